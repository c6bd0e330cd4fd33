#pragma once
// Helpers shared by the character tests: file bytes, a tiny hand-built skinned glTF (as JSON
// with an embedded buffer) that tests corrupt one field at a time, and temp paths.

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace anima::character::test {

inline std::vector<uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline std::string robotPath() { return std::string(ANIMA_TEST_DATA) + "/assets/RobotExpressive.glb"; }

inline std::string tempPath(const std::string& name) {
  return std::string(ANIMA_BINARY_DIR) + "/character_test_" + name;
}

inline void writeBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

inline std::string base64(const std::vector<uint8_t>& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t v = (uint32_t{in[i]} << 16) | (uint32_t{in[i + 1]} << 8) | in[i + 2];
    for (int s = 18; s >= 0; s -= 6) out.push_back(k[(v >> s) & 63]);
  }
  if (i + 1 == in.size()) {
    const uint32_t v = uint32_t{in[i]} << 16;
    out += {k[(v >> 18) & 63], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const uint32_t v = (uint32_t{in[i]} << 16) | (uint32_t{in[i + 1]} << 8);
    out += {k[(v >> 18) & 63], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

template <class T>
void append(std::vector<uint8_t>& buf, const T* data, size_t n) {
  const auto* p = reinterpret_cast<const uint8_t*>(data);
  buf.insert(buf.end(), p, p + n * sizeof(T));
}

// One skinned triangle, 2 joints ("Hips" -> "Spine"), one morph target "jawOpen".
// Buffer layout: positions 0..36, joints 36..48, weights 48..96, IBM 96..224, morph 224..260.
inline nlohmann::json tinySkinnedGltf(uint8_t joint_of_vertex2 = 1) {
  std::vector<uint8_t> buf;
  const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint8_t joints[] = {0, 0, 0, 0, 1, 0, 0, 0, joint_of_vertex2, 0, 0, 0};
  const float weights[] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  float ibm[32] = {};
  for (int m = 0; m < 2; ++m)
    for (int d = 0; d < 4; ++d) ibm[m * 16 + d * 5] = 1.0f;
  ibm[16 + 13] = -1.0f;  // joint 1 sits at y = 1
  const float morph[] = {0, -0.01f, 0, 0, 0, 0, 0, 0, 0};
  append(buf, pos, 9);
  append(buf, joints, 12);
  append(buf, weights, 12);
  append(buf, ibm, 32);
  append(buf, morph, 9);
  nlohmann::json j;
  j["asset"] = {{"version", "2.0"}};
  j["scene"] = 0;
  j["scenes"] = {{{"nodes", {0, 2}}}};
  j["nodes"] = {{{"name", "Hips"}, {"children", {1}}},
                {{"name", "Spine"}, {"translation", {0, 1, 0}}},
                {{"name", "Body"}, {"mesh", 0}, {"skin", 0}}};
  j["skins"] = {{{"joints", {0, 1}}, {"inverseBindMatrices", 3}}};
  j["meshes"] = {{{"name", "M"},
                  {"primitives", {{{"attributes", {{"POSITION", 0}, {"JOINTS_0", 1}, {"WEIGHTS_0", 2}}},
                                   {"targets", {{{"POSITION", 4}}}}}}},
                  {"extras", {{"targetNames", {"jawOpen"}}}}}};
  j["accessors"] = {
      {{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}, {"min", {0, 0, 0}}, {"max", {1, 1, 0}}},
      {{"bufferView", 1}, {"componentType", 5121}, {"count", 3}, {"type", "VEC4"}},
      {{"bufferView", 2}, {"componentType", 5126}, {"count", 3}, {"type", "VEC4"}},
      {{"bufferView", 3}, {"componentType", 5126}, {"count", 2}, {"type", "MAT4"}},
      {{"bufferView", 4}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}, {"min", {0, -0.01, 0}}, {"max", {0, 0, 0}}}};
  j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
                      {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 12}},
                      {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 48}},
                      {{"buffer", 0}, {"byteOffset", 96}, {"byteLength", 128}},
                      {{"buffer", 0}, {"byteOffset", 224}, {"byteLength", 36}}};
  j["buffers"] = {{{"byteLength", buf.size()}, {"uri", "data:application/octet-stream;base64," + base64(buf)}}};
  return j;
}

inline std::vector<uint8_t> bytesOf(const nlohmann::json& j) {
  const std::string s = j.dump();
  return {s.begin(), s.end()};
}

}  // namespace anima::character::test
