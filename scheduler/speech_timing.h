#pragma once
// Speech timing through an interface: the scheduler asks how long a speech lasts and where its
// markers fall; a TTS engine answers with real timings, the text model below answers without
// audio, deterministically.

#include <memory>
#include <vector>

#include "markup/ir.h"

namespace anima::scheduler {

struct SpeechTimes {
  double duration_s = 0.0;
  std::vector<double> marker_s;  // one per markup marker, in IR order; seconds after speech start
};

class SpeechTiming {
 public:
  virtual ~SpeechTiming() = default;
  virtual SpeechTimes time(const markup::Behavior& speech) const = 0;
};

// Deterministic text model: words and their syllables (vowel groups), punctuation pauses, and
// explicit marker times where the markup gives them (`<tm time>`, USC/ICT `<sync time>`).
class TextSpeechModel final : public SpeechTiming {
 public:
  static constexpr double kSyllable_s = 0.19;
  static constexpr double kWordGap_s = 0.05;
  static constexpr double kCommaPause_s = 0.25;
  static constexpr double kSentencePause_s = 0.4;

  SpeechTimes time(const markup::Behavior& speech) const override;

  // Per word start times (seconds) for the whitespace-separated words of text, plus the total
  // duration as the last element. Exposed for tests and for visemes without a TTS.
  static std::vector<double> wordStarts(std::string_view text);
  static int syllables(std::string_view word);
};

}  // namespace anima::scheduler
