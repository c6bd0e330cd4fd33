#pragma once
// Private: procedural mesh building for the default character: tubes swept along straight
// joint chains (elliptical rings, per-ring skin weights blended smoothly across each joint) and
// UV ellipsoids, with area-weighted vertex normals.

#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "character/character.h"

namespace anima::character::detail {

// What a vertex belongs to, for the morph targets. HeadSkin is the face skin above the mouth
// opening (and everywhere away from the mouth), HeadSkinLower the skin below it, so that the two
// lips can part although they rest on the same positions.
enum class Part : uint8_t {
  Other, HeadSkin, EyeLeft, EyeRight, Tongue,
  HeadSkinLower, Brow, LidUpper, LidLower, TeethUpper, TeethLower, MouthInside, Hair
};

// Up to 4 (joint, weight) pairs; weights sum to 1.
using Influences = std::vector<std::pair<int, float>>;

// Skin weights along a chain of joints at model positions `points` (joint k owns the segment
// points[k] -> points[k+1]; the last joint owns everything past its point). Across each joint
// the weight moves from one segment to the next by smoothstep over +-blend_m of arc length.
struct Chain {
  std::vector<int> joints;
  std::vector<glm::vec3> points;
  float blend_m = 0.03f;
  Influences weightsAt(float arc_m) const;  // arc length from points[0]
  glm::vec3 pointAt(float arc_m) const;
  float length() const;
};

class MeshBuilder {
 public:
  // A tube along `chain` from arc a0 to a1 with `rings` x `segments` vertices. radius(s01) gives
  // the two radii of the ring (across `side` and across the third axis) at s in [0,1].
  // `side` is a unit vector perpendicular to the chain. Ends are closed with a pole vertex.
  void addTube(const Chain& chain, float a0, float a1, int rings, int segments, glm::vec3 side,
               const std::function<glm::vec2(float)>& radius, Part part = Part::Other);
  // A UV ellipsoid (lat x lon), each vertex displaced by `shape` (may be null), weighted by `skin`.
  void addEllipsoid(glm::vec3 centre, glm::vec3 radii, int lat, int lon,
                    const std::function<glm::vec3(glm::vec3 unit, glm::vec3 p)>& shape,
                    const std::function<Influences(glm::vec3 p)>& skin, Part part = Part::Other);
  // Finishes: normals from triangles; returns the primitive and the per-vertex parts.
  Primitive build(int material, std::vector<Part>* out_parts = nullptr);
  // Finishes as one primitive per group: triangle t (the t-th added) goes to group
  // triangle_group[t] in [0, materials.size()), which gets material materials[group]. Normals are
  // computed over all triangles first, so a seam between groups shades smoothly; vertices on a
  // seam are copied into each group. Groups with no triangle give no primitive (and no parts
  // entry); out_parts gets one list per primitive returned.
  std::vector<Primitive> buildGroups(const std::vector<int>& materials, const std::vector<int>& triangle_group,
                                     std::vector<std::vector<Part>>* out_parts = nullptr);
  size_t vertexCount() const { return positions_.size(); }
  size_t triangleCount() const { return indices_.size() / 3; }

  // Free-form building: a vertex (returns its index) and a triangle, counter-clockwise seen from
  // outside. If `outside` is not zero the winding is flipped where needed so that the triangle's
  // normal points along it.
  uint32_t addVertex(glm::vec3 p, const Influences& w, Part part);
  void addTriangle(uint32_t a, uint32_t b, uint32_t c, glm::vec3 outside = glm::vec3(0.0f));
  glm::vec3 position(uint32_t v) const { return positions_[v]; }

 private:
  Primitive finish(int material, const std::vector<uint32_t>& indices, const std::vector<glm::vec3>& normals,
                   std::vector<Part>* out_parts) const;
  std::vector<glm::vec3> positions_;
  std::vector<Influences> weights_;
  std::vector<Part> parts_;
  std::vector<uint32_t> indices_;
};

inline float smoothstep01(float e0, float e1, float x) {
  float t = (x - e0) / (e1 - e0);
  t = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
  return t * t * (3.0f - 2.0f * t);
}

}  // namespace anima::character::detail
