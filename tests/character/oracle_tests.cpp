// Oracles we did not write: the Khronos glTF validator and three.js (GLTFLoader + AnimationMixer
// in Node) on what we write. These need tests/js/node_modules (scripts/setup.sh runs npm ci);
// without it they fail with a message saying so, never skip.

#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>

#include "character/default_character.h"
#include "character/gltf_reader.h"
#include "character/gltf_writer.h"
#include "test_animation.h"
#include "test_util.h"

using namespace anima::character;
using namespace anima::character::test;

namespace {

const std::string kJs = std::string(ANIMA_SOURCE_DIR) + "/tests/js";

void requireNodeModules() {
  for (const char* pkg : {"gltf-validator", "three"}) {
    REQUIRE_MESSAGE(std::filesystem::exists(kJs + "/node_modules/" + pkg),
                    "tests/js/node_modules/" << pkg << " is missing: run scripts/setup.sh (npm ci in tests/js)");
  }
}

// Runs a command, returns its stdout; out_status is the exit status.
std::string run(const std::string& cmd, int& out_status) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE_MESSAGE(p != nullptr, "cannot run " << cmd);
  char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = pclose(p);
  out_status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

nlohmann::json validate(const std::string& path) {
  requireNodeModules();
  int status = 0;
  const std::string out = run("node " + kJs + "/validate.mjs '" + path + "'", status);
  INFO(out);
  REQUIRE(status != 2);
  const auto j = nlohmann::json::parse(out, nullptr, false);
  REQUIRE_FALSE(j.is_discarded());
  for (const auto& m : j["messages"]) {
    if (m["severity"] == 0) MESSAGE(m["code"].get<std::string>() << " " << m["pointer"].get<std::string>() << " " << m["message"].get<std::string>());
  }
  return j;
}

std::string writeTemp(const std::string& name, const Character& c, const Animation* a) {
  const std::string path = tempPath(name);
  const Status st = writeGlbFile(c, a, path);
  REQUIRE_MESSAGE(st.ok(), (st.ok() ? "" : st.error().message));
  return path;
}

// Largest differences between three.js and our sampling at the given times.
struct Agreement {
  double rotation = 0, translation = 0, weight = 0;
  size_t compared_rotations = 0, compared_weights = 0;
};

Agreement compareWithThree(const Character& c, const Animation& a, const std::string& path,
                           const std::vector<double>& times) {
  requireNodeModules();
  std::string cmd = "node " + kJs + "/three_sample.mjs '" + path + "'";
  for (double t : times) cmd += " " + std::to_string(t);
  int status = 0;
  const std::string out = run(cmd, status);
  REQUIRE_MESSAGE(status == 0, out);
  const auto j = nlohmann::json::parse(out, nullptr, false);
  REQUIRE_FALSE(j.is_discarded());
  CHECK(j["duration"].get<double>() == doctest::Approx(a.timeOf(a.frames - 1)).epsilon(1e-6));
  Agreement g;
  for (size_t i = 0; i < times.size(); ++i) {
    const auto& s = j["samples"][i];
    std::vector<glm::quat> rot;
    glm::vec3 tr;
    std::vector<std::vector<float>> w;
    sampleAnimation(a, c, times[i], rot, tr, w);
    for (size_t k = 0; k < a.joints.size(); ++k) {
      const auto& q = s["rotations"][std::to_string(a.joints[k])];
      REQUIRE(q.size() == 4);
      const glm::quat theirs(q[3].get<float>(), q[0].get<float>(), q[1].get<float>(), q[2].get<float>());
      // q and -q are the same rotation.
      const double d = std::min(glm::length(glm::vec4(theirs.x - rot[k].x, theirs.y - rot[k].y, theirs.z - rot[k].z, theirs.w - rot[k].w)),
                                glm::length(glm::vec4(theirs.x + rot[k].x, theirs.y + rot[k].y, theirs.z + rot[k].z, theirs.w + rot[k].w)));
      g.rotation = std::max(g.rotation, d);
      ++g.compared_rotations;
    }
    if (a.translation_joint >= 0) {
      const auto& p = s["translations"][std::to_string(a.translation_joint)];
      g.translation = std::max(g.translation, static_cast<double>(glm::length(glm::vec3(p[0], p[1], p[2]) - tr)));
    }
    for (size_t m = 0; m < a.morphs.size(); ++m) {
      for (size_t node = 0; node < c.joints.size(); ++node) {
        if (c.joints[node].mesh != a.morphs[m].mesh) continue;
        const auto& ws = s["weights"][std::to_string(node)];
        REQUIRE(ws.size() == w[m].size());
        for (size_t t = 0; t < w[m].size(); ++t) {
          g.weight = std::max(g.weight, std::abs(ws[t].get<double>() - w[m][t]));
          ++g.compared_weights;
        }
      }
    }
  }
  return g;
}

const std::vector<double> kTimes = {0.0, 0.0123, 1.0 / 30.0, 0.37, 0.5, 1.0, 1.2345, 1.55, 1.999, 2.0};

}  // namespace

TEST_SUITE("character") {

TEST_CASE("khronosValidatorFindsNoErrorsInTheAnimatedDefaultCharacter") {
  const Animation anim = testAnimation(defaultCharacter(), 2.0, 30.0);
  const auto j = validate(writeTemp("default_anim.glb", defaultCharacter(), &anim));
  CHECK(j["errors"] == 0);
  MESSAGE("default character + 2 s animation: " << j["errors"] << " errors, " << j["warnings"] << " warnings, "
                                                << j["infos"] << " infos, " << j["hints"] << " hints");
  CHECK(j["warnings"] == 0);
}

TEST_CASE("khronosValidatorFindsNoErrorsInTheRobotExpressiveRoundTrip") {
  const auto r = loadCharacter(robotPath());
  REQUIRE(r.ok());
  const Animation anim = testAnimation(r.value(), 2.0, 30.0);
  const auto plain = validate(writeTemp("robot_roundtrip.glb", r.value(), nullptr));
  CHECK(plain["errors"] == 0);
  const auto animated = validate(writeTemp("robot_anim.glb", r.value(), &anim));
  CHECK(animated["errors"] == 0);
  // The asset's own skinned Hand meshes are children with transforms: NODE_SKINNED_MESH_NON_ROOT
  // and NODE_SKINNED_MESH_LOCAL_TRANSFORMS, twice each.
  CHECK(plain["warnings"] == 4);
  CHECK(animated["warnings"] == 4);
  MESSAGE("RobotExpressive round trip: " << plain["errors"] << " errors, " << plain["warnings"] << " warnings; animated: "
                                         << animated["errors"] << " errors, " << animated["warnings"] << " warnings");
}

TEST_CASE("threeJsSamplingAgreesWithOursOnTheDefaultCharacter") {
  const Character& c = defaultCharacter();
  const Animation anim = testAnimation(c, 2.0, 30.0);
  const Agreement g = compareWithThree(c, anim, writeTemp("default_three.glb", c, &anim), kTimes);
  MESSAGE("three.js vs ours, default: max |dq| " << g.rotation << " over " << g.compared_rotations << ", max |dt| "
                                                 << g.translation << ", max |dw| " << g.weight << " over " << g.compared_weights);
  CHECK(g.compared_rotations == 55 * kTimes.size());
  CHECK(g.compared_weights == 67 * kTimes.size());
  CHECK(g.rotation < 1e-4);
  CHECK(g.translation < 1e-4);
  CHECK(g.weight < 1e-4);
}

TEST_CASE("threeJsSamplingAgreesWithOursOnRobotExpressive") {
  const auto r = loadCharacter(robotPath());
  REQUIRE(r.ok());
  const Animation anim = testAnimation(r.value(), 2.0, 24.0);
  const Agreement g = compareWithThree(r.value(), anim, writeTemp("robot_three.glb", r.value(), &anim), kTimes);
  MESSAGE("three.js vs ours, RobotExpressive: max |dq| " << g.rotation << ", max |dt| " << g.translation
                                                         << ", max |dw| " << g.weight);
  CHECK(g.compared_rotations > 0);
  CHECK(g.compared_weights == 3 * kTimes.size());
  CHECK(g.rotation < 1e-4);
  CHECK(g.translation < 1e-4);
  CHECK(g.weight < 1e-4);
}

}  // TEST_SUITE
