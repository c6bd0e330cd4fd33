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
constexpr float kDeg = 3.14159265f / 180.0f;

const FaceLandmarks& lm() {
  static const FaceLandmarks f = defaultFaceLandmarks();
  return f;
}

float frontMask(glm::vec3 p) { return smoothstep01(0.03f, 0.06f, p.z - lm().head_centre.z); }

// The skin and what sits on it (the brows follow the skin under them).
bool onFace(Part part) { return part == Part::HeadSkin || part == Part::HeadSkinLower || part == Part::Brow; }

// Weight of a Gaussian region on the face around (cx, cy), zero elsewhere.
float region(glm::vec3 p, Part part, float cx, float cy, float rx, float ry) {
  if (!onFace(part)) return 0.0f;
  const float dx = (p.x - cx) / rx, dy = (p.y - cy) / ry;
  return std::exp(-(dx * dx + dy * dy)) * frontMask(p);
}

// 1 on the side s (+1 left = +X, -1 right), 0 on the midline and beyond.
float sideMask(glm::vec3 p, float s) { return smoothstep01(0.0f, 0.008f, s * p.x); }

glm::vec3 rotateAbout(glm::vec3 p, glm::vec3 pivot, glm::vec3 axis, float angle_rad) {
  return glm::angleAxis(angle_rad, axis) * (p - pivot) + pivot - p;
}

// Across the mouth opening the two lips rest on the same positions: a vertex takes the upper
// lip's motion only from the skin above the slit, the lower lip's only from below it. Away from
// the opening both sides move alike, so the skin stays whole.
float sideOfMouth(glm::vec3 p, Part part, bool lower) {
  const FaceLandmarks& f = lm();
  const float open = mouthOpening(p.x) * frontMask(p) * (1.0f - smoothstep01(0.012f, 0.02f, std::abs(p.y - f.mouth.y)));
  const bool is_lower = part == Part::HeadSkinLower;
  return is_lower == lower ? 1.0f : 1.0f - open;
}

float lipsAcross(float x) { return 1.0f - smoothstep01(lm().mouth_half_width, lm().mouth_half_width + 0.008f, std::abs(x)); }

// The red of the upper lip (and its inner strip): 1 from the lip line to the lip's outline,
// fading over 4 mm beyond.
float upperLip(glm::vec3 p, Part part) {
  if (part != Part::HeadSkin && part != Part::HeadSkinLower) return 0.0f;
  const float y0 = lm().mouth.y, h = upperLipHeight(p.x);
  const float across_y = smoothstep01(y0 - 0.003f, y0 - 0.001f, p.y) * (1.0f - smoothstep01(y0 + h, y0 + h + 0.004f, p.y));
  return across_y * lipsAcross(p.x) * frontMask(p) * sideOfMouth(p, part, false);
}
float lowerLip(glm::vec3 p, Part part) {
  if (part != Part::HeadSkin && part != Part::HeadSkinLower) return 0.0f;
  const float y0 = lm().mouth.y, h = lowerLipHeight(p.x);
  const float across_y = smoothstep01(y0 + 0.003f, y0 + 0.001f, p.y) * (1.0f - smoothstep01(y0 - h, y0 - h - 0.004f, p.y));
  return across_y * lipsAcross(p.x) * frontMask(p) * sideOfMouth(p, part, true);
}
float gaussX(glm::vec3 p, float cx, float rx) { return std::exp(-((p.x - cx) / rx) * ((p.x - cx) / rx)); }

// A mouth corner and the skin around it (both lips alike).
float corner(glm::vec3 p, Part part, float s) {
  return region(p, part, s * lm().mouth_half_width, lm().mouth.y, 0.013f, 0.011f) * sideMask(p, s);
}
float mouthArea(glm::vec3 p, Part part) { return region(p, part, 0.0f, lm().mouth.y, 0.035f, 0.02f); }

float jawRegion(glm::vec3 p, Part part) { return jawWeight(p, part); }
// The jaw opening: a turn about the jaw bone, with the forward glide of the mandible that comes
// with a wide opening (0.7 mm a degree), so that the chin drops more than it retreats and the
// skin under the lip does not fold behind the mouth.
glm::vec3 jawRotation(glm::vec3 p, Part part, float angle_rad) {
  return jawRegion(p, part) * (rotateAbout(p, lm().jaw_pivot, {1, 0, 0}, angle_rad) + glm::vec3(0, 0, 0.04f * angle_rad));
}

// The lips parting at the centre of the mouth: the upper edge up by `up`, the lower down by `down`.
glm::vec3 partLips(glm::vec3 p, Part part, float up, float down) {
  const float open = mouthOpening(p.x);
  return open * (upperLip(p, part) * glm::vec3(0, up, 0) - lowerLip(p, part) * glm::vec3(0, down, 0));
}

// Each lip squeezed toward (ratio < 0) or stretched away from (ratio > 0) the lip line.
glm::vec3 lipHeight(glm::vec3 p, Part part, float upper_ratio, float lower_ratio) {
  const float dy = p.y - lm().mouth.y;
  return glm::vec3(0, (upperLip(p, part) * upper_ratio + lowerLip(p, part) * lower_ratio) * dy, 0);
}

Field eyeRotation(int eye, glm::vec3 axis, float angle_rad) {
  const Part want = eye == 0 ? Part::EyeLeft : Part::EyeRight;
  return [=](glm::vec3 p, Part part) {
    return part == want ? rotateAbout(p, lm().eye[eye], axis, angle_rad) : glm::vec3(0.0f);
  };
}

// An eyelid of one eye turned about the eye's horizontal axis (+ closes the upper lid).
glm::vec3 lid(glm::vec3 p, Part part, Part which, int eye, float angle_rad) {
  const float s = eye == 0 ? 1.0f : -1.0f;
  if (part != which || s * p.x <= 0.0f) return glm::vec3(0.0f);
  return rotateAbout(p, lm().eye[eye], {1, 0, 0}, angle_rad);
}

std::map<std::string, Field> arkitFields() {
  std::map<std::string, Field> m;
  const float y_m = lm().mouth.y;
  for (int e = 0; e < 2; ++e) {
    const float s = e == 0 ? 1.0f : -1.0f;
    const std::string side = e == 0 ? "Left" : "Right";
    const glm::vec3 eye = lm().eye[e];
    auto aboveEye = [=](glm::vec3 p, Part part) { return region(p, part, eye.x, eye.y + 0.016f, 0.02f, 0.008f) * sideMask(p, s); };
    auto belowEye = [=](glm::vec3 p, Part part) { return region(p, part, eye.x, eye.y - 0.018f, 0.02f, 0.008f) * sideMask(p, s); };
    m["eyeBlink" + side] = [=](glm::vec3 p, Part part) {
      return lid(p, part, Part::LidUpper, e, 46 * kDeg) + lid(p, part, Part::LidLower, e, -5 * kDeg) +
             aboveEye(p, part) * glm::vec3(0, -0.002f, 0);
    };
    m["eyeSquint" + side] = [=](glm::vec3 p, Part part) {
      return lid(p, part, Part::LidLower, e, -14 * kDeg) + lid(p, part, Part::LidUpper, e, 8 * kDeg) +
             belowEye(p, part) * glm::vec3(0, 0.003f, 0.001f);
    };
    m["eyeWide" + side] = [=](glm::vec3 p, Part part) {
      return lid(p, part, Part::LidUpper, e, -16 * kDeg) + lid(p, part, Part::LidLower, e, 6 * kDeg) +
             aboveEye(p, part) * glm::vec3(0, 0.002f, 0);
    };
    // Rotations of the eyeball (+X pitch looks down; +Y yaw turns the gaze toward +X); the
    // lids follow the gaze up and down.
    const Field down = eyeRotation(e, {1, 0, 0}, 25 * kDeg), up = eyeRotation(e, {1, 0, 0}, -25 * kDeg);
    m["eyeLookDown" + side] = [=](glm::vec3 p, Part part) {
      return down(p, part) + lid(p, part, Part::LidUpper, e, 14 * kDeg) + lid(p, part, Part::LidLower, e, 5 * kDeg);
    };
    m["eyeLookUp" + side] = [=](glm::vec3 p, Part part) {
      return up(p, part) + lid(p, part, Part::LidUpper, e, -10 * kDeg) + lid(p, part, Part::LidLower, e, -4 * kDeg);
    };
    m["eyeLookIn" + side] = eyeRotation(e, {0, 1, 0}, -s * 28 * kDeg);   // toward the nose
    m["eyeLookOut" + side] = eyeRotation(e, {0, 1, 0}, s * 28 * kDeg);
    m["mouthSmile" + side] = [=](glm::vec3 p, Part part) {
      return corner(p, part, s) * glm::vec3(s * 0.007f, 0.009f, -0.003f) +
             upperLip(p, part) * gaussX(p, s * 0.014f, 0.014f) * sideMask(p, s) * glm::vec3(0, 0.0015f, 0) +
             region(p, part, s * 0.040f, 1.585f, 0.016f, 0.014f) * sideMask(p, s) * glm::vec3(s * 0.001f, 0.004f, 0.002f);
    };
    m["mouthFrown" + side] = [=](glm::vec3 p, Part part) {
      return corner(p, part, s) * glm::vec3(s * 0.002f, -0.008f, 0) +
             region(p, part, s * 0.028f, 1.548f, 0.012f, 0.01f) * sideMask(p, s) * glm::vec3(0, -0.003f, 0);
    };
    m["mouthDimple" + side] = [=](glm::vec3 p, Part part) {
      return corner(p, part, s) * glm::vec3(s * 0.006f, 0.001f, -0.004f) +
             region(p, part, s * 0.037f, y_m, 0.006f, 0.008f) * sideMask(p, s) * glm::vec3(0, 0, -0.005f);
    };
    m["mouthStretch" + side] = [=](glm::vec3 p, Part part) {
      return corner(p, part, s) * glm::vec3(s * 0.010f, -0.004f, -0.002f) +
             lowerLip(p, part) * gaussX(p, s * 0.012f, 0.016f) * sideMask(p, s) * glm::vec3(0, -0.002f, 0);
    };
    m["mouthPress" + side] = [=](glm::vec3 p, Part part) {
      return (lipHeight(p, part, -0.6f, -0.6f) +
              (upperLip(p, part) + lowerLip(p, part)) * glm::vec3(0, 0, -0.0025f)) * gaussX(p, s * 0.012f, 0.018f) * sideMask(p, s);
    };
    m["mouthLowerDown" + side] = [=](glm::vec3 p, Part part) {
      return lowerLip(p, part) * gaussX(p, s * 0.011f, 0.014f) * sideMask(p, s) * glm::vec3(0, -0.007f, 0.001f);
    };
    m["mouthUpperUp" + side] = [=](glm::vec3 p, Part part) {
      return upperLip(p, part) * gaussX(p, s * 0.011f, 0.014f) * sideMask(p, s) * glm::vec3(0, 0.006f, 0.001f);
    };
    m["browDown" + side] = [=](glm::vec3 p, Part part) {
      return (region(p, part, s * 0.032f, 1.653f, 0.028f, 0.012f) * glm::vec3(-s * 0.002f, -0.006f, -0.001f) +
              region(p, part, s * 0.014f, 1.650f, 0.010f, 0.012f) * glm::vec3(-s * 0.002f, -0.002f, 0.001f)) * sideMask(p, s);
    };
    m["browOuterUp" + side] = [=](glm::vec3 p, Part part) {
      return region(p, part, s * 0.048f, 1.654f, 0.017f, 0.013f) * sideMask(p, s) * glm::vec3(0, 0.008f, 0);
    };
    m["cheekSquint" + side] = [=](glm::vec3 p, Part part) {
      return region(p, part, s * 0.040f, 1.600f, 0.018f, 0.014f) * sideMask(p, s) * glm::vec3(0, 0.007f, 0.003f) +
             lid(p, part, Part::LidLower, e, -12 * kDeg);
    };
    m["noseSneer" + side] = [=](glm::vec3 p, Part part) {
      const float wrinkles = std::sin((p.y - 1.60f) * 2.0f * 3.14159265f / 0.0045f);
      return (region(p, part, s * 0.012f, 1.595f, 0.009f, 0.012f) * glm::vec3(0, 0.005f, 0.001f) +
              region(p, part, s * 0.007f, 1.614f, 0.009f, 0.009f) * glm::vec3(0, 0, 0.0012f * wrinkles) +
              upperLip(p, part) * gaussX(p, s * 0.012f, 0.01f) * glm::vec3(0, 0.002f, 0) +
              region(p, part, s * 0.014f, 1.650f, 0.010f, 0.010f) * glm::vec3(0, -0.002f, 0)) * sideMask(p, s);
    };
  }
  m["jawOpen"] = [](glm::vec3 p, Part part) { return jawRotation(p, part, 20 * kDeg); };
  m["jawForward"] = [](glm::vec3 p, Part part) { return jawRegion(p, part) * glm::vec3(0, -0.001f, 0.009f); };
  m["jawLeft"] = [](glm::vec3 p, Part part) { return jawRegion(p, part) * glm::vec3(0.010f, 0, 0); };
  m["jawRight"] = [](glm::vec3 p, Part part) { return jawRegion(p, part) * glm::vec3(-0.010f, 0, 0); };
  m["mouthClose"] = [](glm::vec3 p, Part part) {
    return lipHeight(p, part, -0.35f, -0.35f) + (upperLip(p, part) + lowerLip(p, part)) * glm::vec3(0, 0, 0.002f) +
           region(p, part, 0.0f, 1.540f, 0.025f, 0.012f) * glm::vec3(0, 0.002f, 0.001f);
  };
  m["mouthFunnel"] = [=](glm::vec3 p, Part part) {
    return mouthArea(p, part) * glm::vec3(-p.x * 0.3f, 0, 0.006f) + partLips(p, part, 0.003f, 0.005f) +
           (upperLip(p, part) + lowerLip(p, part)) * glm::vec3(0, 0, 0.002f);
  };
  m["mouthPucker"] = [](glm::vec3 p, Part part) {
    return mouthArea(p, part) * glm::vec3(-p.x * 0.5f, 0, 0.009f) + lipHeight(p, part, 0.25f, 0.25f) +
           (upperLip(p, part) + lowerLip(p, part)) * glm::vec3(0, 0, 0.002f);
  };
  m["mouthLeft"] = [](glm::vec3 p, Part part) { return mouthArea(p, part) * glm::vec3(0.009f, 0, 0); };
  m["mouthRight"] = [](glm::vec3 p, Part part) { return mouthArea(p, part) * glm::vec3(-0.009f, 0, 0); };
  m["mouthRollLower"] = [](glm::vec3 p, Part part) {
    return lipHeight(p, part, 0.0f, -0.7f) + lowerLip(p, part) * glm::vec3(0, 0, -0.004f);
  };
  m["mouthRollUpper"] = [](glm::vec3 p, Part part) {
    return lipHeight(p, part, -0.7f, 0.0f) + upperLip(p, part) * glm::vec3(0, 0, -0.004f);
  };
  m["mouthShrugLower"] = [](glm::vec3 p, Part part) {
    return region(p, part, 0.0f, 1.545f, 0.03f, 0.015f) * glm::vec3(0, 0.004f, 0.003f) + lipHeight(p, part, 0.0f, -0.3f) +
           lowerLip(p, part) * glm::vec3(0, 0.001f, 0.002f);
  };
  m["mouthShrugUpper"] = [](glm::vec3 p, Part part) {
    return upperLip(p, part) * glm::vec3(0, 0.0025f, 0.002f) + lowerLip(p, part) * glm::vec3(0, 0.0015f, 0.001f);
  };
  m["browInnerUp"] = [](glm::vec3 p, Part part) {
    return (region(p, part, 0.016f, 1.653f, 0.014f, 0.012f) + region(p, part, -0.016f, 1.653f, 0.014f, 0.012f)) *
           glm::vec3(0, 0.008f, 0);
  };
  m["cheekPuff"] = [](glm::vec3 p, Part part) {
    if (!onFace(part)) return glm::vec3(0.0f);
    const float side_mask = smoothstep01(-0.02f, 0.02f, p.z - lm().head_centre.z);
    glm::vec3 d(0.0f);
    for (float s : {1.0f, -1.0f}) {
      const float dx = (p.x - s * 0.05f) / 0.024f, dy = (p.y - 1.572f) / 0.022f;
      d += std::exp(-(dx * dx + dy * dy)) * side_mask * sideMask(p, s) * glm::vec3(s * 0.012f, 0, 0.005f);
    }
    return d + (upperLip(p, part) + lowerLip(p, part)) * glm::vec3(0, 0, 0.002f);
  };
  m["tongueOut"] = [](glm::vec3 p, Part part) {
    const glm::vec3 jaw = jawRotation(p, part, 6 * kDeg);
    return part == Part::Tongue ? jaw + glm::vec3(0, 0.002f, 0.040f) : jaw + partLips(p, part, 0.0015f, 0.0f);
  };
  return m;
}

// Visemes as weighted ARKit mixtures (the mouth shapes of vocabularies.md §4.1, Anima's choice).
const std::vector<std::pair<std::string, std::vector<std::pair<std::string, float>>>>& visemeMixes() {
  static const std::vector<std::pair<std::string, std::vector<std::pair<std::string, float>>>> k = {
      {"viseme_sil", {{"mouthClose", 0.5f}, {"mouthRollLower", 0.15f}}},
      {"viseme_PP", {{"mouthPressLeft", 0.5f}, {"mouthPressRight", 0.5f}, {"mouthClose", 0.4f}, {"mouthRollLower", 0.1f}, {"mouthRollUpper", 0.1f}}},
      {"viseme_FF", {{"mouthRollLower", 0.9f}, {"mouthUpperUpLeft", 0.5f}, {"mouthUpperUpRight", 0.5f}, {"jawOpen", 0.08f}}},
      {"viseme_TH", {{"jawOpen", 0.18f}, {"tongueOut", 0.45f}}},
      {"viseme_DD", {{"jawOpen", 0.25f}, {"mouthStretchLeft", 0.3f}, {"mouthStretchRight", 0.3f}}},
      {"viseme_kk", {{"jawOpen", 0.32f}, {"mouthStretchLeft", 0.25f}, {"mouthStretchRight", 0.25f}}},
      {"viseme_CH", {{"mouthFunnel", 0.7f}, {"jawOpen", 0.15f}, {"mouthUpperUpLeft", 0.3f}, {"mouthUpperUpRight", 0.3f}}},
      {"viseme_SS", {{"mouthStretchLeft", 0.5f}, {"mouthStretchRight", 0.5f}, {"jawOpen", 0.1f}, {"mouthUpperUpLeft", 0.3f}, {"mouthUpperUpRight", 0.3f}}},
      {"viseme_nn", {{"jawOpen", 0.18f}, {"mouthStretchLeft", 0.2f}, {"mouthStretchRight", 0.2f}, {"tongueOut", 0.12f}}},
      {"viseme_RR", {{"mouthPucker", 0.5f}, {"mouthFunnel", 0.3f}, {"jawOpen", 0.15f}}},
      {"viseme_aa", {{"jawOpen", 0.65f}, {"mouthLowerDownLeft", 0.3f}, {"mouthLowerDownRight", 0.3f}}},
      {"viseme_E", {{"jawOpen", 0.35f}, {"mouthStretchLeft", 0.5f}, {"mouthStretchRight", 0.5f}, {"mouthUpperUpLeft", 0.2f}, {"mouthUpperUpRight", 0.2f}}},
      {"viseme_I", {{"jawOpen", 0.2f}, {"mouthSmileLeft", 0.5f}, {"mouthSmileRight", 0.5f}, {"mouthStretchLeft", 0.3f}, {"mouthStretchRight", 0.3f}}},
      {"viseme_O", {{"jawOpen", 0.4f}, {"mouthFunnel", 0.8f}}},
      {"viseme_U", {{"jawOpen", 0.1f}, {"mouthPucker", 1.0f}, {"mouthFunnel", 0.2f}}},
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
