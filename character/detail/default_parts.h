#pragma once
// Private: the pieces of the default character (default_character.h), one file each:
// skeleton (default_skeleton.cpp), body mesh (default_body.cpp), head mesh (default_head.cpp),
// morph targets (default_morphs.cpp) and expressions (default_expressions.cpp).

#include <array>
#include <vector>

#include <glm/glm.hpp>

#include "character/character.h"
#include "character/detail/mesh_builder.h"

namespace anima::character::detail {

// Model-space rest position of every humanoid bone (metres; character's left is +X).
glm::vec3 defaultBonePosition(HumanBone bone);

// The 55 bones in depth-first order as joints 0..54, the humanoid table and skin 0 (all bones,
// inverse bind matrices = inverse rest model transforms). Appends nothing else.
void buildDefaultSkeleton(Character& c);

// Body mesh (shirt, skin, trousers, shoes primitives). Joint indices are Character joints.
Mesh buildDefaultBody(const Character& c);

// Head mesh: face skin, eyes, tongue primitives; parts tagged for the morphs.
struct HeadParts {
  std::vector<std::vector<Part>> primitive_parts;  // per primitive, per vertex: its part
};
Mesh buildDefaultHead(const Character& c, HeadParts& out_parts);

// Face landmarks, model space, shared by the head geometry and the morphs.
struct FaceLandmarks {
  glm::vec3 head_centre, head_radii;
  glm::vec3 eye[2];       // [0] left (+X), [1] right
  float eye_radius;
  glm::vec3 mouth;        // centre of the lip line
  glm::vec3 jaw_pivot;    // the jaw bone
  glm::vec3 nose_tip;
};
FaceLandmarks defaultFaceLandmarks();

// Adds the ARKit 52 and the 15 visemes to every primitive of `head`.
void addDefaultMorphs(Mesh& head, const HeadParts& parts);

// The 18 VRM 1.0 expression presets bound to the head mesh's morphs.
std::vector<Expression> defaultExpressions(const Mesh& head, int head_mesh);

}  // namespace anima::character::detail
