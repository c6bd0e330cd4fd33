// By-name humanoid binding (vocabularies.md §1, "Name mapping for common rigs", suggested) and
// mapping files. The alias tables are data; tests check them against real rigs.

#include "character/humanoid_mapping.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace anima::character {
namespace {

using B = HumanBone;

struct Alias {
  std::string_view base;  // lower case, separators removed, side removed
  B left;                 // bone for a left-side (or unsided) name
  B right;                // bone for a right-side name
  bool sided;
};

// Generic aliases: Mixamo, Blender/Rigify-like, Unreal-like and common hand-made rigs.
constexpr Alias kAliases[] = {
    {"hips", B::hips, B::hips, false},           {"pelvis", B::hips, B::hips, false},
    {"spine", B::spine, B::spine, false},        {"spine01", B::spine, B::spine, false},
    {"spine1", B::chest, B::chest, false},       {"chest", B::chest, B::chest, false},
    {"spine02", B::chest, B::chest, false},      {"spine2", B::upperChest, B::upperChest, false},
    {"upperchest", B::upperChest, B::upperChest, false}, {"spine03", B::upperChest, B::upperChest, false},
    {"neck", B::neck, B::neck, false},           {"neck01", B::neck, B::neck, false},
    {"head", B::head, B::head, false},           {"jaw", B::jaw, B::jaw, false},
    {"eye", B::leftEye, B::rightEye, true},
    {"shoulder", B::leftShoulder, B::rightShoulder, true}, {"clavicle", B::leftShoulder, B::rightShoulder, true},
    {"arm", B::leftUpperArm, B::rightUpperArm, true},      {"upperarm", B::leftUpperArm, B::rightUpperArm, true},
    {"forearm", B::leftLowerArm, B::rightLowerArm, true},  {"lowerarm", B::leftLowerArm, B::rightLowerArm, true},
    {"hand", B::leftHand, B::rightHand, true},             {"wrist", B::leftHand, B::rightHand, true},
    {"upleg", B::leftUpperLeg, B::rightUpperLeg, true},    {"upperleg", B::leftUpperLeg, B::rightUpperLeg, true},
    {"thigh", B::leftUpperLeg, B::rightUpperLeg, true},
    {"leg", B::leftLowerLeg, B::rightLowerLeg, true},      {"lowerleg", B::leftLowerLeg, B::rightLowerLeg, true},
    {"calf", B::leftLowerLeg, B::rightLowerLeg, true},     {"shin", B::leftLowerLeg, B::rightLowerLeg, true},
    {"foot", B::leftFoot, B::rightFoot, true},             {"ankle", B::leftFoot, B::rightFoot, true},
    {"toebase", B::leftToes, B::rightToes, true},          {"toes", B::leftToes, B::rightToes, true},
    {"toe", B::leftToes, B::rightToes, true},              {"ball", B::leftToes, B::rightToes, true},
};

// Finger names: base word, then digit 1..3 (Mixamo HandThumb1, Unreal thumb_01).
struct Finger {
  std::string_view word;
  B left1;  // first of three consecutive bones in the enum, left side
  B right1;
};
constexpr Finger kFingers[] = {
    {"thumb", B::leftThumbMetacarpal, B::rightThumbMetacarpal},
    {"index", B::leftIndexProximal, B::rightIndexProximal},
    {"middle", B::leftMiddleProximal, B::rightMiddleProximal},
    {"ring", B::leftRingProximal, B::rightRingProximal},
    {"pinky", B::leftLittleProximal, B::rightLittleProximal},
    {"little", B::leftLittleProximal, B::rightLittleProximal},
};

// Rig profile: RobotExpressive (Quaternius / three.js), vocabularies.md §1. Exact node names.
constexpr std::pair<B, std::string_view> kRobotExpressive[] = {
    {B::hips, "Body"}, {B::spine, "Abdomen"}, {B::chest, "Torso"}, {B::neck, "Neck"}, {B::head, "Head"},
    {B::leftShoulder, "Shoulder.L"}, {B::leftUpperArm, "UpperArm.L"}, {B::leftLowerArm, "LowerArm.L"},
    {B::rightShoulder, "Shoulder.R"}, {B::rightUpperArm, "UpperArm.R"}, {B::rightLowerArm, "LowerArm.R"},
    {B::leftUpperLeg, "UpperLeg.L"}, {B::leftLowerLeg, "LowerLeg.L"}, {B::leftFoot, "Foot.L"},
    {B::rightUpperLeg, "UpperLeg.R"}, {B::rightLowerLeg, "LowerLeg.R"}, {B::rightFoot, "Foot.R"},
    {B::leftThumbMetacarpal, "Thumb.L"}, {B::leftThumbProximal, "Thumb2.L"},
    {B::leftIndexProximal, "Index.L"}, {B::leftIndexIntermediate, "Index2.L"},
    {B::leftMiddleProximal, "Middle1.L"}, {B::leftMiddleIntermediate, "Middle2.L"},
    {B::leftRingProximal, "Ring1.L"}, {B::leftRingIntermediate, "Ring2.L"},
    {B::rightThumbMetacarpal, "Thumb.R"}, {B::rightThumbProximal, "Thumb2.R"},
    {B::rightIndexProximal, "Index.R"}, {B::rightIndexIntermediate, "Index2.R"},
    {B::rightMiddleProximal, "Middle1.R"}, {B::rightMiddleIntermediate, "Middle2.R"},
    {B::rightRingProximal, "Ring1.R"}, {B::rightRingIntermediate, "Ring2.R"},
};

enum class Side { None, Left, Right };

bool startsWith(std::string_view s, std::string_view p) { return s.size() > p.size() && s.substr(0, p.size()) == p; }
bool endsWith(std::string_view s, std::string_view p) {
  return s.size() > p.size() && s.substr(s.size() - p.size()) == p;
}

Side takeSide(std::string_view& s) {
  static constexpr std::string_view kLeftSuffix[] = {".L", "_L", ".l", "_l", " L", "-L", ".left", "_left"};
  static constexpr std::string_view kRightSuffix[] = {".R", "_R", ".r", "_r", " R", "-R", ".right", "_right"};
  static constexpr std::string_view kLeftPrefix[] = {"Left_", "left_", "Left", "left", "L_", "l_", "L.", "l."};
  static constexpr std::string_view kRightPrefix[] = {"Right_", "right_", "Right", "right", "R_", "r_", "R.", "r."};
  for (auto p : kLeftSuffix) if (endsWith(s, p)) { s.remove_suffix(p.size()); return Side::Left; }
  for (auto p : kRightSuffix) if (endsWith(s, p)) { s.remove_suffix(p.size()); return Side::Right; }
  for (auto p : kLeftPrefix) if (startsWith(s, p)) { s.remove_prefix(p.size()); return Side::Left; }
  for (auto p : kRightPrefix) if (startsWith(s, p)) { s.remove_prefix(p.size()); return Side::Right; }
  return Side::None;
}

std::string normalised(std::string_view s) {
  std::string out;
  for (char ch : s) {
    if (ch == '_' || ch == '.' || ch == ' ' || ch == '-') continue;
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
  }
  return out;
}

std::optional<B> fingerBone(std::string base, Side side) {
  if (side == Side::None) return std::nullopt;
  if (base.rfind("hand", 0) == 0) base = base.substr(4);
  for (const Finger& f : kFingers) {
    if (base.rfind(f.word, 0) != 0) continue;
    std::string rest = base.substr(f.word.size());
    if (rest.rfind("finger", 0) == 0) rest = rest.substr(6);
    if (!rest.empty() && rest[0] == '0') rest = rest.substr(1);
    int step = -1;
    if (rest == "1" || rest == "metacarpal" || rest == "proximal") step = 0;
    if (rest == "2" || rest == "intermediate") step = 1;
    if (rest == "3" || rest == "distal") step = 2;
    if (f.word == "thumb") {
      if (rest == "metacarpal") step = 0;
      else if (rest == "proximal") step = 1;
    }
    if (step < 0) return std::nullopt;
    const B first = side == Side::Left ? f.left1 : f.right1;
    return humanBoneAt(static_cast<int>(first) + step);
  }
  return std::nullopt;
}

// Candidates for by-name binding: skin joints when the file has skins, else mesh-less nodes.
std::vector<bool> candidates(const Character& c) {
  std::vector<bool> ok(c.joints.size(), false);
  bool any_skin = false;
  for (const Skin& s : c.skins) {
    for (int j : s.joints) {
      ok[static_cast<size_t>(j)] = true;
      any_skin = true;
    }
  }
  if (!any_skin) {
    for (size_t i = 0; i < c.joints.size(); ++i) ok[i] = c.joints[i].mesh < 0;
  }
  return ok;
}

int findCandidate(const Character& c, const std::vector<bool>& ok, std::string_view name) {
  for (size_t i = 0; i < c.joints.size(); ++i) {
    if (ok[i] && c.joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

std::optional<HumanBone> humanBoneForNodeName(std::string_view name) {
  if (auto colon = name.find_last_of(":|"); colon != std::string_view::npos) name.remove_prefix(colon + 1);
  if (auto exact = humanBoneFromName(name)) return exact;
  const Side side = takeSide(name);
  const std::string base = normalised(name);
  for (const Alias& a : kAliases) {
    if (base != a.base) continue;
    if (a.sided != (side != Side::None)) return std::nullopt;
    return side == Side::Right ? a.right : a.left;
  }
  return fingerBone(base, side);
}

void mapHumanoidByName(Character& c) {
  c.humanoid.fill(-1);
  const std::vector<bool> ok = candidates(c);
  size_t profile_hits = 0;
  for (const auto& [bone, node] : kRobotExpressive) profile_hits += findCandidate(c, ok, node) >= 0 ? 1 : 0;
  bool any = false;
  if (profile_hits * 10 >= std::size(kRobotExpressive) * 8) {
    for (const auto& [bone, node] : kRobotExpressive) {
      const int j = findCandidate(c, ok, node);
      c.humanoid[static_cast<size_t>(bone)] = j;
      any = any || j >= 0;
    }
  } else {
    for (size_t i = 0; i < c.joints.size(); ++i) {
      if (!ok[i]) continue;
      const auto bone = humanBoneForNodeName(c.joints[i].name);
      if (!bone || c.humanoid[static_cast<size_t>(*bone)] >= 0) continue;
      c.humanoid[static_cast<size_t>(*bone)] = static_cast<int>(i);
      any = true;
    }
  }
  c.humanoid_source = any ? HumanoidSource::ByName : HumanoidSource::None;
}

Status applyHumanoidMapping(Character& c, std::string_view text) {
  const nlohmann::json doc = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) {
    return CharacterError{ErrorCode::BadMapping, "mapping file is not a JSON object {\"VRM_NAME\":\"node name\"}"};
  }
  std::array<int, kHumanBoneCount> next = c.humanoid;
  const std::vector<bool> ok = candidates(c);
  std::vector<bool> any_node(c.joints.size(), true);
  for (const auto& [key, value] : doc.items()) {
    const auto bone = humanBoneFromName(key);
    if (!bone) return CharacterError{ErrorCode::BadMapping, "'" + key + "' is not a VRM 1.0 humanoid bone"};
    if (!value.is_string()) return CharacterError{ErrorCode::BadMapping, "value of '" + key + "' is not a string"};
    const std::string node = value.get<std::string>();
    int j = findCandidate(c, ok, node);
    if (j < 0) j = findCandidate(c, any_node, node);
    if (j < 0) return CharacterError{ErrorCode::BadMapping, "no node named '" + node + "' (for " + key + ")"};
    next[static_cast<size_t>(*bone)] = j;
  }
  c.humanoid = next;
  c.humanoid_source = HumanoidSource::MappingFile;
  return Ok{};
}

Status loadHumanoidMapping(Character& c, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return CharacterError{ErrorCode::FileNotReadable, "cannot open mapping file " + path};
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return applyHumanoidMapping(c, text);
}

}  // namespace anima::character
