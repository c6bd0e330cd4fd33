// Front-end benchmarks (DESIGN.md names): pugixml's own parse of the same bytes is the
// reference, so BM_ParseSchedule / BM_PugixmlParse is a ratio measured in one run.
#include <benchmark/benchmark.h>

#include <pugixml.hpp>
#include <string>
#include <vector>

#include "markup/reader.h"
#include "realizer/session.h"
#include "scheduler/composer.h"

namespace {

// A typical block (~1 KB): speech with markers, a beat on a marker, a nod, a gaze, a face.
std::string typicalBlock(int n) {
  std::string id = "bml" + std::to_string(n);
  std::string s =
      "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"" + id + "\" characterId=\"doctor\">\n"
      "  <speech id=\"s1\">\n"
      "    <text>Welcome <sync id=\"tm1\"/>ladies and <sync id=\"tm2\"/>gentlemen, to the humble abode\n"
      "      of the <sync id=\"tm3\"/>doctor. Please sit down and <sync id=\"tm4\"/>make yourselves at home.</text>\n"
      "  </speech>\n"
      "  <gesture id=\"g1\" lexeme=\"BEAT\" mode=\"RIGHT_HAND\" stroke=\"s1:tm1\"/>\n"
      "  <gesture id=\"g2\" lexeme=\"BEAT\" mode=\"LEFT_HAND\" stroke=\"s1:tm3\" relax=\"s1:tm4\"/>\n"
      "  <head id=\"h1\" lexeme=\"NOD\" repetition=\"2\" amount=\"0.4\" stroke=\"s1:tm2\"/>\n"
      "  <gaze id=\"z1\" target=\"camera\" influence=\"HEAD\" start=\"0\" ready=\"s1:tm1\" relax=\"s1:tm4\"/>\n"
      "  <faceLexeme id=\"f1\" lexeme=\"RAISE_BROWS\" amount=\"0.6\" start=\"s1:tm2\" end=\"s1:tm3+0.2\"/>\n"
      "  <constraint id=\"c1\">\n"
      "    <before ref=\"s1:end\"><sync ref=\"g2:end\"/></before>\n"
      "  </constraint>\n"
      "</bml>\n";
  return s;
}

std::vector<std::string> blocksOfSize(size_t bytes) {
  std::vector<std::string> blocks;
  size_t total = 0;
  for (int i = 0; total < bytes || blocks.empty(); ++i) {
    blocks.push_back(typicalBlock(i));
    total += blocks.back().size();
  }
  return blocks;
}

size_t totalBytes(const std::vector<std::string>& blocks) {
  size_t n = 0;
  for (const auto& b : blocks) n += b.size();
  return n;
}

void pugixmlParse(benchmark::State& state, size_t bytes) {
  auto blocks = blocksOfSize(bytes);
  pugi::xml_document doc;
  for (auto _ : state) {
    for (const auto& b : blocks) {
      auto r = doc.load_buffer(b.data(), b.size(), pugi::parse_default | pugi::parse_ws_pcdata);
      benchmark::DoNotOptimize(r);
    }
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * totalBytes(blocks)));
}

void parseSchedule(benchmark::State& state, size_t bytes) {
  auto blocks = blocksOfSize(bytes);
  anima::scheduler::TextSpeechModel speech;
  anima::scheduler::Scene scene = anima::scheduler::defaultScene();
  for (auto _ : state) {
    anima::scheduler::Composer composer(speech, scene);
    double t = 0;
    for (const auto& b : blocks) {
      anima::markup::Diagnostics diags;
      anima::markup::ReadOptions options;
      options.file = "bench.bml";
      auto doc = anima::markup::readDocument(b, options, diags);
      for (auto& block : doc.blocks)
        composer.submit(std::make_shared<const anima::markup::Block>(std::move(block)), options.file, t, diags);
      t += 100.0;  // one block after the other: ids never clash
    }
    benchmark::DoNotOptimize(composer.plans().data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * totalBytes(blocks)));
}

void BM_PugixmlParse_1KB(benchmark::State& s) { pugixmlParse(s, 1000); }
void BM_ParseSchedule_1KB(benchmark::State& s) { parseSchedule(s, 1000); }
void BM_PugixmlParse_10MB(benchmark::State& s) { pugixmlParse(s, 10u << 20); }
void BM_ParseSchedule_10MB(benchmark::State& s) { parseSchedule(s, 10u << 20); }

void BM_SubmitToFirstFeedback(benchmark::State& state) {
  const std::string block = typicalBlock(1);
  for (auto _ : state) {
    anima::realizer::Session session;
    session.submit(block, "bench.bml", ".", 0.0);
    auto events = session.feedback();
    for (const auto& e : events)
      if (e.kind == anima::realizer::FeedbackKind::BlockStart) {
        benchmark::DoNotOptimize(e.line.data());
        break;
      }
  }
}

}  // namespace

BENCHMARK(BM_PugixmlParse_1KB)->Name("BM_PugixmlParse/1KB");
BENCHMARK(BM_ParseSchedule_1KB)->Name("BM_ParseSchedule/1KB");
BENCHMARK(BM_PugixmlParse_10MB)->Name("BM_PugixmlParse/10MB")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParseSchedule_10MB)->Name("BM_ParseSchedule/10MB")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SubmitToFirstFeedback)->Unit(benchmark::kMicrosecond);
