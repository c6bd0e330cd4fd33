#include "character/combine.h"

namespace anima::character {

CombinedCharacter combineCopies(const Character& one, std::span<const Placement> placements) {
  CombinedCharacter out;
  Character& c = out.character;
  c.materials = one.materials;
  c.humanoid_source = one.humanoid_source;
  for (size_t k = 0; k < placements.size(); ++k) {
    const Placement& p = placements[k];
    const int root = static_cast<int>(c.joints.size());
    Joint r;
    r.name = p.id;
    r.translation = p.position_m;
    r.rotation = glm::angleAxis(p.yaw_rad, glm::vec3(0, 1, 0));
    c.joints.push_back(r);
    const int joint_base = static_cast<int>(c.joints.size());
    const int mesh_base = static_cast<int>(c.meshes.size());
    const int skin_base = static_cast<int>(c.skins.size());
    for (const Joint& j : one.joints) {
      Joint copy = j;
      // A skinned mesh node that was a root stays one: glTF ignores its parents' transforms
      // (the skin's joints carry the placement), and validators warn when it has any.
      const bool skinned_root = j.parent < 0 && j.mesh >= 0 && j.skin >= 0;
      copy.parent = skinned_root ? -1 : j.parent < 0 ? root : j.parent + joint_base;
      if (copy.mesh >= 0) copy.mesh += mesh_base;
      if (copy.skin >= 0) copy.skin += skin_base;
      c.joints.push_back(std::move(copy));
    }
    for (const Mesh& m : one.meshes) c.meshes.push_back(m);
    for (const Skin& s : one.skins) {
      Skin copy = s;
      for (int& j : copy.joints) j += joint_base;
      if (copy.skeleton >= 0) copy.skeleton += joint_base;
      // Inverse binds stay: a joint's matrix then carries the copy's root transform, which is
      // what places the skinned copy in the scene.
      c.skins.push_back(std::move(copy));
    }
    if (k == 0) {
      for (int b = 0; b < kHumanBoneCount; ++b)
        c.humanoid[static_cast<size_t>(b)] = one.humanoid[static_cast<size_t>(b)] < 0 ? -1 : one.humanoid[static_cast<size_t>(b)] + joint_base;
      for (const Expression& e : one.expressions) {
        Expression copy = e;
        for (MorphBind& m : copy.binds) m.mesh += mesh_base;
        c.expressions.push_back(std::move(copy));
      }
    }
    out.root.push_back(root);
    out.joint_offset.push_back(joint_base);
    out.mesh_offset.push_back(mesh_base);
  }
  c.joint_of_node.resize(c.joints.size());
  for (size_t i = 0; i < c.joints.size(); ++i) c.joint_of_node[i] = static_cast<int>(i);
  return out;
}

}  // namespace anima::character
