// SSML 1.1 attribute values (W3C Recommendation 2010): §3.2.4 prosody rate, pitch, range and
// volume, §3.2.3 break time and strength, §3.2.2 emphasis level. The named levels share
// smlLevelScale with VHML's SML, so that "slow" means the same in both languages.
#include "markup/detail/ssml.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "markup/detail/text.h"
#include "markup/detail/vhml_tables.h"

namespace anima::markup::detail {
namespace {

constexpr double kMinScale = 0.05;  // a factor below this would stop the voice, not slow it
constexpr double kMaxScale = 10.0;

std::string_view trim(std::string_view v) {
  while (!v.empty() && isXmlSpace(v.front())) v.remove_prefix(1);
  while (!v.empty() && isXmlSpace(v.back())) v.remove_suffix(1);
  return v;
}

// A number written with a sign ("+20", "-3.5"), as SSML's relative values are.
struct Signed {
  bool relative = false;
  double number = 0.0;
};
std::optional<Signed> signedNumber(std::string_view v) {
  Signed out;
  if (!v.empty() && (v.front() == '+' || v.front() == '-')) out.relative = true;
  if (!v.empty() && v.front() == '+') v.remove_prefix(1);
  if (v.empty() || isXmlSpace(v.front()) || (out.relative && v.front() == '+')) return std::nullopt;
  if (v.front() == '-' && v.size() > 1 && v[1] == '-') return std::nullopt;
  const std::optional<double> n = parseNumber(v);
  if (!n) return std::nullopt;
  out.number = *n;
  return out;
}

bool strip(std::string_view& v, std::string_view suffix) {
  if (!v.ends_with(suffix)) return false;
  v.remove_suffix(suffix.size());
  return true;
}

std::optional<double> inRange(double scale) {
  if (!std::isfinite(scale) || scale < 0.0) return std::nullopt;
  return std::clamp(scale, kMinScale, kMaxScale);
}

// "+20%", "-20%" (relative) or "150%" (a multiplier).
std::optional<double> percentScale(std::string_view v) {
  const std::optional<Signed> s = signedNumber(v);
  if (!s) return std::nullopt;
  return inRange(s->relative ? 1.0 + s->number / 100.0 : s->number / 100.0);
}

}  // namespace

std::optional<double> ssmlRateScale(std::string_view value) {
  std::string_view v = trim(value);
  if (const double level = smlLevelScale("rate", v); level > 0.0) return level;
  if (strip(v, "%")) return percentScale(v);
  const std::optional<Signed> s = signedNumber(v);
  if (!s || s->relative) return std::nullopt;
  return inRange(s->number);
}

std::optional<SsmlPitch> ssmlPitch(std::string_view value) {
  std::string_view v = trim(value);
  if (const double level = smlLevelScale("pitch", v); level > 0.0) return SsmlPitch{level, std::nullopt, false};
  if (strip(v, "%")) {
    const std::optional<Signed> s = signedNumber(v);
    if (!s || !s->relative) return std::nullopt;  // SSML: a pitch percentage is relative
    const std::optional<double> scale = inRange(1.0 + s->number / 100.0);
    if (!scale) return std::nullopt;
    return SsmlPitch{*scale, std::nullopt, false};
  }
  if (strip(v, "st")) {
    const std::optional<Signed> s = signedNumber(v);
    if (!s || !s->relative) return std::nullopt;
    const std::optional<double> scale = inRange(std::exp2(s->number / 12.0));
    if (!scale) return std::nullopt;
    return SsmlPitch{*scale, std::nullopt, false};
  }
  if (strip(v, "Hz")) {
    const std::optional<Signed> s = signedNumber(v);
    if (!s || (!s->relative && (s->number <= 0.0 || s->number > 2000.0)) || std::abs(s->number) > 2000.0)
      return std::nullopt;
    return SsmlPitch{1.0, s->number, !s->relative};
  }
  return std::nullopt;
}

std::optional<double> ssmlVolumeScale(std::string_view value) {
  std::string_view v = trim(value);
  if (v == "silent") return 0.0;
  if (const double level = smlLevelScale("volume", v); level > 0.0) return level;
  if (strip(v, "dB")) {
    const std::optional<Signed> s = signedNumber(v);
    if (!s || !s->relative) return std::nullopt;
    if (s->number < -120.0 || s->number > 40.0) return std::nullopt;
    return std::pow(10.0, s->number / 20.0);
  }
  if (strip(v, "%")) return percentScale(v);
  const std::optional<Signed> s = signedNumber(v);
  if (!s || s->relative || s->number < 0.0 || s->number > 100.0) return std::nullopt;
  return s->number / 100.0;
}

std::optional<double> ssmlBreakTime_s(std::string_view value) {
  std::string_view v = trim(value);
  double factor = 1.0;
  if (strip(v, "ms")) factor = 0.001;
  else if (!strip(v, "s")) return std::nullopt;
  const std::optional<Signed> s = signedNumber(v);
  if (!s || s->relative) return std::nullopt;
  const double seconds = s->number * factor;
  if (!(seconds >= 0.0 && seconds <= 60.0)) return std::nullopt;
  return seconds;
}

std::optional<double> ssmlBreakStrength_s(std::string_view value) {
  const std::string_view v = trim(value);
  if (v == "none") return 0.0;
  if (v == "x-weak") return 0.1;
  if (v == "weak") return 0.25;
  if (v == "medium") return 0.5;
  if (v == "strong") return 1.0;
  if (v == "x-strong") return 1.5;
  return std::nullopt;
}

bool isSsmlEmphasisLevel(std::string_view value) {
  const std::string_view v = trim(value);
  return v == "strong" || v == "moderate" || v == "none" || v == "reduced";
}

std::string secondsText(double seconds) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, seconds);
  return std::string(buffer, r.ptr);
}

}  // namespace anima::markup::detail
