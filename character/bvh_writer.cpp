// BVH writing (Biovision BVH as documented by M. Meredith & S. Maddock, "Motion capture file
// formats explained", 2001): ZYX Euler channels, degrees.

#include "character/bvh_writer.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/euler_angles.hpp>

namespace anima::character {
namespace {

std::string bvhName(const std::string& name) {
  std::string out;
  for (char ch : name) out.push_back(ch == ' ' || ch == '\t' || ch == '{' || ch == '}' ? '_' : ch);
  return out.empty() ? "joint" : out;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", std::abs(v) < 5e-7 ? 0.0 : v);
  return buf;
}

struct Tree {
  std::vector<std::vector<int>> children;
  std::vector<int> order;  // joints in BVH (depth-first) order
};

Tree buildTree(const Character& c, int root) {
  Tree t;
  t.children.resize(c.joints.size());
  for (size_t j = 0; j < c.joints.size(); ++j) {
    const int p = c.joints[j].parent;
    if (p >= 0 && c.joints[j].mesh < 0) t.children[static_cast<size_t>(p)].push_back(static_cast<int>(j));
  }
  std::vector<int> stack = {root};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    t.order.push_back(j);
    const auto& ch = t.children[static_cast<size_t>(j)];
    for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
  }
  return t;
}

void writeJoint(const Character& c, const Tree& t, int j, int depth, std::string& out) {
  const std::string pad(static_cast<size_t>(depth) * 2, ' ');
  const Joint& joint = c.joints[static_cast<size_t>(j)];
  out += pad + (depth == 0 ? "ROOT " : "JOINT ") + bvhName(joint.name) + "\n" + pad + "{\n";
  const glm::vec3 o = joint.translation;
  out += pad + "  OFFSET " + num(o.x) + " " + num(o.y) + " " + num(o.z) + "\n";
  out += pad + (depth == 0 ? "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                           : "  CHANNELS 3 Zrotation Yrotation Xrotation\n");
  const auto& ch = t.children[static_cast<size_t>(j)];
  if (ch.empty()) {
    out += pad + "  End Site\n" + pad + "  {\n" + pad + "    OFFSET 0.000000 0.000000 0.000000\n" + pad + "  }\n";
  }
  for (int k : ch) writeJoint(c, t, k, depth + 1, out);
  out += pad + "}\n";
}

}  // namespace

Result<std::string> writeBvh(const Character& c, const Animation& a) {
  if (Status st = validateAnimation(c, a); !st) return st.error();
  int root = c.bone(HumanBone::hips);
  if (root < 0) {
    for (size_t j = 0; j < c.joints.size() && root < 0; ++j) {
      if (c.joints[j].parent < 0 && c.joints[j].mesh < 0) root = static_cast<int>(j);
    }
  }
  if (root < 0) return CharacterError{ErrorCode::BadAnimation, "character has no skeleton to export"};
  const Tree t = buildTree(c, root);
  std::string out = "HIERARCHY\n";
  writeJoint(c, t, root, 0, out);
  out += "MOTION\nFrames: " + std::to_string(a.frames) + "\n";
  out += "Frame Time: " + num(1.0 / a.fps) + "\n";
  std::vector<int> slot(c.joints.size(), -1);
  for (size_t k = 0; k < a.joints.size(); ++k) slot[static_cast<size_t>(a.joints[k])] = static_cast<int>(k);
  const size_t nj = a.joints.size();
  for (size_t f = 0; f < a.frames; ++f) {
    std::string line;
    for (int j : t.order) {
      const Joint& joint = c.joints[static_cast<size_t>(j)];
      if (j == root) {
        const glm::vec3 p = a.translation_joint == root ? a.translations[f] : joint.translation;
        line += num(p.x) + " " + num(p.y) + " " + num(p.z) + " ";
      }
      const int s = slot[static_cast<size_t>(j)];
      const glm::quat q = s >= 0 ? a.rotations[f * nj + static_cast<size_t>(s)] : joint.rotation;
      float z = 0, y = 0, x = 0;
      glm::extractEulerAngleZYX(glm::mat4_cast(glm::normalize(q)), z, y, x);
      line += num(glm::degrees(z)) + " " + num(glm::degrees(y)) + " " + num(glm::degrees(x)) + " ";
    }
    line.back() = '\n';
    out += line;
  }
  return out;
}

Status writeBvhFile(const Character& c, const Animation& a, const std::string& path) {
  auto text = writeBvh(c, a);
  if (!text) return text.error();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return CharacterError{ErrorCode::WriteFailed, "cannot open " + path + " for writing"};
  out << text.value();
  if (!out) return CharacterError{ErrorCode::WriteFailed, "cannot write " + path};
  return Ok{};
}

}  // namespace anima::character
