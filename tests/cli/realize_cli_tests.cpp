// `anima realize` from the command line (DESIGN.md, CLI and Realized output): where files go,
// what it prints, how it fails, and an oracle we did not write: three.js (GLTFLoader +
// AnimationMixer in Node, tests/js/realize_oracle.mjs) plays the GLB and must see, frame by
// frame, what the timeline JSON says; the Khronos validator must find no error.
//
// The oracle needs tests/js/node_modules (scripts/setup.sh runs npm ci there; CI runs it). Without
// them the oracle cases say so and pass without checking anything.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "cli/harness.h"

namespace fs = std::filesystem;
using anima::test::readAll;
using anima::test::RunResult;
using anima::test::runAnima;

namespace {

const std::string kSource = ANIMA_SOURCE_DIR;
const std::string kJs = kSource + "/tests/js";

// A fresh, empty folder for one test case under the build tree.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(ANIMA_BINARY_DIR) / "realize_cli" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  REQUIRE(static_cast<bool>(out));
}

std::string bml(const std::string& body, const std::string& id = "bml1") {
  return "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"" + id + "\" characterId=\"anima\">\n" + body +
         "\n</bml>\n";
}

// Gesture, speech, gaze and a nod in one block: every channel group of the body and the face.
const std::string kTalk = bml(R"(  <speech id="s1"><text>Welcome to <sync id="w1"/>my humble abode.</text></speech>
  <gesture id="g1" lexeme="BEAT" stroke="s1:w1"/>
  <head id="h1" lexeme="NOD" repetition="2" stroke="s1:w1"/>
  <gaze id="z1" target="left" ready="0.4" relax="s1:end"/>)");

// The one line realize prints on stdout.
struct Summary {
  bool parsed = false;
  std::string out;
  double duration_s = 0.0, fps = 0.0;
  int frames = 0, realized = 0, warnings = 0;
};

Summary summaryOf(const std::string& stdout_text) {
  static const std::regex line(R"(^(.+): ([0-9]+\.[0-9]{2}) s, ([0-9]+) frames at ([0-9.]+) fps, ([0-9]+) behaviours realized, ([0-9]+) warnings\n$)");
  Summary s;
  std::smatch m;
  if (!std::regex_match(stdout_text, m, line)) return s;
  s.parsed = true;
  s.out = m[1];
  s.duration_s = std::stod(m[2]);
  s.frames = std::stoi(m[3]);
  s.fps = std::stod(m[4]);
  s.realized = std::stoi(m[5]);
  s.warnings = std::stoi(m[6]);
  return s;
}

nlohmann::json readJson(const fs::path& path) {
  auto j = nlohmann::json::parse(readAll(path.string()), nullptr, false);
  REQUIRE_MESSAGE(!j.is_discarded(), path.string() << " is not JSON");
  return j;
}

size_t timelineFrames(const nlohmann::json& timeline) { return timeline["bones"]["hips"]["rotation"].size(); }

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) v.push_back(l);
  return v;
}

bool nodeModulesPresent() {
  for (const char* pkg : {"gltf-validator", "three"}) {
    if (!fs::exists(kJs + "/node_modules/" + pkg)) {
      MESSAGE("oracle not run: tests/js/node_modules/" << pkg << " is missing (run scripts/setup.sh)");
      return false;
    }
  }
  return true;
}

RunResult runShell(const std::string& cmd) {
  RunResult r;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE_MESSAGE(p != nullptr, "cannot run " << cmd);
  char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// Runs the three.js oracle on a GLB and its timeline; bones_json maps VRM names to node names
// (`anima character --json`), empty for the GLB's own VRMC_vrm. Checks it passed.
void checkOracle(const fs::path& glb, const fs::path& timeline, const fs::path& bones_json = {}) {
  std::string cmd = "node '" + kJs + "/realize_oracle.mjs' '" + glb.string() + "' '" + timeline.string() + "'";
  if (!bones_json.empty()) cmd += " '" + bones_json.string() + "'";
  const RunResult r = runShell(cmd + " 2>&1");
  INFO(glb.filename().string() << ": " << r.out);
  REQUIRE(r.status != 2);
  const auto j = nlohmann::json::parse(r.out, nullptr, false);
  REQUIRE_FALSE(j.is_discarded());
  MESSAGE(glb.filename().string() << ": three.js vs timeline over " << j["frames"] << " frames, " << j["bones"]
                                  << " bones, " << j["morphs"] << " morphs: max |dq| " << j["max_rotation"] << ", max |dt| "
                                  << j["max_translation"] << ", max |dw| " << j["max_weight"] << "; validator "
                                  << j["validator"]["errors"] << " errors, " << j["validator"]["warnings"] << " warnings");
  CHECK(j["ok"] == true);
  CHECK(r.status == 0);
  CHECK(j["validator"]["errors"] == 0);
  CHECK(j["frames"].get<int>() > 1);
  CHECK(j["bones"].get<int>() > 0);
  CHECK(j["max_rotation"].get<double>() < 1e-4);
  CHECK(j["max_weight"].get<double>() < 1e-4);
}

// Realizes `input` (relative to dir) into dir/NAME.glb and dir/NAME.timeline.json.
RunResult realizeWithTimeline(const fs::path& dir, const std::string& input, const std::string& name,
                              const std::string& extra = "") {
  const std::string glb = (dir / (name + ".glb")).string(), timeline = (dir / (name + ".timeline.json")).string();
  return runAnima("realize " + extra + " -o '" + glb + "' --timeline '" + timeline + "' '" + input + "'", dir.string());
}

const char* kNewLexeme = R"({"anima": "gestures/1",
  "gestures": {
    "FLOURISH": {"hands": "RIGHT", "description": "a raised hand flourish",
      "ready":  {"upper": [-0.8, -0.2, 0.5], "elbow": 90, "supination": 60, "wrist": [0, 0], "shape": "OPEN"},
      "stroke": [{"upper": [-0.9, 0.3, 0.3], "elbow": 40, "supination": 90, "wrist": [-20, 0], "shape": "OPEN"}], "peak": 0}}}
)";

// BEAT again, with the arm thrown up: a user file replaces the built-in lexeme.
const char* kRaisedBeat = R"({"anima": "gestures/1",
  "gestures": {
    "BEAT": {"hands": "RIGHT", "description": "a beat with the arm up",
      "ready":  {"upper": [-0.3, 0.9, 0.3], "elbow": 20, "supination": 35, "wrist": [0, 0], "shape": "OPEN"},
      "stroke": [{"upper": [-0.3, 0.95, 0.1], "elbow": 10, "supination": 35, "wrist": [0, 0], "shape": "OPEN"}], "peak": 0}}}
)";

// The largest component difference between two frames' rotations of a bone.
double rotationChange(const nlohmann::json& a, const nlohmann::json& b, const std::string& bone) {
  const auto& ra = a["bones"][bone]["rotation"];
  const auto& rb = b["bones"][bone]["rotation"];
  double d = 0.0;
  for (size_t f = 0; f < std::min(ra.size(), rb.size()); ++f)
    for (size_t k = 0; k < 4; ++k) d = std::max(d, std::abs(ra[f][k].get<double>() - rb[f][k].get<double>()));
  return d;
}

}  // namespace

TEST_SUITE("cli") {

TEST_CASE("realize oracle: three.js plays what the timeline says for gesture, speech, gaze and nod") {
  const fs::path dir = scratch("oracle_talk");
  writeFile(dir / "talk.bml", kTalk);
  const RunResult r = realizeWithTimeline(dir, "talk.bml", "talk");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto timeline = readJson(dir / "talk.timeline.json");
  CHECK(timeline["visemes"].size() > 0);
  if (!nodeModulesPresent()) return;
  checkOracle(dir / "talk.glb", dir / "talk.timeline.json");
}

TEST_CASE("realize oracle: three.js plays what the timeline says for the FML and MPML examples") {
  const fs::path dir = scratch("oracle_examples");
  for (const std::string example : {"seed_fml.fml", "seed_mpml.mpml"}) {
    CAPTURE(example);
    const std::string name = fs::path(example).stem().string();
    const RunResult r = realizeWithTimeline(dir, kSource + "/examples/" + example, name);
    INFO(r.err);
    REQUIRE(r.status == 0);
    REQUIRE(summaryOf(r.out).realized > 0);
    if (nodeModulesPresent()) checkOracle(dir / (name + ".glb"), dir / (name + ".timeline.json"));
  }
}

TEST_CASE("realize oracle: three.js plays what the timeline says on RobotExpressive (-c)") {
  const fs::path dir = scratch("oracle_robot");
  writeFile(dir / "talk.bml", kTalk);
  const std::string robot = std::string(ANIMA_TEST_DATA) + "/assets/RobotExpressive.glb";
  const RunResult r = realizeWithTimeline(dir, "talk.bml", "robot", "-c '" + robot + "'");
  INFO(r.err);
  // RobotExpressive lacks face channels (warnings), not errors.
  REQUIRE(r.status == 0);
  const Summary s = summaryOf(r.out);
  REQUIRE(s.parsed);
  CHECK(s.realized == 4);
  CHECK(fs::file_size(dir / "robot.glb") > 0);
  const RunResult bones = runAnima("character '" + robot + "' --json", dir.string());
  REQUIRE(bones.status == 0);
  writeFile(dir / "robot.bones.json", bones.out);
  if (!nodeModulesPresent()) return;
  checkOracle(dir / "robot.glb", dir / "robot.timeline.json", dir / "robot.bones.json");
}

TEST_CASE("realize writes IN.glb next to the input by default and the -o file otherwise") {
  const fs::path dir = scratch("output_path");
  fs::create_directories(dir / "docs" / "out");
  writeFile(dir / "docs" / "hello.bml", kTalk);
  RunResult r = runAnima("realize docs/hello.bml", dir.string());
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(fs::exists(dir / "docs" / "hello.glb"));
  CHECK_FALSE(fs::exists(dir / "hello.glb"));
  CHECK(summaryOf(r.out).out == "docs/hello.glb");

  r = runAnima("realize -o docs/out/other.glb docs/hello.bml", dir.string());
  CHECK(r.status == 0);
  CHECK(fs::exists(dir / "docs" / "out" / "other.glb"));
  CHECK(summaryOf(r.out).out == "docs/out/other.glb");
  // Both are the same animation.
  CHECK(readAll((dir / "docs" / "hello.glb").string()) == readAll((dir / "docs" / "out" / "other.glb").string()));
}

TEST_CASE("realize - reads standard input into realized.glb; FILE@T starts the document at T") {
  const fs::path dir = scratch("stdin_and_time");
  writeFile(dir / "talk.bml", kTalk);
  const RunResult piped = runAnima("realize - < talk.bml", dir.string());
  INFO(piped.err);
  CHECK(piped.status == 0);
  CHECK(fs::exists(dir / "realized.glb"));
  const Summary s0 = summaryOf(piped.out);
  REQUIRE(s0.parsed);
  CHECK(s0.out == "realized.glb");
  CHECK(runAnima("realize talk.bml", dir.string()).status == 0);
  CHECK(readAll((dir / "realized.glb").string()) == readAll((dir / "talk.glb").string()));

  const RunResult late = runAnima("realize -o late.glb talk.bml@2", dir.string());
  CHECK(late.status == 0);
  const Summary s2 = summaryOf(late.out);
  REQUIRE(s2.parsed);
  CHECK(s2.realized == s0.realized);
  CHECK(s2.duration_s == doctest::Approx(s0.duration_s + 2.0).epsilon(1e-3));
  CHECK(s2.frames == s0.frames + 60);
}

TEST_CASE("realize prints one summary line: duration, frames, behaviours realized, warnings") {
  const fs::path dir = scratch("summary");
  writeFile(dir / "talk.bml", kTalk);
  const RunResult r = realizeWithTimeline(dir, "talk.bml", "talk");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const Summary s = summaryOf(r.out);
  REQUIRE(s.parsed);
  CHECK(s.fps == 30.0);
  CHECK(s.realized == 4);
  CHECK(s.warnings == 0);
  const auto timeline = readJson(dir / "talk.timeline.json");
  CHECK(static_cast<size_t>(s.frames) == timelineFrames(timeline));
  CHECK(s.duration_s == doctest::Approx(timeline["duration"].get<double>()).epsilon(0.01));
  CHECK(s.frames == static_cast<int>(std::lround(timeline["duration"].get<double>() * 30.0)) + 1);

  // A warning (an unknown target drops the gaze) is counted, and the rest is realized.
  writeFile(dir / "warn.bml", bml(R"(<gesture id="g1" lexeme="BEAT" start="0.2"/>
  <gaze id="z1" target="nowhere" start="0.1" ready="0.4"/>)"));
  const RunResult w = runAnima("realize warn.bml", dir.string());
  CHECK(w.status == 0);
  const Summary sw = summaryOf(w.out);
  REQUIRE(sw.parsed);
  CHECK(sw.realized == 1);
  CHECK(sw.warnings >= 1);
  CHECK(w.err.find("NO_SUCH_TARGET") != std::string::npos);
}

TEST_CASE("realize --fps 60 gives twice the frames of the default 30") {
  const fs::path dir = scratch("fps");
  writeFile(dir / "talk.bml", kTalk);
  const RunResult a = realizeWithTimeline(dir, "talk.bml", "at30");
  const RunResult b = realizeWithTimeline(dir, "talk.bml", "at60", "--fps 60");
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  const Summary sa = summaryOf(a.out), sb = summaryOf(b.out);
  REQUIRE(sa.parsed);
  REQUIRE(sb.parsed);
  CHECK(sb.fps == 60.0);
  // Frames are 0 .. the run's end inclusive: the intervals double (one more when the end falls
  // between two 30 fps frames).
  CHECK(std::abs(sa.duration_s - sb.duration_s) <= 1.0 / 30 + 1e-9);
  CHECK(sb.frames - 1 >= 2 * (sa.frames - 1));
  CHECK(sb.frames - 1 <= 2 * (sa.frames - 1) + 1);
  const auto ta = readJson(dir / "at30.timeline.json"), tb = readJson(dir / "at60.timeline.json");
  CHECK(tb["fps"] == 60);
  CHECK(timelineFrames(tb) == static_cast<size_t>(sb.frames));
  // Frame i at 30 fps is frame 2i at 60 fps (the same clock time); motion filters may differ a little.
  double d = 0.0;
  for (size_t f = 0; f < timelineFrames(ta); ++f)
    for (size_t k = 0; k < 4; ++k)
      d = std::max(d, std::abs(ta["bones"]["head"]["rotation"][f][k].get<double>() -
                               tb["bones"]["head"]["rotation"][2 * f][k].get<double>()));
  CHECK(d < 0.02);
}

TEST_CASE("realize --timeline, --bvh and --feedback write their files; the feedback is what perform prints") {
  const fs::path dir = scratch("side_files");
  writeFile(dir / "talk.bml", kTalk);
  const RunResult r = runAnima("realize talk.bml --timeline t.json --bvh m.bvh --feedback f.txt", dir.string());
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Summary s = summaryOf(r.out);
  REQUIRE(s.parsed);

  const auto timeline = readJson(dir / "t.json");
  CHECK(timeline["anima"] == "timeline/1");
  CHECK(timeline["fps"] == 30);
  CHECK(timeline["bones"].contains("head"));
  CHECK(timeline["morphs"].size() > 0);

  const std::string bvh = readAll((dir / "m.bvh").string());
  CHECK(bvh.rfind("HIERARCHY", 0) == 0);
  CHECK(bvh.find("MOTION") != std::string::npos);
  CHECK(bvh.find("Frames: " + std::to_string(s.frames) + "\n") != std::string::npos);

  const std::vector<std::string> feedback = lines(readAll((dir / "f.txt").string()));
  const RunResult perform = runAnima("perform talk.bml", dir.string());
  REQUIRE(perform.status == 0);
  const std::vector<std::string> performed = lines(perform.out);
  REQUIRE(performed.size() > 4);
  const std::set<std::string> have(feedback.begin(), feedback.end());
  for (const auto& l : performed) CHECK_MESSAGE(have.count(l) == 1, "missing from --feedback: " << l);
  // The timeline carries the same lines.
  REQUIRE(timeline["feedback"].size() == feedback.size());
  for (size_t i = 0; i < feedback.size(); ++i) CHECK(timeline["feedback"][i]["line"] == feedback[i]);
}

TEST_CASE("realize drops behaviours with errors, exits 1 and still writes the GLB") {
  const fs::path dir = scratch("errors");
  writeFile(dir / "bad.bml", bml(R"(<gesture id="g1" lexeme="BEAT" start="0.2"/>
  <head id="h1" lexeme="NOD" stroke="g1:nosuch"/>)"));
  const RunResult r = runAnima("realize bad.bml --feedback f.txt", dir.string());
  CHECK(r.status == 1);
  CHECK(r.err.find("bad.bml:3:") != std::string::npos);
  CHECK(r.err.find(": error: ") != std::string::npos);
  CHECK(fs::exists(dir / "bad.glb"));
  const Summary s = summaryOf(r.out);
  REQUIRE(s.parsed);
  CHECK(s.realized == 1);
  const std::string feedback = readAll((dir / "f.txt").string());
  CHECK(feedback.find("bml1:g1:stroke") != std::string::npos);
  CHECK(feedback.find("bml1:h1:") == std::string::npos);
}

TEST_CASE("realize writes nothing and exits 1 when the document does not parse") {
  const fs::path dir = scratch("parse_failure");
  writeFile(dir / "broken.bml", "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"b\"><gesture id=\"g1\"");
  const RunResult r = runAnima("realize broken.bml --timeline t.json --feedback f.txt --bvh m.bvh", dir.string());
  CHECK(r.status == 1);
  CHECK(r.err.find("broken.bml:1:") != std::string::npos);
  CHECK(r.out.empty());
  CHECK_FALSE(fs::exists(dir / "broken.glb"));
  CHECK_FALSE(fs::exists(dir / "t.json"));
  CHECK_FALSE(fs::exists(dir / "f.txt"));
  CHECK_FALSE(fs::exists(dir / "m.bvh"));
  // A file that cannot be read is the same.
  const RunResult missing = runAnima("realize no_such.bml", dir.string());
  CHECK(missing.status == 1);
  CHECK(missing.err.find("no_such.bml:1:1: error:") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "no_such.glb"));
  // Next to a document that does parse, the run realizes that one and still exits 1.
  writeFile(dir / "good.bml", kTalk);
  const RunResult mixed = runAnima("realize good.bml broken.bml", dir.string());
  CHECK(mixed.status == 1);
  CHECK(fs::exists(dir / "good.glb"));
  CHECK(summaryOf(mixed.out).realized == 4);
}

TEST_CASE("realize usage errors exit 2 and write nothing: --fps 0, an unknown option, no file") {
  const fs::path dir = scratch("usage");
  writeFile(dir / "talk.bml", kTalk);
  CHECK(runAnima("realize --fps 0 talk.bml", dir.string()).status == 2);
  CHECK(runAnima("realize --fps -5 talk.bml", dir.string()).status == 2);
  CHECK(runAnima("realize --fps fast talk.bml", dir.string()).status == 2);
  CHECK(runAnima("realize --bogus talk.bml", dir.string()).status == 2);
  CHECK(runAnima("realize", dir.string()).status == 2);
  CHECK_FALSE(fs::exists(dir / "talk.glb"));
}

TEST_CASE("realize --seed changes the idle motion; with --no-idle the output does not depend on it") {
  const fs::path dir = scratch("seed");
  writeFile(dir / "talk.bml", kTalk);
  auto glbOf = [&](const std::string& args, const std::string& name) {
    const RunResult r = runAnima("realize " + args + " -o " + name + " talk.bml", dir.string());
    REQUIRE(r.status == 0);
    return readAll((dir / name).string());
  };
  const std::string seed1 = glbOf("--seed 1", "s1.glb"), seed2 = glbOf("--seed 2", "s2.glb");
  const std::string again = glbOf("--seed 1", "s1_again.glb"), fallback = glbOf("", "default_seed.glb");
  CHECK(seed1 != seed2);
  CHECK(seed1 == again);
  CHECK(seed1 == fallback);  // the default seed is 1
  const std::string still1 = glbOf("--no-idle --seed 1", "n1.glb"), still2 = glbOf("--no-idle --seed 2", "n2.glb");
  CHECK(still1 == still2);
  CHECK(still1 != seed1);
}

TEST_CASE("realize --lexicon replaces a built-in lexeme with the user's poses") {
  const fs::path dir = scratch("lexicon_replace");
  writeFile(dir / "beat.bml", bml(R"(<gesture id="g1" lexeme="BEAT" start="0.2"/>)"));
  writeFile(dir / "raised.json", kRaisedBeat);
  const RunResult a = realizeWithTimeline(dir, "beat.bml", "builtin", "--no-idle");
  const RunResult b = realizeWithTimeline(dir, "beat.bml", "user", "--no-idle --lexicon raised.json");
  INFO(a.err << b.err);
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  const auto ta = readJson(dir / "builtin.timeline.json"), tb = readJson(dir / "user.timeline.json");
  // Same plan, same frames; the right arm goes elsewhere, the left stays.
  REQUIRE(timelineFrames(ta) == timelineFrames(tb));
  CHECK(rotationChange(ta, tb, "rightUpperArm") > 0.2);
  CHECK(rotationChange(ta, tb, "leftUpperArm") < 1e-6);
}

// A lexeme only the user's --lexicon file defines borrows a built-in timing (LexemeResolver) and
// is realized from its own poses.
TEST_CASE("realize --lexicon adds a new lexeme that a document can use") {
  const fs::path dir = scratch("lexicon_new");
  writeFile(dir / "flourish.bml", bml(R"(<gesture id="g1" lexeme="FLOURISH" start="0.2"/>)"));
  writeFile(dir / "mine.json", kNewLexeme);
  const RunResult r = realizeWithTimeline(dir, "flourish.bml", "flourish", "--no-idle --lexicon mine.json");
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(r.err.find("CANNOT_CREATE_BEHAVIOR") == std::string::npos);
  const Summary s = summaryOf(r.out);
  REQUIRE(s.parsed);
  CHECK(s.realized == 1);
  CHECK(s.warnings == 0);
  const auto t = readJson(dir / "flourish.timeline.json");
  const auto& arm = t["bones"]["rightUpperArm"]["rotation"];
  REQUIRE(arm.size() > 10);
  double moved = 0.0;
  for (size_t f = 0; f < arm.size(); ++f)
    for (size_t k = 0; k < 4; ++k) moved = std::max(moved, std::abs(arm[f][k].get<double>() - arm[0][k].get<double>()));
  CHECK(moved > 0.2);
}

// realize()'s own diagnostics name a file: the character's for what it lacks, the document for
// the cap (DESIGN.md's FILE:LINE:COLUMN rule).
TEST_CASE("realize names a file in every diagnostic, not <input>") {
  const fs::path dir = scratch("diagnostic_files");
  writeFile(dir / "talk.bml", kTalk);
  writeFile(dir / "long.bml", bml(R"(<gaze id="z1" target="left" start="0" ready="1" relax="3990" end="4000"/>)"));
  const std::string robot = std::string(ANIMA_TEST_DATA) + "/assets/RobotExpressive.glb";
  const RunResult lacks = runAnima("realize -c '" + robot + "' talk.bml", dir.string());
  CHECK(lacks.status == 0);
  CHECK(lacks.err.find("CHARACTER_LACKS_CHANNEL") != std::string::npos);
  CHECK(lacks.err.find("<input>") == std::string::npos);
  CHECK(lacks.err.find(robot + ":") != std::string::npos);
  const RunResult capped = runAnima("realize --fps 1 long.bml", dir.string());
  CHECK(capped.status == 0);
  CHECK(capped.err.find("DURATION_CAPPED") != std::string::npos);
  CHECK(capped.err.find("<input>") == std::string::npos);
  CHECK(capped.err.find("long.bml:") != std::string::npos);
}

TEST_CASE("realize caps a run at 3600 s with a warning") {
  const fs::path dir = scratch("duration_cap");
  writeFile(dir / "long.bml", bml(R"(<gaze id="z1" target="left" start="0" ready="1" relax="3990" end="4000"/>)"));
  const RunResult r = runAnima("realize --fps 1 long.bml", dir.string());
  CHECK(r.status == 0);
  CHECK(r.err.find("[DURATION_CAPPED]") != std::string::npos);
  const Summary s = summaryOf(r.out);
  REQUIRE(s.parsed);
  CHECK(s.duration_s == 3600.0);
  CHECK(s.frames == 3601);
  CHECK(s.warnings == 1);
}

TEST_CASE("realize --lexicon with a malformed file is an error at FILE:1:1, exit 1, nothing written") {
  const fs::path dir = scratch("lexicon_bad");
  writeFile(dir / "beat.bml", bml(R"(<gesture id="g1" lexeme="BEAT" start="0.2"/>)"));
  writeFile(dir / "broken.json", "{\"gestures\": {\"BEAT\": ");
  writeFile(dir / "wrong.json", R"({"gestures": {"BEAT": {"ready": {"upper": [1, 2]}, "stroke": []}}})");
  for (const std::string file : {"broken.json", "wrong.json", "absent.json"}) {
    CAPTURE(file);
    const RunResult r = runAnima("realize --lexicon " + file + " beat.bml", dir.string());
    CHECK(r.status == 1);
    CHECK(r.err.rfind(file + ":1:1: error: ", 0) == 0);
    CHECK(r.err.find(file == "absent.json" ? "[IO_ERROR]" : "[LEXICON_INVALID]") != std::string::npos);
    CHECK(r.out.empty());
    CHECK_FALSE(fs::exists(dir / "beat.glb"));
  }
}

}  // TEST_SUITE
