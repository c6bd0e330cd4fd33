// libFuzzer target: any bytes through the reader and the scheduler (a realizer session on the
// virtual clock: read, plan, compose, feedback). Must never crash, hang or grow without bound,
// whatever the input (DESIGN.md, Hostile input). The reader dispatches on the root element, so
// mutated inputs also reach the FML, VHML and MPML readers.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "realizer/session.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  anima::realizer::Session session;
  session.submit(bytes, "fuzz.bml", ".", 0.0);
  session.submit(bytes, "fuzz.bml", ".", 0.5);  // composition against the first copy
  auto feedback = session.feedback();
  for (const auto& issue : session.issues()) (void)anima::markup::formatDiagnostic(issue.diagnostic);
  (void)feedback;
  return 0;
}
