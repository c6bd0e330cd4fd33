#pragma once
// Speech timing through an interface: the scheduler asks how long a speech lasts and where its
// markers fall; a TTS engine answers with real timings, the text model below answers without
// audio, deterministically.

#include <memory>
#include <span>
#include <string_view>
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
  // Fills out (reusing its capacity: the scheduler asks for every speech of every block).
  virtual void time(const markup::Behavior& speech, SpeechTimes& out) const = 0;
  SpeechTimes time(const markup::Behavior& speech) const {
    SpeechTimes out;
    time(speech, out);
    return out;
  }
};

// Deterministic text model: words and their syllables (vowel groups), punctuation pauses, and
// explicit marker times where the markup gives them (`<tm time>`, USC/ICT `<sync time>`).
// Rate prosody (Behavior::prosody, kind "rate", VHML SML `<rate speed>`) stretches each word of
// its span, pauses after the word included, by 1 / scale; nested rate spans multiply. The other
// prosody kinds (pitch, range, volume, emphasis, say-as, voice, ...) do not change timing:
// vhml/EXPECTATIONS.md gives emphasis no lengthening.
class TextSpeechModel final : public SpeechTiming {
 public:
  static constexpr double kSyllable_s = 0.19;
  static constexpr double kWordGap_s = 0.05;
  static constexpr double kCommaPause_s = 0.25;
  static constexpr double kSentencePause_s = 0.4;

  using SpeechTiming::time;
  void time(const markup::Behavior& speech, SpeechTimes& out) const override;

  // Per word start times (seconds) for the whitespace-separated words of text, plus the total
  // duration as the last element. Exposed for tests and for visemes without a TTS.
  static std::vector<double> wordStarts(std::string_view text);
  // The same with the rate spans of prosody applied (spans of other kinds are ignored).
  static std::vector<double> wordStarts(std::string_view text, std::span<const markup::ProsodySpan> prosody);
  // The speaking-rate multiplier of word `word` (0-based): the product of the scales of the
  // rate spans that cover it; 1 when none does. A scale that is not a positive finite number
  // counts as 1.
  static double rateOf(uint32_t word, std::span<const markup::ProsodySpan> prosody);
  static int syllables(std::string_view word);

 private:
  // wordStarts() into starts, with slots as scratch; both keep their capacity.
  static void wordStarts(std::string_view text, std::span<const markup::ProsodySpan> prosody,
                         std::vector<double>& slots, std::vector<double>& starts);
};

}  // namespace anima::scheduler
