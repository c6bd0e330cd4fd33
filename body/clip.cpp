// Keyframe clip build and sampling (after ozz-animation's AnimationBuilder / SamplingJob:
// flat sorted keys, per-instance cursor cache for forward playback). Interpolation modes:
// glTF 2.0 Appendix C (STEP, LINEAR, CUBICSPLINE: Hermite with tangents scaled by the key
// interval, rotations normalised after), Kochanek & Bartels 1984 (TCB with the unequal-spacing
// correction; Catmull-Rom is its zero-parameter case) and Shoemake 1985 (squad for rotations),
// through interpolation.h. End keys of a TCB / Catmull-Rom track get a phantom neighbour
// mirrored through them, as sampleTcb() does, so a clip track and sampleTcb() agree.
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

bool finite(float f) { return std::isfinite(f); }
bool finite(const glm::quat& q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}
bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool validMode(Interpolation m) {
  return static_cast<unsigned>(m) <= static_cast<unsigned>(Interpolation::kTcb);
}
bool curved(Interpolation m) {
  return m == Interpolation::kCubicSpline || m == Interpolation::kCatmullRom || m == Interpolation::kTcb;
}
bool finiteTcb(const TcbParams& p) {
  return std::isfinite(p.tension) && std::isfinite(p.continuity) && std::isfinite(p.bias) &&
         std::fabs(p.tension) <= 1.0f && std::fabs(p.continuity) <= 1.0f && std::fabs(p.bias) <= 1.0f;
}

template <class T>
ClipBuildResult checkCurve(const RawCurve<T>& c, std::size_t n, int track, bool scalar) {
  if (!validMode(c.interpolation)) return {ClipError::kBadInterpolation, track, -1, scalar};
  if (c.interpolation == Interpolation::kCubicSpline) {
    if (c.in_tangents.size() != n || c.out_tangents.size() != n) {
      return {ClipError::kCurveSizeMismatch, track, -1, scalar};
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (!finite(c.in_tangents[k]) || !finite(c.out_tangents[k])) {
        return {ClipError::kNotFinite, track, static_cast<int>(k), scalar};
      }
    }
  }
  if (c.interpolation == Interpolation::kTcb) {
    if (!c.tcb.empty() && c.tcb.size() != n) return {ClipError::kCurveSizeMismatch, track, -1, scalar};
    for (std::size_t k = 0; k < c.tcb.size(); ++k) {
      if (!finiteTcb(c.tcb[k])) return {ClipError::kBadTcb, track, static_cast<int>(k), scalar};
    }
  }
  return {};
}

// Per-key tangents of a curved float / vec3 track of n keys at times t, values v (n >= 1).
template <class T>
void bakeTangents(const RawCurve<T>& curve, const float* t, const T* v, std::size_t n,
                  std::vector<CurveTangents<T>>& out) {
  if (curve.interpolation == Interpolation::kCubicSpline) {
    for (std::size_t k = 0; k < n; ++k) out.push_back({curve.in_tangents[k], curve.out_tangents[k]});
    return;
  }
  if (n < 2) {
    out.push_back({T(0), T(0)});
    return;
  }
  const bool zero = curve.interpolation == Interpolation::kCatmullRom || curve.tcb.empty();
  for (std::size_t k = 0; k < n; ++k) {
    const bool first = k == 0, last = k + 1 == n;
    const float dt_prev = first ? t[1] - t[0] : t[k] - t[k - 1];
    const float dt_next = last ? t[k] - t[k - 1] : t[k + 1] - t[k];
    const T prev = first ? v[0] * 2.0f - v[1] : v[k - 1];
    const T next = last ? v[k] * 2.0f - v[k - 1] : v[k + 1];
    const TcbTangents<T> m = tcbTangents(prev, v[k], next, zero ? TcbParams{} : curve.tcb[k], dt_prev, dt_next);
    out.push_back({m.incoming / dt_prev, m.outgoing / dt_next});  // per unit parameter -> per second
  }
}

// Rotations: kCubicSpline keeps the given tangents; kCatmullRom / kTcb bake squad controls
// from hemisphere-aligned unit keys q.
void bakeRotationTangents(const RawCurve<glm::quat>& curve, const float* t, const glm::quat* q, std::size_t n,
                          std::vector<CurveTangents<glm::quat>>& out) {
  if (curve.interpolation == Interpolation::kCubicSpline) {
    for (std::size_t k = 0; k < n; ++k) out.push_back({curve.in_tangents[k], curve.out_tangents[k]});
    return;
  }
  if (n < 2) {
    out.push_back({q[0], q[0]});
    return;
  }
  const bool zero = curve.interpolation == Interpolation::kCatmullRom || curve.tcb.empty();
  for (std::size_t k = 0; k < n; ++k) {
    const bool first = k == 0, last = k + 1 == n;
    const float dt_prev = first ? t[1] - t[0] : t[k] - t[k - 1];
    const float dt_next = last ? t[k] - t[k - 1] : t[k + 1] - t[k];
    // Mirrored phantoms at the ends: cur * (next^-1 cur) continues the chord.
    const glm::quat prev = first ? q[0] * glm::conjugate(q[1]) * q[0] : q[k - 1];
    const glm::quat next = last ? q[k] * glm::conjugate(q[k - 1]) * q[k] : q[k + 1];
    const SquadControls s = tcbQuatControls(prev, q[k], next, zero ? TcbParams{} : curve.tcb[k], dt_prev, dt_next);
    out.push_back({s.s_in, s.s_out});
  }
}

// Value of a float / vec3 track between keys k and k + 1 at u in [0, 1]; dt = key interval.
template <class T>
T sampleSegment(Interpolation mode, const T* v, const CurveTangents<T>* tg, std::uint32_t k, float u, float dt) {
  switch (mode) {
    case Interpolation::kStep: return u >= 1.0f ? v[k + 1] : v[k];
    case Interpolation::kLinear:
    case Interpolation::kSlerp: return v[k] + (v[k + 1] - v[k]) * u;
    default: return hermite(v[k], tg[k].b * dt, v[k + 1], tg[k + 1].a * dt, u);
  }
}

// Rotations other than kLinear (which run() does inline).
glm::quat sampleRotationSegment(Interpolation mode, const glm::quat* q, const CurveTangents<glm::quat>* tg,
                                std::uint32_t k, float u, float dt) {
  switch (mode) {
    case Interpolation::kStep: return u >= 1.0f ? q[k + 1] : q[k];
    case Interpolation::kSlerp: return slerp(q[k], q[k + 1], u);
    case Interpolation::kCubicSpline:
      return safeNormalize(hermite(q[k], tg[k].b * dt, q[k + 1], tg[k + 1].a * dt, u));
    case Interpolation::kCatmullRom:
    case Interpolation::kTcb: return safeNormalize(squad(q[k], tg[k].b, tg[k + 1].a, q[k + 1], u));
    default: return nlerp(q[k], q[k + 1], u);
  }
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
    if (auto r = checkCurve(tr.rotation_curve, tr.rotations.size(), ji, false); !r) return r;
    if (auto r = checkCurve(tr.translation_curve, tr.translations.size(), ji, false); !r) return r;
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
    if (auto r = checkCurve(raw.scalars[s].curve, raw.scalars[s].keys.size(), si, true); !r) return r;
    for (std::size_t k = 0; k < raw.scalars[s].keys.size(); ++k) {
      if (!std::isfinite(raw.scalars[s].keys[k].value)) return {ClipError::kNotFinite, si, int(k), true};
    }
    nscalar += raw.scalars[s].keys.size();
  }
  constexpr std::size_t kMax = std::numeric_limits<std::int32_t>::max();
  if (nrot > kMax || ntrans > kMax || nscalar > kMax) return {ClipError::kTooManyKeys};

  bool rot_curved = false, trans_curved = false, scalar_curved = false;
  for (const RawJointTrack& tr : raw.joints) {
    rot_curved = rot_curved || curved(tr.rotation_curve.interpolation);
    trans_curved = trans_curved || curved(tr.translation_curve.interpolation);
  }
  for (const RawScalarTrack& s : raw.scalars) scalar_curved = scalar_curved || curved(s.curve.interpolation);

  Clip c;
  c.duration_s_ = raw.duration_s;
  c.rot_begin_.reserve(raw.joints.size() + 1);
  c.trans_begin_.reserve(raw.joints.size() + 1);
  c.rot_mode_.reserve(raw.joints.size());
  c.trans_mode_.reserve(raw.joints.size());
  c.rot_times_.reserve(nrot);
  c.rot_values_.reserve(nrot);
  c.trans_times_.reserve(ntrans);
  c.trans_values_.reserve(ntrans);
  if (rot_curved) c.rot_tangents_.reserve(nrot);
  if (trans_curved) c.trans_tangents_.reserve(ntrans);
  for (const RawJointTrack& tr : raw.joints) {
    const std::size_t rb = c.rot_times_.size(), nr = tr.rotations.size();
    const Interpolation rmode = tr.rotation_curve.interpolation;
    // kCubicSpline interpolates the keys as given, so that the given tangents still belong to
    // them (glTF normalises the result only); a lone key is simply held.
    const bool raw_values = rmode == Interpolation::kCubicSpline && nr >= 2;
    glm::quat prev(1.0f, 0.0f, 0.0f, 0.0f);
    for (std::size_t k = 0; k < nr; ++k) {
      glm::quat q = tr.rotations[k].value;
      if (!raw_values) {
        q = glm::normalize(q);
        if (k > 0) q = alignHemisphere(q, prev);  // nlerp needs no sign test at run time
      }
      prev = q;
      c.rot_times_.push_back(tr.rotations[k].time_s);
      c.rot_values_.push_back(q);
    }
    if (rot_curved) {
      if (curved(rmode) && nr > 0) {
        bakeRotationTangents(tr.rotation_curve, c.rot_times_.data() + rb, c.rot_values_.data() + rb, nr,
                             c.rot_tangents_);
      } else {
        c.rot_tangents_.resize(c.rot_times_.size());
      }
    }
    const std::size_t tb = c.trans_times_.size(), nt = tr.translations.size();
    for (const TranslationKey& k : tr.translations) {
      c.trans_times_.push_back(k.time_s);
      c.trans_values_.push_back(k.value);
    }
    if (trans_curved) {
      if (curved(tr.translation_curve.interpolation) && nt > 0) {
        bakeTangents(tr.translation_curve, c.trans_times_.data() + tb, c.trans_values_.data() + tb, nt,
                     c.trans_tangents_);
      } else {
        c.trans_tangents_.resize(c.trans_times_.size());
      }
    }
    c.rot_begin_.push_back(static_cast<std::uint32_t>(c.rot_times_.size()));
    c.trans_begin_.push_back(static_cast<std::uint32_t>(c.trans_times_.size()));
    c.rot_mode_.push_back(rmode);
    c.trans_mode_.push_back(tr.translation_curve.interpolation);
  }
  c.scalar_times_.reserve(nscalar);
  c.scalar_values_.reserve(nscalar);
  if (scalar_curved) c.scalar_tangents_.reserve(nscalar);
  for (const RawScalarTrack& s : raw.scalars) {
    const std::size_t sb = c.scalar_times_.size(), ns = s.keys.size();
    for (const ScalarKey& k : s.keys) {
      c.scalar_times_.push_back(k.time_s);
      c.scalar_values_.push_back(k.value);
    }
    if (scalar_curved) {
      if (curved(s.curve.interpolation) && ns > 0) {
        bakeTangents(s.curve, c.scalar_times_.data() + sb, c.scalar_values_.data() + sb, ns, c.scalar_tangents_);
      } else {
        c.scalar_tangents_.resize(c.scalar_times_.size());
      }
    }
    c.scalar_begin_.push_back(static_cast<std::uint32_t>(c.scalar_times_.size()));
    c.scalar_mode_.push_back(s.curve.interpolation);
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
  const Interpolation* rmode = c.rot_mode_.data();
  const Interpolation* tmode = c.trans_mode_.data();
  std::uint32_t* rcur = context->rot_.data();
  std::uint32_t* tcur = context->trans_.data();
  for (std::size_t j = 0; j < n; ++j) {
    Transform& o = out_local[j];
    o.scale = rest_pose[j].scale;
    const std::uint32_t b = rb[j], e = rb[j + 1];
    if (e - b >= 2) {
      const std::uint32_t k = seek(rt, b, e, rcur[j], t);
      rcur[j] = k;
      const float dt = rt[k + 1] - rt[k];
      const float u = glm::clamp((t - rt[k]) / dt, 0.0f, 1.0f);
      if (rmode[j] == Interpolation::kLinear) {
        const glm::quat& q0 = c.rot_values_[k];
        const glm::quat& q1 = c.rot_values_[k + 1];
        const glm::quat q = q0 + (q1 - q0) * u;  // same hemisphere by construction
        o.rotation = q * (1.0f / std::sqrt(glm::dot(q, q)));
      } else {
        o.rotation = sampleRotationSegment(rmode[j], c.rot_values_.data(), c.rot_tangents_.data(), k, u, dt);
      }
    } else {
      o.rotation = e > b ? c.rot_values_[b] : rest_pose[j].rotation;
    }
    const std::uint32_t tb0 = tb[j], te = tb[j + 1];
    if (te - tb0 >= 2) {
      const std::uint32_t k = seek(tt, tb0, te, tcur[j], t);
      tcur[j] = k;
      const float dt = tt[k + 1] - tt[k];
      const float u = glm::clamp((t - tt[k]) / dt, 0.0f, 1.0f);
      if (tmode[j] == Interpolation::kLinear) {
        o.translation = c.trans_values_[k] + (c.trans_values_[k + 1] - c.trans_values_[k]) * u;
      } else {
        o.translation = sampleSegment(tmode[j], c.trans_values_.data(), c.trans_tangents_.data(), k, u, dt);
      }
    } else {
      o.translation = te > tb0 ? c.trans_values_[tb0] : rest_pose[j].translation;
    }
  }
  if (!out_scalars.empty()) {
    const std::uint32_t* sb = c.scalar_begin_.data();
    const float* st = c.scalar_times_.data();
    const Interpolation* smode = c.scalar_mode_.data();
    std::uint32_t* scur = context->scalar_.data();
    for (std::size_t s = 0; s < out_scalars.size(); ++s) {
      const std::uint32_t b = sb[s], e = sb[s + 1];
      if (e - b >= 2) {
        const std::uint32_t k = seek(st, b, e, scur[s], t);
        scur[s] = k;
        const float dt = st[k + 1] - st[k];
        const float u = glm::clamp((t - st[k]) / dt, 0.0f, 1.0f);
        out_scalars[s] = sampleSegment(smode[s], c.scalar_values_.data(), c.scalar_tangents_.data(), k, u, dt);
      } else {
        out_scalars[s] = e > b ? c.scalar_values_[b] : 0.0f;
      }
    }
  }
  return true;
}

}  // namespace anima::body
