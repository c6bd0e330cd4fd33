// The default character's body: torso, neck, arms, hands with five fingers, legs and feet as
// tubes swept along the skeleton's chains (mesh_builder.h), in four material primitives.

#include <cmath>

#include "character/detail/default_parts.h"

namespace anima::character::detail {
namespace {

using B = HumanBone;

glm::vec2 lerp2(glm::vec2 a, glm::vec2 b, float t) { return a + (b - a) * t; }

// Piecewise-linear radius profile through (s, radii) keys.
std::function<glm::vec2(float)> profile(std::vector<std::pair<float, glm::vec2>> keys) {
  return [keys = std::move(keys)](float s) {
    if (s <= keys.front().first) return keys.front().second;
    for (size_t i = 1; i < keys.size(); ++i) {
      if (s <= keys[i].first) {
        const float t = (s - keys[i - 1].first) / (keys[i].first - keys[i - 1].first);
        return lerp2(keys[i - 1].second, keys[i].second, t * t * (3.0f - 2.0f * t));
      }
    }
    return keys.back().second;
  };
}

glm::vec3 pos(B b) { return defaultBonePosition(b); }

Chain chainOf(const Character& c, std::vector<B> bones, glm::vec3 start, float blend) {
  Chain ch;
  ch.blend_m = blend;
  ch.points.push_back(start);
  for (size_t i = 0; i < bones.size(); ++i) {
    ch.joints.push_back(c.bone(bones[i]));
    if (i > 0) ch.points.push_back(pos(bones[i]));
  }
  return ch;
}

void addTorso(const Character& c, MeshBuilder& mb) {
  Chain ch = chainOf(c, {B::hips, B::spine, B::chest, B::upperChest, B::neck}, pos(B::hips), 0.05f);
  // Height 0.86 .. 1.47 m; radii (half-width along X, half-depth along Z).
  mb.addTube(ch, -0.09f, 0.52f, 44, 36, {1, 0, 0},
             profile({{0.0f, {0.150f, 0.100f}}, {0.18f, {0.160f, 0.110f}}, {0.33f, {0.140f, 0.095f}},
                      {0.62f, {0.165f, 0.110f}}, {0.80f, {0.185f, 0.100f}}, {0.90f, {0.150f, 0.085f}},
                      {1.0f, {0.060f, 0.055f}}}));
}

void addNeck(const Character& c, MeshBuilder& mb) {
  Chain ch = chainOf(c, {B::neck, B::head}, pos(B::neck), 0.03f);
  mb.addTube(ch, -0.02f, 0.11f, 10, 24, {1, 0, 0}, profile({{0.0f, {0.055f, 0.055f}}, {1.0f, {0.048f, 0.052f}}}));
}

void addArm(const Character& c, MeshBuilder& mb, bool left) {
  const auto side = [left](B l, B r) { return left ? l : r; };
  Chain ch = chainOf(c, {side(B::leftShoulder, B::rightShoulder), side(B::leftUpperArm, B::rightUpperArm),
                         side(B::leftLowerArm, B::rightLowerArm), side(B::leftHand, B::rightHand)},
                     pos(side(B::leftShoulder, B::rightShoulder)), 0.035f);
  mb.addTube(ch, 0.08f, 0.705f, 40, 20, {0, 1, 0},
             profile({{0.0f, {0.055f, 0.050f}}, {0.15f, {0.048f, 0.046f}}, {0.45f, {0.037f, 0.036f}},
                      {0.60f, {0.040f, 0.038f}}, {0.95f, {0.026f, 0.022f}}, {1.0f, {0.025f, 0.020f}}}));
}

void addHand(const Character& c, MeshBuilder& mb, bool left) {
  const float sx = left ? 1.0f : -1.0f;
  const B hand = left ? B::leftHand : B::rightHand;
  const int hand_joint = c.bone(hand);
  mb.addEllipsoid(pos(hand) + glm::vec3(sx * 0.048f, -0.002f, 0.0f), {0.05f, 0.016f, 0.045f}, 12, 16, nullptr,
                  [hand_joint](glm::vec3) { return Influences{{hand_joint, 1.0f}}; });
  const int first = static_cast<int>(left ? B::leftThumbMetacarpal : B::rightThumbMetacarpal);
  for (int f = 0; f < 5; ++f) {
    const B b0 = humanBoneAt(first + 3 * f), b1 = humanBoneAt(first + 3 * f + 1), b2 = humanBoneAt(first + 3 * f + 2);
    const glm::vec3 dir = glm::normalize(pos(b2) - pos(b0));
    const float back = f == 0 ? 0.02f : 0.03f;
    Chain ch = chainOf(c, {hand, b0, b1, b2}, pos(b0) - dir * back, 0.008f);
    const float len = ch.length() + 0.022f;
    const float r = f == 0 ? 0.0105f : (f == 4 ? 0.0075f : 0.009f);
    mb.addTube(ch, back * 0.5f, len, 14, 10, {0, 1, 0}, profile({{0.0f, {r, r * 1.05f}}, {1.0f, {r * 0.8f, r * 0.8f}}}));
  }
}

void addLeg(const Character& c, MeshBuilder& mb, bool left) {
  const auto side = [left](B l, B r) { return left ? l : r; };
  const B upper = side(B::leftUpperLeg, B::rightUpperLeg);
  Chain ch = chainOf(c, {B::hips, upper, side(B::leftLowerLeg, B::rightLowerLeg), side(B::leftFoot, B::rightFoot)},
                     pos(upper) + glm::vec3(0, 0.09f, 0), 0.05f);
  mb.addTube(ch, 0.05f, 0.90f, 44, 24, {1, 0, 0},
             profile({{0.0f, {0.080f, 0.085f}}, {0.1f, {0.078f, 0.080f}}, {0.5f, {0.052f, 0.055f}},
                      {0.65f, {0.055f, 0.060f}}, {0.95f, {0.038f, 0.040f}}, {1.0f, {0.037f, 0.039f}}}));
}

void addFoot(const Character& c, MeshBuilder& mb, bool left) {
  const float x = left ? 0.09f : -0.09f;
  Chain ch;
  ch.blend_m = 0.02f;
  ch.joints = {c.bone(left ? B::leftFoot : B::rightFoot), c.bone(left ? B::leftToes : B::rightToes)};
  ch.points = {{x, 0.04f, -0.07f}, {x, 0.04f, 0.12f}};
  // Radii (half-width, half-height); the height never exceeds the centre height 0.04, so the
  // sole touches Y = 0 at the heel and ball.
  mb.addTube(ch, 0.0f, 0.27f, 24, 20, {1, 0, 0},
             profile({{0.0f, {0.035f, 0.040f}}, {0.4f, {0.042f, 0.040f}}, {0.7f, {0.046f, 0.034f}},
                      {1.0f, {0.030f, 0.020f}}}));
}

}  // namespace

std::vector<Material> defaultMaterials() {
  // Linear base colours; the face's parts contrast with the skin so that a flat-lit front view
  // shows the lips, the mouth opening, the eyes and the brows.
  std::vector<Material> m(kMatLashes + 1);
  m[kMatSkin] = {"Skin", {0.86f, 0.67f, 0.56f, 1.0f}, 0.0f, 0.7f, false};
  m[kMatShirt] = {"Shirt", {0.16f, 0.33f, 0.58f, 1.0f}, 0.0f, 0.8f, false};
  m[kMatTrousers] = {"Trousers", {0.13f, 0.13f, 0.17f, 1.0f}, 0.0f, 0.9f, false};
  m[kMatShoes] = {"Shoes", {0.09f, 0.07f, 0.06f, 1.0f}, 0.0f, 0.5f, false};
  m[kMatIris] = {"Iris", {0.10f, 0.24f, 0.40f, 1.0f}, 0.0f, 0.3f, false};
  m[kMatTongue] = {"Tongue", {0.78f, 0.36f, 0.40f, 1.0f}, 0.0f, 0.6f, false};
  m[kMatSclera] = {"Sclera", {0.88f, 0.86f, 0.82f, 1.0f}, 0.0f, 0.3f, false};
  m[kMatPupil] = {"Pupil", {0.01f, 0.01f, 0.012f, 1.0f}, 0.0f, 0.2f, false};
  m[kMatLips] = {"Lips", {0.50f, 0.16f, 0.15f, 1.0f}, 0.0f, 0.5f, false};
  m[kMatMouth] = {"Mouth", {0.05f, 0.012f, 0.015f, 1.0f}, 0.0f, 1.0f, false};
  m[kMatTeeth] = {"Teeth", {0.90f, 0.88f, 0.80f, 1.0f}, 0.0f, 0.35f, false};
  m[kMatBrows] = {"Brows", {0.07f, 0.045f, 0.03f, 1.0f}, 0.0f, 0.9f, false};
  m[kMatHair] = {"Hair", {0.09f, 0.055f, 0.035f, 1.0f}, 0.0f, 0.8f, false};
  m[kMatEyelids] = {"Eyelids", {0.78f, 0.56f, 0.46f, 1.0f}, 0.0f, 0.7f, false};
  m[kMatLashes] = {"Lashes", {0.03f, 0.02f, 0.02f, 1.0f}, 0.0f, 0.9f, false};
  return m;
}

Mesh buildDefaultBody(const Character& c) {
  Mesh mesh;
  mesh.name = "Body";
  MeshBuilder shirt, skin, trousers, shoes;
  addTorso(c, shirt);
  addNeck(c, skin);
  for (bool left : {true, false}) {
    addArm(c, skin, left);
    addHand(c, skin, left);
    addLeg(c, trousers, left);
    addFoot(c, shoes, left);
  }
  mesh.primitives.push_back(shirt.build(kMatShirt));
  mesh.primitives.push_back(skin.build(kMatSkin));
  mesh.primitives.push_back(trousers.build(kMatTrousers));
  mesh.primitives.push_back(shoes.build(kMatShoes));
  return mesh;
}

}  // namespace anima::character::detail
