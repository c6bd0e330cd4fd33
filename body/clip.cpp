// Keyframe clip build and sampling (after ozz-animation's AnimationBuilder / SamplingJob:
// flat sorted keys, per-instance cursor cache for forward playback).
#include "body/clip.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "body/interpolation.h"

namespace anima::body {

namespace {

template <class K>
ClipBuildResult checkTrack(const std::vector<K>& keys, float duration, int track, bool scalar) {
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const float t = keys[k].time_s;
    const int ki = static_cast<int>(k);
    if (!std::isfinite(t)) return {ClipError::kNotFinite, track, ki, scalar};
    if (t < 0.0f || t > duration) return {ClipError::kKeyOutOfRange, track, ki, scalar};
    if (k > 0 && !(t > keys[k - 1].time_s)) return {ClipError::kKeysNotIncreasing, track, ki, scalar};
  }
  return {};
}

bool finite(const glm::quat& q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}
bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Segment start for `time` in keys [b, e) (e - b >= 2): last k in [b, e-2] with times[k] <= time.
inline std::uint32_t seek(const float* times, std::uint32_t b, std::uint32_t e, std::uint32_t k,
                          float time) {
  if (k < b || k + 1 >= e || time < times[k]) {
    const float* it = std::upper_bound(times + b, times + e, time);
    const std::uint32_t i = static_cast<std::uint32_t>(it - times);
    k = i == b ? b : i - 1;
    return std::min(k, e - 2);
  }
  while (k + 2 < e && time >= times[k + 1]) ++k;
  return k;
}

}  // namespace

ClipBuildResult buildClip(const RawClip& raw, Clip& out_clip) {
  if (!std::isfinite(raw.duration_s) || raw.duration_s < 0.0f) return {ClipError::kBadDuration};
  std::size_t nrot = 0, ntrans = 0, nscalar = 0;
  for (std::size_t j = 0; j < raw.joints.size(); ++j) {
    const RawJointTrack& tr = raw.joints[j];
    const int ji = static_cast<int>(j);
    if (auto r = checkTrack(tr.rotations, raw.duration_s, ji, false); !r) return r;
    if (auto r = checkTrack(tr.translations, raw.duration_s, ji, false); !r) return r;
    for (std::size_t k = 0; k < tr.rotations.size(); ++k) {
      const glm::quat& q = tr.rotations[k].value;
      if (!finite(q)) return {ClipError::kNotFinite, ji, int(k)};
      if (glm::dot(q, q) < 1e-12f) return {ClipError::kZeroRotation, ji, int(k)};
    }
    for (std::size_t k = 0; k < tr.translations.size(); ++k) {
      if (!finite(tr.translations[k].value)) return {ClipError::kNotFinite, ji, int(k)};
    }
    nrot += tr.rotations.size();
    ntrans += tr.translations.size();
  }
  for (std::size_t s = 0; s < raw.scalars.size(); ++s) {
    const int si = static_cast<int>(s);
    if (auto r = checkTrack(raw.scalars[s].keys, raw.duration_s, si, true); !r) return r;
    for (std::size_t k = 0; k < raw.scalars[s].keys.size(); ++k) {
      if (!std::isfinite(raw.scalars[s].keys[k].value)) return {ClipError::kNotFinite, si, int(k), true};
    }
    nscalar += raw.scalars[s].keys.size();
  }
  constexpr std::size_t kMax = std::numeric_limits<std::int32_t>::max();
  if (nrot > kMax || ntrans > kMax || nscalar > kMax) return {ClipError::kTooManyKeys};

  Clip c;
  c.duration_s_ = raw.duration_s;
  c.rot_begin_.reserve(raw.joints.size() + 1);
  c.trans_begin_.reserve(raw.joints.size() + 1);
  c.rot_times_.reserve(nrot);
  c.rot_values_.reserve(nrot);
  c.trans_times_.reserve(ntrans);
  c.trans_values_.reserve(ntrans);
  for (const RawJointTrack& tr : raw.joints) {
    glm::quat prev(1.0f, 0.0f, 0.0f, 0.0f);
    for (std::size_t k = 0; k < tr.rotations.size(); ++k) {
      glm::quat q = glm::normalize(tr.rotations[k].value);
      if (k > 0) q = alignHemisphere(q, prev);  // nlerp needs no sign test at run time
      prev = q;
      c.rot_times_.push_back(tr.rotations[k].time_s);
      c.rot_values_.push_back(q);
    }
    for (const TranslationKey& k : tr.translations) {
      c.trans_times_.push_back(k.time_s);
      c.trans_values_.push_back(k.value);
    }
    c.rot_begin_.push_back(static_cast<std::uint32_t>(c.rot_times_.size()));
    c.trans_begin_.push_back(static_cast<std::uint32_t>(c.trans_times_.size()));
  }
  c.scalar_times_.reserve(nscalar);
  c.scalar_values_.reserve(nscalar);
  for (const RawScalarTrack& s : raw.scalars) {
    for (const ScalarKey& k : s.keys) {
      c.scalar_times_.push_back(k.time_s);
      c.scalar_values_.push_back(k.value);
    }
    c.scalar_begin_.push_back(static_cast<std::uint32_t>(c.scalar_times_.size()));
    c.scalar_names_.push_back(s.name);
  }
  out_clip = std::move(c);
  return {};
}

void SamplingContext::resize(const Clip& clip) {
  clip_ = &clip;
  rot_.assign(clip.rot_begin_.size() - 1, 0);
  trans_.assign(clip.trans_begin_.size() - 1, 0);
  scalar_.assign(clip.scalar_begin_.size() - 1, 0);
  invalidate();
}

void SamplingContext::invalidate() {
  // An out-of-range cursor makes the next seek fall back to a binary search.
  std::fill(rot_.begin(), rot_.end(), std::numeric_limits<std::uint32_t>::max() - 1);
  std::fill(trans_.begin(), trans_.end(), std::numeric_limits<std::uint32_t>::max() - 1);
  std::fill(scalar_.begin(), scalar_.end(), std::numeric_limits<std::uint32_t>::max() - 1);
}

bool SamplingJob::validate() const {
  if (clip == nullptr || context == nullptr || context->clip_ != clip) return false;
  const std::size_t n = static_cast<std::size_t>(clip->numJoints());
  if (rest_pose.size() != n || out_local.size() != n) return false;
  if (!out_scalars.empty() && out_scalars.size() != static_cast<std::size_t>(clip->numScalarTracks())) {
    return false;
  }
  return std::isfinite(time_s);
}

bool SamplingJob::run() const {
  if (!validate()) return false;
  const Clip& c = *clip;
  const float t = glm::clamp(time_s, 0.0f, c.duration_s_);
  const std::size_t n = out_local.size();
  const std::uint32_t* rb = c.rot_begin_.data();
  const std::uint32_t* tb = c.trans_begin_.data();
  const float* rt = c.rot_times_.data();
  const float* tt = c.trans_times_.data();
  std::uint32_t* rcur = context->rot_.data();
  std::uint32_t* tcur = context->trans_.data();
  for (std::size_t j = 0; j < n; ++j) {
    Transform& o = out_local[j];
    o.scale = rest_pose[j].scale;
    const std::uint32_t b = rb[j], e = rb[j + 1];
    if (e - b >= 2) {
      const std::uint32_t k = seek(rt, b, e, rcur[j], t);
      rcur[j] = k;
      const float u = glm::clamp((t - rt[k]) / (rt[k + 1] - rt[k]), 0.0f, 1.0f);
      const glm::quat& q0 = c.rot_values_[k];
      const glm::quat& q1 = c.rot_values_[k + 1];
      const glm::quat q = q0 + (q1 - q0) * u;  // same hemisphere by construction
      o.rotation = q * (1.0f / std::sqrt(glm::dot(q, q)));
    } else {
      o.rotation = e > b ? c.rot_values_[b] : rest_pose[j].rotation;
    }
    const std::uint32_t tb0 = tb[j], te = tb[j + 1];
    if (te - tb0 >= 2) {
      const std::uint32_t k = seek(tt, tb0, te, tcur[j], t);
      tcur[j] = k;
      const float u = glm::clamp((t - tt[k]) / (tt[k + 1] - tt[k]), 0.0f, 1.0f);
      o.translation = c.trans_values_[k] + (c.trans_values_[k + 1] - c.trans_values_[k]) * u;
    } else {
      o.translation = te > tb0 ? c.trans_values_[tb0] : rest_pose[j].translation;
    }
  }
  if (!out_scalars.empty()) {
    const std::uint32_t* sb = c.scalar_begin_.data();
    const float* st = c.scalar_times_.data();
    std::uint32_t* scur = context->scalar_.data();
    for (std::size_t s = 0; s < out_scalars.size(); ++s) {
      const std::uint32_t b = sb[s], e = sb[s + 1];
      if (e - b >= 2) {
        const std::uint32_t k = seek(st, b, e, scur[s], t);
        scur[s] = k;
        const float u = glm::clamp((t - st[k]) / (st[k + 1] - st[k]), 0.0f, 1.0f);
        out_scalars[s] = c.scalar_values_[k] + (c.scalar_values_[k + 1] - c.scalar_values_[k]) * u;
      } else {
        out_scalars[s] = e > b ? c.scalar_values_[b] : 0.0f;
      }
    }
  }
  return true;
}

}  // namespace anima::body
