// Sync references are resolved once, by the reader (markup/bml_constraints.cpp): the scheduler
// looks up what the reader kept and diagnoses only what a run can tell.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "markup/reader.h"
#include "test_util.h"

using namespace anima;
using namespace anima::scheduler::test;

namespace {

struct ReadAndSolved {
  markup::Diagnostics read;  // the reader's diagnostics; the scheduler's are solved.diags
  Solved solved;
};

ReadAndSolved readAndSolve(const std::string& body) {
  ReadAndSolved r;
  markup::ReadOptions options;
  options.file = "t.bml";
  markup::Document doc = markup::readDocument(
      "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"bml1\">\n" + body + "</bml>\n", options, r.read);
  REQUIRE(doc.blocks.size() == 1);
  r.solved = solve(std::move(doc.blocks[0]));
  return r;
}

}  // namespace

TEST_SUITE("scheduler") {

TEST_CASE("theReaderKeepsAReferenceToAHeadIterationExactlyWhenThePlanHasThatKey") {
  // A head plans at most kMaxStrokeCycles cycles, whatever its repetition: stroke:999 is its
  // last iteration key, and a reference to stroke:1000 is the reader's error, not the
  // scheduler's.
  ReadAndSolved r = readAndSolve(
      "<head id=\"h1\" lexeme=\"NOD\" repetition=\"1500\"/>\n"
      "<gesture id=\"g1\" lexeme=\"BEAT\" stroke=\"h1:stroke:999\"/>\n"
      "<gesture id=\"g2\" lexeme=\"BEAT\" stroke=\"h1:stroke:1000\"/>\n"
      "<constraint><synchronize><sync ref=\"h1:stroke:1200\"/><sync ref=\"g1:end\"/></synchronize></constraint>\n");
  REQUIRE(r.read.size() == 2);
  CHECK(r.read.items()[0].code == "PARSING_FAILURE");
  CHECK(r.read.items()[0].pos == markup::SourcePos{4, 32});  // g2's stroke=
  CHECK(r.read.items()[0].message.find("no sync point \"stroke:1000\"") != std::string::npos);
  CHECK(r.read.items()[1].pos == markup::SourcePos{5, 32});  // the constraint's <sync ref>
  CHECK(r.read.items()[1].message.find("constraint dropped") != std::string::npos);
  const Solved& s = r.solved;
  REQUIRE(s.ok);
  CHECK(s.diags.size() == 0);
  REQUIRE(s.plan.behaviors.size() == 2);
  CHECK(std::isnan(s.at("h1", "stroke:1000")));
  CHECK(s.at("g1", "stroke") == doctest::Approx(s.at("h1", "stroke:999")));
}

TEST_CASE("referencesTheReaderDroppedAreNotDiagnosedAgainWhenScheduling") {
  ReadAndSolved r = readAndSolve(
      "<gesture id=\"g1\" lexeme=\"BEAT\" stroke=\"nobody:stroke\"/>\n"
      "<gesture id=\"g2\" lexeme=\"BEAT\" stroke=\"g3:attackPeak\"/>\n"
      "<gesture id=\"g3\" lexeme=\"BEAT\" start=\"-1\"/>\n"
      "<gesture id=\"g4\" lexeme=\"BEAT\" start=\"g1:end\"/>\n"
      "<gesture id=\"g5\" lexeme=\"BEAT\"/>\n");
  CHECK(r.read.size() == 4);
  const Solved& s = r.solved;
  REQUIRE(s.ok);
  CHECK(s.diags.size() == 0);
  REQUIRE(s.plan.behaviors.size() == 1);
  CHECK(s.plan.ir(s.plan.behaviors[0]).id == "g5");
}

TEST_CASE("aHandMadeBlockThatNamesAPointItDoesNotHaveLosesThatBehaviourAsIfItsTargetWereDropped") {
  // No reader makes such a block (scheduleBlock's precondition); it is still planned safely.
  markup::Block b;
  auto g1 = behavior("g1", markup::BehaviorType::Gesture, "BEAT");
  bind(g1, "stroke", ref("nobody", "stroke"));
  auto g2 = behavior("g2", markup::BehaviorType::Gesture, "BEAT");
  bind(g2, "stroke", ref("g3", "attackPeak"));
  auto g3 = behavior("g3", markup::BehaviorType::Gesture, "BEAT");
  bind(g3, "attackPeak", ref("g4", "stroke"));
  b.behaviors = {g1, g2, g3, behavior("g4", markup::BehaviorType::Gesture, "BEAT")};
  Solved s = solve(std::move(b));
  REQUIRE(s.ok);
  REQUIRE(s.plan.behaviors.size() == 1);
  CHECK(s.plan.ir(s.plan.behaviors[0]).id == "g4");
  REQUIRE(s.diags.size() == 3);
  for (const auto& d : s.diags.items()) {
    CHECK(d.severity == markup::Severity::Warning);
    CHECK(d.bml_type == markup::BmlWarning::IMPOSSIBLE_TO_SCHEDULE);
  }
}

}  // TEST_SUITE
