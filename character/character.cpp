// Character helpers (rest transforms, lookups) and the error code names.

#include "character/character.h"

#include "character/error.h"

namespace anima::character {

std::string_view errorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::FileNotReadable: return "FILE_NOT_READABLE";
    case ErrorCode::EmptyFile: return "GLTF_EMPTY_FILE";
    case ErrorCode::NotGltf: return "GLTF_NOT_GLTF";
    case ErrorCode::Truncated: return "GLTF_TRUNCATED";
    case ErrorCode::ParseFailed: return "GLTF_PARSE_FAILED";
    case ErrorCode::BadAccessor: return "GLTF_BAD_ACCESSOR";
    case ErrorCode::BadNode: return "GLTF_BAD_NODE";
    case ErrorCode::BadSkin: return "GLTF_BAD_SKIN";
    case ErrorCode::BadJointIndex: return "GLTF_BAD_JOINT_INDEX";
    case ErrorCode::BadMesh: return "GLTF_BAD_MESH";
    case ErrorCode::Unsupported: return "GLTF_UNSUPPORTED";
    case ErrorCode::BadMapping: return "BONE_MAPPING_INVALID";
    case ErrorCode::WriteFailed: return "GLTF_WRITE_FAILED";
    case ErrorCode::BadAnimation: return "ANIMATION_INVALID";
  }
  return "GLTF_ERROR";
}

std::string formatError(std::string_view file, const CharacterError& error) {
  std::string out(file);
  out += ":1:1: error: ";
  out += error.message;
  out += " [";
  out += errorCodeName(error.code);
  out += "]";
  return out;
}

int findJoint(const Character& character, const std::string& name) {
  for (size_t i = 0; i < character.joints.size(); ++i) {
    if (character.joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

glm::mat4 composeTrs(const glm::vec3& t, const glm::quat& r, const glm::vec3& s) {
  glm::mat4 m = glm::mat4_cast(r);
  m[0] *= s.x;
  m[1] *= s.y;
  m[2] *= s.z;
  m[3] = glm::vec4(t, 1.0f);
  return m;
}

std::vector<glm::mat4> restModelTransforms(const Character& character) {
  std::vector<glm::mat4> out(character.joints.size());
  for (size_t i = 0; i < character.joints.size(); ++i) {
    const Joint& j = character.joints[i];
    const glm::mat4 local = composeTrs(j.translation, j.rotation, j.scale);
    out[i] = j.parent < 0 ? local : out[static_cast<size_t>(j.parent)] * local;
  }
  return out;
}

}  // namespace anima::character
