// libFuzzer target: any bytes through the BML reader (markup/reader.h). Must never crash, hang
// or grow without bound, whatever the input (DESIGN.md, Hostile input).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "markup/reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  anima::markup::ReadOptions options;
  options.file = "fuzz.bml";
  anima::markup::Diagnostics diagnostics;
  anima::markup::Document doc = anima::markup::readDocument(bytes, options, diagnostics);
  // Scheduler stage goes here once it joins the target (link anima_scheduler in
  // fuzz/CMakeLists.txt): schedule `doc` and discard the plan.
  (void)doc;
  for (const auto& d : diagnostics.items()) (void)anima::markup::formatDiagnostic(d);
  return 0;
}
