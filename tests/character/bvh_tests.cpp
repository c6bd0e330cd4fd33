// BVH export: hierarchy with rest offsets, ZYX channels in degrees, frames that reproduce the
// animation's local rotations and the hips translation.

#include <doctest/doctest.h>

#include <sstream>

#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/euler_angles.hpp>

#include "character/bvh_writer.h"
#include "character/default_character.h"
#include "character/gltf_reader.h"
#include "test_animation.h"
#include "test_util.h"

using namespace anima::character;
using namespace anima::character::test;

namespace {

struct ParsedBvh {
  std::vector<std::string> joints;        // in channel order
  std::vector<glm::vec3> offsets;
  size_t frames = 0;
  double frame_time = 0;
  std::vector<std::vector<double>> motion;
};

ParsedBvh parse(const std::string& text) {
  ParsedBvh b;
  std::istringstream in(text);
  std::string word;
  bool end_site = false;
  while (in >> word) {
    if (word == "ROOT" || word == "JOINT") {
      std::string name;
      in >> name;
      b.joints.push_back(name);
    } else if (word == "End") {
      end_site = true;
    } else if (word == "OFFSET") {
      glm::vec3 o;
      in >> o.x >> o.y >> o.z;
      if (!end_site) b.offsets.push_back(o);
      end_site = false;
    } else if (word == "Frames:") {
      in >> b.frames;
    } else if (word == "Time:") {
      in >> b.frame_time;
      std::string line;
      std::getline(in, line);
      while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::vector<double> v;
        double x;
        while (ls >> x) v.push_back(x);
        if (!v.empty()) b.motion.push_back(v);
      }
    }
  }
  return b;
}

glm::quat fromZyxDegrees(double z, double y, double x) {
  const glm::mat4 m = glm::eulerAngleZYX(static_cast<float>(glm::radians(z)), static_cast<float>(glm::radians(y)),
                                         static_cast<float>(glm::radians(x)));
  return glm::quat_cast(glm::mat3(m));
}

}  // namespace

TEST_SUITE("character") {

TEST_CASE("bvhOfTheDefaultCharacterReproducesItsLocalRotations") {
  const Character& c = defaultCharacter();
  const Animation a = testAnimation(c, 2.0, 30.0);
  const auto text = writeBvh(c, a);
  REQUIRE(text.ok());
  CHECK(text.value().find("CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation") != std::string::npos);
  const ParsedBvh b = parse(text.value());
  REQUIRE(b.joints.size() == 55);
  CHECK(b.joints[0] == "hips");
  CHECK(b.frames == 61);
  CHECK(b.frame_time == doctest::Approx(1.0 / 30.0).epsilon(1e-5));
  REQUIRE(b.motion.size() == 61);
  double worst = 0;
  for (size_t f = 0; f < b.frames; f += 7) {
    const auto& v = b.motion[f];
    REQUIRE(v.size() == 6 + 3 * 54);
    CHECK(glm::length(glm::vec3(v[0], v[1], v[2]) - a.translations[f]) < 1e-5f);
    for (size_t k = 0; k < b.joints.size(); ++k) {
      const int joint = findJoint(c, b.joints[k]);
      REQUIRE(joint >= 0);
      CHECK(glm::length(b.offsets[k] - c.joints[static_cast<size_t>(joint)].translation) < 1e-5f);
      const size_t at = 3 + 3 * k;
      const glm::quat q = fromZyxDegrees(v[at], v[at + 1], v[at + 2]);
      const auto slot = std::find(a.joints.begin(), a.joints.end(), joint) - a.joints.begin();
      const glm::quat expect = a.rotations[f * a.joints.size() + static_cast<size_t>(slot)];
      const glm::quat e = glm::dot(q, expect) < 0.0f ? -expect : expect;
      worst = std::max(worst, static_cast<double>(glm::length(glm::vec4(q.x - e.x, q.y - e.y, q.z - e.z, q.w - e.w))));
    }
  }
  CHECK(worst < 1e-5);  // six decimals of a degree
}

TEST_CASE("bvhOfRobotExpressiveStartsAtItsHipsAndSkipsMeshNodes") {
  const auto r = loadCharacter(robotPath());
  REQUIRE(r.ok());
  const Animation a = testAnimation(r.value(), 0.5, 10.0);
  const auto text = writeBvh(r.value(), a);
  REQUIRE(text.ok());
  const ParsedBvh b = parse(text.value());
  CHECK(b.joints[0] == "Body");
  for (const std::string& n : b.joints) {
    const int j = findJoint(r.value(), n);
    CHECK(j >= 0);
  }
  CHECK(b.motion.size() == 6);
  CHECK(b.motion[0].size() == 3 + 3 * b.joints.size());
  CHECK(writeBvhFile(r.value(), a, tempPath("robot.bvh")).ok());
}

}  // TEST_SUITE
