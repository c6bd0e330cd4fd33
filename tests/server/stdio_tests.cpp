// `anima serve --stdio`: the protocol as JSON lines through pipes (docs/SERVER.md, --stdio).
#include <doctest/doctest.h>

#include "cli/harness.h"
#include "server/test_util.h"
#include "server/ws_client.h"

namespace anima::test {
namespace {

const std::string kCore = std::string(ANIMA_TEST_DATA) + "/conformance/bml/realizertester/bml-1/core";

std::optional<nlohmann::json> nextJson(ServerProcess& p, std::chrono::milliseconds timeout = 10000ms) {
  auto line = p.readLine(timeout);
  if (!line) return std::nullopt;
  auto j = nlohmann::json::parse(*line, nullptr, false);
  if (!j.is_object()) return std::nullopt;
  return j;
}

// Lines until one of `type` (nullopt: none in time); feedback lines seen on the way are kept.
std::optional<nlohmann::json> untilType(ServerProcess& p, const std::string& type,
                                        std::vector<nlohmann::json>* seen = nullptr) {
  for (int i = 0; i < 10000; ++i) {
    auto j = nextJson(p);
    if (!j) return std::nullopt;
    if ((*j)["type"] == type) return j;
    if (seen) seen->push_back(*j);
  }
  return std::nullopt;
}

}  // namespace

TEST_SUITE("server") {

TEST_CASE("stdioSpeaksTheProtocolAsJsonLinesWithPerformsFeedback") {
  ServerProcess p(ANIMA_CLI, {}, true);
  auto hello = nextJson(p);
  REQUIRE(hello);
  CHECK((*hello)["type"] == "hello");
  CHECK((*hello)["anima"] == "serve/1");
  CHECK_FALSE(hello->contains("character_url"));
  REQUIRE((*hello)["characters"].size() == 1);

  // A JSON string is a document.
  p.writeLine(nlohmann::json(slurp(kCore + "/testbeatgesture.xml")).dump());
  std::vector<nlohmann::json> early;
  auto submitted = untilType(p, "submitted", &early);
  REQUIRE(submitted);
  CHECK(early.empty());
  CHECK((*submitted)["blocks"] == nlohmann::json::array({"bml1"}));
  const double t0 = (*submitted)["time"].get<double>();
  std::vector<nlohmann::json> feedback;
  for (;;) {
    auto j = nextJson(p);
    REQUIRE(j);
    if ((*j)["type"] != "feedback") continue;
    feedback.push_back(*j);
    if ((*j)["xml"].get<std::string>().find("bml1:end") != std::string::npos) break;
  }
  const RunResult perform = runAnima("perform testbeatgesture.xml@" + fixed(t0, 9), kCore);
  const auto expected = lines(perform.out);
  REQUIRE(feedback.size() == expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    const std::string xml = feedback[i]["xml"].get<std::string>();
    CAPTURE(xml);
    CHECK(stripTimes(xml) == stripTimes(expected[i]));
    const auto a = timesOf(xml), b = timesOf(expected[i]);
    REQUIRE(a.size() == b.size());
    for (size_t k = 0; k < a.size(); ++k) CHECK(std::fabs(a[k] - b[k]) <= kFrame + 0.002);
    // "time" is when the line became due: its globalTime, to within a frame.
    if (const double due = dueTime(xml); std::isfinite(due) && due > t0) {
      CHECK(feedback[i]["time"].get<double>() >= due - 0.0006);  // due: printed to 1 ms
      CHECK(feedback[i]["time"].get<double>() <= due + kFrame + 0.0006);
    }
  }

  // Pose lines after subscribing; a command with a name; a ping.
  p.writeLine(R"({"subscribe":{"poses":true}})");
  auto pose = untilType(p, "pose");
  REQUIRE(pose);
  REQUIRE((*pose)["characters"].size() == 1);
  CHECK((*pose)["characters"][0]["rotations"].size() == 4 * (*hello)["characters"][0]["bones"].size());
  CHECK((*pose)["characters"][0]["hips"].size() == 3);
  size_t morphs = 0;
  for (const auto& m : (*hello)["characters"][0]["meshes"]) morphs += m["targets"].size();
  CHECK((*pose)["characters"][0]["morphs"].size() == morphs);
  p.writeLine(R"({"subscribe":{"poses":false}})");
  p.writeLine(R"({"ping":[1,"two"]})");
  auto pong = untilType(p, "pong");
  REQUIRE(pong);
  CHECK((*pong)["pong"] == nlohmann::json::array({1, "two"}));
}

TEST_CASE("stdioAnswersBadLinesWithErrorsAndEndsOnceTheInputAndEveryBlockHaveEnded") {
  ServerProcess p(ANIMA_CLI, {"--no-idle"}, true);
  REQUIRE(nextJson(p));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"not json", "BAD_JSON"},
      {"42", "UNKNOWN_COMMAND"},
      {"{\"dance\":true}", "UNKNOWN_COMMAND"},
      {"\"\xff\xfe\"", "BAD_UTF8"},
  };
  for (const auto& item : cases) {
    const auto& line = item.first;  // not a structured binding: CAPTURE captures it (clang 14)
    const auto& code = item.second;
    CAPTURE(line);
    p.writeLine(line);
    auto e = untilType(p, "error");
    REQUIRE(e);
    CHECK((*e)["code"] == code);
  }
  p.writeLine("");  // blank lines are skipped
  // Diagnostics go to standard error as perform prints them.
  p.writeLine(nlohmann::json{{"submit", "<bml id=\"x\""}, {"name", "broken.bml"}}.dump());
  auto submitted = untilType(p, "submitted");
  REQUIRE(submitted);
  CHECK((*submitted)["ok"] == false);
  // A 2 s nod, then the end of input: every line of it still comes, then the exit.
  p.writeLine(nlohmann::json(R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="last">)"
                             R"(<head id="h1" lexeme="NOD" start="0" end="2"/></bml>)")
                  .dump());
  p.closeStdin();
  std::vector<nlohmann::json> rest;
  for (;;) {
    auto j = nextJson(p, 10000ms);
    if (!j) break;
    rest.push_back(*j);
  }
  REQUIRE_FALSE(rest.empty());
  bool ended = false;
  for (const auto& j : rest)
    ended = ended || (j["type"] == "feedback" && j["xml"].get<std::string>().find("last:end") != std::string::npos);
  CHECK(ended);
  CHECK(p.waitExit(5000ms) == std::optional<int>(0));
  CHECK(p.stderrText().find("broken.bml:1:") != std::string::npos);
}

}  // TEST_SUITE

}  // namespace anima::test
