// The `anima character` report, as text and as JSON.

#include "character/character_report.h"

#include <algorithm>
#include <string_view>
#include <unordered_set>

#include <nlohmann/json.hpp>

namespace anima::character {
namespace {

std::string sourceName(HumanoidSource s) {
  switch (s) {
    case HumanoidSource::Vrm1: return "VRMC_vrm";
    case HumanoidSource::Vrm0: return "VRM0";
    case HumanoidSource::ByName: return "names";
    case HumanoidSource::MappingFile: return "mapping";
    case HumanoidSource::None: break;
  }
  return "none";
}

std::string viaName(BindVia v) {
  switch (v) {
    case BindVia::Morph: return "morph";
    case BindVia::Expression: return "expression";
    case BindVia::Bone: return "bone";
    case BindVia::None: break;
  }
  return "none";
}

}  // namespace

CharacterReport makeReport(const Character& c) {
  CharacterReport r;
  r.humanoid_source = sourceName(c.humanoid_source);
  r.joints = c.joints.size();
  r.meshes = c.meshes.size();
  r.skins = c.skins.size();
  for (const Mesh& m : c.meshes) {
    for (const Primitive& p : m.primitives) r.vertices += p.positions.size();
  }
  for (int b = 0; b < kHumanBoneCount; ++b) {
    const int j = c.humanoid[static_cast<size_t>(b)];
    const std::string name(humanBoneName(humanBoneAt(b)));
    if (j >= 0) {
      r.bones.emplace_back(name, c.joints[static_cast<size_t>(j)].name);
    } else {
      r.missing.push_back(name);
    }
  }
  // A set, not a search of r.morphs: hostile files have tens of thousands of targets.
  std::unordered_set<std::string_view> seen;
  for (const Mesh& m : c.meshes) {
    for (const std::string& t : m.target_names) {
      if (seen.insert(t).second) r.morphs.push_back(t);
    }
  }
  const FaceBinding fb = bindFace(c);
  for (const auto* group : {&fb.arkit, &fb.visemes, &fb.expressions}) {
    for (const ChannelBinding& b : *group) {
      if (b.via == BindVia::None) {
        r.missing.push_back(b.channel);
      } else {
        r.bound.emplace_back(b.channel, viaName(b.via));
      }
    }
  }
  return r;
}

std::string reportJson(const CharacterReport& r) {
  nlohmann::ordered_json j;
  j["bones"] = nlohmann::ordered_json::object();
  for (const auto& [bone, node] : r.bones) j["bones"][bone] = node;
  j["morphs"] = r.morphs;
  j["missing"] = r.missing;
  return j.dump();
}

std::string reportText(const CharacterReport& r) {
  std::string out;
  out += "joints: " + std::to_string(r.joints) + ", skins: " + std::to_string(r.skins) +
         ", meshes: " + std::to_string(r.meshes) + ", vertices: " + std::to_string(r.vertices) + "\n";
  out += "humanoid (" + r.humanoid_source + "): " + std::to_string(r.bones.size()) + " of " +
         std::to_string(kHumanBoneCount) + " VRM bones\n";
  for (const auto& [bone, node] : r.bones) out += "  " + bone + " -> " + node + "\n";
  out += "morph targets: " + std::to_string(r.morphs.size()) + "\n";
  for (const std::string& m : r.morphs) out += "  " + m + "\n";
  out += "face channels bound: " + std::to_string(r.bound.size()) + "\n";
  for (const auto& [channel, via] : r.bound) out += "  " + channel + " (" + via + ")\n";
  out += "missing: " + std::to_string(r.missing.size()) + "\n";
  for (const std::string& m : r.missing) out += "  " + m + "\n";
  return out;
}

}  // namespace anima::character
