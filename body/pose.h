// Blending local poses: weighted layers, override layers, additive layers, cross-fades.
//
// A pose is a span of local Transforms, one per joint of a Skeleton (parent space).
#pragma once

#include <span>

#include "body/transform.h"

namespace anima::body {

struct BlendLayer {
  std::span<const Transform> pose;       // local, one per joint
  float weight = 1.0f;                   // >= 0
  std::span<const float> joint_weights;  // optional per-joint factor in [0,1]; empty = all 1
};

// out = normalised weighted average of `layers` (rest pose fills in where their total weight is
// below `threshold`), then each override layer in order: out = mix(out, layer, weight * joint
// weight), then each additive layer: out = out * delta^(weight * joint weight) (see makeAdditive).
// Rotations are averaged in the hemisphere of the first contributor and renormalised (nlerp
// blending). Caller owns every buffer; no allocation.
struct BlendingJob {
  std::span<const BlendLayer> layers;
  std::span<const BlendLayer> override_layers;
  std::span<const BlendLayer> additive_layers;
  std::span<const Transform> rest_pose;  // one per joint
  float threshold = 0.1f;                // total base weight under which rest pose fills in
  std::span<Transform> out;              // one per joint

  // False when sizes differ, a weight is negative or not finite, or threshold <= 0.
  bool validate() const;
  bool run() const;
};

// delta = reference^-1 * pose per joint (rotation: conj(ref) * rot, translation: difference,
// scale: ratio): the additive layer that takes `reference` to `pose`.
bool makeAdditive(std::span<const Transform> pose, std::span<const Transform> reference,
                  std::span<Transform> out_delta);

// Weight of the incoming clip in a cross-fade that starts at start_s and lasts duration_s:
// 0 before, 1 after, smoothstep (C1, zero slope at both ends) in between. duration_s <= 0 is a cut.
float crossFadeWeight(float time_s, float start_s, float duration_s);

}  // namespace anima::body
