// The default character's head, built to read in a front view at a few hundred pixels:
// - face skin: a displaced ellipsoid (nose, eye sockets, brow ridge, chin, narrowed jaw, ears)
//   sampled densely over the face, with the mouth as a slit whose two edges rest on the same
//   positions (so the closed mouth shows no seam and jawOpen parts the lips), lip rows warped to a
//   cupid's-bow outline and given volume, inner lip strips curling into the mouth;
// - a dark mouth cavity (an ellipsoid wound inwards, so only its far wall shows through the
//   opening), upper teeth on the head and lower teeth and tongue on the jaw;
// - eyeballs on the eye bones with sclera, iris and pupil, so that gaze shows;
// - eyelids as shells just outside each eyeball with dark lash lines (the blink rotates them);
// - brows as ribbons just in front of the skin, and hair as a cap over the skull.
// One primitive per material (MeshBuilder::buildGroups).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>

#include "character/detail/default_parts.h"

namespace anima::character::detail {
namespace {

using B = HumanBone;
constexpr float kPi = 3.14159265358979f;
constexpr float kDeg = kPi / 180.0f;

// Primitive order of the head mesh; the test suite relies on skin first, iris second, tongue third.
enum Group : int { kSkin, kIris, kTongue, kSclera, kPupil, kLips, kMouth, kTeeth, kEyelids, kLashes, kBrows, kHair, kGroups };
const std::vector<int>& groupMaterials() {
  static const std::vector<int> k = {kMatSkin, kMatIris, kMatTongue, kMatSclera, kMatPupil, kMatLips, kMatMouth,
                                     kMatTeeth, kMatEyelids, kMatLashes, kMatBrows, kMatHair};
  return k;
}

const FaceLandmarks& lm() {
  static const FaceLandmarks f = defaultFaceLandmarks();
  return f;
}

// exp(-|d/r|^2) over x and y only.
float blob2(glm::vec3 p, float cx, float cy, float rx, float ry) {
  const float dx = (p.x - cx) / rx, dy = (p.y - cy) / ry;
  return std::exp(-(dx * dx + dy * dy));
}

// The skin at a unit direction of the head ellipsoid, before the lips are shaped.
glm::vec3 skinAt(glm::vec3 unit) {
  const FaceLandmarks& f = lm();
  glm::vec3 p = f.head_centre + unit * f.head_radii;
  const float front_mask = std::clamp((unit.z - 0.35f) / 0.3f, 0.0f, 1.0f);
  // Narrower jaw and chin below the cheekbones.
  const float low = std::clamp((1.585f - p.y) / 0.08f, 0.0f, 1.0f);
  p.x = f.head_centre.x + (p.x - f.head_centre.x) * (1.0f - 0.28f * low * low);
  glm::vec3 d(0.0f);
  d.z += front_mask * 0.024f * blob2(p, 0.0f, 1.603f, 0.011f, 0.022f);           // nose
  d.z += front_mask * 0.008f * blob2(p, 0.0f, 1.588f, 0.016f, 0.006f);           // nostrils
  d.z -= front_mask * 0.003f * blob2(p, 0.0f, 1.578f, 0.004f, 0.004f);           // philtrum
  for (int s = 0; s < 2; ++s) {
    const glm::vec3 e = f.eye[s];
    const float side = s == 0 ? 1.0f : -1.0f;
    // The socket is deep enough for the lids, not the skin, to outline the eye; its centre sits
    // toward the nose, where the face stands further forward.
    d.z -= front_mask * 0.021f * blob2(p, e.x - side * 0.0015f, e.y, 0.021f, 0.0135f);  // eye socket
    d.z += front_mask * 0.005f * blob2(p, e.x, e.y + 0.02f, 0.022f, 0.006f);     // brow ridge
    const float ear_mask = std::clamp((side * unit.x - 0.8f) / 0.15f, 0.0f, 1.0f);
    d.x += side * ear_mask * 0.014f * std::exp(-std::pow((p.y - 1.615f) / 0.025f, 2.0f) -
                                                 std::pow((p.z - f.head_centre.z) / 0.014f, 2.0f));
  }
  d.z += front_mask * 0.008f * blob2(p, 0.0f, 1.522f, 0.02f, 0.012f);            // chin
  return p + d;
}

glm::vec3 unitAt(float theta, float phi) {
  return {std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi)};
}

// The skin's z in front of (x, y) (front of the face, above the jaw line).
float skinZ(float x, float y) {
  const FaceLandmarks& f = lm();
  const float ux = (x - f.head_centre.x) / f.head_radii.x, uy = (y - f.head_centre.y) / f.head_radii.y;
  return skinAt({ux, uy, std::sqrt(std::max(0.0f, 1.0f - ux * ux - uy * uy))}).z;
}

// n + 1 angles from lo to hi, spaced in inverse proportion to density(angle).
std::vector<float> sampleAngles(int n, float lo, float hi, const std::function<float(float)>& density) {
  constexpr int kSteps = 4096;
  std::vector<float> cum(kSteps + 1, 0.0f);
  for (int i = 0; i < kSteps; ++i) {
    const float a = lo + (hi - lo) * (static_cast<float>(i) + 0.5f) / kSteps;
    cum[static_cast<size_t>(i) + 1] = cum[static_cast<size_t>(i)] + density(a);
  }
  std::vector<float> out(static_cast<size_t>(n) + 1);
  size_t j = 0;
  for (int i = 0; i <= n; ++i) {
    const float want = cum[kSteps] * static_cast<float>(i) / static_cast<float>(n);
    while (j + 1 < static_cast<size_t>(kSteps) && cum[j + 1] < want) ++j;
    const float t = (want - cum[j]) / std::max(1e-9f, cum[j + 1] - cum[j]);
    out[static_cast<size_t>(i)] = lo + (hi - lo) * (static_cast<float>(j) + std::clamp(t, 0.0f, 1.0f)) / kSteps;
  }
  out.front() = lo;
  out.back() = hi;
  return out;
}

struct Builder {
  MeshBuilder mb;
  std::vector<int> groups;  // per triangle
  // Skips degenerate triangles (a patch's pole, where a row collapses to one vertex).
  void tri(uint32_t a, uint32_t b, uint32_t c, glm::vec3 outside, int group) {
    if (a == b || b == c || a == c) return;
    const glm::vec3 n = glm::cross(mb.position(b) - mb.position(a), mb.position(c) - mb.position(a));
    if (glm::dot(n, n) < 1e-20f) return;
    mb.addTriangle(a, b, c, outside);
    groups.push_back(group);
  }
  void quad(uint32_t a, uint32_t b, uint32_t c, uint32_t d, glm::vec3 outside, int group) {
    tri(a, b, c, outside, group);
    tri(a, c, d, outside, group);
  }
};

Influences one(int joint) { return Influences{{joint, 1.0f}}; }

Influences headJaw(float w, int head, int jaw) {
  if (w <= 1e-4f) return one(head);
  if (w >= 1.0f - 1e-4f) return one(jaw);
  return Influences{{jaw, w}, {head, 1.0f - w}};
}

// The face skin with the mouth slit, the lips and the inner lip strips.
void addFaceSkin(Builder& b, int head, int jaw) {
  const FaceLandmarks& f = lm();
  const float y_m = f.mouth.y, c = f.mouth_half_width;
  const float theta_m = std::acos((y_m - f.head_centre.y) / f.head_radii.y);
  constexpr int kRows = 68, kCols = 80;  // rows of latitude (pole to pole), columns of longitude
  const std::vector<float> theta = sampleAngles(kRows, 0.0f, kPi, [theta_m](float th) {
    return 1.0f + 1.6f * std::exp(-std::pow((th - 1.80f) / 0.62f, 4.0f)) +
           2.4f * std::exp(-std::pow((th - theta_m) / 0.10f, 2.0f));
  });
  // Symmetric longitudes, phi = 0 in front, dense over the face.
  const std::vector<float> half = sampleAngles(kCols / 2, 0.0f, kPi, [](float ph) { return 1.0f + 2.6f * std::exp(-(ph / 0.75f) * (ph / 0.75f)); });
  std::vector<float> phi(kCols);
  for (int k = 0; k < kCols; ++k) {
    const int j = k - kCols / 2;  // column kCols/2 faces +Z; x grows with k in front
    phi[static_cast<size_t>(k)] = j >= 0 ? half[static_cast<size_t>(j)] : -half[static_cast<size_t>(-j)];
  }
  int m = 1;
  for (int i = 1; i < kRows; ++i)
    if (std::abs(theta[static_cast<size_t>(i)] - theta_m) < std::abs(theta[static_cast<size_t>(m)] - theta_m)) m = i;
  constexpr int kUpper = 4, kLower = 5, kBlend = 3;  // rows of red lip above and below the slit
  auto rowOffset = [&](int i) { return f.head_centre.y + f.head_radii.y * std::cos(theta[static_cast<size_t>(i)]) - y_m; };
  // Where the lip rows go: y of row i at longitude phi (x0 = its unwarped x).
  auto warpedY = [&](int i, float x0, float ph) {
    const float lipness = (1.0f - smoothstep01(c - 0.001f, c + 0.014f, std::abs(x0))) * smoothstep01(0.5f, 0.8f, std::cos(ph));
    const int r = i - m;
    const int band = r < 0 ? kUpper : kLower;
    const int j = std::abs(r);
    if (j > band + kBlend) return y_m + rowOffset(i);
    const float edge = rowOffset(r < 0 ? m - kUpper : m + kLower);  // signed, + above
    const float lip = r < 0 ? upperLipHeight(x0) : -lowerLipHeight(x0);
    const float h = lip + (edge - lip) * (1.0f - lipness);
    if (j <= band) return y_m + h * static_cast<float>(j) / static_cast<float>(band);
    return y_m + rowOffset(i) + (h - edge) * (1.0f - static_cast<float>(j - band) / kBlend);
  };
  auto lipBulge = [&](int i, float x) {
    const int r = i - m;
    const float u = std::min(1.0f, std::abs(x) / c);
    const float amp = (r < 0 ? 0.0034f : 0.0040f) * std::sqrt(1.0f - u * u);
    const float t = static_cast<float>(std::abs(r)) / static_cast<float>(r < 0 ? kUpper : kLower);
    if (t > 1.0f) return 0.0f;
    return amp * (1.0f - t * t) * (0.6f + 1.2f * t);
  };
  std::vector<uint32_t> grid(static_cast<size_t>((kRows + 1) * kCols), 0);
  std::vector<uint32_t> lower(static_cast<size_t>(kCols), UINT32_MAX);  // lower copies on the slit
  auto at = [&](int i, int k) -> uint32_t& { return grid[static_cast<size_t>(i * kCols + ((k + kCols) % kCols))]; };
  auto skinInfluences = [&](glm::vec3 p, Part part) { return headJaw(jawWeight(p, part), head, jaw); };
  const uint32_t top = b.mb.addVertex(skinAt({0, 1, 0}), one(head), Part::HeadSkin);
  const uint32_t bottom = b.mb.addVertex(skinAt({0, -1, 0}), one(head), Part::HeadSkinLower);
  int k_lo = kCols, k_hi = -1;  // slit columns
  for (int i = 1; i < kRows; ++i) {
    for (int k = 0; k < kCols; ++k) {
      const float ph = phi[static_cast<size_t>(k)];
      const float x0 = f.head_radii.x * std::sin(theta[static_cast<size_t>(i)]) * std::sin(ph);
      const float y = warpedY(i, x0, ph);
      const float th = std::acos(std::clamp((y - f.head_centre.y) / f.head_radii.y, -1.0f, 1.0f));
      glm::vec3 p = skinAt(unitAt(th, ph));
      p.z += lipBulge(i, p.x) * smoothstep01(0.5f, 0.8f, std::cos(ph));
      const Part part = i <= m ? Part::HeadSkin : Part::HeadSkinLower;
      at(i, k) = b.mb.addVertex(p, skinInfluences(p, part), part);
      if (i == m && std::cos(ph) > 0.5f && std::abs(p.x) < c) {
        lower[static_cast<size_t>(k)] = b.mb.addVertex(p, skinInfluences(p, Part::HeadSkinLower), Part::HeadSkinLower);
        k_lo = std::min(k_lo, k);
        k_hi = std::max(k_hi, k);
      }
    }
  }
  const glm::vec3 centre = f.head_centre;
  auto out = [&](uint32_t v) { return (b.mb.position(v) - centre) / (f.head_radii * f.head_radii); };
  for (int k = 0; k < kCols; ++k) b.tri(top, at(1, k), at(1, k + 1), out(top), kSkin);
  for (int i = 1; i + 1 < kRows; ++i) {
    for (int k = 0; k < kCols; ++k) {
      const int k1 = (k + 1) % kCols;
      auto below = [&](int kk) { return i == m && lower[static_cast<size_t>(kk)] != UINT32_MAX ? lower[static_cast<size_t>(kk)] : at(i, kk); };
      const bool lip_cols = k >= k_lo - 1 && k1 <= k_hi + 1 && k1 > k;
      const bool lip_rows = i >= m - kUpper && i < m + kLower;
      const int group = lip_cols && lip_rows ? kLips : kSkin;
      b.quad(below(k), at(i + 1, k), at(i + 1, k1), below(k1), out(at(i + 1, k)), group);
    }
  }
  for (int k = 0; k < kCols; ++k) b.tri(bottom, at(kRows - 1, k + 1), at(kRows - 1, k), out(bottom), kSkin);
  // Inner lip strips from the slit edges into the mouth, meeting at the corners.
  const int n = k_hi - k_lo + 3;  // corner, slit columns, corner
  std::vector<uint32_t> u0(static_cast<size_t>(n)), u1(static_cast<size_t>(n)), u2(static_cast<size_t>(n)),
      l0(static_cast<size_t>(n)), l1(static_cast<size_t>(n)), l2(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    const int k = k_lo - 1 + j;
    const bool corner = j == 0 || j == n - 1;
    const glm::vec3 e = b.mb.position(at(m, k));
    const float open = mouthOpening(e.x);
    const float inward = corner ? 0.85f : 1.0f;
    u0[static_cast<size_t>(j)] = at(m, k);
    l0[static_cast<size_t>(j)] = corner ? at(m, k) : lower[static_cast<size_t>(k)];
    for (int side = 0; side < 2; ++side) {
      const float s = side == 0 ? 1.0f : -1.0f;
      const Part part = side == 0 ? Part::HeadSkin : Part::HeadSkinLower;
      const glm::vec3 p1(e.x * inward, e.y + s * 0.0008f * open, e.z - 0.0025f);
      const glm::vec3 p2(e.x * inward * 0.97f, e.y + s * 0.0025f * open, e.z - 0.0075f);
      if (corner && side == 1) {
        l1[static_cast<size_t>(j)] = u1[static_cast<size_t>(j)];
        l2[static_cast<size_t>(j)] = u2[static_cast<size_t>(j)];
        continue;
      }
      (side == 0 ? u1 : l1)[static_cast<size_t>(j)] = b.mb.addVertex(p1, skinInfluences(p1, part), part);
      (side == 0 ? u2 : l2)[static_cast<size_t>(j)] = b.mb.addVertex(p2, skinInfluences(p2, part), part);
    }
  }
  for (int j = 0; j + 1 < n; ++j) {
    const size_t a = static_cast<size_t>(j), z = a + 1;
    b.quad(u0[a], u0[z], u1[z], u1[a], {0, -1, 0.3f}, kLips);
    b.quad(u1[a], u1[z], u2[z], u2[a], {0, -1, 0.6f}, kMouth);
    b.quad(l0[a], l0[z], l1[z], l1[a], {0, 1, 0.3f}, kLips);
    b.quad(l1[a], l1[z], l2[z], l2[a], {0, 1, 0.6f}, kMouth);
  }
}

// A grid of (rows + 1) x (cols + 1) vertices at pos(r01, c01), quads facing along outside(p).
// Vertices of a row that land on its first vertex are that vertex (a pole, or a closed ring's
// seam), so spheres come out closed and smooth.
void addPatch(Builder& b, int rows, int cols, const std::function<glm::vec3(float, float)>& pos,
              const std::function<Influences(glm::vec3)>& skin, Part part,
              const std::function<glm::vec3(glm::vec3)>& outside, int group) {
  std::vector<uint32_t> v(static_cast<size_t>((rows + 1) * (cols + 1)));
  for (int r = 0; r <= rows; ++r) {
    uint32_t first = 0;
    glm::vec3 first_p(0.0f);
    for (int k = 0; k <= cols; ++k) {
      const glm::vec3 p = pos(static_cast<float>(r) / static_cast<float>(rows), static_cast<float>(k) / static_cast<float>(cols));
      uint32_t& slot = v[static_cast<size_t>(r * (cols + 1) + k)];
      if (k > 0 && glm::distance(p, first_p) < 1e-6f) {
        slot = first;
        continue;
      }
      slot = b.mb.addVertex(p, skin(p), part);
      if (k == 0) {
        first = slot;
        first_p = p;
      }
    }
  }
  auto at = [&](int r, int k) { return v[static_cast<size_t>(r * (cols + 1) + k)]; };
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < cols; ++k)
      b.quad(at(r, k), at(r + 1, k), at(r + 1, k + 1), at(r, k + 1), outside(b.mb.position(at(r, k))), group);
}

// A sphere zone around centre with its pole on +Z: polar angle a0..a1 (radians).
void addZone(Builder& b, glm::vec3 centre, float radius, float a0, float a1, int rings, int segs, int joint, Part part,
             int group) {
  addPatch(b, rings, segs,
           [=](float r, float s) {
             const float a = a0 + (a1 - a0) * r, az = 2.0f * kPi * s;
             return centre + radius * glm::vec3(std::sin(a) * std::cos(az), std::sin(a) * std::sin(az), std::cos(a));
           },
           [joint](glm::vec3) { return one(joint); }, part, [centre](glm::vec3 p) { return p - centre; }, group);
}

void addEye(Builder& b, int side, int joint, int head) {
  const FaceLandmarks& f = lm();
  const glm::vec3 e = f.eye[side];
  const float r = f.eye_radius;
  const Part part = side == 0 ? Part::EyeLeft : Part::EyeRight;
  addZone(b, e, r, 0.0f, 13 * kDeg, 3, 20, joint, part, kPupil);
  addZone(b, e, r, 13 * kDeg, 36 * kDeg, 5, 20, joint, part, kIris);
  addZone(b, e, r, 36 * kDeg, kPi, 9, 20, joint, part, kSclera);
  // Lids: shells just outside the eyeball, their margins arched (elevation in eye space).
  const float s = side == 0 ? 1.0f : -1.0f;
  auto shell = [e](float radius, float az, float el) {
    return e + radius * glm::vec3(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
  };
  auto upperMargin = [](float az) { return 16 * kDeg - 0.30f * az * az; };
  auto lowerMargin = [s](float az) { return -24 * kDeg + 0.22f * az * az + 3 * kDeg * s * std::sin(az); };
  const float az_max = 100 * kDeg, lash_max = 64 * kDeg;  // lids wrap past the eye's sides
  auto out = [e](glm::vec3 p) { return p - e; };
  auto headSkin = [head](glm::vec3) { return one(head); };
  const float ru = r + 0.0018f, rl = r + 0.0012f;
  addPatch(b, 10, 20, [=](float t, float k) {
    const float az = (2 * k - 1) * az_max, m = upperMargin(az);
    return shell(ru, az, m + (125 * kDeg - m) * t * t);  // over the top, so a closed lid still covers
  }, headSkin, Part::LidUpper, out, kEyelids);
  addPatch(b, 2, 16, [=](float t, float k) {
    const float az = (2 * k - 1) * lash_max, m = upperMargin(az);
    return shell(ru + 0.0005f, az, m - 1.5f * kDeg + 5.0f * kDeg * t * (1.0f - 0.5f * std::abs(2 * k - 1)));
  }, headSkin, Part::LidUpper, out, kLashes);
  addPatch(b, 5, 20, [=](float t, float k) {
    const float az = (2 * k - 1) * az_max, m = lowerMargin(az);
    return shell(rl, az, m - (110 * kDeg + m) * t * t);
  }, headSkin, Part::LidLower, out, kEyelids);
  addPatch(b, 1, 16, [=](float t, float k) {
    const float az = (2 * k - 1) * lash_max * 0.94f, m = lowerMargin(az);
    return shell(rl + 0.0003f, az, m + 0.6f * kDeg - 1.6f * kDeg * t);
  }, headSkin, Part::LidLower, out, kLashes);
}

void addBrow(Builder& b, int side, int head) {
  const float s = side == 0 ? 1.0f : -1.0f;
  constexpr int kAlong = 16;
  // Centre line and thickness along the brow, s01 from the inner end to the outer end.
  auto centreY = [](float t) { return 1.650f + 0.0070f * std::sin(kPi * std::pow(t, 0.8f)) - 0.0015f * t; };
  auto thickness = [](float t) { return 0.0058f * (1.0f - t) + 0.0022f * t; };
  auto point = [&](float t, float across, float lift) {
    const float x = s * (0.011f + 0.045f * t);
    const float y = centreY(t) + across * 0.5f * thickness(t) * (t < 0.08f ? 0.6f + 5.0f * t : 1.0f);
    return glm::vec3(x, y, skinZ(x, y) + lift);
  };
  auto headSkin = [head](glm::vec3) { return one(head); };
  // Front face, then the two edges sinking into the skin.
  addPatch(b, 2, kAlong, [&](float r, float t) { return point(t, 2 * r - 1, 0.0013f); }, headSkin, Part::Brow,
           [](glm::vec3) { return glm::vec3(0, 0, 1); }, kBrows);
  for (float edge : {-1.0f, 1.0f}) {
    addPatch(b, 1, kAlong, [&](float r, float t) { return point(t, edge, 0.0013f - 0.0025f * r); }, headSkin, Part::Brow,
             [edge](glm::vec3) { return glm::vec3(0, edge, 0.2f); }, kBrows);
  }
}

void addHair(Builder& b, int head) {
  const FaceLandmarks& f = lm();
  constexpr int kRings = 14, kSegs = 48;
  auto hairline = [](float ph) {
    const float a = std::abs(ph);
    return 0.78f + 0.10f * smoothstep01(0.3f, 0.9f, a) + 0.34f * smoothstep01(0.9f, 1.5f, a) +
           0.88f * smoothstep01(1.75f, 2.7f, a);
  };
  addPatch(b, kRings, kSegs, [&](float t, float k) {
    const float ph = (2 * k - 1) * kPi;
    const float th = t * hairline(ph);
    const glm::vec3 unit = unitAt(th, ph);
    const glm::vec3 n = glm::normalize(unit / f.head_radii);
    const float thick = 0.0006f + 0.009f * (1.0f - smoothstep01(0.45f, 1.0f, t));
    return skinAt(unit) + n * thick;
  }, [head](glm::vec3) { return one(head); }, Part::Hair, [&](glm::vec3 p) { return p - f.head_centre; }, kHair);
}

// An arch of teeth: a slab swept round a vertical axis through (0, *, zc), outer radius r.
void addTeeth(Builder& b, float y_top, float y_bottom, float zc, float r, int joint, Part part, bool upper) {
  constexpr float kDepth = 0.0028f, kArc = 62 * kDeg, kTooth = 0.17f;
  auto at = [=](float k, float radius, float y) {
    const float az = (2 * k - 1) * kArc;
    // Shallow grooves between teeth; the front teeth a little longer.
    const float groove = 0.00035f * (1.0f - std::cos(2.0f * kPi * az / kTooth));
    const float longer = 0.0012f * (1.0f - std::abs(2 * k - 1));
    const float yy = upper ? (y == y_bottom ? y - longer : y) : (y == y_top ? y + longer : y);
    const float rr = radius - groove;
    return glm::vec3(rr * std::sin(az), yy, zc + rr * std::cos(az));
  };
  auto skin = [joint](glm::vec3) { return one(joint); };
  auto radial = [zc](glm::vec3 p) { return glm::vec3(p.x, 0, p.z - zc); };
  addPatch(b, 1, 32, [&](float t, float k) { return at(k, r, t < 0.5f ? y_top : y_bottom); }, skin, part, radial, kTeeth);
  addPatch(b, 1, 32, [&](float t, float k) { return at(k, r - kDepth, t < 0.5f ? y_top : y_bottom); }, skin, part,
           [radial](glm::vec3 p) { return -radial(p); }, kTeeth);
  const float edge = upper ? y_bottom : y_top;
  addPatch(b, 1, 32, [&](float t, float k) { return at(k, r - kDepth * t, edge); }, skin, part,
           [upper](glm::vec3) { return glm::vec3(0, upper ? -1.0f : 1.0f, 0); }, kTeeth);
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
  f.mouth_half_width = 0.026f;
  f.jaw_pivot = defaultBonePosition(B::jaw);
  f.nose_tip = {0.0f, 1.600f, 0.125f};
  return f;
}

float upperLipHeight(float x) {
  const float u = std::min(1.0f, std::abs(x) / lm().mouth_half_width);
  const float bow = 1.0f + 0.15f * std::exp(-std::pow((u - 0.3f) / 0.12f, 2.0f)) - 0.12f * std::exp(-(u / 0.1f) * (u / 0.1f));
  return 0.0062f * std::pow(1.0f - u * u, 0.6f) * bow + 0.0008f;
}

float lowerLipHeight(float x) {
  const float u = std::min(1.0f, std::abs(x) / lm().mouth_half_width);
  return 0.0082f * std::sqrt(1.0f - u * u) + 0.0008f;
}

float mouthOpening(float x) {
  const float u = x / lm().mouth_half_width;
  return std::sqrt(std::max(0.0f, 1.0f - u * u));
}

float jawWeight(glm::vec3 p, Part part) {
  const FaceLandmarks& f = lm();
  switch (part) {
    case Part::Tongue:
    case Part::TeethLower: return 1.0f;
    case Part::MouthInside: return smoothstep01(f.mouth.y + 0.004f, f.mouth.y - 0.012f, p.y);  // the floor follows the jaw
    case Part::HeadSkin:
    case Part::HeadSkinLower: {
      const float base = smoothstep01(1.577f, 1.548f, p.y) * smoothstep01(0.0f, 0.05f, p.z - f.head_centre.z);
      const float open = mouthOpening(p.x) * smoothstep01(0.03f, 0.06f, p.z - f.head_centre.z) *
                         (1.0f - smoothstep01(0.012f, 0.02f, std::abs(p.y - f.mouth.y)));
      return part == Part::HeadSkinLower ? base + (1.0f - base) * open : base * (1.0f - open);
    }
    default: return 0.0f;
  }
}

Mesh buildDefaultHead(const Character& c, HeadParts& out_parts) {
  const FaceLandmarks& f = lm();
  const int head = c.bone(B::head), jaw = c.bone(B::jaw);
  Builder b;
  addFaceSkin(b, head, jaw);
  for (int s = 0; s < 2; ++s) {
    addEye(b, s, c.bone(s == 0 ? B::leftEye : B::rightEye), head);
    addBrow(b, s, head);
  }
  addHair(b, head);
  // The mouth: a cavity wound inwards, the teeth, the tongue.
  // Its far wall stays in front of the neck's top (z 0.055 m), which reaches up behind the mouth,
  // and its floor and sides behind the skin of the chin and the cheeks.
  const glm::vec3 cav_c(0.0f, f.mouth.y - 0.004f, 0.076f), cav_r(0.033f, 0.019f, 0.017f);
  addPatch(b, 12, 24, [&](float t, float k) {
    const float th = t * kPi, ph = 2.0f * kPi * k;
    return cav_c + cav_r * unitAt(th, ph);
  }, [&](glm::vec3 p) { return headJaw(jawWeight(p, Part::MouthInside), head, jaw); }, Part::MouthInside,
           [cav_c](glm::vec3 p) { return cav_c - p; }, kMouth);
  addTeeth(b, f.mouth.y + 0.006f, f.mouth.y - 0.0032f, 0.066f, 0.022f, head, Part::TeethUpper, true);
  addTeeth(b, f.mouth.y - 0.0045f, f.mouth.y - 0.013f, 0.065f, 0.0205f, jaw, Part::TeethLower, false);
  const glm::vec3 tc(0.0f, f.mouth.y - 0.0085f, 0.064f), tr(0.015f, 0.0065f, 0.019f);
  addPatch(b, 8, 16, [&](float t, float k) { return tc + tr * unitAt(t * kPi, 2.0f * kPi * k); },
           [jaw](glm::vec3) { return one(jaw); }, Part::Tongue, [tc](glm::vec3 p) { return p - tc; }, kTongue);
  Mesh mesh;
  mesh.name = "Head";
  mesh.primitives = b.mb.buildGroups(groupMaterials(), b.groups, &out_parts.primitive_parts);
  return mesh;
}

}  // namespace anima::character::detail
