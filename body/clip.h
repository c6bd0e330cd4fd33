// Keyframe clips: per-joint rotation and translation tracks and named scalar tracks.
//
// Editable RawClip -> buildClip() -> immutable Clip (flat key arrays, one allocation per array,
// rotations pre-aligned to one hemisphere). SamplingJob samples a Clip into a local pose with a
// per-character SamplingContext that remembers the current key of every track, so forward
// playback finds its keys in O(1). Each track has its own interpolation (glTF 2.0's STEP, LINEAR
// and CUBICSPLINE, plus Catmull-Rom and Kochanek-Bartels); buildClip bakes what a mode needs
// (tangents, squad controls) so that sampling is O(1) per track and never allocates.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "body/interpolation.h"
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

// How a track moves from key k to key k + 1 (glTF 2.0 §3.11 animation.sampler.interpolation for
// the first four). Between keys only; before the first / after the last key the end value holds.
enum class Interpolation : unsigned char {
  kStep,         // glTF STEP: key k's value until key k + 1
  kLinear,       // glTF LINEAR: lerp; rotations nlerp (slerp's path, not its constant speed)
  kSlerp,        // rotations: slerp, constant angular speed (glTF LINEAR exactly); others: lerp
  kCubicSpline,  // glTF CUBICSPLINE: Hermite through the keys with the per-key tangents given
  kCatmullRom,   // C1 spline through the keys: kTcb with every parameter 0
  kTcb,          // Kochanek-Bartels with per-key tension / continuity / bias
};

// A track's interpolation and the per-key data its mode needs (ignored by the other modes).
template <class T>
struct RawCurve {
  Interpolation interpolation = Interpolation::kLinear;
  // kCubicSpline: one per key, glTF's in-tangent a_k and out-tangent b_k, in value units per
  // second (sampling scales them by the key interval). The first in-tangent and the last
  // out-tangent are unused. Rotation tangents are derivatives of the quaternion's components.
  std::vector<T> in_tangents;
  std::vector<T> out_tangents;
  // kTcb: one per key, each parameter in [-1, 1]; empty means all 0 (= kCatmullRom).
  std::vector<TcbParams> tcb;
};

struct RawJointTrack {
  std::vector<RotationKey> rotations;        // empty: the joint keeps its rest rotation
  std::vector<TranslationKey> translations;  // empty: the joint keeps its rest translation
  RawCurve<glm::quat> rotation_curve{};
  RawCurve<glm::vec3> translation_curve{};
};

struct RawScalarTrack {
  std::string name;  // e.g. a morph target or face channel
  std::vector<ScalarKey> keys;
  RawCurve<float> curve{};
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
  kBadInterpolation,   // not an Interpolation value
  kCurveSizeMismatch,  // kCubicSpline tangents or kTcb parameters not one per key
  kBadTcb,             // a TCB parameter not finite or outside [-1, 1]
};

struct ClipBuildResult {
  ClipError error = ClipError::kOk;
  int track = -1;  // joint (or scalar track) index at fault
  int key = -1;     // key at fault, -1 for the whole track
  bool scalar = false;  // the track is a scalar track
  explicit operator bool() const { return error == ClipError::kOk; }
};

// What a Clip keeps per key of a curved track (built by buildClip; shown for the curious).
// kCubicSpline / kCatmullRom / kTcb on vec3 and float: glTF's in-tangent (a) and out-tangent (b),
// per second. Rotations: kCubicSpline the same (quaternion components); kCatmullRom / kTcb the
// squad inner controls (a = s_in, b = s_out, see tcbQuatControls).
template <class T>
struct CurveTangents {
  T a;
  T b;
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
  std::vector<Interpolation> rot_mode_, trans_mode_, scalar_mode_;  // one per track
  std::vector<float> rot_times_, trans_times_, scalar_times_;
  std::vector<glm::quat> rot_values_;  // unit, hemisphere-aligned along a track (kCubicSpline: as given)
  std::vector<glm::vec3> trans_values_;
  std::vector<float> scalar_values_;
  // Parallel to the key arrays; empty when no track of that kind is curved.
  std::vector<CurveTangents<glm::quat>> rot_tangents_;
  std::vector<CurveTangents<glm::vec3>> trans_tangents_;
  std::vector<CurveTangents<float>> scalar_tangents_;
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
