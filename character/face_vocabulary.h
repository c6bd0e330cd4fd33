#pragma once
// The face channel name sets a character can offer (shared/reference/vocabularies.md §2-§4):
// ARKit's 52 blendshapes, the Oculus 15 visemes under their Ready Player Me morph names, and the
// 18 VRM 1.0 expression presets.

#include <array>
#include <string_view>

#include "face/channels.h"

namespace anima::character {

inline constexpr const auto& kArkitShapes = face::kArkitNames;

// Index i is Oculus viseme i (sil, PP, FF, TH, DD, kk, CH, SS, nn, RR, aa, E, ih, oh, ou).
inline constexpr const auto& kVisemeMorphs = face::kVisemeMorphNames;

inline constexpr std::array<std::string_view, 18> kVrmExpressions = {
    "happy", "angry", "sad", "relaxed", "surprised", "aa", "ih", "ou", "ee", "oh",
    "blink", "blinkLeft", "blinkRight", "lookUp", "lookDown", "lookLeft", "lookRight", "neutral"};

}  // namespace anima::character
