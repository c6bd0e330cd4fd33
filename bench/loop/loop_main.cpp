// anima-bench-loop: reads (and schedules) the typical block N times, for instruction counts
// under callgrind (scripts/instruction_counts.sh), which are deterministic where times on a
// shared machine are not. docs/BENCHMARKS.md quotes them.
//
//   anima-bench-loop pugixml|domwalk|read|schedule N
//
// domwalk is pugixml's parse plus the least walk of its DOM into flat views (dom_walk.h): the
// floor under what read + IR can cost.
#include <pugixml.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "bench/loop/dom_walk.h"
#include "bench/typical_block.h"
#include "markup/reader.h"
#include "scheduler/composer.h"

int main(int argc, char** argv) {
  if (argc != 3 || (std::strcmp(argv[1], "pugixml") != 0 && std::strcmp(argv[1], "domwalk") != 0 &&
                    std::strcmp(argv[1], "read") != 0 && std::strcmp(argv[1], "schedule") != 0)) {
    std::fprintf(stderr, "usage: anima-bench-loop pugixml|domwalk|read|schedule N\n");
    return 2;
  }
  const std::string mode = argv[1];
  const long n = std::atol(argv[2]);
  const std::string block = anima::bench::typicalBlock(1);
  anima::scheduler::TextSpeechModel speech;
  const anima::scheduler::Scene scene = anima::scheduler::defaultScene();
  pugi::xml_document doc;
  anima::bench::FlatBlock flat;
  size_t count = 0;
  for (long k = 0; k < n; ++k) {
    if (mode == "pugixml") {
      count += doc.load_buffer(block.data(), block.size(), pugi::parse_default | pugi::parse_ws_pcdata) ? 1 : 0;
      continue;
    }
    if (mode == "domwalk") {
      doc.load_buffer(block.data(), block.size(), pugi::parse_default | pugi::parse_ws_pcdata);
      count += anima::bench::walkBlock(doc, flat) > 0 ? 1 : 0;
      continue;
    }
    anima::markup::Diagnostics diags;
    anima::markup::ReadOptions options;
    options.file = "bench.bml";
    auto read = anima::markup::readDocument(block, options, diags);
    if (mode == "read") {
      count += read.blocks.size();
      continue;
    }
    anima::scheduler::Composer composer(speech, scene);
    for (auto& b : read.blocks)
      composer.submit(std::make_shared<const anima::markup::Block>(std::move(b)), options.file, 0.0, diags);
    count += composer.plans().size();
  }
  std::printf("%zu\n", count);
  return count == static_cast<size_t>(n) ? 0 : 1;
}
