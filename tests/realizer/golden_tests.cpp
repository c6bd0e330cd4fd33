// Golden timelines (doctest's way: a run's output against a stored reference, a readable diff on
// mismatch, one command to refresh). Each tests/golden/realize/NAME.bml is realized by the CLI
// as scripts/refresh_goldens.sh does it,
//   anima realize --no-idle --fps 10 --timeline T.json NAME.bml   (in tests/golden/realize)
// and T.json must equal NAME.timeline.json byte for byte. On a mismatch the test names the first
// differing bone or morph and frame of each kind of difference. When a change of motion is
// intended, run scripts/refresh_goldens.sh and commit the new goldens with the reason.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kGoldenDir = fs::path(ANIMA_SOURCE_DIR) / "tests" / "golden" / "realize";

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs `anima realize` as the refresh script does; the timeline text, empty when it failed.
std::string realizeGolden(const std::string& name, const fs::path& out_dir, const std::string& tag) {
  const fs::path glb = out_dir / (name + "." + tag + ".glb"), timeline = out_dir / (name + "." + tag + ".json");
  const std::string cmd = "cd '" + kGoldenDir.string() + "' && '" + ANIMA_CLI + "' realize --no-idle --fps 10 -o '" +
                          glb.string() + "' --timeline '" + timeline.string() + "' '" + name + ".bml' 2>&1";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = pclose(p);
  const int status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  INFO(out);
  CHECK_MESSAGE(status == 0, "anima realize " << name << ".bml exited " << status);
  return status == 0 ? readAll(timeline) : std::string();
}

std::string show(const nlohmann::json& j) {
  std::string s = j.dump();
  return s.size() > 120 ? s.substr(0, 117) + "..." : s;
}

// One line per array that differs: how many of its frames and the first of them.
void diffFrames(const std::string& what, const nlohmann::json& want, const nlohmann::json& got, double fps,
                std::vector<std::string>& out) {
  if (!want.is_array() || !got.is_array()) {
    if (want != got) out.push_back(what + ": expected " + show(want) + ", got " + show(got));
    return;
  }
  size_t differing = 0, first = 0;
  const size_t n = std::min(want.size(), got.size());
  for (size_t f = 0; f < n; ++f) {
    if (want[f] == got[f]) continue;
    if (differing++ == 0) first = f;
  }
  std::ostringstream line;
  if (want.size() != got.size()) line << what << ": " << got.size() << " frames, expected " << want.size() << "; ";
  if (differing > 0) {
    char t[32];
    std::snprintf(t, sizeof t, "%.3f", fps > 0 ? static_cast<double>(first) / fps : 0.0);
    line << what << ": " << differing << " of " << n << " frames differ, first frame " << first << " (t=" << t
         << " s): expected " << show(want[first]) << ", got " << show(got[first]);
  }
  if (!line.str().empty()) out.push_back(line.str());
}

// What differs between two timelines, section by section (at most a few lines per section).
std::vector<std::string> diffTimelines(const std::string& want_text, const std::string& got_text) {
  std::vector<std::string> out;
  const auto want = nlohmann::json::parse(want_text, nullptr, false);
  const auto got = nlohmann::json::parse(got_text, nullptr, false);
  if (want.is_discarded() || got.is_discarded()) {
    size_t i = 0;
    while (i < want_text.size() && i < got_text.size() && want_text[i] == got_text[i]) ++i;
    out.push_back(std::string(want.is_discarded() ? "the golden" : "the output") + " is not JSON; texts differ from byte " +
                  std::to_string(i));
    return out;
  }
  for (const char* key : {"anima", "fps", "duration"})
    if (want[key] != got[key]) out.push_back(std::string(key) + ": expected " + show(want[key]) + ", got " + show(got[key]));
  const double fps = want.value("fps", 0.0);
  for (const char* section : {"bones", "morphs"}) {
    const auto& w = want[section];
    const auto& g = got[section];
    std::vector<std::string> lines;
    for (const auto& [name, value] : w.items()) {
      if (!g.contains(name)) {
        lines.push_back(std::string(section) + "." + name + ": missing from the output");
        continue;
      }
      if (std::string(section) == "bones") {
        for (const auto& [channel, frames] : value.items())
          diffFrames("bones." + name + "." + channel, frames, g[name].value(channel, nlohmann::json()), fps, lines);
        for (const auto& [channel, frames] : g[name].items())
          if (!value.contains(channel)) lines.push_back("bones." + name + "." + channel + ": not in the golden");
      } else {
        diffFrames("morphs." + name, value, g[name], fps, lines);
      }
    }
    for (const auto& [name, value] : g.items())
      if (!w.contains(name)) lines.push_back(std::string(section) + "." + name + ": not in the golden");
    if (lines.size() > 6) {
      const size_t more = lines.size() - 5;
      lines.resize(5);
      lines.push_back(std::string(section) + ": " + std::to_string(more) + " more differ");
    }
    out.insert(out.end(), lines.begin(), lines.end());
  }
  for (const char* section : {"visemes", "feedback"}) {
    const auto& w = want[section];
    const auto& g = got[section];
    if (w == g) continue;
    size_t i = 0;
    while (i < w.size() && i < g.size() && w[i] == g[i]) ++i;
    out.push_back(std::string(section) + ": " + std::to_string(g.size()) + " entries, expected " + std::to_string(w.size()) +
                  "; first difference at " + std::to_string(i) + ": expected " +
                  (i < w.size() ? show(w[i]) : std::string("nothing")) + ", got " +
                  (i < g.size() ? show(g[i]) : std::string("nothing")));
  }
  if (out.empty()) out.push_back("same JSON values, different text (number formatting or key order)");
  return out;
}

std::vector<std::string> goldenNames() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kGoldenDir))
    if (e.path().extension() == ".bml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST_SUITE("realizer") {

TEST_CASE("golden timelines: every document realizes to its stored timeline, byte for byte") {
  const std::vector<std::string> names = goldenNames();
  REQUIRE(names.size() >= 4);
  const fs::path out_dir = fs::path(ANIMA_BINARY_DIR) / "golden_out";
  fs::create_directories(out_dir);
  for (const std::string& name : names) {
    CAPTURE(name);
    const fs::path golden = kGoldenDir / (name + ".timeline.json");
    REQUIRE_MESSAGE(fs::exists(golden), golden.string() << " is missing: run scripts/refresh_goldens.sh");
    const std::string want = readAll(golden);
    const std::string got = realizeGolden(name, out_dir, "1");
    if (got == want) continue;
    std::string report;
    for (const auto& line : diffTimelines(want, got)) report += "\n  " + line;
    FAIL_CHECK(name << ".bml no longer realizes to " << name << ".timeline.json:" << report
                    << "\n  (if the change is intended: scripts/refresh_goldens.sh, and say why in the commit)");
  }
}

TEST_CASE("golden timelines are deterministic: two runs give the same bytes, GLB included") {
  const fs::path out_dir = fs::path(ANIMA_BINARY_DIR) / "golden_out";
  fs::create_directories(out_dir);
  for (const std::string& name : goldenNames()) {
    CAPTURE(name);
    const std::string a = realizeGolden(name, out_dir, "a");
    const std::string b = realizeGolden(name, out_dir, "b");
    CHECK(!a.empty());
    CHECK(a == b);
    CHECK(readAll(out_dir / (name + ".a.glb")) == readAll(out_dir / (name + ".b.glb")));
  }
}

TEST_CASE("golden timelines show their behaviours realized: no warning, every stroke or peak reported") {
  for (const std::string& name : goldenNames()) {
    CAPTURE(name);
    const auto j = nlohmann::json::parse(readAll(kGoldenDir / (name + ".timeline.json")), nullptr, false);
    REQUIRE_FALSE(j.is_discarded());
    CHECK(j["fps"] == 10);
    size_t syncs = 0;
    for (const auto& f : j["feedback"]) {
      const std::string line = f["line"];
      CHECK_MESSAGE(line.find("<warningFeedback") == std::string::npos, line);
      syncs += line.find("<syncPointProgress") == 0;
    }
    CHECK(syncs >= 2);
  }
}

TEST_CASE("golden diff summary names the first differing bone and frame") {
  const std::string want = R"({"anima":"timeline/1","fps":10,"duration":0.2,"bones":{"head":{"rotation":[[0,0,0,1],[0,0,0,1],[0,0,0,1]]}},"morphs":{"jawOpen":[0,0,0]},"visemes":[],"feedback":[]})";
  const std::string got = R"({"anima":"timeline/1","fps":10,"duration":0.2,"bones":{"head":{"rotation":[[0,0,0,1],[0.1,0,0,0.99],[0.1,0,0,0.99]]}},"morphs":{"jawOpen":[0,0,0.5]},"visemes":[],"feedback":[]})";
  const auto lines = diffTimelines(want, got);
  REQUIRE(lines.size() == 2);
  CHECK(lines[0].find("bones.head.rotation: 2 of 3 frames differ, first frame 1 (t=0.100 s)") == 0);
  CHECK(lines[1].find("morphs.jawOpen: 1 of 3 frames differ, first frame 2 (t=0.200 s)") == 0);
  CHECK(diffTimelines(want, want).front().find("same JSON values") == 0);
}

}  // TEST_SUITE
