// libFuzzer target: any bytes as a markup document through the whole of `anima realize`: read and
// plan in a realizer session (as the CLI does), realize on the embedded default character, write
// the timeline JSON. Must never crash, hang or grow without bound, whatever the input (DESIGN.md,
// Hostile input). The run is capped at 20 s of realizer clock and sampled at 10 fps, so one input
// costs at most 201 frames whatever times the document asks for.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "character/default_character.h"
#include "markup/diagnostics.h"
#include "realizer/outputs/timeline.h"
#include "realizer/realize.h"
#include "realizer/session.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  anima::realizer::Session session;
  session.submit(bytes, "fuzz.bml", ".", 0.0);
  anima::realizer::RealizeOptions options;
  options.fps = 10.0;
  options.max_duration_s = 20.0;
  anima::markup::Diagnostics diagnostics;
  const auto& character = anima::character::defaultCharacter();
  const anima::realizer::Realized realized = anima::realizer::realize(session.plans(), character, options, diagnostics);
  for (const auto& d : diagnostics.items()) (void)anima::markup::formatDiagnostic(d);
  (void)anima::realizer::timelineJson(realized, character, session.feedback());
  return 0;
}
