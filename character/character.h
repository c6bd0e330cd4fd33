#pragma once
// Anima's own character model: what a glTF 2.0 / VRM file holds that the realizer needs, and
// enough to write the file back out. No tinygltf type appears here (STYLE.md); see
// character/gltf_reader.h to load one and character/gltf_writer.h to write one.
//
// Spaces and units: metres, glTF axes (Y up; VRM 1.0 and the default character face +Z).
// Rotations are unit quaternions (glm::quat, w first in memory order of GLM, x,y,z,w in files).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "character/humanoid.h"

namespace anima::character {

// Up to 8 influences per vertex (glTF JOINTS_0/1 + WEIGHTS_0/1).
inline constexpr int kMaxInfluences = 8;

// One node of the scene. Character::joints holds every node reachable from the scene roots in
// depth-first order, so parent < child and local-to-model is one forward pass.
struct Joint {
  std::string name;
  int parent = -1;                         // index into Character::joints, -1 for a root
  glm::vec3 translation{0.0f};             // rest local TRS, relative to the parent, metres
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
  int mesh = -1;                           // index into Character::meshes, -1 = none
  int skin = -1;                           // index into Character::skins, -1 = none
};

struct Skin {
  std::string name;
  std::vector<int> joints;                 // indices into Character::joints
  std::vector<glm::mat4> inverse_bind;     // one per joint: model space -> joint space at rest
  int skeleton = -1;                       // optional root joint, -1 = unspecified
};

struct MorphTarget {
  std::string name;                        // mesh.extras.targetNames[i], or "target<i>"
  std::vector<glm::vec3> position_deltas;  // one per vertex, metres (empty = no POSITION)
  std::vector<glm::vec3> normal_deltas;    // one per vertex (empty = no NORMAL)
};

struct Primitive {
  std::vector<glm::vec3> positions;        // mesh space, metres
  std::vector<glm::vec3> normals;          // unit, may be empty
  std::vector<std::array<uint16_t, kMaxInfluences>> joints;  // indices into the skin's joints
  std::vector<std::array<float, kMaxInfluences>> weights;    // as stored (should sum to 1; the writer renormalises)
  int influences = 0;                      // 0 (unskinned), 4 or 8 slots in use
  std::vector<uint32_t> indices;           // triangles; empty = non-indexed
  std::vector<MorphTarget> targets;        // same count and names in every primitive of a mesh
  int material = -1;                       // index into Character::materials
};

struct Mesh {
  std::string name;
  std::vector<Primitive> primitives;
  std::vector<std::string> target_names;   // the mesh's morph target names, in order
  std::vector<float> default_weights;      // mesh.weights (one per target; zeros if absent)
};

// Enough of a material to write it back (no textures: Anima's inputs and outputs have none).
struct Material {
  std::string name;
  glm::vec4 base_color{1.0f};              // linear RGBA
  float metallic = 1.0f;
  float roughness = 1.0f;
  bool double_sided = false;
};

// A morph target driven by an expression: mesh index, target index, weight in [0,1].
struct MorphBind {
  int mesh = -1;
  int target = -1;
  float weight01 = 1.0f;
};

// A VRM expression (1.0 preset or custom name; 0.x blend shapes are renamed to 1.0 presets).
struct Expression {
  std::string name;
  std::vector<MorphBind> binds;
  bool is_binary = false;
};

enum class HumanoidSource : uint8_t { None, Vrm1, Vrm0, ByName, MappingFile };

struct Character {
  std::vector<Joint> joints;               // every scene node, depth-first
  std::vector<int> joint_of_node;          // glTF node index -> joint index (-1: not in the scene)
  std::vector<Skin> skins;
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<Expression> expressions;     // from VRMC_vrm / VRM 0.x, else empty
  // Joint index per VRM humanoid bone (-1 = absent), filled by the reader and mapHumanoid().
  std::array<int, kHumanBoneCount> humanoid{};
  HumanoidSource humanoid_source = HumanoidSource::None;

  Character() { humanoid.fill(-1); }
  int bone(HumanBone b) const { return humanoid[static_cast<int>(b)]; }
};

// Index of the first joint named `name`, or -1.
int findJoint(const Character& character, const std::string& name);

// Model-space rest transforms of every joint (one pass; parent < child).
std::vector<glm::mat4> restModelTransforms(const Character& character);

// Local TRS as a matrix.
glm::mat4 composeTrs(const glm::vec3& t, const glm::quat& r, const glm::vec3& s);

}  // namespace anima::character
