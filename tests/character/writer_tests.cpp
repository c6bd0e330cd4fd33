// GLB writing: RobotExpressive round trip, animation layout (frame i at i/fps), validation of
// animation input, and the CLI command logic.

#include <doctest/doctest.h>

#include <cstdlib>
#include <sstream>
#include <sys/wait.h>

#include "character/character_command.h"
#include "character/character_report.h"
#include "character/default_character.h"
#include "character/gltf_reader.h"
#include "character/gltf_writer.h"
#include "character/humanoid_mapping.h"
#include "test_animation.h"
#include "test_util.h"

using namespace anima::character;
using namespace anima::character::test;

namespace {

nlohmann::json glbJson(const std::vector<uint8_t>& glb) {
  REQUIRE(glb.size() > 20);
  uint32_t len;
  std::memcpy(&len, glb.data() + 12, 4);
  return nlohmann::json::parse(glb.begin() + 20, glb.begin() + 20 + len);
}

int run(const std::vector<std::string>& args, std::string& out, std::string& err) {
  std::ostringstream o, e;
  const int code = runCharacterCommand(args, o, e);
  out = o.str();
  err = e.str();
  return code;
}

}  // namespace

TEST_SUITE("character") {

TEST_CASE("robotExpressiveRoundTripKeepsNodesMeshesSkinsAndMorphs") {
  const auto a = loadCharacter(robotPath());
  REQUIRE(a.ok());
  const auto glb = writeGlb(a.value());
  REQUIRE(glb.ok());
  const auto b = loadCharacterFromMemory(glb.value());
  REQUIRE_MESSAGE(b.ok(), (b.ok() ? "" : b.error().message));
  const Character& x = a.value();
  const Character& y = b.value();
  REQUIRE(x.joints.size() == y.joints.size());
  for (size_t i = 0; i < x.joints.size(); ++i) {
    CHECK(x.joints[i].name == y.joints[i].name);
    CHECK(x.joints[i].parent == y.joints[i].parent);
    CHECK(glm::length(x.joints[i].translation - y.joints[i].translation) < 1e-6f);
    CHECK(std::abs(glm::dot(x.joints[i].rotation, y.joints[i].rotation)) > 1.0f - 1e-6f);
  }
  REQUIRE(x.meshes.size() == y.meshes.size());
  for (size_t m = 0; m < x.meshes.size(); ++m) {
    CHECK(x.meshes[m].target_names == y.meshes[m].target_names);
    REQUIRE(x.meshes[m].primitives.size() == y.meshes[m].primitives.size());
    for (size_t p = 0; p < x.meshes[m].primitives.size(); ++p) {
      const Primitive& px = x.meshes[m].primitives[p];
      const Primitive& py = y.meshes[m].primitives[p];
      CHECK(px.positions == py.positions);
      CHECK(px.indices == py.indices);
      CHECK(px.targets.size() == py.targets.size());
      for (const auto& w : py.weights) CHECK(std::abs(w[0] + w[1] + w[2] + w[3] - 1.0f) < 1e-5f);
    }
  }
  CHECK(makeReport(x).bones == makeReport(y).bones);
  for (size_t s = 0; s < x.skins.size(); ++s) CHECK(x.skins[s].inverse_bind == y.skins[s].inverse_bind);
}

TEST_CASE("animationKeysSitAtFrameOverFpsFromClockZero") {
  const Character& c = defaultCharacter();
  const Animation anim = testAnimation(c, 2.0, 30.0);
  const auto glb = writeGlb(c, &anim);
  REQUIRE(glb.ok());
  const nlohmann::json j = glbJson(glb.value());
  REQUIRE(j["animations"].size() == 1);
  const auto& an = j["animations"][0];
  // 55 rotations + hips translation + weights on the head node.
  CHECK(an["channels"].size() == 55 + 1 + 1);
  const int input = an["samplers"][0]["input"];
  CHECK(j["accessors"][input]["count"] == 61);
  CHECK(j["accessors"][input]["min"][0] == 0.0);
  CHECK(j["accessors"][input]["max"][0].get<double>() == doctest::Approx(2.0));
  CHECK(j["meshes"][kDefaultHeadMesh]["extras"]["targetNames"].size() == 67);
  CHECK(j["extensionsUsed"][0] == "VRMC_vrm");
}

TEST_CASE("animationWithWrongSizesIsRejected") {
  const Character& c = defaultCharacter();
  Animation a = testAnimation(c, 0.5, 10.0);
  a.rotations.pop_back();
  auto r = writeGlb(c, &a);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == ErrorCode::BadAnimation);
  Animation b = testAnimation(c, 0.5, 10.0);
  b.joints[0] = 999;
  CHECK(writeGlb(c, &b).error().code == ErrorCode::BadAnimation);
  Animation d = testAnimation(c, 0.5, 10.0);
  d.fps = 0;
  CHECK(writeGlb(c, &d).error().code == ErrorCode::BadAnimation);
  Animation e = testAnimation(c, 0.5, 10.0);
  e.morphs[0].weights.push_back(0.0f);
  CHECK(writeGlb(c, &e).error().code == ErrorCode::BadAnimation);
}

TEST_CASE("ourSamplingInterpolatesBetweenFrames") {
  const Character& c = defaultCharacter();
  const Animation a = testAnimation(c, 1.0, 10.0);
  std::vector<glm::quat> r;
  glm::vec3 t;
  std::vector<std::vector<float>> w;
  sampleAnimation(a, c, 0.35, r, t, w);
  const size_t nj = a.joints.size();
  const glm::quat expect = glm::slerp(a.rotations[3 * nj], a.rotations[4 * nj], 0.5f);
  CHECK(std::abs(glm::dot(r[0], expect)) > 1.0f - 1e-6f);
  CHECK(w[0][0] == doctest::Approx(0.5f * (a.morphs[0].weights[3 * 67] + a.morphs[0].weights[4 * 67])));
  sampleAnimation(a, c, 5.0, r, t, w);  // clamps past the end
  CHECK(glm::length(t - a.translations.back()) < 1e-6f);
}

TEST_CASE("characterCommandPrintsTheJsonReport") {
  std::string out, err;
  CHECK(run({robotPath(), "--json"}, out, err) == 0);
  const auto j = nlohmann::json::parse(out);
  CHECK(j["bones"]["hips"] == "Body");
  CHECK(j["morphs"] == nlohmann::json({"Angry", "Surprised", "Sad"}));
  CHECK(j["missing"].size() > 0);
  CHECK(run({"--default", "--json"}, out, err) == 0);
  const auto d = nlohmann::json::parse(out);
  CHECK(d["bones"].size() == 55);
  CHECK(d["morphs"].size() == 67);
  CHECK(d["missing"].empty());
  CHECK(run({robotPath()}, out, err) == 0);
  CHECK(out.find("hips -> Body") != std::string::npos);
}

TEST_CASE("characterCommandWritesTheDefaultCharacter") {
  const std::string path = tempPath("default.glb");
  std::string out, err;
  CHECK(run({"--default", "-o", path}, out, err) == 0);
  CHECK(readBytes(path) == writeGlb(defaultCharacter()).value());
}

TEST_CASE("characterCommandReportsBadFilesAndUsage") {
  const std::string path = tempPath("empty.glb");
  writeBytes(path, {});
  std::string out, err;
  CHECK(run({path}, out, err) == 1);
  CHECK(err == path + ":1:1: error: empty file [GLTF_EMPTY_FILE]\n");
  CHECK(run({}, out, err) == 2);
  CHECK(run({"--default", robotPath()}, out, err) == 2);
  CHECK(run({"--bogus"}, out, err) == 2);
  CHECK(run({"--default", "-o"}, out, err) == 2);
}

TEST_CASE("mappingFileOverridesBonesAndRejectsUnknownNames") {
  auto r = loadCharacter(robotPath());
  REQUIRE(r.ok());
  Character c = r.value();
  REQUIRE(applyHumanoidMapping(c, R"({"hips":"Hips","leftHand":"Palm2.L"})").ok());
  CHECK(c.joints[static_cast<size_t>(c.bone(HumanBone::hips))].name == "Hips");
  CHECK(c.joints[static_cast<size_t>(c.bone(HumanBone::leftHand))].name == "Palm2.L");
  CHECK(c.humanoid_source == HumanoidSource::MappingFile);
  CHECK(applyHumanoidMapping(c, R"({"hipz":"Hips"})").error().code == ErrorCode::BadMapping);
  CHECK(applyHumanoidMapping(c, R"({"hips":"NoSuchNode"})").error().code == ErrorCode::BadMapping);
  CHECK(applyHumanoidMapping(c, R"(["hips"])").error().code == ErrorCode::BadMapping);
  CHECK(applyHumanoidMapping(c, R"({"hips":3})").error().code == ErrorCode::BadMapping);
  CHECK(applyHumanoidMapping(c, "{").error().code == ErrorCode::BadMapping);
}

TEST_CASE("commonRigNamesMapToVrmBones") {
  CHECK(humanBoneForNodeName("mixamorig:Hips") == HumanBone::hips);
  CHECK(humanBoneForNodeName("mixamorig:LeftForeArm") == HumanBone::leftLowerArm);
  CHECK(humanBoneForNodeName("mixamorig:RightUpLeg") == HumanBone::rightUpperLeg);
  CHECK(humanBoneForNodeName("mixamorig:LeftHandThumb1") == HumanBone::leftThumbMetacarpal);
  CHECK(humanBoneForNodeName("mixamorig:RightHandPinky3") == HumanBone::rightLittleDistal);
  CHECK(humanBoneForNodeName("mixamorig:Spine2") == HumanBone::upperChest);
  CHECK(humanBoneForNodeName("upper_arm.L") == HumanBone::leftUpperArm);
  CHECK(humanBoneForNodeName("thigh_R") == HumanBone::rightUpperLeg);
  CHECK(humanBoneForNodeName("LeftToeBase") == HumanBone::leftToes);
  CHECK(humanBoneForNodeName("l_hand") == HumanBone::leftHand);
  CHECK(humanBoneForNodeName("R_Shoulder") == HumanBone::rightShoulder);
  CHECK(humanBoneForNodeName("leftIndexIntermediate") == HumanBone::leftIndexIntermediate);
  CHECK_FALSE(humanBoneForNodeName("Foot.L_end").has_value());
  CHECK_FALSE(humanBoneForNodeName("Arm").has_value());  // sided bone without a side
}

TEST_CASE("vrm0HumanoidAndBlendShapesAreRead") {
  auto j = tinySkinnedGltf();
  j["extensionsUsed"] = {"VRM"};
  j["extensions"]["VRM"] = {
      {"humanoid", {{"humanBones", {{{"bone", "hips"}, {"node", 1}}, {{"bone", "leftThumbIntermediate"}, {"node", 0}}}}}},
      {"blendShapeMaster",
       {{"blendShapeGroups", {{{"name", "A"}, {"presetName", "a"}, {"binds", {{{"mesh", 0}, {"index", 0}, {"weight", 50}}}}}}}}}};
  const auto r = loadCharacterFromMemory(bytesOf(j));
  REQUIRE(r.ok());
  const Character& c = r.value();
  CHECK(c.humanoid_source == HumanoidSource::Vrm0);
  CHECK(c.bone(HumanBone::hips) == 1);
  CHECK(c.bone(HumanBone::leftThumbProximal) == 0);  // 0.x Intermediate is 1.0 Proximal
  REQUIRE(c.expressions.size() == 1);
  CHECK(c.expressions[0].name == "aa");
  CHECK(c.expressions[0].binds[0].weight01 == doctest::Approx(0.5f));
}

}  // TEST_SUITE

TEST_SUITE("character") {

TEST_CASE("eightInfluencesRoundTripThroughJoints1AndWeights1") {
  Character c = loadCharacterFromMemory(bytesOf(tinySkinnedGltf())).value();
  Primitive& p = c.meshes[0].primitives[0];
  p.influences = 8;
  for (size_t v = 0; v < p.positions.size(); ++v) {
    p.joints[v] = {0, 1, 0, 0, 0, 0, 1, 0};
    p.weights[v] = {0.25f, 0.25f, 0.0f, 0.0f, 0.0f, 0.0f, 0.5f, 0.0f};
  }
  const auto glb = writeGlb(c);
  REQUIRE(glb.ok());
  const nlohmann::json j = glbJson(glb.value());
  CHECK(j["meshes"][0]["primitives"][0]["attributes"].contains("JOINTS_1"));
  CHECK(j["meshes"][0]["primitives"][0]["attributes"].contains("WEIGHTS_1"));
  const auto back = loadCharacterFromMemory(glb.value());
  REQUIRE(back.ok());
  const Primitive& q = back.value().meshes[0].primitives[0];
  CHECK(q.influences == 8);
  CHECK(q.joints[1][6] == 1);
  CHECK(q.weights[1][6] == doctest::Approx(0.5f));
  CHECK(q.weights[1][0] == doctest::Approx(0.25f));
}

TEST_CASE("animaExecutableExitCodesFollowTheContract") {
  const std::string cli = ANIMA_CLI;
  const std::string empty = tempPath("cli_empty.glb");
  writeBytes(empty, {});
  const std::string err = tempPath("cli_err.txt");
  auto status = [](const std::string& cmd) {
    const int st = std::system(cmd.c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  };
  CHECK(status(cli + " character --default --json > /dev/null") == 0);
  CHECK(status(cli + " character '" + robotPath() + "' --json > /dev/null") == 0);
  CHECK(status(cli + " character '" + empty + "' 2> '" + err + "'") == 1);
  const auto text = readBytes(err);
  CHECK(std::string(text.begin(), text.end()) == empty + ":1:1: error: empty file [GLTF_EMPTY_FILE]\n");
  CHECK(status(cli + " character 2> /dev/null") == 2);
  const std::string out = tempPath("cli_default.glb");
  CHECK(status(cli + " character --default -o '" + out + "'") == 0);
  CHECK(readBytes(out) == writeGlb(defaultCharacter()).value());
}

}  // TEST_SUITE
