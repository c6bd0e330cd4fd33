// libFuzzer target: any bytes through the readers, as VHML documents are (markup/reader.h).
// Must never crash, hang or grow without bound, whatever the input (DESIGN.md, Hostile input).
// The seed corpus is tests/data/conformance/vhml/.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "markup/reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  anima::markup::ReadOptions options;
  options.file = "fuzz.vhml";
  anima::markup::Diagnostics diagnostics;
  anima::markup::Document doc = anima::markup::readDocument(bytes, options, diagnostics);
  (void)doc;
  for (const auto& d : diagnostics.items()) (void)anima::markup::formatDiagnostic(d);
  return 0;
}
