// VRM 1.0 (VRMC_vrm) and VRM 0.x (extensions.VRM) humanoid and expression reading.

#include "character/detail/vrm_reader.h"

#include <string>
#include <string_view>

namespace anima::character::detail {
namespace {

// Value::Get asserts on the wrong type in debug builds: every lookup of untrusted JSON goes here.
const tinygltf::Value& member(const tinygltf::Value& obj, const char* key) {
  static const tinygltf::Value kNull;
  return obj.IsObject() && obj.Has(key) ? obj.Get(key) : kNull;
}

int intOf(const tinygltf::Value& obj, const char* key, int fallback) {
  if (!obj.IsObject() || !obj.Has(key)) return fallback;
  const tinygltf::Value& v = obj.Get(key);
  if (!v.IsNumber()) return fallback;
  const double d = v.GetNumberAsDouble();
  if (!(d >= -1e9 && d <= 1e9)) return fallback;
  return static_cast<int>(d);
}

double numberOf(const tinygltf::Value& obj, const char* key, double fallback) {
  if (!obj.IsObject() || !obj.Has(key)) return fallback;
  const tinygltf::Value& v = obj.Get(key);
  return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
}

std::string stringOf(const tinygltf::Value& obj, const char* key) {
  if (!obj.IsObject() || !obj.Has(key)) return {};
  const tinygltf::Value& v = obj.Get(key);
  return v.IsString() ? v.Get<std::string>() : std::string{};
}

bool boolOf(const tinygltf::Value& obj, const char* key) {
  if (!obj.IsObject() || !obj.Has(key)) return false;
  const tinygltf::Value& v = obj.Get(key);
  return v.IsBool() && v.Get<bool>();
}

int jointOfNode(const Character& c, int node) {
  if (node < 0 || static_cast<size_t>(node) >= c.joint_of_node.size()) return -1;
  return c.joint_of_node[static_cast<size_t>(node)];
}

void addBind(Character& c, Expression& e, int mesh, int target, double weight01) {
  if (mesh < 0 || static_cast<size_t>(mesh) >= c.meshes.size()) return;
  if (target < 0 || static_cast<size_t>(target) >= c.meshes[static_cast<size_t>(mesh)].target_names.size()) return;
  if (!(weight01 >= 0.0)) weight01 = 0.0;
  if (weight01 > 1.0) weight01 = 1.0;
  e.binds.push_back({mesh, target, static_cast<float>(weight01)});
}

void readVrm1Expressions(const tinygltf::Value& group, Character& c) {
  if (!group.IsObject()) return;
  for (const std::string& name : group.Keys()) {
    const tinygltf::Value& ex = group.Get(name);
    if (!ex.IsObject()) continue;
    Expression e;
    e.name = name;
    e.is_binary = boolOf(ex, "isBinary");
    if (ex.Has("morphTargetBinds") && ex.Get("morphTargetBinds").IsArray()) {
      const tinygltf::Value& binds = ex.Get("morphTargetBinds");
      for (size_t i = 0; i < binds.ArrayLen(); ++i) {
        const tinygltf::Value& b = binds.Get(static_cast<int>(i));
        const int joint = jointOfNode(c, intOf(b, "node", -1));
        const int mesh = joint >= 0 ? c.joints[static_cast<size_t>(joint)].mesh : -1;
        addBind(c, e, mesh, intOf(b, "index", -1), numberOf(b, "weight", 1.0));
      }
    }
    c.expressions.push_back(std::move(e));
  }
}

bool readVrm1(const tinygltf::Value& ext, Character& c) {
  if (!ext.IsObject()) return false;
  if (ext.Has("humanoid") && ext.Get("humanoid").IsObject()) {
    const tinygltf::Value& bones = member(member(ext, "humanoid"), "humanBones");
    if (bones.IsObject()) {
      for (const std::string& name : bones.Keys()) {
        const auto bone = humanBoneFromName(name);
        if (!bone) continue;
        const int joint = jointOfNode(c, intOf(bones.Get(name), "node", -1));
        if (joint >= 0) c.humanoid[static_cast<size_t>(*bone)] = joint;
      }
    }
  }
  if (ext.Has("expressions") && ext.Get("expressions").IsObject()) {
    const tinygltf::Value& ex = ext.Get("expressions");
    if (ex.Has("preset")) readVrm1Expressions(ex.Get("preset"), c);
    if (ex.Has("custom")) readVrm1Expressions(ex.Get("custom"), c);
  }
  c.humanoid_source = HumanoidSource::Vrm1;
  return true;
}

// VRM 0.x bone names are the 1.0 names except for the thumb (migration notes).
std::string vrm0BoneTo1(const std::string& name) {
  static constexpr std::string_view kSides[] = {"left", "right"};
  for (std::string_view side : kSides) {
    const std::string s(side);
    if (name == s + "ThumbProximal") return s + "ThumbMetacarpal";
    if (name == s + "ThumbIntermediate") return s + "ThumbProximal";
  }
  return name;
}

std::string vrm0PresetTo1(const std::string& preset) {
  static constexpr std::pair<std::string_view, std::string_view> kMap[] = {
      {"a", "aa"}, {"i", "ih"}, {"u", "ou"}, {"e", "ee"}, {"o", "oh"}, {"joy", "happy"},
      {"angry", "angry"}, {"sorrow", "sad"}, {"fun", "relaxed"}, {"blink", "blink"},
      {"blink_l", "blinkLeft"}, {"blink_r", "blinkRight"}, {"lookup", "lookUp"},
      {"lookdown", "lookDown"}, {"lookleft", "lookLeft"}, {"lookright", "lookRight"},
      {"neutral", "neutral"}};
  for (const auto& [from, to] : kMap) {
    if (preset == from) return std::string(to);
  }
  return {};
}

bool readVrm0(const tinygltf::Value& ext, Character& c) {
  if (!ext.IsObject()) return false;
  if (ext.Has("humanoid") && ext.Get("humanoid").IsObject()) {
    const tinygltf::Value& bones = member(member(ext, "humanoid"), "humanBones");
    if (bones.IsArray()) {
      for (size_t i = 0; i < bones.ArrayLen(); ++i) {
        const tinygltf::Value& b = bones.Get(static_cast<int>(i));
        const auto bone = humanBoneFromName(vrm0BoneTo1(stringOf(b, "bone")));
        const int joint = jointOfNode(c, intOf(b, "node", -1));
        if (bone && joint >= 0) c.humanoid[static_cast<size_t>(*bone)] = joint;
      }
    }
  }
  if (ext.Has("blendShapeMaster") && ext.Get("blendShapeMaster").IsObject()) {
    const tinygltf::Value& groups = member(member(ext, "blendShapeMaster"), "blendShapeGroups");
    if (groups.IsArray()) {
      for (size_t i = 0; i < groups.ArrayLen(); ++i) {
        const tinygltf::Value& g = groups.Get(static_cast<int>(i));
        Expression e;
        e.name = vrm0PresetTo1(stringOf(g, "presetName"));
        if (e.name.empty()) e.name = stringOf(g, "name");
        if (e.name.empty()) continue;
        e.is_binary = boolOf(g, "isBinary");
        const tinygltf::Value& binds = member(g, "binds");
        if (binds.IsArray()) {
          for (size_t k = 0; k < binds.ArrayLen(); ++k) {
            const tinygltf::Value& b = binds.Get(static_cast<int>(k));
            // 0.x weights are 0..100.
            addBind(c, e, intOf(b, "mesh", -1), intOf(b, "index", -1), numberOf(b, "weight", 100.0) / 100.0);
          }
        }
        c.expressions.push_back(std::move(e));
      }
    }
  }
  c.humanoid_source = HumanoidSource::Vrm0;
  return true;
}

}  // namespace

bool readVrm(const tinygltf::Model& model, Character& character) {
  if (auto it = model.extensions.find("VRMC_vrm"); it != model.extensions.end()) {
    return readVrm1(it->second, character);
  }
  if (auto it = model.extensions.find("VRM"); it != model.extensions.end()) {
    return readVrm0(it->second, character);
  }
  return false;
}

}  // namespace anima::character::detail
