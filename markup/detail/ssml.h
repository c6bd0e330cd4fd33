#pragma once
// Private to markup/: SSML 1.1 values inside BML speech descriptions, as the IR's prosody spans
// carry them (ProsodySpan::scale is a multiplier, a break's value is seconds). W3C SSML 1.1
// §3.2.4 (prosody), §3.2.3 (break), §3.2.2 (emphasis). Each parser returns nullopt for a value
// it cannot read; the reader then warns and ignores the attribute.

#include <optional>
#include <string>
#include <string_view>

namespace anima::markup::detail {

// rate: x-slow|slow|medium|fast|x-fast|default, a non-negative number ("1.5", a multiplier),
// "150%" (a multiplier), "+20%" / "-20%" (relative). The factor on the speaking rate.
std::optional<double> ssmlRateScale(std::string_view value);
// pitch (and range): x-low..x-high|default, "+20%", "+2st" (semitones), "+10Hz" / "120Hz".
// Hertz need the voice's baseline, which the reader does not know: for them scale is 1 and
// hertz is set (absolute = true for "120Hz"), and the synthesizer resolves them.
struct SsmlPitch {
  double scale = 1.0;
  std::optional<double> hertz;
  bool absolute = false;
};
std::optional<SsmlPitch> ssmlPitch(std::string_view value);
// volume: silent|x-soft|soft|medium|loud|x-loud|default, "+6dB" / "-6dB", "+10%" (relative),
// "50%" (a multiplier), a number 0..100 (100 = the default level). An amplitude factor.
std::optional<double> ssmlVolumeScale(std::string_view value);
// break time: "500ms", "1s", "1.5s" (SSML requires the unit). Seconds, 0..60.
std::optional<double> ssmlBreakTime_s(std::string_view value);
// break strength: none|x-weak|weak|medium|strong|x-strong. Seconds of pause.
std::optional<double> ssmlBreakStrength_s(std::string_view value);
// emphasis level: strong|moderate|none|reduced.
bool isSsmlEmphasisLevel(std::string_view value);
// Seconds as the IR's break spans carry them ("0.5"): shortest round-trip form.
std::string secondsText(double seconds);

}  // namespace anima::markup::detail
