// Keyframe clips: per-joint rotation and translation tracks and named scalar tracks.
//
// Editable RawClip -> buildClip() -> immutable Clip (flat key arrays, one allocation per array,
// rotations pre-aligned to one hemisphere). SamplingJob samples a Clip into a local pose with a
// per-character SamplingContext that remembers the current key of every track, so forward
// playback finds its keys in O(1). Keys are interpolated linearly (lerp / nlerp); smoother
// curves (TCB, Bezier) are baked into keys by the caller (interpolation.h).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "body/transform.h"

namespace anima::body {

struct RotationKey {
  float time_s;
  glm::quat value;  // local rotation, parent space
};
struct TranslationKey {
  float time_s;
  glm::vec3 value;  // local translation, parent space, metres
};
struct ScalarKey {
  float time_s;
  float value;
};

struct RawJointTrack {
  std::vector<RotationKey> rotations;        // empty: the joint keeps its rest rotation
  std::vector<TranslationKey> translations;  // empty: the joint keeps its rest translation
};

struct RawScalarTrack {
  std::string name;  // e.g. a morph target or face channel
  std::vector<ScalarKey> keys;
};

struct RawClip {
  float duration_s = 0.0f;
  std::vector<RawJointTrack> joints;  // one per skeleton joint
  std::vector<RawScalarTrack> scalars;
};

enum class ClipError : unsigned char {
  kOk,
  kBadDuration,        // duration not finite or < 0
  kKeysNotIncreasing,  // key times must strictly increase within a track
  kKeyOutOfRange,      // a key time outside [0, duration]
  kNotFinite,          // NaN or infinity in a value
  kZeroRotation,       // a rotation key of (near) zero length
  kTooManyKeys,        // more than 2^31 keys in all
};

struct ClipBuildResult {
  ClipError error = ClipError::kOk;
  int track = -1;  // joint (or scalar track) index at fault
  int key = -1;
  bool scalar = false;  // the track is a scalar track
  explicit operator bool() const { return error == ClipError::kOk; }
};

// Immutable runtime clip. Track t's keys are [begin[t], begin[t + 1]) of the key arrays.
class Clip {
 public:
  float duration() const { return duration_s_; }
  int numJoints() const { return static_cast<int>(rot_begin_.size()) - 1; }
  int numScalarTracks() const { return static_cast<int>(scalar_begin_.size()) - 1; }
  const std::vector<std::string>& scalarNames() const { return scalar_names_; }

 private:
  friend ClipBuildResult buildClip(const RawClip& raw, Clip& out_clip);
  friend struct SamplingJob;
  friend class SamplingContext;

  float duration_s_ = 0.0f;
  std::vector<std::uint32_t> rot_begin_{0}, trans_begin_{0}, scalar_begin_{0};
  std::vector<float> rot_times_, trans_times_, scalar_times_;
  std::vector<glm::quat> rot_values_;
  std::vector<glm::vec3> trans_values_;
  std::vector<float> scalar_values_;
  std::vector<std::string> scalar_names_;
};

// Validates `raw` and builds out_clip (which is left unchanged on failure).
ClipBuildResult buildClip(const RawClip& raw, Clip& out_clip);

// Per-character, per-clip cache: the current key index of every track. Allocates in resize()
// only; sampling never allocates.
class SamplingContext {
 public:
  void resize(const Clip& clip);  // sizes for clip and invalidates every cursor
  void invalidate();              // forget cursors (e.g. after switching clips)

 private:
  friend struct SamplingJob;
  const Clip* clip_ = nullptr;
  std::vector<std::uint32_t> rot_, trans_, scalar_;  // absolute key index of the segment start
};

// Samples clip at time_s (clamped to [0, duration]) into out_local (one per joint; joints without
// a track take rest_pose's value, scale always comes from rest_pose) and out_scalars (one per
// scalar track, may be empty). Backward jumps are allowed (binary search for that track).
struct SamplingJob {
  const Clip* clip = nullptr;
  float time_s = 0.0f;
  SamplingContext* context = nullptr;  // resized for `clip`
  std::span<const Transform> rest_pose;
  std::span<Transform> out_local;
  std::span<float> out_scalars;

  bool validate() const;
  bool run() const;
};

}  // namespace anima::body
