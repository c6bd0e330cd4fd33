// libFuzzer target: any bytes through the glTF / GLB loader; what it accepts goes through the
// report and the GLB writer too. Must never crash, hang or grow without bound, whatever the input
// (DESIGN.md, Hostile input; the "malformed or hostile files give a diagnostic").
// base_dir is "": a .gltf may not reach outside the input for its buffers.
#include <cstddef>
#include <cstdint>
#include <span>

#include "character/character_report.h"
#include "character/gltf_reader.h"
#include "character/gltf_writer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto loaded = anima::character::loadCharacterFromMemory(std::span<const uint8_t>(data, size), "");
  if (!loaded) {
    (void)anima::character::formatError("fuzz.glb", loaded.error());
    return 0;
  }
  const auto report = anima::character::makeReport(loaded.value());
  (void)anima::character::reportJson(report);
  (void)anima::character::reportText(report);
  auto written = anima::character::writeGlb(loaded.value());
  (void)written;
  return 0;
}
