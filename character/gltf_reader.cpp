// glTF 2.0 / GLB loading (Khronos glTF 2.0 specification §3-§4, GLB §4.4) through tinygltf 2.7,
// then conversion into Anima's Character with every index and range checked.

#include "character/gltf_reader.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>

#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtc/type_ptr.hpp>
#include <glm/gtx/matrix_decompose.hpp>

#include "character/detail/accessor_reader.h"
#include "character/detail/tinygltf.h"
#include "character/detail/vrm_reader.h"
#include "character/humanoid_mapping.h"

namespace anima::character {
namespace {

using detail::readFloats;
using detail::readUints;

uint32_t readU32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// Our own checks of the container before tinygltf sees it, for stable codes.
Status sniff(std::span<const uint8_t> bytes, bool& out_binary) {
  if (bytes.empty()) return CharacterError{ErrorCode::EmptyFile, "empty file"};
  if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
    out_binary = true;
    if (bytes.size() < 20) return CharacterError{ErrorCode::Truncated, "GLB header truncated"};
    const uint32_t version = readU32(bytes.data() + 4);
    const uint32_t length = readU32(bytes.data() + 8);
    const uint32_t json_length = readU32(bytes.data() + 12);
    if (version != 2) return CharacterError{ErrorCode::NotGltf, "GLB version " + std::to_string(version) + " is not 2"};
    if (length > bytes.size()) {
      return CharacterError{ErrorCode::Truncated, "GLB declares " + std::to_string(length) + " bytes but has " +
                                                      std::to_string(bytes.size())};
    }
    if (static_cast<uint64_t>(json_length) + 20 > length) {
      return CharacterError{ErrorCode::Truncated, "GLB JSON chunk exceeds the file"};
    }
    if (std::memcmp(bytes.data() + 16, "JSON", 4) != 0) {
      return CharacterError{ErrorCode::NotGltf, "GLB first chunk is not JSON"};
    }
    const uint64_t bin_at = 20 + static_cast<uint64_t>(json_length);
    if (bin_at < length) {
      if (bin_at + 8 > length) return CharacterError{ErrorCode::Truncated, "GLB BIN chunk header truncated"};
      const uint32_t bin_length = readU32(bytes.data() + bin_at);
      if (bin_at + 8 + bin_length > length) return CharacterError{ErrorCode::Truncated, "GLB BIN chunk exceeds the file"};
    }
    return Ok{};
  }
  out_binary = false;
  size_t i = 0;
  if (bytes.size() >= 3 && bytes[0] == 0xEF && bytes[1] == 0xBB && bytes[2] == 0xBF) i = 3;
  while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\n' || bytes[i] == '\r')) ++i;
  if (i == bytes.size() || bytes[i] != '{') {
    return CharacterError{ErrorCode::NotGltf, "not a glTF file (no GLB header and no JSON object)"};
  }
  return Ok{};
}

// tinygltf turns extras and extensions into Values recursively (ParseJsonAsValue), so a deeply
// nested document overflows the stack inside it. glTF itself needs a dozen levels; VRM a few more.
constexpr int kMaxJsonDepth = 128;

// Nesting depth of the JSON text (brackets outside strings), stopping once it passes the limit.
Status checkJsonDepth(std::span<const uint8_t> json) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < json.size(); ++i) {
    const uint8_t ch = json[i];
    if (in_string) {
      if (ch == '\\') {
        ++i;
      } else if (ch == '"') {
        in_string = false;
      }
    } else if (ch == '"') {
      in_string = true;
    } else if (ch == '[' || ch == '{') {
      if (++depth > kMaxJsonDepth) {
        return CharacterError{ErrorCode::Unsupported, "JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                                                          " levels (at byte " + std::to_string(i) + ")"};
      }
    } else if (ch == ']' || ch == '}') {
      --depth;
    }
  }
  return Ok{};
}

// The JSON part of a file that sniff() accepted.
std::span<const uint8_t> jsonPart(std::span<const uint8_t> bytes, bool binary) {
  if (!binary) return bytes;
  return bytes.subspan(20, readU32(bytes.data() + 12));
}

// Elements the conversion will decode (accessor count x components, summed over every use), so
// that a small file cannot make it decode without bound: accessors without a bufferView are
// zeros of any count, and one accessor may be shared by any number of primitives.
constexpr uint64_t kDecodeFloor = uint64_t{1} << 24;  // elements always allowed (64 MB as floats)
constexpr uint64_t kDecodePerByte = 4;                 // plus this many per input byte

Status checkDecodeBudget(const tinygltf::Model& model, size_t input_bytes) {
  const uint64_t budget = kDecodeFloor + kDecodePerByte * static_cast<uint64_t>(input_bytes);
  uint64_t total = 0;
  const auto add = [&](int accessor, uint64_t components) {
    if (accessor >= 0 && static_cast<size_t>(accessor) < model.accessors.size()) {
      total += std::min<uint64_t>(model.accessors[static_cast<size_t>(accessor)].count, budget + 1) * components;
    }
    return total <= budget;
  };
  bool ok = true;
  for (const tinygltf::Skin& skin : model.skins) ok = ok && add(skin.inverseBindMatrices, 16);
  for (const tinygltf::Mesh& mesh : model.meshes) {
    for (const tinygltf::Primitive& p : mesh.primitives) {
      for (const auto& [name, accessor] : p.attributes) {
        ok = ok && add(accessor, name == "POSITION" || name == "NORMAL" ? 3 : 4);
      }
      ok = ok && add(p.indices, 1);
      for (const auto& target : p.targets) {
        for (const auto& [name, accessor] : target) ok = ok && add(accessor, 3);
      }
      if (!ok) break;
    }
    if (!ok) break;
  }
  if (ok) return Ok{};
  return CharacterError{ErrorCode::Unsupported, "the file's accessors would decode to more than " +
                                                    std::to_string(budget) + " values"};
}

// Images are never decoded: Anima does not use textures, and decoders are attack surface.
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

struct FsPolicy {
  std::string base_dir;
};

bool fsExists(const std::string& path, void* user) {
  const auto* policy = static_cast<const FsPolicy*>(user);
  if (policy->base_dir.empty()) return false;
  return tinygltf::FileExists(path, nullptr);
}
std::string fsExpand(const std::string& path, void*) { return path; }
bool fsRead(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  const auto* policy = static_cast<const FsPolicy*>(user);
  if (policy->base_dir.empty()) {
    if (err) *err += "external file '" + path + "' not allowed here\n";
    return false;
  }
  return tinygltf::ReadWholeFile(out, err, path, nullptr);
}
bool fsWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is not allowed while loading\n";
  return false;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  for (char& ch : s) {
    if (ch == '\n') ch = ' ';
  }
  return s;
}

Status checkRequiredExtensions(const tinygltf::Model& model) {
  for (const std::string& ext : model.extensionsRequired) {
    if (ext == "KHR_draco_mesh_compression" || ext == "EXT_meshopt_compression" || ext == "KHR_mesh_quantization" ||
        ext == "KHR_texture_basisu") {
      return CharacterError{ErrorCode::Unsupported, "required extension " + ext + " is not supported"};
    }
  }
  return Ok{};
}

void setTrs(const tinygltf::Node& node, Joint& joint) {
  if (node.matrix.size() == 16) {
    glm::dmat4 m;
    std::memcpy(glm::value_ptr(m), node.matrix.data(), sizeof(double) * 16);
    glm::vec3 skew;
    glm::vec4 perspective;
    glm::decompose(glm::mat4(m), joint.scale, joint.rotation, joint.translation, skew, perspective);
    joint.rotation = glm::normalize(joint.rotation);
    return;
  }
  if (node.translation.size() == 3) {
    joint.translation = glm::vec3(node.translation[0], node.translation[1], node.translation[2]);
  }
  if (node.rotation.size() == 4) {
    glm::quat q(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2]));
    const float len = glm::length(q);
    joint.rotation = len > 1e-6f ? q / len : glm::quat(1, 0, 0, 0);
  }
  if (node.scale.size() == 3) joint.scale = glm::vec3(node.scale[0], node.scale[1], node.scale[2]);
}

// Depth-first joints from the scene roots; rejects bad child indices, shared children, cycles.
Status buildJoints(const tinygltf::Model& model, Character& c) {
  const size_t n = model.nodes.size();
  std::vector<int> parent_of(n, -1);
  for (size_t i = 0; i < n; ++i) {
    for (int child : model.nodes[i].children) {
      if (child < 0 || static_cast<size_t>(child) >= n) {
        return CharacterError{ErrorCode::BadNode, "node " + std::to_string(i) + " has child " +
                                                      std::to_string(child) + " out of range"};
      }
      if (parent_of[static_cast<size_t>(child)] != -1 || static_cast<size_t>(child) == i) {
        return CharacterError{ErrorCode::BadNode, "node " + std::to_string(child) + " has more than one parent"};
      }
      parent_of[static_cast<size_t>(child)] = static_cast<int>(i);
    }
  }
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    int scene = model.defaultScene;
    if (scene < 0 || static_cast<size_t>(scene) >= model.scenes.size()) scene = 0;
    for (int r : model.scenes[static_cast<size_t>(scene)].nodes) {
      if (r < 0 || static_cast<size_t>(r) >= n) {
        return CharacterError{ErrorCode::BadNode, "scene root " + std::to_string(r) + " out of range"};
      }
      if (parent_of[static_cast<size_t>(r)] != -1) {
        return CharacterError{ErrorCode::BadNode, "scene root " + std::to_string(r) + " has a parent"};
      }
      roots.push_back(r);
    }
  } else {
    for (size_t i = 0; i < n; ++i) {
      if (parent_of[i] == -1) roots.push_back(static_cast<int>(i));
    }
  }
  c.joint_of_node.assign(n, -1);
  std::vector<std::pair<int, int>> stack;  // (node, parent joint); explicit: deep trees are input
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, -1);
  while (!stack.empty()) {
    const auto [node, parent] = stack.back();
    stack.pop_back();
    if (c.joint_of_node[static_cast<size_t>(node)] != -1) {
      return CharacterError{ErrorCode::BadNode, "node " + std::to_string(node) + " is reached twice"};
    }
    const tinygltf::Node& src = model.nodes[static_cast<size_t>(node)];
    Joint j;
    j.name = src.name.empty() ? "node" + std::to_string(node) : src.name;
    j.parent = parent;
    setTrs(src, j);
    if (src.mesh >= 0) {
      if (static_cast<size_t>(src.mesh) >= model.meshes.size()) {
        return CharacterError{ErrorCode::BadNode, "node " + std::to_string(node) + " has mesh index out of range"};
      }
      j.mesh = src.mesh;
    }
    if (src.skin >= 0) {
      if (static_cast<size_t>(src.skin) >= model.skins.size()) {
        return CharacterError{ErrorCode::BadNode, "node " + std::to_string(node) + " has skin index out of range"};
      }
      j.skin = src.skin;
    }
    const int self = static_cast<int>(c.joints.size());
    c.joint_of_node[static_cast<size_t>(node)] = self;
    c.joints.push_back(std::move(j));
    for (auto ch = src.children.rbegin(); ch != src.children.rend(); ++ch) stack.emplace_back(*ch, self);
  }
  return Ok{};
}

Status buildSkins(const tinygltf::Model& model, Character& c) {
  for (size_t s = 0; s < model.skins.size(); ++s) {
    const tinygltf::Skin& src = model.skins[s];
    Skin skin;
    skin.name = src.name;
    const std::string what = "skin " + std::to_string(s);
    if (src.joints.empty()) return CharacterError{ErrorCode::BadSkin, what + " has no joints"};
    for (int node : src.joints) {
      if (node < 0 || static_cast<size_t>(node) >= c.joint_of_node.size() ||
          c.joint_of_node[static_cast<size_t>(node)] < 0) {
        return CharacterError{ErrorCode::BadSkin, what + " refers to node " + std::to_string(node) +
                                                      " that is not in the scene"};
      }
      skin.joints.push_back(c.joint_of_node[static_cast<size_t>(node)]);
    }
    if (src.skeleton >= 0 && static_cast<size_t>(src.skeleton) < c.joint_of_node.size()) {
      skin.skeleton = c.joint_of_node[static_cast<size_t>(src.skeleton)];
    }
    skin.inverse_bind.assign(skin.joints.size(), glm::mat4(1.0f));
    if (src.inverseBindMatrices >= 0) {
      std::vector<float> m;
      size_t count = 0;
      if (Status st = readFloats(model, src.inverseBindMatrices, 16, what + " inverseBindMatrices", m, count); !st) {
        return st;
      }
      if (count < skin.joints.size()) {
        return CharacterError{ErrorCode::BadSkin, what + " has fewer inverse bind matrices than joints"};
      }
      for (size_t j = 0; j < skin.joints.size(); ++j) skin.inverse_bind[j] = glm::make_mat4(m.data() + j * 16);
    }
    c.skins.push_back(std::move(skin));
  }
  return Ok{};
}

Status readVec3s(const tinygltf::Model& model, int acc, const std::string& what, size_t expect,
                 std::vector<glm::vec3>& out) {
  std::vector<float> f;
  size_t count = 0;
  if (Status st = readFloats(model, acc, 3, what, f, count); !st) return st;
  if (expect != SIZE_MAX && count != expect) {
    return CharacterError{ErrorCode::BadMesh, what + " has " + std::to_string(count) + " elements, expected " +
                                                  std::to_string(expect)};
  }
  out.resize(count);
  for (size_t i = 0; i < count; ++i) out[i] = glm::vec3(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
  return Ok{};
}

int attribute(const tinygltf::Primitive& p, const char* name) {
  auto it = p.attributes.find(name);
  return it == p.attributes.end() ? -2 : it->second;
}

// Per mesh, the smallest joint count of the skins it is drawn with (SIZE_MAX when never skinned).
// One pass over the joints: a per-mesh search would be quadratic on files with many meshes.
std::vector<size_t> jointLimits(const Character& c, size_t mesh_count) {
  std::vector<size_t> limit(mesh_count, SIZE_MAX);
  for (const Joint& j : c.joints) {
    if (j.mesh >= 0 && static_cast<size_t>(j.mesh) < mesh_count && j.skin >= 0) {
      size_t& l = limit[static_cast<size_t>(j.mesh)];
      l = std::min(l, c.skins[static_cast<size_t>(j.skin)].joints.size());
    }
  }
  return limit;
}

Status buildPrimitive(const tinygltf::Model& model, const tinygltf::Primitive& src, const std::string& what,
                      size_t joint_limit, size_t target_count, Primitive& out) {
  if (src.mode != TINYGLTF_MODE_TRIANGLES && src.mode != -1) {
    return CharacterError{ErrorCode::Unsupported, what + ": only triangle primitives are supported"};
  }
  const int pos = attribute(src, "POSITION");
  if (pos == -2) return CharacterError{ErrorCode::BadMesh, what + " has no POSITION"};
  if (Status st = readVec3s(model, pos, what + " POSITION", SIZE_MAX, out.positions); !st) return st;
  const size_t n = out.positions.size();
  if (int nrm = attribute(src, "NORMAL"); nrm != -2) {
    if (Status st = readVec3s(model, nrm, what + " NORMAL", n, out.normals); !st) return st;
  }
  for (int set = 0; set < 2; ++set) {
    const int ja = attribute(src, set == 0 ? "JOINTS_0" : "JOINTS_1");
    const int wa = attribute(src, set == 0 ? "WEIGHTS_0" : "WEIGHTS_1");
    if (ja == -2 && wa == -2) break;
    if (ja == -2 || wa == -2) return CharacterError{ErrorCode::BadMesh, what + " has JOINTS without WEIGHTS"};
    std::vector<uint32_t> jv;
    std::vector<float> wv;
    size_t jc = 0, wc = 0;
    if (Status st = readUints(model, ja, 4, what + " JOINTS_" + std::to_string(set), jv, jc); !st) return st;
    if (Status st = readFloats(model, wa, 4, what + " WEIGHTS_" + std::to_string(set), wv, wc); !st) return st;
    if (jc != n || wc != n) return CharacterError{ErrorCode::BadMesh, what + " skin attributes count mismatch"};
    if (set == 0) {
      out.joints.assign(n, {});
      out.weights.assign(n, {});
    }
    for (size_t v = 0; v < n; ++v) {
      for (int k = 0; k < 4; ++k) {
        const uint32_t joint = jv[4 * v + static_cast<size_t>(k)];
        const float w = wv[4 * v + static_cast<size_t>(k)];
        if (w != 0.0f && joint >= joint_limit) {
          return CharacterError{ErrorCode::BadJointIndex, what + " vertex " + std::to_string(v) + " uses joint " +
                                                              std::to_string(joint) + " of a skin with " +
                                                              std::to_string(joint_limit) + " joints"};
        }
        if (joint > 0xFFFF) return CharacterError{ErrorCode::BadJointIndex, what + " joint index too large"};
        out.joints[v][static_cast<size_t>(4 * set + k)] = static_cast<uint16_t>(joint);
        out.weights[v][static_cast<size_t>(4 * set + k)] = w;
      }
    }
    out.influences = 4 * (set + 1);
  }
  if (src.indices >= 0) {
    std::vector<uint32_t> idx;
    size_t count = 0;
    if (Status st = readUints(model, src.indices, 1, what + " indices", idx, count); !st) return st;
    for (uint32_t i : idx) {
      if (i >= n) return CharacterError{ErrorCode::BadMesh, what + " index " + std::to_string(i) + " out of range"};
    }
    out.indices = std::move(idx);
  }
  if (src.targets.size() != target_count) {
    return CharacterError{ErrorCode::BadMesh, what + " has a different morph target count than its mesh"};
  }
  for (size_t t = 0; t < src.targets.size(); ++t) {
    MorphTarget target;
    const auto& attrs = src.targets[t];
    const std::string tw = what + " target " + std::to_string(t);
    if (auto it = attrs.find("POSITION"); it != attrs.end()) {
      if (Status st = readVec3s(model, it->second, tw + " POSITION", n, target.position_deltas); !st) return st;
    }
    if (auto it = attrs.find("NORMAL"); it != attrs.end()) {
      if (Status st = readVec3s(model, it->second, tw + " NORMAL", n, target.normal_deltas); !st) return st;
    }
    out.targets.push_back(std::move(target));
  }
  if (src.material >= 0 && static_cast<size_t>(src.material) < model.materials.size()) out.material = src.material;
  return Ok{};
}

Status buildMeshes(const tinygltf::Model& model, Character& c) {
  const std::vector<size_t> limits = jointLimits(c, model.meshes.size());
  for (size_t m = 0; m < model.meshes.size(); ++m) {
    const tinygltf::Mesh& src = model.meshes[m];
    Mesh mesh;
    mesh.name = src.name;
    const std::string what = "mesh " + std::to_string(m) + (src.name.empty() ? "" : " '" + src.name + "'");
    const size_t targets = src.primitives.empty() ? 0 : src.primitives[0].targets.size();
    const size_t limit = limits[m];
    for (size_t p = 0; p < src.primitives.size(); ++p) {
      Primitive prim;
      if (Status st = buildPrimitive(model, src.primitives[p], what + " primitive " + std::to_string(p), limit, targets, prim);
          !st) {
        return st;
      }
      mesh.primitives.push_back(std::move(prim));
    }
    static const tinygltf::Value kNull;
    const tinygltf::Value& names =
        src.extras.IsObject() && src.extras.Has("targetNames") ? src.extras.Get("targetNames") : kNull;
    for (size_t t = 0; t < targets; ++t) {
      std::string name;
      if (names.IsArray() && t < names.ArrayLen() && names.Get(static_cast<int>(t)).IsString()) {
        name = names.Get(static_cast<int>(t)).Get<std::string>();
      }
      if (name.empty()) name = "target" + std::to_string(t);
      mesh.target_names.push_back(name);
      for (Primitive& prim : mesh.primitives) prim.targets[t].name = name;
      mesh.default_weights.push_back(t < src.weights.size() ? static_cast<float>(src.weights[t]) : 0.0f);
    }
    c.meshes.push_back(std::move(mesh));
  }
  return Ok{};
}

void buildMaterials(const tinygltf::Model& model, Character& c) {
  for (const tinygltf::Material& src : model.materials) {
    Material m;
    m.name = src.name;
    const auto& f = src.pbrMetallicRoughness.baseColorFactor;
    if (f.size() == 4) m.base_color = glm::vec4(f[0], f[1], f[2], f[3]);
    m.metallic = static_cast<float>(src.pbrMetallicRoughness.metallicFactor);
    m.roughness = static_cast<float>(src.pbrMetallicRoughness.roughnessFactor);
    m.double_sided = src.doubleSided;
    c.materials.push_back(std::move(m));
  }
}

Result<Character> convert(const tinygltf::Model& model, size_t input_bytes) {
  Character c;
  if (Status st = checkRequiredExtensions(model); !st) return st.error();
  if (Status st = checkDecodeBudget(model, input_bytes); !st) return st.error();
  if (Status st = buildJoints(model, c); !st) return st.error();
  if (Status st = buildSkins(model, c); !st) return st.error();
  buildMaterials(model, c);
  if (Status st = buildMeshes(model, c); !st) return st.error();
  if (!detail::readVrm(model, c)) mapHumanoidByName(c);
  return c;
}

}  // namespace

Result<Character> loadCharacterFromMemory(std::span<const uint8_t> bytes, const std::string& base_dir) {
  bool binary = false;
  if (Status st = sniff(bytes, binary); !st) return st.error();
  if (bytes.size() > 0xFFFFFFFFu) return CharacterError{ErrorCode::Unsupported, "file larger than 4 GiB"};
  if (Status st = checkJsonDepth(jsonPart(bytes, binary)); !st) return st.error();
  try {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skipImage, nullptr);
    FsPolicy policy{base_dir};
    loader.SetFsCallbacks({fsExists, fsExpand, fsRead, fsWrite, &policy});
    tinygltf::Model model;
    std::string err, warn;
    const auto size = static_cast<unsigned int>(bytes.size());
    const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), size, base_dir)
                           : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                        size, base_dir);
    if (!ok) {
      return CharacterError{ErrorCode::ParseFailed, err.empty() ? "tinygltf could not read the file" : trimmed(err)};
    }
    return convert(model, bytes.size());
  } catch (const std::exception& e) {
    return CharacterError{ErrorCode::ParseFailed, std::string("tinygltf: ") + e.what()};
  } catch (...) {
    return CharacterError{ErrorCode::ParseFailed, "tinygltf failed"};
  }
}

Result<Character> loadCharacter(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return CharacterError{ErrorCode::FileNotReadable, "cannot open file"};
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return CharacterError{ErrorCode::FileNotReadable, "cannot read file"};
  std::string dir = ".";
  if (auto slash = path.find_last_of('/'); slash != std::string::npos) dir = path.substr(0, slash);
  return loadCharacterFromMemory(bytes, dir);
}

}  // namespace anima::character
