// Swept tubes and ellipsoids for the default character, with smooth linear-blend skin weights
// (smoothstep across each joint region, Magnenat-Thalmann et al. 1988 "joint-dependent local
// deformations" in spirit) and area-weighted normals.

#include "character/detail/mesh_builder.h"

#include <algorithm>
#include <cstdint>
#include <cmath>

namespace anima::character::detail {
namespace {
constexpr float kPi = 3.14159265358979f;
}

float Chain::length() const {
  float len = 0.0f;
  for (size_t i = 1; i < points.size(); ++i) len += glm::distance(points[i - 1], points[i]);
  return len;
}

glm::vec3 Chain::pointAt(float arc) const {
  const glm::vec3 dir0 = glm::normalize(points[1] - points[0]);
  if (arc <= 0.0f) return points[0] + dir0 * arc;
  float at = 0.0f;
  for (size_t i = 1; i < points.size(); ++i) {
    const float seg = glm::distance(points[i - 1], points[i]);
    if (arc <= at + seg || i + 1 == points.size()) {
      const glm::vec3 dir = glm::normalize(points[i] - points[i - 1]);
      return points[i - 1] + dir * (arc - at);
    }
    at += seg;
  }
  return points.back();
}

Influences Chain::weightsAt(float arc) const {
  // f[b] = share of the chain at or past joint b's point.
  const size_t n = joints.size();
  std::vector<float> f(n + 1, 0.0f);
  f[0] = 1.0f;
  float at = 0.0f;
  for (size_t b = 1; b < n; ++b) {
    at += glm::distance(points[b - 1], points[b]);
    f[b] = smoothstep01(at - blend_m, at + blend_m, arc);
  }
  Influences out;
  for (size_t k = 0; k < n; ++k) {
    const float w = f[k] - f[k + 1];
    if (w > 1e-4f) out.emplace_back(joints[k], w);
  }
  return out;
}

uint32_t MeshBuilder::addVertex(glm::vec3 p, const Influences& w, Part part) {
  positions_.push_back(p);
  weights_.push_back(w);
  parts_.push_back(part);
  return static_cast<uint32_t>(positions_.size() - 1);
}

void MeshBuilder::addTube(const Chain& chain, float a0, float a1, int rings, int segments, glm::vec3 side,
                          const std::function<glm::vec2(float)>& radius, Part part) {
  const glm::vec3 axis = glm::normalize(chain.pointAt(a1) - chain.pointAt(a0));
  const glm::vec3 u = glm::normalize(side - axis * glm::dot(side, axis));
  const glm::vec3 v = glm::cross(axis, u);
  const uint32_t first = static_cast<uint32_t>(positions_.size());
  for (int r = 0; r < rings; ++r) {
    const float s = static_cast<float>(r) / static_cast<float>(rings - 1);
    const float arc = a0 + (a1 - a0) * s;
    const glm::vec3 c = chain.pointAt(arc);
    const glm::vec2 rad = radius(s);
    const Influences w = chain.weightsAt(arc);
    for (int k = 0; k < segments; ++k) {
      const float ang = 2.0f * kPi * static_cast<float>(k) / static_cast<float>(segments);
      addVertex(c + u * (rad.x * std::cos(ang)) + v * (rad.y * std::sin(ang)), w, part);
    }
  }
  auto at = [&](int r, int k) { return first + static_cast<uint32_t>(r * segments + (k % segments)); };
  for (int r = 0; r + 1 < rings; ++r) {
    for (int k = 0; k < segments; ++k) {
      indices_.insert(indices_.end(), {at(r, k), at(r, k + 1), at(r + 1, k + 1), at(r, k), at(r + 1, k + 1), at(r + 1, k)});
    }
  }
  const uint32_t start_pole = addVertex(chain.pointAt(a0) - axis * (radius(0.0f).x * 0.3f), chain.weightsAt(a0), part);
  const uint32_t end_pole = addVertex(chain.pointAt(a1) + axis * (radius(1.0f).x * 0.3f), chain.weightsAt(a1), part);
  for (int k = 0; k < segments; ++k) {
    indices_.insert(indices_.end(), {start_pole, at(0, k + 1), at(0, k)});
    indices_.insert(indices_.end(), {end_pole, at(rings - 1, k), at(rings - 1, k + 1)});
  }
}

void MeshBuilder::addEllipsoid(glm::vec3 centre, glm::vec3 radii, int lat, int lon,
                               const std::function<glm::vec3(glm::vec3, glm::vec3)>& shape,
                               const std::function<Influences(glm::vec3)>& skin, Part part) {
  const uint32_t first = static_cast<uint32_t>(positions_.size());
  auto emit = [&](glm::vec3 unit) {
    glm::vec3 p = centre + unit * radii;
    if (shape) p = shape(unit, p);
    return addVertex(p, skin(p), part);
  };
  const uint32_t top = emit(glm::vec3(0, 1, 0));
  for (int i = 1; i < lat; ++i) {
    const float th = kPi * static_cast<float>(i) / static_cast<float>(lat);
    for (int k = 0; k < lon; ++k) {
      const float ph = 2.0f * kPi * static_cast<float>(k) / static_cast<float>(lon);
      emit(glm::vec3(std::sin(th) * std::sin(ph), std::cos(th), std::sin(th) * std::cos(ph)));
    }
  }
  const uint32_t bottom = emit(glm::vec3(0, -1, 0));
  auto at = [&](int i, int k) { return first + 1 + static_cast<uint32_t>((i - 1) * lon + (k % lon)); };
  for (int k = 0; k < lon; ++k) indices_.insert(indices_.end(), {top, at(1, k), at(1, k + 1)});
  for (int i = 1; i + 1 < lat; ++i) {
    for (int k = 0; k < lon; ++k) {
      indices_.insert(indices_.end(), {at(i, k), at(i + 1, k), at(i + 1, k + 1), at(i, k), at(i + 1, k + 1), at(i, k + 1)});
    }
  }
  for (int k = 0; k < lon; ++k) indices_.insert(indices_.end(), {bottom, at(lat - 1, k + 1), at(lat - 1, k)});
}

void MeshBuilder::addTriangle(uint32_t a, uint32_t b, uint32_t c, glm::vec3 outside) {
  const glm::vec3 n = glm::cross(positions_[b] - positions_[a], positions_[c] - positions_[a]);
  if (glm::dot(n, outside) < 0.0f) std::swap(b, c);
  indices_.insert(indices_.end(), {a, b, c});
}

namespace {

std::vector<glm::vec3> vertexNormals(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices) {
  std::vector<glm::vec3> normals(positions.size(), glm::vec3(0.0f));
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const glm::vec3 a = positions[indices[t]], b = positions[indices[t + 1]], c = positions[indices[t + 2]];
    const glm::vec3 n = glm::cross(b - a, c - a);  // length = 2 x area: area weighting
    for (int k = 0; k < 3; ++k) normals[indices[t + static_cast<size_t>(k)]] += n;
  }
  for (glm::vec3& n : normals) {
    const float len = glm::length(n);
    n = len > 1e-12f ? n / len : glm::vec3(0, 1, 0);
  }
  return normals;
}

}  // namespace

Primitive MeshBuilder::build(int material, std::vector<Part>* out_parts) {
  return finish(material, indices_, vertexNormals(positions_, indices_), out_parts);
}

std::vector<Primitive> MeshBuilder::buildGroups(const std::vector<int>& materials, const std::vector<int>& triangle_group,
                                                std::vector<std::vector<Part>>* out_parts) {
  const std::vector<glm::vec3> normals = vertexNormals(positions_, indices_);
  std::vector<Primitive> out;
  if (out_parts) out_parts->clear();
  for (size_t g = 0; g < materials.size(); ++g) {
    std::vector<uint32_t> indices;
    for (size_t t = 0; t < triangle_group.size() && 3 * t + 2 < indices_.size(); ++t) {
      if (triangle_group[t] == static_cast<int>(g)) indices.insert(indices.end(), indices_.begin() + 3 * t, indices_.begin() + 3 * t + 3);
    }
    if (indices.empty()) continue;
    std::vector<Part> parts;
    out.push_back(finish(materials[g], indices, normals, out_parts ? &parts : nullptr));
    if (out_parts) out_parts->push_back(std::move(parts));
  }
  return out;
}

Primitive MeshBuilder::finish(int material, const std::vector<uint32_t>& indices, const std::vector<glm::vec3>& normals,
                              std::vector<Part>* out_parts) const {
  // Keep only the vertices the triangles use, in first-use order (all of them, in order, when
  // the triangles use every vertex in turn, as build() does).
  std::vector<uint32_t> remap(positions_.size(), UINT32_MAX);
  std::vector<uint32_t> order;
  const bool all = indices.size() == indices_.size();
  if (all) {
    for (uint32_t v = 0; v < positions_.size(); ++v) remap[v] = v;
    order.resize(positions_.size());
    for (uint32_t v = 0; v < positions_.size(); ++v) order[v] = v;
  } else {
    for (uint32_t v : indices) {
      if (remap[v] == UINT32_MAX) {
        remap[v] = static_cast<uint32_t>(order.size());
        order.push_back(v);
      }
    }
  }
  Primitive p;
  p.material = material;
  p.indices.reserve(indices.size());
  for (uint32_t v : indices) p.indices.push_back(remap[v]);
  p.influences = 4;
  p.positions.reserve(order.size());
  p.normals.reserve(order.size());
  p.joints.assign(order.size(), {});
  p.weights.assign(order.size(), {});
  if (out_parts) out_parts->clear();
  for (size_t i = 0; i < order.size(); ++i) {
    const uint32_t v = order[i];
    p.positions.push_back(positions_[v]);
    p.normals.push_back(normals[v]);
    if (out_parts) out_parts->push_back(parts_[v]);
    Influences w = weights_[v];
    std::sort(w.begin(), w.end(), [](const auto& x, const auto& y) {
      return x.second != y.second ? x.second > y.second : x.first < y.first;
    });
    if (w.size() > 4) w.resize(4);
    float sum = 0.0f;
    for (const auto& [j, x] : w) sum += x;
    for (size_t k = 0; k < w.size(); ++k) {
      p.joints[i][k] = static_cast<uint16_t>(w[k].first);
      p.weights[i][k] = w[k].second / sum;
    }
  }
  return p;
}

}  // namespace anima::character::detail
