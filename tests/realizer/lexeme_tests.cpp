// Generators' own lexemes (Greta, MPML's Microsoft Agent acts, a user's lexicon) reach the
// closest realization with one warning, instead of being dropped.
#include <doctest/doctest.h>

#include "realizer/behaviors/lexeme_resolver.h"
#include "scheduler/lexicon.h"
#include "tests/realizer/harness.h"

using namespace anima;
using namespace anima::test;
using B = character::HumanBone;

namespace {

struct Planned {
  realizer::Session session;
  std::vector<std::string> warnings;
  explicit Planned(const std::string& doc, std::shared_ptr<const realizer::LexemeResolver> lexemes = nullptr)
      : session([&] {
          realizer::SessionOptions o;
          o.lexemes = std::move(lexemes);
          return o;
        }()) {
    session.submit(doc, "t.xml", ".", 0.0);
    for (const auto& i : session.issues()) warnings.push_back(i.diagnostic.message);
  }
  const markup::Behavior* behavior(const std::string& id) {
    for (const auto& p : session.plans())
      for (const auto& b : p.behaviors)
        if (p.ir(b).id == id) return &p.ir(b);
    return nullptr;
  }
};

}  // namespace

TEST_SUITE("realizer") {

TEST_CASE("gretaGestureNamesAreReadByTheirPartsWithOneWarningEach") {
  Planned p(bml(R"(<gesture id="g1" lexeme="GREET_GES_R" start="0.2"/>
                   <gesture id="g2" lexeme="BEAT_GES_L" start="2.0"/>
                   <gesture id="g3" lexeme="DEICTIC_YOU" start="4.0"/>
                   <gesture id="g4" lexeme="XYZZY" start="6.0"/>)"));
  REQUIRE(p.behavior("g1"));
  CHECK(p.behavior("g1")->lexeme == "WAVE");
  CHECK(p.behavior("g1")->param("mode")->text == "RIGHT_HAND");
  REQUIRE(p.behavior("g2"));
  CHECK(p.behavior("g2")->lexeme == "BEAT");
  CHECK(p.behavior("g2")->param("mode")->text == "LEFT_HAND");
  REQUIRE(p.behavior("g3"));
  CHECK(p.behavior("g3")->lexeme == "DEICTIC");
  CHECK_FALSE(p.behavior("g4"));  // nothing fits: dropped as before
  int read_as = 0, dropped = 0;
  for (const auto& w : p.warnings) {
    read_as += w.find(" read as ") != std::string::npos ? 1 : 0;
    dropped += w.find("XYZZY") != std::string::npos ? 1 : 0;
  }
  CHECK(read_as == 3);
  CHECK(dropped == 1);
}

TEST_CASE("headDirectionsInAGeneratorsNameBecomeTheClosestHeadMotion") {
  CHECK(realizer::headLexemeByParts("DOWN_ASIDE_LEFT") == "TILT_LEFT");
  CHECK(realizer::headLexemeByParts("UP") == "TURN_UP");
  CHECK(realizer::headLexemeByParts("HEAD_NOD_SMALL") == "NOD");
  CHECK(realizer::headLexemeByParts("Y").empty());
  Planned p(bml(R"(<head id="h1" lexeme="DOWN_ASIDE_LEFT" start="0.2"/><head id="h2" lexeme="Y" start="2"/>)"));
  REQUIRE(p.behavior("h1"));
  CHECK(p.behavior("h1")->lexeme == "TILT_LEFT");
  CHECK_FALSE(p.behavior("h2"));
}

TEST_CASE("anMpmlActOfMicrosoftAgentIsRealizedNotDropped") {
  const std::string mpml = R"(<?xml version="1.0"?>
<mpml><head><agent id="ken" character="ken"/></head>
<body><seq><act agent="ken" act="Greet"/><act agent="ken" act="Explain"/></seq></body></mpml>)";
  Planned p(mpml);
  int gestures = 0;
  for (const auto& plan : p.session.plans())
    for (const auto& b : plan.behaviors) gestures += plan.ir(b).type == markup::BehaviorType::Gesture ? 1 : 0;
  CHECK(gestures == 2);
}

TEST_CASE("aUsersLexiconAddsALexemeThatBorrowsItsTimingAndIsRealizedFromItsOwnPoses") {
  realizer::GestureLexicon lexicon = realizer::GestureLexicon::builtIn();
  const auto error = lexicon.merge(R"({"gestures": {"SALUTE": {"hands": "RIGHT", "timing": "HELLO",
      "ready": {"upper": [-0.7, 0.2, 0.3], "elbow": 120, "supination": 0, "shape": "FLAT"},
      "stroke": [{"upper": [-0.72, 0.25, 0.3], "elbow": 135, "supination": 0, "wrist": [-20, 0], "shape": "FLAT"}]}}})");
  REQUIRE_FALSE(error);
  auto resolver = std::make_shared<realizer::LexemeResolver>(lexicon);
  Planned p(bml(R"(<gesture id="g1" lexeme="SALUTE" start="0.2"/>)"), resolver);
  REQUIRE(p.behavior("g1"));
  CHECK(p.behavior("g1")->lexeme == "HELLO");
  CHECK(p.behavior("g1")->param("form")->text == "SALUTE");
  CHECK(p.warnings.empty());
  // Realized from SALUTE's poses: the hand goes up to the head.
  realizer::RealizeOptions o;
  o.lexicon = &lexicon;
  markup::Diagnostics d;
  const auto r = realizer::realize(p.session.plans(), character::defaultCharacter(), o, d);
  CHECK(r.realized == 1);
  CHECK(d.size() == 0);
  const Sampled s = realizeDefault(bml(R"(<gesture id="g1" lexeme="SALUTE" start="0.2"/>)"), o);
  const size_t f = s.frameAt(s.sync("g1", "stroke"));
  const Sampled hello = realizeDefault(bml(R"(<gesture id="g1" lexeme="HELLO" start="0.2"/>)"), o);
  // SALUTE's own poses, not HELLO's whose timing it borrows: the upper arm is raised higher.
  CHECK(s.pos(f, B::rightLowerArm).y > hello.pos(hello.frameAt(hello.sync("g1", "stroke")), B::rightLowerArm).y + 0.1f);
}

TEST_CASE("aMalformedLexiconIsRefusedWithWhereAndWhyAndLeavesTheLexiconAsItWas") {
  realizer::GestureLexicon lexicon = realizer::GestureLexicon::builtIn();
  const size_t before = lexicon.forms().size();
  const auto error = lexicon.merge(R"({"gestures": {"BAD": {"ready": {"upper": [1, 2]}, "stroke": []}}})");
  REQUIRE(error);
  CHECK(error->find("gestures.BAD.ready.upper") != std::string::npos);
  CHECK(lexicon.forms().size() == before);
  CHECK(lexicon.merge("not json"));
}

TEST_CASE("theBuiltInLexiconCoversEveryGestureLexemeTheSchedulerKnows") {
  const auto& lexicon = realizer::GestureLexicon::builtIn();
  for (const auto& e : scheduler::lexiconEntries()) {
    if (e.type != markup::BehaviorType::Gesture || e.lexeme.empty()) continue;
    CAPTURE(e.lexeme);
    CHECK(lexicon.find(e.lexeme));
  }
}

}  // TEST_SUITE
