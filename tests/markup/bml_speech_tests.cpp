// Speech: text, markers, SSML descriptions, the pre-1.0 forms of the seed lecture (GALA 2006
// example), and the other dialect entry points (mindmakers, SmartBody).
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "bml_test_util.h"

using namespace anima::markup;
using anima::markup::test::binding;
using anima::markup::test::readString;

namespace {

constexpr const char* kNs = "xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\"";

// shared/seed/000_3cebace694bfe9ad.txt lines 720-733, with the tags self-closed.
constexpr const char* kSeedExample = R"(<bml>
  <speech id="s1" start="0.0" type="audio/x-wav"
    ref="utterancel.wav" text="this is very nice">
    <tm id="tm1" time="0.1" /> <!-- This is -->
    <tm id="tm2" time="1.1" /> <!-- very nice -->
  </speech>
  <gesture id="g1" stroke="s1:tm2" type="BEAT"/>
  <head id="h1" stroke="g1:stroke" type="NOD"/>
  <gaze id="l1" ready="s1:tm1" relax="s1:tm2"
    target="book1"/>
</bml>
)";

}  // namespace

TEST_SUITE("markup") {
  TEST_CASE("seedLectureExampleReadsMarkersTimesAndBindings") {
    auto r = readString(kSeedExample, "seed.bml");
    INFO(r.dump());
    REQUIRE(r.doc.blocks.size() == 1);
    const Block& b = r.doc.blocks[0];
    CHECK(b.id == "anima-1");
    CHECK(b.id_generated);
    CHECK(b.dialect == BmlDialect::Vienna);
    CHECK_FALSE(r.diags.hasErrors());
    CHECK(r.feedbackCount() == 0);
    const Behavior* s1 = r.beh("s1");
    REQUIRE(s1 != nullptr);
    CHECK(s1->text == "this is very nice");
    CHECK(s1->audio_ref == "utterancel.wav");
    REQUIRE(s1->markers.size() == 2);
    CHECK(s1->markers[0].id == "tm1");
    CHECK(s1->markers[0].time_s == doctest::Approx(0.1));
    CHECK(s1->markers[1].id == "tm2");
    CHECK(s1->markers[1].time_s == doctest::Approx(1.1));
    CHECK(binding(r.beh("g1"), "stroke")->ref.behavior == "s1");
    CHECK(binding(r.beh("g1"), "stroke")->ref.sync == "tm2");
    CHECK(binding(r.beh("h1"), "stroke")->ref.behavior == "g1");
    CHECK(binding(r.beh("h1"), "stroke")->ref.sync == "stroke");
    CHECK(binding(r.beh("l1"), "ready")->ref.sync == "tm1");
    CHECK(binding(r.beh("l1"), "relax")->ref.sync == "tm2");
    CHECK(r.beh("g1")->lexeme == "BEAT");
    CHECK(r.beh("h1")->lexeme == "NOD");
    CHECK(r.beh("l1")->param("target")->text == "book1");
    const Diagnostic* audio = r.first("AUDIO_NOT_FOUND");
    REQUIRE(audio != nullptr);
    CHECK(audio->severity == Severity::Warning);
    CHECK(audio->bml_type == BmlWarning::None);
    CHECK(audio->pos == SourcePos{3, 5});
    CHECK(r.first("GENERATED_ID") != nullptr);
    CHECK(r.first("DIALECT_VIENNA") != nullptr);
  }

  TEST_CASE("seedLectureFirstExampleGetsGeneratedBehaviourIds") {
    auto r = readString("<bml>\n <gaze target=\"PERSON1\" />\n <speech> Welcome to my humble abode </speech>\n"
                        " <head type=\"NOD\" />\n</bml>\n");
    REQUIRE(r.doc.blocks.size() == 1);
    CHECK(r.doc.blocks[0].behaviors.size() == 3);
    REQUIRE(r.beh("anima-speech-1") != nullptr);
    CHECK(r.beh("anima-speech-1")->text == "Welcome to my humble abode");
    CHECK(r.beh("anima-head-1")->lexeme == "NOD");
    CHECK(r.beh("anima-gaze-1")->param("target")->text == "PERSON1");
    CHECK(r.feedbackCount() == 0);
  }

  TEST_CASE("speechMarkersCountTheWordsBeforeThem") {
    auto r = readString(std::string("<bml ") + kNs + " id=\"b\"><speech id=\"s1\"><text>\n  Welcome <sync id=\"tm1\"/>ladies\tand <sync id=\"tm2\"/> gentlemen!<sync id=\"tm3\"/></text></speech></bml>");
    const Behavior* s = r.beh("s1");
    REQUIRE(s != nullptr);
    CHECK(s->text == "Welcome ladies and gentlemen!");
    REQUIRE(s->markers.size() == 3);
    CHECK(s->markers[0].word_index == 1);
    CHECK(s->markers[1].word_index == 3);
    CHECK(s->markers[2].word_index == 4);
    CHECK(std::isnan(s->markers[0].time_s));
    CHECK(r.diags.size() == 0);
  }

  TEST_CASE("ssmlDescriptionWinsOverTheCoreTextAndUnknownDescriptionsAreIgnored") {
    auto r = readString(std::string("<bml ") + kNs + R"( id="b">
<speech id="s1"><text>Plain <sync id="a"/>text</text>
  <description priority="1" type="application/ssml+xml">
    <speak xmlns="http://www.w3.org/2001/10/synthesis">Rich <prosody rate="slow">spoken</prosody> <mark name="s1:m1"/>words</speak>
  </description>
  <description priority="5" type="murml-description"><murml/></description>
</speech>
<head id="h1" lexeme="NOD" start="s1:m1"/>
</bml>)");
    const Behavior* s = r.beh("s1");
    REQUIRE(s != nullptr);
    CHECK(s->text == "Rich spoken words");
    REQUIRE(s->markers.size() == 1);
    CHECK(s->markers[0].id == "m1");
    CHECK(s->markers[0].word_index == 2);
    CHECK(r.beh("h1") != nullptr);
    CHECK(r.diags.size() == 0);
  }

  TEST_CASE("speechWithoutTextIsAnErrorInBml1") {
    auto r = readString(std::string("<bml ") + kNs + " id=\"b\">\n<speech id=\"s1\">hello</speech></bml>");
    CHECK(r.beh("s1") == nullptr);
    REQUIRE(r.first("PARSING_FAILURE") != nullptr);
    CHECK(r.first("PARSING_FAILURE")->pos == SourcePos{2, 1});
  }

  TEST_CASE("badMarkerTimeIsAnErrorAtTheAttribute") {
    auto r = readString("<bml id=\"b\"><speech id=\"s1\" text=\"x\"><tm id=\"t\" time=\"nan\"/></speech></bml>");
    CHECK(r.beh("s1") == nullptr);
    REQUIRE(r.first("PARSING_FAILURE") != nullptr);
    CHECK(r.first("PARSING_FAILURE")->pos == SourcePos{1, 49});
  }

  TEST_CASE("mindmakersSpeechWithEmptyNamespaceAndMarksAndCharacter") {
    auto r = readString(R"(<bml xmlns="http://www.mindmakers.org/projects/BML" id="g1" character="Greta" composition="blend">
<speech xmlns="" id="s1" language="english" text="Hi there"><tm id="tm1"/></speech>
<gesture id="b1" lexeme="Beat_Pos_B_Social" start="-1" end="s1:tm1"/>
</bml>)");
    REQUIRE(r.doc.blocks.size() == 1);
    CHECK(r.doc.blocks[0].character == "Greta");
    CHECK(r.doc.blocks[0].composition == Composition::Merge);
    CHECK(r.doc.blocks[0].dialect == BmlDialect::Mindmakers);
    CHECK(r.beh("s1") != nullptr);
    REQUIRE(r.beh("b1") != nullptr);
    CHECK(r.beh("b1")->lexeme == "BEAT_POS_B_SOCIAL");
    CHECK(binding(r.beh("b1"), "start")->ref.offset_s == doctest::Approx(-1.0));
    CHECK(r.feedbackCount() == 0);
    CHECK(r.first("DIALECT_MINDMAKERS") != nullptr);
  }

  TEST_CASE("smartBodyActWrapperAndSelfRelativeReferences") {
    auto r = readString(R"(<act><participant id="brad" role="actor"/><bml>
<head type="NOD" repeats="2" id="h1" end="start+5" sbm:velocity="2"/>
<gesture id="g1" lexeme="DEICTIC" type="YOU" stroke_start="1"/>
</bml></act>)");
    REQUIRE(r.doc.blocks.size() == 1);
    CHECK(r.doc.blocks[0].dialect == BmlDialect::SmartBody);
    const Behavior* h = r.beh("h1");
    REQUIRE(h != nullptr);
    CHECK(h->lexeme == "NOD");
    CHECK(h->number("repetition", 0) == 2);
    CHECK(binding(h, "end")->ref.behavior == "h1");
    CHECK(binding(h, "end")->ref.offset_s == doctest::Approx(5.0));
    CHECK(r.beh("g1")->lexeme == "DEICTIC_YOU");
    CHECK(binding(r.beh("g1"), "strokeStart") != nullptr);
    CHECK(r.count("CUSTOM_ATTRIBUTE_NOT_SUPPORTED") == 1);
  }

  TEST_CASE("faceFacsInTheCoreExtensionsNamespaceAndPostureChildren") {
    auto r = readString(std::string("<bml ") + kNs + R"( xmlns:ext="http://www.bml-initiative.org/bml/coreextensions-1.0" id="b">
<ext:faceFacs id="f1" au="12"/>
<posture id="p1"><stance type="sitting"/><pose part="ARMS" lexeme="arms_crossed"/></posture>
<faceLexeme id="l1" lexeme="raise_brows"/>
<locomotion id="w1" target="door"/>
</bml>)");
    INFO(r.dump());
    CHECK(r.diags.size() == 0);
    const Behavior* f = r.beh("f1");
    REQUIRE(f != nullptr);
    CHECK(f->type == BehaviorType::FaceFacs);
    CHECK(f->number("au", 0) == 12);
    CHECK(f->param("side")->text == "BOTH");
    CHECK(f->number("amount", 0) == doctest::Approx(0.5));
    CHECK(r.beh("p1")->param("stance")->text == "SITTING");
    CHECK(r.beh("p1")->param("pose.ARMS")->text == "ARMS_CROSSED");
    CHECK(r.beh("l1")->lexeme == "RAISE_BROWS");
    CHECK(r.beh("w1")->param("manner")->text == "WALK");
  }
}
