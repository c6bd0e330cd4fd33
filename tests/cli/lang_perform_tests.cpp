// `anima perform` on every FML, VHML and MPML conformance file (tests/data/conformance/{fml,vhml,
// mpml}/EXPECTATIONS.md, "Feedback"): one block start and end per block; every behaviour's
// default sync points (bml/EXPECTATIONS.md §2) in order, each sync point of the plan once and at
// its planned time, speech markers between the speech's start and end; warningFeedback only for
// the diagnostics the EXPECTATIONS list; characterId = the behaviour's character where the
// language assigns one (MPML agents, VHML persons); the exit status as stated. Also FML-APML
// and intent-only <fml> roots, which are not iFACE FML (shared/reference/fml-vhml-mpml.md §3).
#include <filesystem>
#include <fstream>
#include <set>

#include "cli/harness.h"

using anima::test::attrOf;
using anima::test::Run;
using anima::test::scheduleOf;

namespace {

const std::string kConformance = std::string(ANIMA_TEST_DATA) + "/conformance";

// bml/EXPECTATIONS.md §2.
std::vector<std::string> defaultSyncPoints(const std::string& type) {
  static const std::map<std::string, std::vector<std::string>> kTable = {
      {"speech", anima::test::kStartEnd},           {"gesture", anima::test::kGesturePoints},
      {"pointing", anima::test::kGesturePoints},    {"head", anima::test::kGesturePoints},
      {"gaze", anima::test::kGazePoints},           {"gazeShift", anima::test::kStartEnd},
      {"headDirectionShift", anima::test::kStartEnd}, {"faceLexeme", anima::test::kFacePoints},
      {"faceFacs", anima::test::kFacePoints},       {"face", anima::test::kFacePoints},
      {"faceShift", anima::test::kStartEnd},        {"posture", anima::test::kGazePoints},
      {"postureShift", anima::test::kStartEnd},     {"locomotion", anima::test::kStartEnd},
      {"wait", anima::test::kStartEnd}};
  auto it = kTable.find(type);
  REQUIRE_MESSAGE(it != kTable.end(), "no default sync points for type " << type);
  return it->second;
}

struct Expected {
  const char* file;
  std::vector<std::string> diagnostics;  // "line:column:severity", in order
  int status;
  std::vector<std::string> agents;       // characters the behaviours must name (MPML agents)
};

// The diagnostics tables of the EXPECTATIONS, file by file.
const std::vector<Expected> kFiles = {
    {"fml/01_minimal_talk.fml", {}, 0, {}},
    {"fml/03_seq_default_container.fml", {}, 0, {}},
    {"fml/05_excl_repeat_until_event.fml", {"15:45:warning"}, 0, {}},
    {"fml/07_template_behavior.fml", {}, 0, {}},
    {"fml/09_multiple_acts.fml", {}, 0, {}},
    {"fml/11_invalid_cases.fml",
     {"8:24:warning", "8:49:warning", "9:13:warning", "10:13:warning", "11:9:warning"}, 0, {}},
    {"vhml/01_person_disposition_nested_emotion.vhml", {}, 0, {}},
    {"vhml/03_faml_look_wait.vhml", {}, 0, {}},
    {"vhml/05_gml_gestures.vhml", {}, 0, {}},
    {"vhml/07_mark_embed_paragraph.vhml", {"8:39:warning"}, 0, {}},
    {"vhml/09_sml_sable_like.vhml", {}, 0, {}},
    {"mpml/01_hello_task.mpml", {}, 0, {"ken"}},
    {"mpml/03_nested_containers_strings.mpml", {}, 0, {"yuuki"}},
    {"mpml/05_bad_calls.mpml", {"9:9:warning", "10:9:error", "11:9:warning", "12:9:warning", "13:9:warning"}, 1, {"ken"}},
    {"mpml/07_emotion_think_consult.mpml",
     {"12:38:warning", "13:9:warning", "14:9:warning", "18:9:warning", "19:9:warning"}, 0, {"genie"}},
};

const std::set<std::string> kBmlWarningTypes = {"PARSING_FAILURE",        "NO_SUCH_TARGET",
                                                "IMPOSSIBLE_TO_SCHEDULE", "BEHAVIOR_TYPE_NOT_SUPPORTED",
                                                "CUSTOM_BEHAVIOUR_NOT_SUPPORTED", "CUSTOM_ATTRIBUTE_NOT_SUPPORTED",
                                                "CANNOT_CREATE_BEHAVIOR"};

struct StderrDiagnostic {
  std::string where;  // "line:column:severity"
  std::string code;
};

// `FILE:LINE:COL: severity: message [CODE]` lines.
std::vector<StderrDiagnostic> parseStderr(const std::string& err) {
  std::vector<StderrDiagnostic> out;
  std::istringstream in(err);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    // The file name has no ':' here; split FILE, LINE, COL, " severity", " message [CODE]".
    std::vector<std::string> parts;
    size_t p = 0;
    for (int k = 0; k < 4; ++k) {
      size_t c = line.find(':', p);
      REQUIRE_MESSAGE(c != std::string::npos, "not a diagnostic: " << line);
      parts.push_back(line.substr(p, c - p));
      p = c + 1;
    }
    std::string severity = parts[3].substr(1);
    size_t open = line.rfind('[');
    REQUIRE_MESSAGE(open != std::string::npos, "no code: " << line);
    out.push_back({parts[1] + ":" + parts[2] + ":" + severity, line.substr(open + 1, line.size() - open - 2)});
  }
  return out;
}

// The raw feedback lines, in the same order as Run::fb.
std::vector<std::string> rawLines(const Run& r) {
  std::vector<std::string> v;
  std::istringstream in(r.result.out);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) v.push_back(line);
  return v;
}

int indexOf(const Run& r, const std::string& element, const std::string& id) {
  for (size_t i = 0; i < r.fb.size(); ++i)
    if (r.fb[i].element == element && r.fb[i].id == id) return static_cast<int>(i);
  return -1;
}

int countOf(const Run& r, const std::string& element, const std::string& id) {
  int n = 0;
  for (const auto& f : r.fb) n += f.element == element && f.id == id;
  return n;
}

// Every check of the header comment except the diagnostics, for one run and its schedule.
void checkFeedback(const Run& r, const nlohmann::json& schedule, const std::vector<std::string>& agents) {
  const std::vector<std::string> lines = rawLines(r);
  REQUIRE(lines.size() == r.fb.size());
  CHECK(r.noDupes());
  std::vector<std::string> blocks;
  std::set<std::string> characters;
  for (const auto& b : schedule["blocks"]) {
    const std::string bid = b["id"];
    CAPTURE(bid);
    blocks.push_back(bid);
    CHECK(countOf(r, "blockProgress", bid + ":start") == 1);
    CHECK(countOf(r, "blockProgress", bid + ":end") == 1);
    const int start = indexOf(r, "blockProgress", bid + ":start");
    const int end = indexOf(r, "blockProgress", bid + ":end");
    CHECK(start < end);
    const bool interrupted = b["status"] == "INTERRUPTED";
    const std::string block_character = b["character"].get<std::string>();
    for (const auto& beh : b["behaviors"]) {
      const std::string id = bid + ":" + beh["id"].get<std::string>();
      const std::string type = beh["type"];
      CAPTURE(id);
      CAPTURE(type);
      CHECK(r.ordered(id, defaultSyncPoints(type)));
      const std::string who = beh.contains("character") ? beh["character"].get<std::string>()
                              : !block_character.empty() ? block_character
                                                         : std::string("anima");
      characters.insert(who);
      const int s_start = indexOf(r, "syncPointProgress", id + ":start");
      const int s_end = indexOf(r, "syncPointProgress", id + ":end");
      for (const auto& item : beh["sync"].items()) {
        const std::string key = item.key();
        const nlohmann::json& value = item.value();
        CAPTURE(key);
        const std::string sid = id + ":" + key;
        CHECK(countOf(r, "syncPointProgress", sid) == 1);
        const int k = indexOf(r, "syncPointProgress", sid);
        if (k < 0) continue;
        CHECK((k > start && k < end));
        if (!interrupted) CHECK(std::fabs(r.fb[static_cast<size_t>(k)].global - value.get<double>()) <= 6e-4);
        CHECK(attrOf(lines[static_cast<size_t>(k)], "characterId") == who);
        if (type == "speech" && key != "start" && key != "end") CHECK((k > s_start && k < s_end));
      }
    }
  }
  CHECK(r.blocks(":start") == blocks);
  CHECK(r.blocks(":end").size() == blocks.size());
  for (const auto& a : agents) CHECK_MESSAGE(characters.count(a) == 1, "no behaviour of agent " << a);
  // Delivery in time order.
  double last = -1.0;
  for (const auto& f : r.fb)
    if (std::isfinite(f.global)) {
      CHECK(f.global >= last - 1e-9);
      last = f.global;
    }
}

}  // namespace

TEST_SUITE("cli") {

TEST_CASE("lang perform: every FML, VHML and MPML conformance file gives complete, ordered feedback") {
  for (const Expected& e : kFiles) {
    CAPTURE(e.file);
    Run r(std::string("perform ") + e.file, kConformance);
    CHECK(r.result.status == e.status);
    int status = -1;
    const nlohmann::json schedule = scheduleOf(e.file, &status, nullptr, kConformance);
    CHECK(status == e.status);
    CHECK(schedule["blocks"].size() == 1);  // each of these documents is one block
    checkFeedback(r, schedule, e.agents);

    // Diagnostics: exactly the EXPECTATIONS' list; warningFeedback exactly for those of them
    // that have a BML warning type, in the same order.
    const std::vector<StderrDiagnostic> diags = parseStderr(r.result.err);
    std::vector<std::string> where;
    std::vector<std::string> client_types;
    for (const auto& d : diags) {
      where.push_back(d.where);
      if (kBmlWarningTypes.count(d.code)) client_types.push_back(d.code);
    }
    CHECK(where == e.diagnostics);
    std::vector<std::string> feedback_types;
    for (const auto* w : r.warningList()) feedback_types.push_back(w->type);
    CHECK(feedback_types == client_types);
    if (e.diagnostics.empty()) CHECK(r.warnings() == 0);
  }
}

TEST_CASE("lang perform: VHML persons and MPML agents are the characterId of their sync points") {
  const std::string dir = std::string(ANIMA_BINARY_DIR) + "/lang_perform_tests";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/persons.vhml") << R"(<vhml>
  <person name="anna" gender="female">Good morning. <agree/> Nice to see you.</person>
  <person name="bert">Hello <smile/> Anna.</person>
  Thank you both.
</vhml>
)";
  std::ofstream(dir + "/agents.mpml") << R"(<MPML3D version="1.0">
  <Head><Entities><Entity type="human" name="ken"/><Entity type="human" name="yuuki"/></Entities></Head>
  <Body startImmediately="t">
    <Task name="t"><Sequential>
      <Action>ken.turnHead(15, 0.3, 0.5, 0.3)</Action>
      <Parallel>
        <Action>yuuki.speak("Welcome, please come in.")</Action>
        <Action>ken.gesture("BEAT_SINGLE", 0.2, 0.6)</Action>
      </Parallel>
    </Sequential></Task>
  </Body>
</MPML3D>
)";
  for (const auto& run : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"persons.vhml", {"anna", "bert", "anima"}}, {"agents.mpml", {"ken", "yuuki"}}}) {
    const std::string& file = run.first;
    const std::vector<std::string>& agents = run.second;
    CAPTURE(file);
    Run r("perform " + file, dir);
    CHECK(r.result.status == 0);
    const nlohmann::json schedule = scheduleOf(file, nullptr, nullptr, dir);
    checkFeedback(r, schedule, agents);
  }
}

TEST_CASE("lang perform: an fml-apml document is FML-APML, not iFACE FML: PARSING_FAILURE, exit 1") {
  const std::string dir = std::string(ANIMA_BINARY_DIR) + "/lang_perform_tests";
  std::filesystem::create_directories(dir);
  // The shape of Greta's files (fml-vhml-mpml.md §3): <fml-apml> with <bml> speech and <fml> intents.
  std::ofstream(dir + "/greta.xml") << R"(<?xml version="1.0" encoding="UTF-8"?>
<fml-apml>
  <bml>
    <speech id="s1" start="0.0" language="english" voice="marytts" type="SAPI4" text="">
      <tm id="tm1"/>Hello <tm id="tm2"/>world<tm id="tm3"/>
    </speech>
  </bml>
  <fml>
    <performative id="p1" type="greet" start="s1:tm1" end="s1:tm3" importance="1.0"/>
    <emotion id="e1" type="joy" start="s1:tm1" end="s1:tm3" intensity="0.8"/>
  </fml>
</fml-apml>
)";
  // An intent-only <fml> root (Greta's inner <fml>, or SAIBA FML), without the wrapper.
  std::ofstream(dir + "/intents.fml") << R"(<fml>
  <performative id="p1" type="inform" start="0" end="1"/>
  <turntaking id="t1" type="takethefloor" start="0" end="0.5"/>
</fml>
)";
  for (const auto& run : std::vector<std::pair<std::string, std::string>>{
           {"greta.xml", "<fml-apml> is FML-APML"}, {"intents.fml", "<performative>, FML-APML or SAIBA FML"}}) {
    const std::string& file = run.first;
    const std::string& needle = run.second;
    CAPTURE(file);
    Run r("perform " + file, dir);
    CHECK(r.result.status == 1);
    CHECK(r.blocks(":start").empty());
    REQUIRE(r.warnings() == 1);
    CHECK(r.warningList()[0]->type == "PARSING_FAILURE");
    const std::vector<StderrDiagnostic> diags = parseStderr(r.result.err);
    REQUIRE(diags.size() == 1);
    CHECK(diags[0].where == (file == "greta.xml" ? "2:1:error" : "1:1:error"));
    CHECK(diags[0].code == "PARSING_FAILURE");
    CHECK(r.result.err.find(needle) != std::string::npos);
    CHECK(r.result.err.find("not iFACE FML") != std::string::npos);
    CHECK(anima::test::runAnima("check " + file, dir).status == 1);
  }
}

TEST_CASE("lang perform: an iFACE fml root with an act is still iFACE FML, whatever else it holds") {
  const std::string dir = std::string(ANIMA_BINARY_DIR) + "/lang_perform_tests";
  std::filesystem::create_directories(dir);
  // <emotion> is also an element of the later iFACE dialect (story > emotion): with an <act>
  // beside it, the document is iFACE FML and the unknown element is only warned about.
  std::ofstream(dir + "/iface.fml") << R"(<fml>
  <emotion type="joy"/>
  <act><talk>Hello there.</talk></act>
</fml>
)";
  Run r("perform iface.fml", dir);
  CHECK(r.result.status == 0);
  CHECK(r.blocks(":start").size() == 1);
  CHECK(r.result.err.find("FML-APML") == std::string::npos);
  const nlohmann::json schedule = scheduleOf("iface.fml", nullptr, nullptr, dir);
  REQUIRE(schedule["blocks"].size() == 1);
  REQUIRE(schedule["blocks"][0]["behaviors"].size() == 1);
  CHECK(schedule["blocks"][0]["behaviors"][0]["type"] == "speech");
  checkFeedback(r, schedule, {});
}

}  // TEST_SUITE
