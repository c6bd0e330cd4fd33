#pragma once
// Private to markup/: the VHML element tables (EML, GML, FAML, SML) as data, shared by the
// reader (vhml_reader.cpp) and `anima lexicon` (vhml_vocabulary.cpp). Spellings from the VHML
// working draft as far as it is known (shared/reference/fml-vhml-mpml.md §4); mappings from
// tests/data/conformance/vhml/EXPECTATIONS.md.

#include <string_view>

#include "markup/behavior_types.h"

namespace anima::markup::detail {

enum class VhmlChannel : uint8_t { None, Gaze, Head, Gesture };

// An EML emotion, GML gesture or FAML action that becomes one behaviour.
struct VhmlAction {
  std::string_view element;
  BehaviorType type;
  std::string_view lexeme;     // faceLexeme/head/gesture lexeme; for `which` variants see below
  std::string_view direction;  // gaze offsetDirection
  std::string_view influence;  // gaze influence
  int au = 0;                  // faceFacs action unit
  VhmlChannel channel = VhmlChannel::None;
  std::string_view left_lexeme = {};   // which="left"
  std::string_view right_lexeme = {};  // which="right"
};

inline constexpr VhmlAction kVhmlActions[] = {
    // GML
    {"agree", BehaviorType::Head, "NOD", "", "", 0, VhmlChannel::Head},
    {"disagree", BehaviorType::Head, "SHAKE", "", "", 0, VhmlChannel::Head},
    {"concentrate", BehaviorType::FaceLexeme, "LOWER_BROWS", "", "", 0, VhmlChannel::None},
    {"smile", BehaviorType::FaceLexeme, "RAISE_MOUTH_CORNERS", "", "", 0, VhmlChannel::None},
    {"shrug", BehaviorType::Gesture, "SHRUG", "", "", 0, VhmlChannel::Gesture},
    {"sigh", BehaviorType::Gesture, "SIGH", "", "", 0, VhmlChannel::Gesture},
    // FAML
    {"look-left", BehaviorType::Gaze, "", "LEFT", "HEAD", 0, VhmlChannel::Gaze},
    {"look-right", BehaviorType::Gaze, "", "RIGHT", "HEAD", 0, VhmlChannel::Gaze},
    {"look-up", BehaviorType::Gaze, "", "UP", "HEAD", 0, VhmlChannel::Gaze},
    {"look-down", BehaviorType::Gaze, "", "DOWN", "HEAD", 0, VhmlChannel::Gaze},
    {"eyes-left", BehaviorType::Gaze, "", "LEFT", "EYES", 0, VhmlChannel::Gaze},
    {"eyes-right", BehaviorType::Gaze, "", "RIGHT", "EYES", 0, VhmlChannel::Gaze},
    {"eyes-up", BehaviorType::Gaze, "", "UP", "EYES", 0, VhmlChannel::Gaze},
    {"eyes-down", BehaviorType::Gaze, "", "DOWN", "EYES", 0, VhmlChannel::Gaze},
    {"head-left", BehaviorType::Head, "TURN_LEFT", "", "", 0, VhmlChannel::Head},
    {"head-right", BehaviorType::Head, "TURN_RIGHT", "", "", 0, VhmlChannel::Head},
    {"head-up", BehaviorType::Head, "TURN_UP", "", "", 0, VhmlChannel::Head},
    {"head-down", BehaviorType::Head, "TURN_DOWN", "", "", 0, VhmlChannel::Head},
    {"head-roll-left", BehaviorType::Head, "TILT_LEFT", "", "", 0, VhmlChannel::Head},
    {"head-roll-right", BehaviorType::Head, "TILT_RIGHT", "", "", 0, VhmlChannel::Head},
    {"eyebrow-up", BehaviorType::FaceLexeme, "RAISE_BROWS", "", "", 0, VhmlChannel::None, "RAISE_LEFT_BROW", "RAISE_RIGHT_BROW"},
    {"eyebrow-down", BehaviorType::FaceLexeme, "LOWER_BROWS", "", "", 0, VhmlChannel::None, "LOWER_LEFT_BROW", "LOWER_RIGHT_BROW"},
    {"eye-blink", BehaviorType::FaceFacs, "", "", "", 45, VhmlChannel::None},
    {"wink", BehaviorType::FaceFacs, "", "", "", 46, VhmlChannel::None},
    {"open-eyes", BehaviorType::FaceLexeme, "WIDEN_EYES", "", "", 0, VhmlChannel::None},
    {"close-eyes", BehaviorType::FaceLexeme, "CLOSE_EYES", "", "", 0, VhmlChannel::None},
    {"jaw-open", BehaviorType::FaceLexeme, "OPEN_MOUTH", "", "", 0, VhmlChannel::None},
};

inline const VhmlAction* findVhmlAction(std::string_view element) {
  for (const auto& a : kVhmlActions)
    if (a.element == element) return &a;
  return nullptr;
}

// EML emotions: spans; the faceLexeme lexeme is the element name in upper case.
inline constexpr std::string_view kVhmlEmotions[] = {"afraid", "angry",   "confused", "dazed", "disgusted",
                                                     "happy",  "neutral", "sad",      "surprised"};

inline bool isVhmlEmotion(std::string_view element) {
  for (auto e : kVhmlEmotions)
    if (e == element) return true;
  return false;
}

// SML elements that only shape the voice: a ProsodySpan each, no behaviour, no diagnostic.
struct SmlProsody {
  std::string_view element;
  std::string_view kind;       // ProsodySpan::kind
  std::string_view attribute;  // the attribute whose value is kept ("" = none)
  std::string_view kind2 = {};       // a second span (pitch range)
  std::string_view attribute2 = {};
};

inline constexpr SmlProsody kSmlProsody[] = {
    {"rate", "rate", "speed"},
    {"pitch", "pitch", "middle", "range", "range"},
    {"volume", "volume", "level"},
    {"say-as", "say-as", "type"},
    {"voice", "voice", "name"},
    {"speaker", "voice", "name"},
    {"phoneme", "phoneme", "ph"},
    {"engine", "engine", "id"},
    {"emphasise-syllable", "emphasis", "target"},
};

inline const SmlProsody* findSmlProsody(std::string_view element) {
  for (const auto& p : kSmlProsody)
    if (p.element == element) return &p;
  return nullptr;
}

// Gap of a pause/break level in seconds; negative when the level is unknown.
inline double smlGap_s(std::string_view level) {
  if (level == "none") return 0.0;
  if (level == "short" || level == "small" || level == "weak" || level == "x-weak") return 0.25;
  if (level == "medium") return 0.5;
  if (level == "long" || level == "large" || level == "strong" || level == "x-strong") return 1.0;
  return -1.0;
}

// Multiplier for a named rate/pitch/volume level; 0 when the name is not a level.
inline double smlLevelScale(std::string_view kind, std::string_view level) {
  if (level == "medium" || level == "default") return 1.0;
  if (kind == "rate") {
    if (level == "x-slow") return 0.5;
    if (level == "slow") return 0.75;
    if (level == "fast") return 1.25;
    if (level == "x-fast") return 1.5;
  } else if (kind == "volume") {
    if (level == "silent") return 1e-6;
    if (level == "x-soft") return 0.25;
    if (level == "soft") return 0.5;
    if (level == "loud") return 1.5;
    if (level == "x-loud") return 2.0;
  } else if (kind == "pitch" || kind == "range") {
    if (level == "x-low") return 0.7;
    if (level == "low") return 0.85;
    if (level == "high") return 1.15;
    if (level == "x-high") return 1.3;
  }
  return 0.0;
}

}  // namespace anima::markup::detail
