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

// The character's materials, in this order (flat colours, no textures).
enum DefaultMaterial : int {
  kMatSkin, kMatShirt, kMatTrousers, kMatShoes, kMatIris, kMatTongue, kMatSclera, kMatPupil,
  kMatLips, kMatMouth, kMatTeeth, kMatBrows, kMatHair, kMatEyelids, kMatLashes
};
std::vector<Material> defaultMaterials();

// Body mesh (shirt, skin, trousers, shoes primitives). Joint indices are Character joints.
Mesh buildDefaultBody(const Character& c);

// Head mesh: face skin, lips, inner mouth, teeth, tongue, eyes (sclera, iris, pupil on the eye
// bones), eyelids with lash lines, brows and hair, one primitive per material; parts tagged for
// the morphs.
struct HeadParts {
  std::vector<std::vector<Part>> primitive_parts;  // per primitive, per vertex: its part
};
Mesh buildDefaultHead(const Character& c, HeadParts& out_parts);

// Face landmarks, model space, shared by the head geometry and the morphs.
struct FaceLandmarks {
  glm::vec3 head_centre, head_radii;
  glm::vec3 eye[2];       // [0] left (+X), [1] right
  float eye_radius;
  glm::vec3 mouth;        // centre of the lip line, where the lips part
  float mouth_half_width; // x of the mouth corners (metres)
  glm::vec3 jaw_pivot;    // the jaw bone
  glm::vec3 nose_tip;
};
FaceLandmarks defaultFaceLandmarks();

// Rest height of the upper lip's red above the lip line, and of the lower lip's below it, at x
// (metres; about 1 mm at the corners, 0 beyond them).
float upperLipHeight(float x);
float lowerLipHeight(float x);
// 1 across the mouth opening, falling to 0 at the corners (an oval profile over x).
float mouthOpening(float x);
// Share of the jaw in a head vertex at rest position p (skin weight and jawOpen's weight): the
// lower lip and chin follow the jaw, the upper lip stays with the head.
float jawWeight(glm::vec3 p, Part part);

// Adds the ARKit 52 and the 15 visemes to every primitive of `head`.
void addDefaultMorphs(Mesh& head, const HeadParts& parts);

// The 18 VRM 1.0 expression presets bound to the head mesh's morphs.
std::vector<Expression> defaultExpressions(const Mesh& head, int head_mesh);

}  // namespace anima::character::detail
