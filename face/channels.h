// The face's output channels: ARKit's 52 blendshapes and the Oculus 15 visemes, as dense arrays of
// weights in [0,1] (shared/reference/vocabularies.md §3, §4.1). Every face job writes a FaceWeights;
// the character binding maps the channels onto whatever morphs a model really has.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace anima::face {

inline constexpr std::size_t kArkitCount = 52;
inline constexpr std::size_t kVisemeCount = 15;

// The channel names, the vocabulary every module binds by (shared/reference/vocabularies.md):
// ARKit's 52 blendshapes in Apple's order, and the Oculus 15 visemes under their Ready Player Me
// morph names (index i is Oculus viseme i).
inline constexpr std::array<std::string_view, kArkitCount> kArkitNames = {
    "eyeBlinkLeft", "eyeLookDownLeft", "eyeLookInLeft", "eyeLookOutLeft", "eyeLookUpLeft", "eyeSquintLeft",
    "eyeWideLeft", "eyeBlinkRight", "eyeLookDownRight", "eyeLookInRight", "eyeLookOutRight", "eyeLookUpRight",
    "eyeSquintRight", "eyeWideRight", "jawForward", "jawLeft", "jawRight", "jawOpen", "mouthClose",
    "mouthFunnel", "mouthPucker", "mouthLeft", "mouthRight", "mouthSmileLeft", "mouthSmileRight",
    "mouthFrownLeft", "mouthFrownRight", "mouthDimpleLeft", "mouthDimpleRight", "mouthStretchLeft",
    "mouthStretchRight", "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper",
    "mouthPressLeft", "mouthPressRight", "mouthLowerDownLeft", "mouthLowerDownRight", "mouthUpperUpLeft",
    "mouthUpperUpRight", "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft",
    "browOuterUpRight", "cheekPuff", "cheekSquintLeft", "cheekSquintRight", "noseSneerLeft",
    "noseSneerRight", "tongueOut"};
inline constexpr std::array<std::string_view, kVisemeCount> kVisemeMorphNames = {
    "viseme_sil", "viseme_PP", "viseme_FF", "viseme_TH", "viseme_DD", "viseme_kk", "viseme_CH", "viseme_SS",
    "viseme_nn", "viseme_RR", "viseme_aa", "viseme_E", "viseme_I", "viseme_O", "viseme_U"};

// Oculus / OpenXR XrFaceTrackingVisemeMETA order 0..14.
enum class Viseme : std::uint8_t { sil, PP, FF, TH, DD, kk, CH, SS, nn, RR, aa, E, ih, oh, ou };

// Apple ARFaceAnchor.BlendShapeLocation, in the order of character::kArkitShapes (a test checks it).
// Left and Right are the face's own sides.
enum class Arkit : std::uint8_t {
  eyeBlinkLeft, eyeLookDownLeft, eyeLookInLeft, eyeLookOutLeft, eyeLookUpLeft, eyeSquintLeft, eyeWideLeft,
  eyeBlinkRight, eyeLookDownRight, eyeLookInRight, eyeLookOutRight, eyeLookUpRight, eyeSquintRight, eyeWideRight,
  jawForward, jawLeft, jawRight, jawOpen,
  mouthClose, mouthFunnel, mouthPucker, mouthLeft, mouthRight, mouthSmileLeft, mouthSmileRight,
  mouthFrownLeft, mouthFrownRight, mouthDimpleLeft, mouthDimpleRight, mouthStretchLeft, mouthStretchRight,
  mouthRollLower, mouthRollUpper, mouthShrugLower, mouthShrugUpper, mouthPressLeft, mouthPressRight,
  mouthLowerDownLeft, mouthLowerDownRight, mouthUpperUpLeft, mouthUpperUpRight,
  browDownLeft, browDownRight, browInnerUp, browOuterUpLeft, browOuterUpRight,
  cheekPuff, cheekSquintLeft, cheekSquintRight, noseSneerLeft, noseSneerRight, tongueOut,
};

constexpr std::size_t index(Arkit a) { return static_cast<std::size_t>(a); }
constexpr std::size_t index(Viseme v) { return static_cast<std::size_t>(v); }

// One frame of face output. Weights are ratios in [0,1]; jobs that add clamp at the end.
struct FaceWeights {
  std::array<float, kArkitCount> arkit{};
  std::array<float, kVisemeCount> viseme{};

  float& operator[](Arkit a) { return arkit[index(a)]; }
  float operator[](Arkit a) const { return arkit[index(a)]; }
  float& operator[](Viseme v) { return viseme[index(v)]; }
  float operator[](Viseme v) const { return viseme[index(v)]; }
};

// ARKit name of channel i ("eyeBlinkLeft"); empty when i >= kArkitCount.
std::string_view arkitName(std::size_t i);
// Ready Player Me morph name of viseme i ("viseme_sil" ... "viseme_I", "viseme_O", "viseme_U");
// empty when i >= kVisemeCount.
std::string_view visemeName(std::size_t i);
// Oculus short name of viseme i ("sil", "PP", ... "ih", "oh", "ou"); empty when out of range.
std::string_view visemeShortName(std::size_t i);

// Which side of the face an ARKit channel belongs to (Center: one shape for both sides).
enum class Side : std::uint8_t { Both, Left, Right };
enum class ChannelSide : std::uint8_t { Center, Left, Right };
ChannelSide channelSide(Arkit a);

}  // namespace anima::face
