#pragma once
// Binding face channels (ARKit 52, Oculus 15 visemes, VRM expressions) to what a character has:
// morph targets by name, VRM expressions, or jaw and eye bones. Computed once per character; the
// face module drives the result by index (no string lookups per frame).

#include <string>
#include <vector>

#include "character/character.h"
#include "character/face_vocabulary.h"

namespace anima::character {

enum class BindVia : uint8_t {
  None,        // the character lacks this channel
  Morph,       // morph targets of the same name (in every mesh that has one)
  Expression,  // a VRM expression's morph binds (e.g. eyeBlinkLeft -> blinkLeft)
  Bone,        // a jaw or eye bone (jawOpen, eyeLook*) rotated by the face module
};

struct ChannelBinding {
  std::string channel;           // "jawOpen", "viseme_aa", "happy"
  BindVia via = BindVia::None;
  std::vector<MorphBind> morphs; // Morph / Expression: which targets, at which weight
  int joint = -1;                // Bone: the joint index
};

struct FaceBinding {
  std::vector<ChannelBinding> arkit;        // kArkitShapes order
  std::vector<ChannelBinding> visemes;      // kVisemeMorphs order
  std::vector<ChannelBinding> expressions;  // kVrmExpressions order
  int jaw = -1, left_eye = -1, right_eye = -1;  // joint indices (humanoid jaw/leftEye/rightEye)
};

// Morph targets named `name` in any mesh: exact, else case-insensitive, else with a
// "prefix." stripped (Apple "blendShape1.jawOpen"), else Face Cap's `_L`/`_R` for Left/Right.
std::vector<MorphBind> findMorphs(const Character& character, std::string_view name);

FaceBinding bindFace(const Character& character);

}  // namespace anima::character
