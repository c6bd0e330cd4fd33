// The default face reads in a front view: a small z-buffered software rasteriser draws the head
// mesh front-on (orthographic, flat Lambert shading of the morphed triangles, back faces culled,
// each pixel also keeping its material) with one morph target at weight 1, and the tests compare
// that picture with the neutral one. scripts/render_faces.mjs draws the same shapes with three.js
// for people (docs/faces.png); this is the check that runs everywhere, in well under a second.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "character/default_character.h"
#include "character/face_vocabulary.h"

using namespace anima::character;

namespace {

// The picture: x in [-0.09, 0.09] m, y in [1.50, 1.74] m at 1.2 mm a pixel.
constexpr float kX0 = -0.09f, kY1 = 1.74f, kPx = 0.0012f;
constexpr int kW = 150, kH = 200;

struct Picture {
  std::vector<glm::vec3> rgb = std::vector<glm::vec3>(kW * kH, glm::vec3(0.3f, 0.35f, 0.4f));  // linear
  std::vector<float> depth = std::vector<float>(kW * kH, -1e9f);
  std::vector<int> material = std::vector<int>(kW * kH, -1);  // -1 = background
};

int column(float x) { return static_cast<int>(std::floor((x - kX0) / kPx)); }
int row(float y) { return static_cast<int>(std::floor((kY1 - y) / kPx)); }

const Mesh& head() { return defaultCharacter().meshes[kDefaultHeadMesh]; }

int targetIndex(const std::string& name) {
  const auto& names = head().target_names;
  const auto it = std::find(names.begin(), names.end(), name);
  REQUIRE(it != names.end());
  return static_cast<int>(it - names.begin());
}

// The character with the head's morph weights (target, weight01) applied, seen from +Z.
Picture renderWeights(const std::vector<std::pair<int, float>>& weights) {
  const Character& c = defaultCharacter();
  const glm::vec3 light = glm::normalize(glm::vec3(0.3f, 0.6f, 1.0f));
  Picture pic;
  // The body too: whatever shows through the open mouth must be the mouth, not the neck.
  std::vector<const Primitive*> prims;
  for (int m : {kDefaultBodyMesh, kDefaultHeadMesh})
    for (const Primitive& prim : c.meshes[static_cast<size_t>(m)].primitives) prims.push_back(&prim);
  for (const Primitive* pr : prims) {
    const Primitive& prim = *pr;
    std::vector<glm::vec3> p = prim.positions;
    for (const auto& [t, w] : weights)
      if (!prim.targets.empty())
        for (size_t v = 0; v < p.size(); ++v) p[v] += w * prim.targets[static_cast<size_t>(t)].position_deltas[v];
    const glm::vec3 base = glm::vec3(c.materials[static_cast<size_t>(prim.material)].base_color);
    for (size_t i = 0; i + 2 < prim.indices.size(); i += 3) {
      const glm::vec3 a = p[prim.indices[i]], b = p[prim.indices[i + 1]], d = p[prim.indices[i + 2]];
      const glm::vec3 n = glm::cross(b - a, d - a);
      if (n.z <= 0.0f) continue;  // facing away
      const glm::vec3 colour = base * (0.3f + 0.7f * std::max(0.0f, glm::dot(glm::normalize(n), light)));
      const int c0 = std::max(0, column(std::min({a.x, b.x, d.x}))), c1 = std::min(kW - 1, column(std::max({a.x, b.x, d.x})));
      const int r0 = std::max(0, row(std::max({a.y, b.y, d.y}))), r1 = std::min(kH - 1, row(std::min({a.y, b.y, d.y})));
      const float area = (b.x - a.x) * (d.y - a.y) - (b.y - a.y) * (d.x - a.x);
      for (int r = r0; r <= r1; ++r) {
        for (int k = c0; k <= c1; ++k) {
          const float x = kX0 + (static_cast<float>(k) + 0.5f) * kPx, y = kY1 - (static_cast<float>(r) + 0.5f) * kPx;
          // Barycentric weights of the pixel centre.
          const float wa = ((b.x - x) * (d.y - y) - (b.y - y) * (d.x - x)) / area;
          const float wb = ((d.x - x) * (a.y - y) - (d.y - y) * (a.x - x)) / area;
          const float wd = 1.0f - wa - wb;
          if (wa < 0.0f || wb < 0.0f || wd < 0.0f) continue;
          const float z = wa * a.z + wb * b.z + wd * d.z;
          const size_t px = static_cast<size_t>(r * kW + k);
          if (z <= pic.depth[px]) continue;
          pic.depth[px] = z;
          pic.rgb[px] = colour;
          pic.material[px] = prim.material;
        }
      }
    }
  }
  return pic;
}

Picture render(const std::string& target) { return renderWeights({{targetIndex(target), 1.0f}}); }

const Picture& neutral() {
  static const Picture p = renderWeights({});
  return p;
}

// Pixels whose colour differs from the neutral face's by more than 0.05 in some channel.
int changedPixels(const Picture& p) {
  int n = 0;
  for (size_t i = 0; i < p.rgb.size(); ++i) {
    const glm::vec3 d = glm::abs(p.rgb[i] - neutral().rgb[i]);
    if (std::max({d.x, d.y, d.z}) > 0.05f) ++n;
  }
  return n;
}

// Pixels of `material` (any if -1) inside the box [x0, x1] x [y0, y1] (metres), optionally
// only those darker than max_luma.
int count(const Picture& p, float x0, float x1, float y0, float y1, int material, float max_luma = 2.0f) {
  int n = 0;
  for (int r = std::max(0, row(y1)); r <= std::min(kH - 1, row(y0)); ++r) {
    for (int k = std::max(0, column(x0)); k <= std::min(kW - 1, column(x1)); ++k) {
      const size_t i = static_cast<size_t>(r * kW + k);
      if (material >= 0 && p.material[i] != material) continue;
      if (p.material[i] < 0) continue;
      const glm::vec3 c = p.rgb[i];
      if (0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z <= max_luma) ++n;
    }
  }
  return n;
}

int materialIndex(const std::string& name) {
  const auto& m = defaultCharacter().materials;
  for (size_t i = 0; i < m.size(); ++i)
    if (m[i].name == name) return static_cast<int>(i);
  FAIL("no material " << name);
  return -1;
}

// The mouth box and the left eye's box (the face's left is +X, the picture's right).
constexpr float kMouthX = 0.022f, kMouthTop = 1.567f, kMouthBottom = 1.525f;
int darkInMouth(const Picture& p) { return count(p, -kMouthX, kMouthX, kMouthBottom, kMouthTop, -1, 0.03f); }
int eyePixels(const Picture& p, float side) {
  int n = 0;
  for (const char* m : {"Sclera", "Iris", "Pupil"}) n += count(p, side > 0 ? 0.012f : -0.052f, side > 0 ? 0.052f : -0.012f, 1.61f, 1.646f, materialIndex(m));
  return n;
}

// Mean x of the pupil's pixels of one eye (metres).
float pupilX(const Picture& p, float side) {
  const int pupil = materialIndex("Pupil");
  float sum = 0;
  int n = 0;
  for (int r = row(1.646f); r <= row(1.61f); ++r)
    for (int k = 0; k < kW; ++k) {
      const float x = kX0 + (static_cast<float>(k) + 0.5f) * kPx;
      if (side * x > 0.01f && p.material[static_cast<size_t>(r * kW + k)] == pupil) {
        sum += x;
        ++n;
      }
    }
  REQUIRE(n > 0);
  return sum / static_cast<float>(n);
}

}  // namespace

TEST_SUITE("character") {

TEST_CASE("everyArkitShapeAndVisemeVisiblyChangesTheFrontViewOfTheDefaultFace") {
  // 60 pixels = 86 mm^2 of the face changing colour by more than 5 %: the smallest shape must
  // still be seen at this size, and the face must be seen too (a blank render changes nothing).
  REQUIRE(count(neutral(), -0.09f, 0.09f, 1.50f, 1.74f, materialIndex("Skin")) > 8000);
  int fewest = 1 << 30;
  std::string weakest;
  std::vector<std::string> names(kArkitShapes.begin(), kArkitShapes.end());
  names.insert(names.end(), kVisemeMorphs.begin(), kVisemeMorphs.end());
  for (const std::string& name : names) {
    CAPTURE(name);
    const int changed = changedPixels(render(name));
    CHECK(changed >= 60);
    if (changed < fewest) {
      fewest = changed;
      weakest = name;
    }
  }
  MESSAGE("fewest changed pixels: " << fewest << " (" << weakest << ")");
}

TEST_CASE("theNeutralMouthIsShutAndJawOpenAndTheOpenVisemesShowTheDarkMouthCavity") {
  CHECK(darkInMouth(neutral()) == 0);
  CHECK(darkInMouth(render("jawOpen")) >= 150);
  for (const char* v : {"viseme_aa", "viseme_O", "viseme_E", "viseme_kk"}) {
    CAPTURE(v);
    CHECK(darkInMouth(render(v)) >= 20);
  }
  CHECK(count(render("jawOpen"), -kMouthX, kMouthX, kMouthBottom, kMouthTop, materialIndex("Teeth")) >= 30);
  // Nothing skin-coloured (the neck behind, the inside of the face) shows through the opening.
  CHECK(count(render("jawOpen"), -0.012f, 0.012f, 1.545f, 1.560f, materialIndex("Skin")) == 0);
  for (const char* shut : {"viseme_PP", "mouthClose", "mouthPressLeft", "mouthPucker"}) {
    CAPTURE(shut);
    CHECK(darkInMouth(render(shut)) == 0);
  }
}

TEST_CASE("tongueOutShowsTheTongueThatTheNeutralFaceHides") {
  const int tongue = materialIndex("Tongue");
  CHECK(count(neutral(), -0.09f, 0.09f, 1.50f, 1.74f, tongue) == 0);
  CHECK(count(render("tongueOut"), -kMouthX, kMouthX, kMouthBottom, kMouthTop, tongue) >= 60);
}

TEST_CASE("eyeBlinkClosesItsOwnEyeFullyAndEyeWideShowsMore") {
  CHECK(eyePixels(neutral(), 1) >= 80);
  CHECK(eyePixels(neutral(), -1) >= 80);
  CHECK(eyePixels(render("eyeBlinkLeft"), 1) == 0);
  CHECK(eyePixels(render("eyeBlinkLeft"), -1) == eyePixels(neutral(), -1));
  CHECK(eyePixels(render("eyeBlinkRight"), -1) == 0);
  CHECK(eyePixels(render("eyeWideLeft"), 1) > eyePixels(neutral(), 1) * 6 / 5);
  CHECK(eyePixels(render("eyeSquintLeft"), 1) < eyePixels(neutral(), 1) * 4 / 5);
}

TEST_CASE("thePupilsShowWhereTheEyesLook") {
  // 2 mm = nearly 2 pixels.
  CHECK(pupilX(render("eyeLookOutLeft"), 1) > pupilX(neutral(), 1) + 0.002f);
  CHECK(pupilX(render("eyeLookInLeft"), 1) < pupilX(neutral(), 1) - 0.002f);
  CHECK(pupilX(render("eyeLookOutRight"), -1) < pupilX(neutral(), -1) - 0.002f);
  CHECK(pupilX(render("eyeLookInRight"), -1) > pupilX(neutral(), -1) + 0.002f);
}

TEST_CASE("smileRaisesAndFrownLowersTheLipsAtTheirOwnCorner") {
  const int lips = materialIndex("Lips");
  // Lip pixels in a band above / below the rest corner, on the face's left (+X).
  auto above = [&](const Picture& p) { return count(p, 0.018f, 0.04f, 1.570f, 1.59f, lips); };
  auto below = [&](const Picture& p) { return count(p, 0.018f, 0.04f, 1.54f, 1.558f, lips); };
  CHECK(above(render("mouthSmileLeft")) > above(neutral()) + 10);
  CHECK(below(render("mouthFrownLeft")) > below(neutral()) + 10);
  CHECK(above(render("mouthSmileRight")) == above(neutral()));
}

}  // TEST_SUITE
