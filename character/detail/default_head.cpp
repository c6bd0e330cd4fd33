// The default character's head: a displaced ellipsoid with nose, eye sockets, brow ridge, lips
// and mouth line, chin, narrowed jaw and ears; two eyeballs on the eye bones; a tongue inside
// the mouth on the jaw bone.

#include <cmath>

#include "character/detail/default_parts.h"

namespace anima::character::detail {
namespace {

using B = HumanBone;

// exp(-|d/r|^2) over x and y only.
float blob2(glm::vec3 p, float cx, float cy, float rx, float ry) {
  const float dx = (p.x - cx) / rx, dy = (p.y - cy) / ry;
  return std::exp(-(dx * dx + dy * dy));
}

}  // namespace

FaceLandmarks defaultFaceLandmarks() {
  FaceLandmarks f;
  f.head_centre = {0.0f, 1.615f, 0.01f};
  f.head_radii = {0.078f, 0.11f, 0.095f};
  f.eye[0] = defaultBonePosition(B::leftEye);
  f.eye[1] = defaultBonePosition(B::rightEye);
  f.eye_radius = 0.0125f;
  f.mouth = {0.0f, 1.565f, 0.095f};
  f.jaw_pivot = defaultBonePosition(B::jaw);
  f.nose_tip = {0.0f, 1.600f, 0.125f};
  return f;
}

Mesh buildDefaultHead(const Character& c, HeadParts& out_parts) {
  const FaceLandmarks f = defaultFaceLandmarks();
  const int head = c.bone(B::head), jaw = c.bone(B::jaw);
  auto shape = [f](glm::vec3 unit, glm::vec3 p) {
    const float front = std::max(0.0f, unit.z);
    const float front_mask = std::clamp((unit.z - 0.35f) / 0.3f, 0.0f, 1.0f);
    // Narrower jaw and chin below the cheekbones.
    const float low = std::clamp((1.585f - p.y) / 0.08f, 0.0f, 1.0f);
    p.x = f.head_centre.x + (p.x - f.head_centre.x) * (1.0f - 0.28f * low * low);
    glm::vec3 d(0.0f);
    d.z += front_mask * 0.024f * blob2(p, 0.0f, 1.603f, 0.011f, 0.022f);           // nose
    d.z += front_mask * 0.008f * blob2(p, 0.0f, 1.588f, 0.016f, 0.006f);           // nostrils
    for (int s = 0; s < 2; ++s) {
      const glm::vec3 e = f.eye[s];
      d.z -= front_mask * 0.016f * blob2(p, e.x, e.y, 0.017f, 0.011f);             // eye socket
      d.z += front_mask * 0.005f * blob2(p, e.x, e.y + 0.02f, 0.022f, 0.006f);     // brow ridge
      const float side = s == 0 ? 1.0f : -1.0f;
      const float ear_mask = std::clamp((side * unit.x - 0.8f) / 0.15f, 0.0f, 1.0f);
      d.x += side * ear_mask * 0.014f * std::exp(-std::pow((p.y - 1.615f) / 0.025f, 2.0f) -
                                                   std::pow((p.z - f.head_centre.z) / 0.014f, 2.0f));
    }
    d.z += front_mask * 0.006f * blob2(p, 0.0f, 1.571f, 0.024f, 0.0045f);          // upper lip
    d.z += front_mask * 0.006f * blob2(p, 0.0f, 1.558f, 0.022f, 0.0045f);          // lower lip
    d.z -= front_mask * 0.005f * blob2(p, 0.0f, f.mouth.y, 0.026f, 0.0022f);       // mouth line
    d.z += front_mask * 0.008f * blob2(p, 0.0f, 1.522f, 0.02f, 0.012f);            // chin
    (void)front;
    return p + d;
  };
  auto skin = [f, head, jaw](glm::vec3 p) {
    const float w = smoothstep01(1.577f, 1.548f, p.y) * smoothstep01(0.0f, 0.05f, p.z - f.head_centre.z);
    if (w <= 1e-4f) return Influences{{head, 1.0f}};
    if (w >= 1.0f - 1e-4f) return Influences{{jaw, 1.0f}};
    return Influences{{jaw, w}, {head, 1.0f - w}};
  };
  MeshBuilder face, eyes, tongue;
  face.addEllipsoid(f.head_centre, f.head_radii, 44, 48, shape, skin, Part::HeadSkin);
  for (int s = 0; s < 2; ++s) {
    const int eye_joint = c.bone(s == 0 ? B::leftEye : B::rightEye);
    eyes.addEllipsoid(f.eye[s], glm::vec3(f.eye_radius), 10, 14, nullptr,
                      [eye_joint](glm::vec3) { return Influences{{eye_joint, 1.0f}}; },
                      s == 0 ? Part::EyeLeft : Part::EyeRight);
  }
  tongue.addEllipsoid({0.0f, 1.558f, 0.045f}, {0.017f, 0.006f, 0.03f}, 8, 12, nullptr,
                      [jaw](glm::vec3) { return Influences{{jaw, 1.0f}}; }, Part::Tongue);
  Mesh mesh;
  mesh.name = "Head";
  out_parts.primitive_parts.resize(3);
  mesh.primitives.push_back(face.build(0, &out_parts.primitive_parts[0]));
  mesh.primitives.push_back(eyes.build(4, &out_parts.primitive_parts[1]));
  mesh.primitives.push_back(tongue.build(5, &out_parts.primitive_parts[2]));
  return mesh;
}

}  // namespace anima::character::detail
