// The bundled examples schedule as the seed lecture describes them.
#include <algorithm>
#include <cctype>

#include "cli/harness.h"

using anima::test::at;
using anima::test::near;
using anima::test::scheduleOf;

TEST_SUITE("cli") {

TEST_CASE("example seed_lecture.bml: strokes on tm2, gaze ready at tm1 and relaxed at tm2") {
  int status = -1;
  auto j = scheduleOf("--scene examples/seed_lecture.scene.json examples/seed_lecture.bml", &status, nullptr,
                      ANIMA_SOURCE_DIR);
  CHECK(status == 0);
  CHECK(near(at(j, "s1", "tm1"), 0.1, 1e-3));
  CHECK(near(at(j, "s1", "tm2"), 1.1, 1e-3));
  CHECK(near(at(j, "g1", "stroke"), 1.1, 1e-3));
  CHECK(near(at(j, "h1", "stroke"), 1.1, 1e-3));
  CHECK(near(at(j, "l1", "ready"), 0.1, 1e-3));
  CHECK(near(at(j, "l1", "relax"), 1.1, 1e-3));
  // The missing audio file is a warning, not an error.
  bool audio_warning = false;
  for (const auto& d : j["diagnostics"]) {
    CHECK(d["severity"] == "warning");
    audio_warning = audio_warning || d["message"].get<std::string>().find("utterancel.wav") != std::string::npos;
  }
  CHECK(audio_warning);
}

TEST_CASE("example seed_lecture.bml without its scene: the gaze target is unknown, the rest runs") {
  int status = -1;
  auto j = scheduleOf("examples/seed_lecture.bml", &status, nullptr, ANIMA_SOURCE_DIR);
  CHECK(status == 0);
  CHECK(std::isnan(at(j, "l1", "ready")));
  CHECK(near(at(j, "g1", "stroke"), 1.1, 1e-3));
  bool no_target = false;
  for (const auto& d : j["diagnostics"]) no_target = no_target || d["code"] == "NO_SUCH_TARGET";
  CHECK(no_target);
}

TEST_CASE("schedule and perform are deterministic") {
  auto a = anima::test::runAnima("perform --scene examples/seed_lecture.scene.json examples/seed_lecture.bml", ANIMA_SOURCE_DIR);
  auto b = anima::test::runAnima("perform --scene examples/seed_lecture.scene.json examples/seed_lecture.bml", ANIMA_SOURCE_DIR);
  CHECK(a.out == b.out);
  CHECK(!a.out.empty());
}

TEST_CASE("usage errors exit 2, unreadable files exit 1 with a diagnostic and a PARSING_FAILURE") {
  CHECK(anima::test::runAnima("").status == 2);
  CHECK(anima::test::runAnima("schedule").status == 2);
  CHECK(anima::test::runAnima("perform --bogus x.bml").status == 2);
  auto r = anima::test::runAnima("perform no_such_file.bml");
  CHECK(r.status == 1);
  CHECK(r.err.find("no_such_file.bml:1:1: error:") != std::string::npos);
  CHECK(r.out.find("type=\"PARSING_FAILURE\"") != std::string::npos);
}

TEST_CASE("every subcommand answers --help with its options on stdout, exit 0") {
  for (const char* command : {"check", "schedule", "perform"}) {
    auto r = anima::test::runAnima(std::string(command) + " --help");
    CHECK(r.status == 0);
    CHECK(r.out.find("--scene") != std::string::npos);
    CHECK(r.out.find("--event") != std::string::npos);
    CHECK(r.out.find("FILE[@T]") != std::string::npos);
  }
  CHECK(anima::test::runAnima("perform --help").out.find("--realtime") != std::string::npos);
  CHECK(anima::test::runAnima("lexicon --help").out.find("--json") != std::string::npos);
  CHECK(anima::test::runAnima("character --help").out.find("--default") != std::string::npos);
  auto top = anima::test::runAnima("--help");
  CHECK(top.status == 0);
  CHECK(top.out.find("usage: anima <command>") == 0);
}

TEST_CASE("--version prints the project version, exit 0") {
  auto r = anima::test::runAnima("--version");
  CHECK(r.status == 0);
  REQUIRE(r.out.size() > 7);
  CHECK(r.out.rfind("anima ", 0) == 0);
  CHECK(std::isdigit(static_cast<unsigned char>(r.out[6])));
  CHECK(std::count(r.out.begin(), r.out.end(), '.') == 2);
  CHECK(r.out.back() == '\n');
}

TEST_CASE("usage errors of the option parser exit 2 with a message on stderr and nothing on stdout") {
  for (const char* args : {"bogus", "schedule --event", "schedule --event noequals x.bml", "perform --event a=b@-1 x.bml",
                           "check --realtime x.bml", "lexicon extra", "schedule --json x.bml"}) {
    CAPTURE(args);
    auto r = anima::test::runAnima(args);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(!r.err.empty());
  }
}

TEST_CASE("--event works before the files and after them, and --scene may be repeated (the last wins)") {
  auto before = anima::test::runAnima("perform --event kbd=F2_up@0 examples/seed_fml.fml", ANIMA_SOURCE_DIR);
  auto after = anima::test::runAnima("perform examples/seed_fml.fml --event kbd=F2_up@0", ANIMA_SOURCE_DIR);
  CHECK(before.status == 0);
  CHECK(before.out == after.out);
  auto twice = anima::test::runAnima(
      "schedule --scene no_such.json --scene examples/seed_lecture.scene.json examples/seed_lecture.bml", ANIMA_SOURCE_DIR);
  CHECK(twice.status == 0);
}

TEST_CASE("stdin is read with -") {
  auto r = anima::test::runAnima(
      "perform - < '" + std::string(ANIMA_TEST_DATA) + "/conformance/bml/realizertester/bml-1/core/testspeech.xml'");
  CHECK(r.status == 0);
  CHECK(r.out.find("bml1:speech1:end") != std::string::npos);
}

TEST_CASE("lexicon lists types, lexemes and the default scene") {
  auto r = anima::test::runAnima("lexicon --json");
  REQUIRE(r.status == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["types"].size() == 15);
  bool nod = false;
  for (const auto& l : j["lexemes"]) nod = nod || (l["type"] == "head" && l["lexeme"] == "NOD");
  CHECK(nod);
  CHECK(j["targets"].contains("bluebox"));
  CHECK(j["markup"].size() > 20);
}

}  // TEST_SUITE

TEST_SUITE("cli") {

TEST_CASE("perform --realtime prints the same lines as the virtual clock") {
  const std::string file = std::string(ANIMA_TEST_DATA) + "/conformance/bml/realizertester/bml-1/core/appendandreplace/testspeech1.xml";
  auto virtual_run = anima::test::runAnima("perform '" + file + "'");
  auto realtime_run = anima::test::runAnima("perform --realtime '" + file + "'");
  CHECK(realtime_run.status == 0);
  CHECK(realtime_run.out == virtual_run.out);
}

}  // TEST_SUITE
