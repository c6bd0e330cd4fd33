// Private to the speech backends: what a behaviour's prosody spans (markup::ProsodySpan) ask of
// each of its words, as every synthesizer applies them. SSML 1.1 §3.2.4 (prosody: rate as a
// duration factor, pitch as a factor on the baseline, volume as an amplitude factor), §3.2.3
// (break), §3.2.2 (emphasis), as the readers put them in the IR.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "markup/ir.h"

namespace anima::speech::detail {

// The whitespace-separated words of text, as markers and spans count them.
std::vector<std::string_view> splitWords(std::string_view text);

// What the prosody spans ask of one word: rate, pitch and gain factors, a duration stretch from
// emphasis (strong 1.2x longer and 1.4x louder, moderate 1.1x and 1.2x, reduced 0.95x and
// 0.8x), and the pause before it.
struct WordProsody {
  double rate = 1.0, pitch = 1.0, gain = 1.0, stretch = 1.0;
  double break_before_s = 0.0;
};

// One entry per word and one more: a break after the last word (its break_before_s only).
// base_f0_hz: the voice's mean F0, against which pitch in hertz ("120Hz", "+10Hz") is taken;
// 0 when unknown (such spans then change nothing). Spans of other kinds change nothing.
std::vector<WordProsody> wordProsody(size_t words, std::span<const markup::ProsodySpan> spans, double base_f0_hz);

}  // namespace anima::speech::detail
