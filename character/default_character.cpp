// Assembles the embedded default character from its parts (detail/default_parts.h).

#include "character/default_character.h"

#include "character/detail/default_parts.h"

namespace anima::character {

Character makeDefaultCharacter() {
  Character c;
  detail::buildDefaultSkeleton(c);
  c.materials = detail::defaultMaterials();
  c.meshes.push_back(detail::buildDefaultBody(c));
  detail::HeadParts parts;
  Mesh head = detail::buildDefaultHead(c, parts);
  detail::addDefaultMorphs(head, parts);
  c.expressions = detail::defaultExpressions(head, kDefaultHeadMesh);
  c.meshes.push_back(std::move(head));
  // Skinned mesh nodes sit at the scene root with no transform (ecosystem.md §4).
  for (int m : {kDefaultBodyMesh, kDefaultHeadMesh}) {
    Joint node;
    node.name = c.meshes[static_cast<size_t>(m)].name;
    node.mesh = m;
    node.skin = 0;
    c.joints.push_back(node);
  }
  c.joint_of_node.resize(c.joints.size());
  for (size_t i = 0; i < c.joints.size(); ++i) c.joint_of_node[i] = static_cast<int>(i);
  return c;
}

const Character& defaultCharacter() {
  static const Character c = makeDefaultCharacter();
  return c;
}

}  // namespace anima::character
