// Front-end benchmarks (DESIGN.md names): pugixml's own parse of the same bytes is the
// reference, so BM_ParseSchedule / BM_PugixmlParse is a ratio measured in one run.
#include <benchmark/benchmark.h>

#include <pugixml.hpp>
#include <string>
#include <vector>

#include "bench/loop/dom_walk.h"
#include "bench/typical_block.h"
#include "markup/reader.h"
#include "scheduler/composer.h"

namespace {

std::vector<std::string> blocksOfSize(size_t bytes) {
  std::vector<std::string> blocks;
  size_t total = 0;
  for (int i = 0; total < bytes || blocks.empty(); ++i) {
    blocks.push_back(anima::bench::typicalBlock(i));
    total += blocks.back().size();
  }
  return blocks;
}

size_t totalBytes(const std::vector<std::string>& blocks) {
  size_t n = 0;
  for (const auto& b : blocks) n += b.size();
  return n;
}

const std::string kFile = "bench.bml";

// One block's bytes read as the CLI reads a file.
anima::markup::Document readBytes(const std::string& bytes, anima::markup::Diagnostics& diags) {
  anima::markup::ReadOptions options;
  options.file = kFile;
  return anima::markup::readDocument(bytes, options, diags);
}

// Reads the bytes and submits every block read to composer at submitted_s.
void readAndSubmit(const std::string& bytes, anima::scheduler::Composer& composer, double submitted_s) {
  anima::markup::Diagnostics diags;
  auto doc = readBytes(bytes, diags);
  for (auto& block : doc.blocks)
    composer.submit(std::make_shared<const anima::markup::Block>(std::move(block)), kFile, submitted_s, diags);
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
      readAndSubmit(b, composer, t);
      t += 100.0;  // one block after the other: ids never clash
    }
    benchmark::DoNotOptimize(composer.plans().data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * totalBytes(blocks)));
}

// parseSchedule with a Composer of its own per block, so that nothing a block leaves is kept
// after it is planned: against BM_ParseSchedule/10MB, what keeping every plan (as the CLI must)
// costs in cold memory. Not a goal, a diagnostic (docs/BENCHMARKS.md, fifth run).
void parseScheduleNoHistory(benchmark::State& state, size_t bytes) {
  auto blocks = blocksOfSize(bytes);
  anima::scheduler::TextSpeechModel speech;
  anima::scheduler::Scene scene = anima::scheduler::defaultScene();
  for (auto _ : state) {
    for (const auto& b : blocks) {
      anima::scheduler::Composer composer(speech, scene);
      readAndSubmit(b, composer, 0.0);
      benchmark::DoNotOptimize(composer.plans().data());
    }
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * totalBytes(blocks)));
}

// Diagnostics, not goals: the parts of BM_ParseSchedule/1KB measured in the same run, each as a
// ratio to BM_PugixmlParse/1KB. domWalk is pugixml's parse plus the least walk of its DOM into
// flat views (bench/loop/dom_walk.h), the floor under any reader built on pugixml; read is
// readDocument alone (pugixml, the BML reader, the IR), without scheduling.
void domWalk(benchmark::State& state, size_t bytes) {
  auto blocks = blocksOfSize(bytes);
  pugi::xml_document doc;
  anima::bench::FlatBlock flat;
  for (auto _ : state) {
    for (const auto& b : blocks) {
      doc.load_buffer(b.data(), b.size(), pugi::parse_default | pugi::parse_ws_pcdata);
      benchmark::DoNotOptimize(anima::bench::walkBlock(doc, flat));
    }
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * totalBytes(blocks)));
}

void readOnly(benchmark::State& state, size_t bytes) {
  auto blocks = blocksOfSize(bytes);
  for (auto _ : state) {
    for (const auto& b : blocks) {
      anima::markup::Diagnostics diags;
      auto doc = readBytes(b, diags);
      benchmark::DoNotOptimize(doc.blocks.data());
    }
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * totalBytes(blocks)));
}

void BM_PugixmlParse_1KB(benchmark::State& s) { pugixmlParse(s, 1000); }
void BM_ParseSchedule_1KB(benchmark::State& s) { parseSchedule(s, 1000); }
void BM_DomWalk_1KB(benchmark::State& s) { domWalk(s, 1000); }
void BM_Read_1KB(benchmark::State& s) { readOnly(s, 1000); }
void BM_PugixmlParse_10MB(benchmark::State& s) { pugixmlParse(s, 10u << 20); }
void BM_ParseSchedule_10MB(benchmark::State& s) { parseSchedule(s, 10u << 20); }
void BM_ParseScheduleNoHistory_10MB(benchmark::State& s) { parseScheduleNoHistory(s, 10u << 20); }

}  // namespace

BENCHMARK(BM_PugixmlParse_1KB)->Name("BM_PugixmlParse/1KB");
BENCHMARK(BM_ParseSchedule_1KB)->Name("BM_ParseSchedule/1KB");
BENCHMARK(BM_DomWalk_1KB)->Name("BM_DomWalk/1KB");
BENCHMARK(BM_Read_1KB)->Name("BM_Read/1KB");
BENCHMARK(BM_PugixmlParse_10MB)->Name("BM_PugixmlParse/10MB")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParseSchedule_10MB)->Name("BM_ParseSchedule/10MB")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParseScheduleNoHistory_10MB)->Name("BM_ParseScheduleNoHistory/10MB")->Unit(benchmark::kMillisecond);
