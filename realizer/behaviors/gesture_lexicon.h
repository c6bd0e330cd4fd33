#pragma once
// The gesture lexicon: key poses per lexeme in normalized humanoid space (character/rig.h), in
// the spirit of AsapRealizer's gesture binding and Greta's gestuary. The built-in lexicon is the
// data file realizer/data/gestures.json, compiled into the binary; `--lexicon F` merges a user's
// file of the same format over it (a lexeme given again replaces the built-in one). The format
// is documented in the file's "about" entry and in docs/DESIGN.md.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace anima::realizer {

// One arm's posture: normalized rotations of the shoulder, upper arm, lower arm and hand, and the
// curl of each finger (thumb, index, middle, ring, little; degrees). Always for the right arm;
// mirrored() gives the left.
struct ArmPose {
  glm::quat shoulder{1.0f, 0.0f, 0.0f, 0.0f};
  glm::quat upper{1.0f, 0.0f, 0.0f, 0.0f};
  glm::quat lower{1.0f, 0.0f, 0.0f, 0.0f};
  glm::quat hand{1.0f, 0.0f, 0.0f, 0.0f};
  std::array<float, 5> curl_deg{};
};

ArmPose mirroredPose(const ArmPose& pose);
// Component-wise slerp (shortest arc) and linear curl; u in [0,1].
ArmPose blendPose(const ArmPose& a, const ArmPose& b, float u);

// The right arm's key poses of one hand's part of a gesture.
struct HandForm {
  ArmPose ready;                 // reached by `ready`, held to strokeStart
  std::vector<ArmPose> stroke;   // spread over strokeStart..strokeEnd; the last is held to relax
  int peak = 0;                  // stroke[peak] falls on the stroke sync point
};

enum class Hands : uint8_t { One, Both };

struct GestureForm {
  std::string lexeme;
  std::string description;
  std::string timing = "BEAT";   // the scheduler lexicon entry whose phase durations a new lexeme borrows
  Hands hands = Hands::One;
  HandForm right;
  std::optional<HandForm> left;  // a BOTH gesture whose left hand does not mirror the right (right-arm space)
};

// What a lexeme name resolved to.
struct GestureMatch {
  const GestureForm* form = nullptr;  // nullptr: nothing fits
  bool exact = false;                 // the name itself is in the lexicon
  std::string how;                    // for the warning when not exact: "GREET_GES_R read as WAVE (right hand)"
  int hand = 0;                       // -1 left, +1 right, 0 as the mode says
};

// The arms of a posture pose part (ARMS_CROSSED, ...): right-arm space, left mirrored.
struct PostureArms {
  ArmPose right;
  std::optional<ArmPose> left;
};

class GestureLexicon {
 public:
  // The built-in lexicon (parsed once, thread-safe).
  static const GestureLexicon& builtIn();

  // Merges a lexicon file's JSON text over this one. On failure returns the reason
  // ("gestures.WAVE.stroke[1].upper: expected 3 numbers") and leaves this lexicon unchanged.
  std::optional<std::string> merge(std::string_view json_text);

  const GestureForm* find(std::string_view upper_lexeme) const;
  // Exact name, else an alias, else by its parts: a hand suffix (_R, _L, _RIGHT, _LEFT, RIGHT,
  // LEFT) and a known lexeme or alias inside the name (Greta's GREET_GES_R, DEICTIC_YOU,
  // BEAT_GES_L), compared case-insensitively.
  GestureMatch resolve(std::string_view name) const;

  const ArmPose& rest() const { return rest_; }
  const PostureArms* posture(std::string_view upper_lexeme) const {
    auto it = postures_.find(upper_lexeme);
    return it == postures_.end() ? nullptr : &it->second;
  }
  const std::map<std::string, GestureForm, std::less<>>& forms() const { return forms_; }
  const std::map<std::string, std::string, std::less<>>& aliases() const { return aliases_; }

 private:
  ArmPose rest_;
  std::map<std::string, std::array<float, 5>> shapes_;  // hand shapes by name: finger curls (deg)
  std::map<std::string, GestureForm, std::less<>> forms_;
  std::map<std::string, std::string, std::less<>> aliases_;
  std::map<std::string, PostureArms, std::less<>> postures_;
};

}  // namespace anima::realizer
