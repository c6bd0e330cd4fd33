// The default character's morph targets: the ARKit 52 blendshapes (Apple
// ARFaceAnchor.BlendShapeLocation; vocabularies.md §3) as displacement fields over the face
// (Gaussian regions on the face skin, rotations of the jaw region and the eyeballs), and the 15
// Oculus visemes (vocabularies.md §4.1) as mixtures of those shapes. Left = the face's own left,
// +X. Position deltas only (normals stay those of the rest face).

#include <cmath>
#include <functional>
#include <map>
#include <string>

#include <glm/gtc/quaternion.hpp>

#include "character/detail/default_parts.h"
#include "character/face_vocabulary.h"

namespace anima::character::detail {
namespace {

using Field = std::function<glm::vec3(glm::vec3 p, Part part)>;

const FaceLandmarks& lm() {
  static const FaceLandmarks f = defaultFaceLandmarks();
  return f;
}

float frontMask(glm::vec3 p) { return smoothstep01(0.03f, 0.06f, p.z - lm().head_centre.z); }

// Weight of a Gaussian region on the face skin around (cx, cy), zero elsewhere.
float region(glm::vec3 p, Part part, float cx, float cy, float rx, float ry) {
  if (part != Part::HeadSkin) return 0.0f;
  const float dx = (p.x - cx) / rx, dy = (p.y - cy) / ry;
  return std::exp(-(dx * dx + dy * dy)) * frontMask(p);
}

// 1 on the side s (+1 left = +X, -1 right), 0 on the midline and beyond.
float sideMask(glm::vec3 p, float s) { return smoothstep01(0.0f, 0.008f, s * p.x); }

glm::vec3 rotateAbout(glm::vec3 p, glm::vec3 pivot, glm::vec3 axis, float angle_rad) {
  return glm::angleAxis(angle_rad, axis) * (p - pivot) + pivot - p;
}

float jawRegion(glm::vec3 p, Part part) {
  if (part == Part::Tongue) return 1.0f;
  if (part != Part::HeadSkin) return 0.0f;
  return smoothstep01(1.577f, 1.548f, p.y) * smoothstep01(0.0f, 0.05f, p.z - lm().head_centre.z);
}

float lowerLip(glm::vec3 p, Part part, float cx = 0.0f, float rx = 0.024f) {
  return region(p, part, cx, 1.557f, rx, 0.007f);
}
float upperLip(glm::vec3 p, Part part, float cx = 0.0f, float rx = 0.024f) {
  return region(p, part, cx, 1.572f, rx, 0.006f);
}
float corner(glm::vec3 p, Part part, float s) {
  return region(p, part, s * 0.026f, 1.565f, 0.013f, 0.011f) * sideMask(p, s);
}
float mouthArea(glm::vec3 p, Part part) { return region(p, part, 0.0f, 1.563f, 0.035f, 0.02f); }

Field eyeRotation(int eye, glm::vec3 axis, float angle_rad) {
  const Part want = eye == 0 ? Part::EyeLeft : Part::EyeRight;
  return [=](glm::vec3 p, Part part) {
    return part == want ? rotateAbout(p, lm().eye[eye], axis, angle_rad) : glm::vec3(0.0f);
  };
}

std::map<std::string, Field> arkitFields() {
  std::map<std::string, Field> m;
  const float deg = 3.14159265f / 180.0f;
  for (int e = 0; e < 2; ++e) {
    const float s = e == 0 ? 1.0f : -1.0f;
    const std::string side = e == 0 ? "Left" : "Right";
    const glm::vec3 eye = lm().eye[e];
    auto upperLid = [=](glm::vec3 p, Part part) {
      return region(p, part, eye.x, eye.y + 0.012f, 0.02f, 0.009f) * sideMask(p, s);
    };
    auto lowerLid = [=](glm::vec3 p, Part part) {
      return region(p, part, eye.x, eye.y - 0.013f, 0.019f, 0.007f) * sideMask(p, s);
    };
    m["eyeBlink" + side] = [=](glm::vec3 p, Part part) {
      return upperLid(p, part) * glm::vec3(0, -0.017f, 0.006f) + lowerLid(p, part) * glm::vec3(0, 0.003f, 0.002f);
    };
    m["eyeSquint" + side] = [=](glm::vec3 p, Part part) {
      return lowerLid(p, part) * glm::vec3(0, 0.006f, 0.002f) + upperLid(p, part) * glm::vec3(0, -0.003f, 0);
    };
    m["eyeWide" + side] = [=](glm::vec3 p, Part part) { return upperLid(p, part) * glm::vec3(0, 0.006f, 0); };
    // Rotations of the eyeball: +X pitch looks down; +Y yaw turns the gaze toward +X.
    m["eyeLookDown" + side] = eyeRotation(e, {1, 0, 0}, 20 * deg);
    m["eyeLookUp" + side] = eyeRotation(e, {1, 0, 0}, -20 * deg);
    m["eyeLookIn" + side] = eyeRotation(e, {0, 1, 0}, -s * 25 * deg);   // toward the nose
    m["eyeLookOut" + side] = eyeRotation(e, {0, 1, 0}, s * 25 * deg);
    m["mouthSmile" + side] = [=](glm::vec3 p, Part part) { return corner(p, part, s) * glm::vec3(s * 0.006f, 0.009f, -0.002f); };
    m["mouthFrown" + side] = [=](glm::vec3 p, Part part) { return corner(p, part, s) * glm::vec3(0, -0.008f, 0); };
    m["mouthDimple" + side] = [=](glm::vec3 p, Part part) { return corner(p, part, s) * glm::vec3(s * 0.004f, 0, -0.005f); };
    m["mouthStretch" + side] = [=](glm::vec3 p, Part part) { return corner(p, part, s) * glm::vec3(s * 0.009f, -0.003f, 0); };
    m["mouthPress" + side] = [=](glm::vec3 p, Part part) {
      return (upperLip(p, part, s * 0.012f, 0.014f) * glm::vec3(0, -0.002f, -0.003f) +
              lowerLip(p, part, s * 0.012f, 0.014f) * glm::vec3(0, 0.002f, -0.003f)) * sideMask(p, s);
    };
    m["mouthLowerDown" + side] = [=](glm::vec3 p, Part part) {
      return lowerLip(p, part, s * 0.012f, 0.014f) * sideMask(p, s) * glm::vec3(0, -0.007f, 0);
    };
    m["mouthUpperUp" + side] = [=](glm::vec3 p, Part part) {
      return upperLip(p, part, s * 0.012f, 0.014f) * sideMask(p, s) * glm::vec3(0, 0.006f, 0);
    };
    m["browDown" + side] = [=](glm::vec3 p, Part part) {
      return region(p, part, s * 0.03f, 1.652f, 0.028f, 0.01f) * sideMask(p, s) * glm::vec3(-s * 0.002f, -0.007f, 0);
    };
    m["browOuterUp" + side] = [=](glm::vec3 p, Part part) {
      return region(p, part, s * 0.045f, 1.652f, 0.016f, 0.01f) * sideMask(p, s) * glm::vec3(0, 0.008f, 0);
    };
    m["cheekSquint" + side] = [=](glm::vec3 p, Part part) {
      return region(p, part, s * 0.042f, 1.598f, 0.017f, 0.014f) * sideMask(p, s) * glm::vec3(0, 0.006f, 0.001f);
    };
    m["noseSneer" + side] = [=](glm::vec3 p, Part part) {
      return region(p, part, s * 0.011f, 1.595f, 0.008f, 0.012f) * sideMask(p, s) * glm::vec3(0, 0.005f, 0.001f);
    };
  }
  m["jawOpen"] = [=](glm::vec3 p, Part part) {
    return jawRegion(p, part) * rotateAbout(p, lm().jaw_pivot, {1, 0, 0}, 20 * deg);
  };
  m["jawForward"] = [](glm::vec3 p, Part part) { return jawRegion(p, part) * glm::vec3(0, 0, 0.008f); };
  m["jawLeft"] = [](glm::vec3 p, Part part) { return jawRegion(p, part) * glm::vec3(0.009f, 0, 0); };
  m["jawRight"] = [](glm::vec3 p, Part part) { return jawRegion(p, part) * glm::vec3(-0.009f, 0, 0); };
  m["mouthClose"] = [](glm::vec3 p, Part part) {
    return lowerLip(p, part) * glm::vec3(0, 0.012f, 0.002f) + upperLip(p, part) * glm::vec3(0, -0.003f, 0);
  };
  m["mouthFunnel"] = [](glm::vec3 p, Part part) {
    return mouthArea(p, part) * glm::vec3(-p.x * 0.25f, 0, 0.008f) + lowerLip(p, part) * glm::vec3(0, -0.003f, 0);
  };
  m["mouthPucker"] = [](glm::vec3 p, Part part) { return mouthArea(p, part) * glm::vec3(-p.x * 0.45f, 0, 0.009f); };
  m["mouthLeft"] = [](glm::vec3 p, Part part) { return mouthArea(p, part) * glm::vec3(0.008f, 0, 0); };
  m["mouthRight"] = [](glm::vec3 p, Part part) { return mouthArea(p, part) * glm::vec3(-0.008f, 0, 0); };
  m["mouthRollLower"] = [](glm::vec3 p, Part part) { return lowerLip(p, part) * glm::vec3(0, 0.002f, -0.006f); };
  m["mouthRollUpper"] = [](glm::vec3 p, Part part) { return upperLip(p, part) * glm::vec3(0, -0.002f, -0.006f); };
  m["mouthShrugLower"] = [](glm::vec3 p, Part part) {
    return region(p, part, 0.0f, 1.545f, 0.03f, 0.015f) * glm::vec3(0, 0.005f, 0.003f);
  };
  m["mouthShrugUpper"] = [](glm::vec3 p, Part part) { return upperLip(p, part) * glm::vec3(0, 0.004f, 0.002f); };
  m["browInnerUp"] = [](glm::vec3 p, Part part) {
    return (region(p, part, 0.016f, 1.652f, 0.012f, 0.01f) + region(p, part, -0.016f, 1.652f, 0.012f, 0.01f)) *
           glm::vec3(0, 0.008f, 0);
  };
  m["cheekPuff"] = [](glm::vec3 p, Part part) {
    const float l = region(p, part, 0.045f, 1.575f, 0.02f, 0.02f), r = region(p, part, -0.045f, 1.575f, 0.02f, 0.02f);
    return l * glm::vec3(0.01f, 0, 0.006f) + r * glm::vec3(-0.01f, 0, 0.006f);
  };
  m["tongueOut"] = [](glm::vec3, Part part) { return part == Part::Tongue ? glm::vec3(0, -0.003f, 0.04f) : glm::vec3(0.0f); };
  return m;
}

// Visemes as weighted ARKit mixtures (the mouth shapes of vocabularies.md §4.1, Anima's choice).
const std::vector<std::pair<std::string, std::vector<std::pair<std::string, float>>>>& visemeMixes() {
  static const std::vector<std::pair<std::string, std::vector<std::pair<std::string, float>>>> k = {
      {"viseme_sil", {{"mouthClose", 0.2f}, {"mouthRollLower", 0.1f}}},
      {"viseme_PP", {{"mouthPressLeft", 1.0f}, {"mouthPressRight", 1.0f}, {"mouthRollLower", 0.3f}, {"mouthRollUpper", 0.3f}}},
      {"viseme_FF", {{"mouthRollLower", 0.8f}, {"mouthUpperUpLeft", 0.3f}, {"mouthUpperUpRight", 0.3f}, {"jawOpen", 0.1f}}},
      {"viseme_TH", {{"jawOpen", 0.15f}, {"tongueOut", 0.3f}}},
      {"viseme_DD", {{"jawOpen", 0.2f}, {"mouthStretchLeft", 0.3f}, {"mouthStretchRight", 0.3f}}},
      {"viseme_kk", {{"jawOpen", 0.25f}, {"mouthStretchLeft", 0.2f}, {"mouthStretchRight", 0.2f}}},
      {"viseme_CH", {{"mouthFunnel", 0.6f}, {"jawOpen", 0.15f}}},
      {"viseme_SS", {{"mouthStretchLeft", 0.5f}, {"mouthStretchRight", 0.5f}, {"jawOpen", 0.1f}}},
      {"viseme_nn", {{"jawOpen", 0.15f}, {"mouthStretchLeft", 0.2f}, {"mouthStretchRight", 0.2f}, {"tongueOut", 0.1f}}},
      {"viseme_RR", {{"mouthPucker", 0.5f}, {"jawOpen", 0.15f}}},
      {"viseme_aa", {{"jawOpen", 0.7f}, {"mouthLowerDownLeft", 0.3f}, {"mouthLowerDownRight", 0.3f}}},
      {"viseme_E", {{"jawOpen", 0.4f}, {"mouthStretchLeft", 0.5f}, {"mouthStretchRight", 0.5f}}},
      {"viseme_I", {{"jawOpen", 0.25f}, {"mouthSmileLeft", 0.4f}, {"mouthSmileRight", 0.4f}, {"mouthStretchLeft", 0.3f}, {"mouthStretchRight", 0.3f}}},
      {"viseme_O", {{"jawOpen", 0.5f}, {"mouthFunnel", 0.7f}}},
      {"viseme_U", {{"jawOpen", 0.2f}, {"mouthPucker", 0.9f}}},
  };
  return k;
}

}  // namespace

void addDefaultMorphs(Mesh& head, const HeadParts& parts) {
  const auto fields = arkitFields();
  std::vector<std::pair<std::string, Field>> all;
  for (std::string_view name : kArkitShapes) all.emplace_back(std::string(name), fields.at(std::string(name)));
  for (const auto& [name, mix] : visemeMixes()) {
    std::vector<std::pair<Field, float>> terms;
    for (const auto& [shape, w] : mix) terms.emplace_back(fields.at(shape), w);
    all.emplace_back(name, [terms](glm::vec3 p, Part part) {
      glm::vec3 d(0.0f);
      for (const auto& [f, w] : terms) d += w * f(p, part);
      return d;
    });
  }
  for (const auto& [name, field] : all) {
    head.target_names.push_back(name);
    head.default_weights.push_back(0.0f);
    for (size_t pi = 0; pi < head.primitives.size(); ++pi) {
      Primitive& prim = head.primitives[pi];
      MorphTarget t;
      t.name = name;
      t.position_deltas.resize(prim.positions.size());
      for (size_t v = 0; v < prim.positions.size(); ++v) {
        glm::vec3 d = field(prim.positions[v], parts.primitive_parts[pi][v]);
        // Quantise to 1/100 mm so that no denormal noise reaches the file.
        for (int k = 0; k < 3; ++k) d[k] = std::round(d[k] * 1e5f) / 1e5f;
        t.position_deltas[v] = d;
      }
      prim.targets.push_back(std::move(t));
    }
  }
}

}  // namespace anima::character::detail
