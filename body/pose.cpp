// Pose blending (ozz-animation BlendingJob: normalised weighted sum, rest pose under a
// threshold; additive layers as in Unreal / ozz "additive blending").
#include "body/pose.h"

#include <cmath>

#include "body/interpolation.h"

namespace anima::body {

namespace {

bool validLayers(std::span<const BlendLayer> layers, std::size_t n) {
  for (const BlendLayer& l : layers) {
    if (l.pose.size() != n) return false;
    if (!(l.weight >= 0.0f) || !std::isfinite(l.weight)) return false;
    if (!l.joint_weights.empty() && l.joint_weights.size() != n) return false;
  }
  return true;
}

inline float jointWeight(const BlendLayer& l, std::size_t j) {
  return l.joint_weights.empty() ? l.weight : l.weight * l.joint_weights[j];
}

}  // namespace

bool BlendingJob::validate() const {
  const std::size_t n = rest_pose.size();
  return out.size() == n && threshold > 0.0f && validLayers(layers, n) &&
         validLayers(override_layers, n) && validLayers(additive_layers, n);
}

bool BlendingJob::run() const {
  if (!validate()) return false;
  const std::size_t n = rest_pose.size();
  const std::size_t num_layers = layers.size();
  for (std::size_t j = 0; j < n; ++j) {
    glm::vec3 t(0.0f), s(0.0f);
    glm::quat r(0.0f, 0.0f, 0.0f, 0.0f);
    float total = 0.0f;
    glm::quat reference = rest_pose[j].rotation;
    bool have_reference = false;
    for (std::size_t l = 0; l < num_layers; ++l) {
      const float w = jointWeight(layers[l], j);
      if (w <= 0.0f) continue;
      const Transform& x = layers[l].pose[j];
      if (!have_reference) {
        reference = x.rotation;
        have_reference = true;
      }
      const float sign = glm::dot(x.rotation, reference) < 0.0f ? -w : w;
      r = r + x.rotation * sign;
      t += x.translation * w;
      s += x.scale * w;
      total += w;
    }
    if (total < threshold) {
      const float w = threshold - total;
      const Transform& x = rest_pose[j];
      const float sign = glm::dot(x.rotation, reference) < 0.0f ? -w : w;
      r = r + x.rotation * sign;
      t += x.translation * w;
      s += x.scale * w;
      total = threshold;
    }
    const float inv = 1.0f / total;
    Transform& o = out[j];
    o.translation = t * inv;
    o.scale = s * inv;
    o.rotation = safeNormalize(r);
  }
  for (const BlendLayer& l : override_layers) {
    for (std::size_t j = 0; j < n; ++j) {
      const float w = glm::min(jointWeight(l, j), 1.0f);
      if (w <= 0.0f) continue;
      Transform& o = out[j];
      const Transform& x = l.pose[j];
      o.translation = lerp(o.translation, x.translation, w);
      o.scale = lerp(o.scale, x.scale, w);
      o.rotation = nlerp(o.rotation, x.rotation, w);
    }
  }
  for (const BlendLayer& l : additive_layers) {
    const glm::quat identity(1.0f, 0.0f, 0.0f, 0.0f);
    for (std::size_t j = 0; j < n; ++j) {
      const float w = jointWeight(l, j);
      if (w <= 0.0f) continue;
      Transform& o = out[j];
      const Transform& d = l.pose[j];
      o.translation += d.translation * w;
      o.scale *= lerp(glm::vec3(1.0f), d.scale, w);
      o.rotation = safeNormalize(o.rotation * nlerp(identity, d.rotation, w));
    }
  }
  return true;
}

bool makeAdditive(std::span<const Transform> pose, std::span<const Transform> reference,
                  std::span<Transform> out_delta) {
  if (pose.size() != reference.size() || out_delta.size() != pose.size()) return false;
  for (std::size_t j = 0; j < pose.size(); ++j) {
    out_delta[j].rotation = glm::normalize(glm::conjugate(reference[j].rotation) * pose[j].rotation);
    out_delta[j].translation = pose[j].translation - reference[j].translation;
    out_delta[j].scale = pose[j].scale / reference[j].scale;
  }
  return true;
}

float crossFadeWeight(float time_s, float start_s, float duration_s) {
  if (!(duration_s > 0.0f)) return time_s >= start_s ? 1.0f : 0.0f;
  const float x = glm::clamp((time_s - start_s) / duration_s, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

}  // namespace anima::body
