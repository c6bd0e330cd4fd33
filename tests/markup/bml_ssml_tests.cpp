// SSML inside BML speech descriptions (bml-1.0.md §8, W3C SSML 1.1 §3.1-3.2): prosody, break,
// emphasis, say-as and sub become the IR's prosody spans and text; bad values are diagnosed at
// their attribute and ignored.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "bml_test_util.h"

using namespace anima::markup;
using anima::markup::test::readString;

namespace {

// A BML block whose speech s1 has the SSML body `speak` (line 3 starts the <speak> element).
std::string ssmlDoc(const std::string& speak, const std::string& text = "plain text") {
  return "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"b\">\n"
         "<speech id=\"s1\"><text>" + text + "</text><description priority=\"1\" type=\"application/ssml+xml\">\n"
         "<speak xmlns=\"http://www.w3.org/2001/10/synthesis\">" + speak + "</speak>\n"
         "</description></speech>\n</bml>";
}

const ProsodySpan* spanOf(const Behavior* b, std::string_view kind) {
  if (!b) return nullptr;
  for (const ProsodySpan& p : b->prosody)
    if (p.kind == kind) return &p;
  return nullptr;
}

}  // namespace

TEST_SUITE("markup") {
  TEST_CASE("ssmlProsodyBecomesSpansOverTheWordsInside") {
    auto r = readString(ssmlDoc(R"(One <prosody rate="slow" pitch="+20%" volume="loud">two three</prosody> four)"));
    INFO(r.dump());
    const Behavior* s = r.beh("s1");
    REQUIRE(s != nullptr);
    CHECK(s->text == "One two three four");
    CHECK(r.diags.size() == 0);
    for (const char* kind : {"rate", "pitch", "volume"}) {
      const ProsodySpan* p = spanOf(s, kind);
      REQUIRE_MESSAGE(p != nullptr, kind);
      CHECK(p->first_word == 1);
      CHECK(p->end_word == 3);
    }
    CHECK(spanOf(s, "rate")->scale == doctest::Approx(0.75));
    CHECK(spanOf(s, "pitch")->scale == doctest::Approx(1.2));
    CHECK(spanOf(s, "volume")->scale == doctest::Approx(1.5));
  }

  TEST_CASE("ssmlProsodyValuesInEveryFormTheRecommendationAllows") {
    struct Case {
      const char* attribute;
      const char* value;
      double scale;
    };
    const Case cases[] = {
        {"rate", "x-slow", 0.5},   {"rate", "150%", 1.5},     {"rate", "+20%", 1.2},    {"rate", "-20%", 0.8},
        {"rate", "1.25", 1.25},    {"rate", "default", 1.0},  {"pitch", "x-high", 1.3}, {"pitch", "-10%", 0.9},
        {"pitch", "+12st", 2.0},   {"pitch", "-12st", 0.5},   {"volume", "+6dB", 1.9953}, {"volume", "-6dB", 0.5012},
        {"volume", "50%", 0.5},    {"volume", "+10%", 1.1},   {"volume", "50", 0.5},    {"volume", "x-soft", 0.25},
        {"volume", "silent", 0.0},
    };
    for (const Case& c : cases) {
      auto r = readString(ssmlDoc(std::string("a <prosody ") + c.attribute + "=\"" + c.value + "\">b</prosody>"));
      INFO(c.attribute << "=" << c.value << "\n" << r.dump());
      CHECK(r.diags.size() == 0);
      const ProsodySpan* p = spanOf(r.beh("s1"), c.attribute);
      REQUIRE(p != nullptr);
      CHECK(p->value == c.value);
      CHECK(p->scale == doctest::Approx(c.scale).epsilon(0.001));
    }
  }

  TEST_CASE("ssmlPitchInHertzIsKeptForTheVoiceToResolve") {
    auto r = readString(ssmlDoc(R"(a <prosody pitch="120Hz">b</prosody> <prosody pitch="+10Hz">c</prosody>)"));
    CHECK(r.diags.size() == 0);
    const Behavior* s = r.beh("s1");
    REQUIRE(s != nullptr);
    REQUIRE(s->prosody.size() == 2);
    CHECK(s->prosody[0].value == "120Hz");
    CHECK(s->prosody[1].value == "+10Hz");
    CHECK(s->prosody[0].scale == 1.0);
  }

  TEST_CASE("ssmlBreakIsASpanOfNoWordsBeforeTheNextWordInSeconds") {
    auto r = readString(ssmlDoc(R"(one <break time="500ms"/>two <break strength="strong"/>three <break/>four <break time="2s"/>)"));
    INFO(r.dump());
    const Behavior* s = r.beh("s1");
    REQUIRE(s != nullptr);
    CHECK(s->text == "one two three four");
    std::vector<std::pair<uint32_t, std::string>> breaks;
    for (const ProsodySpan& p : s->prosody)
      if (p.kind == "break") breaks.emplace_back(p.first_word, p.value);
    REQUIRE(breaks.size() == 4);
    CHECK(breaks[0] == std::pair<uint32_t, std::string>{1, "0.5"});
    CHECK(breaks[1] == std::pair<uint32_t, std::string>{2, "1"});
    CHECK(breaks[2] == std::pair<uint32_t, std::string>{3, "0.5"});
    CHECK(breaks[3] == std::pair<uint32_t, std::string>{4, "2"});  // after the last word: trailing silence
  }

  TEST_CASE("ssmlEmphasisSayAsAndSubKeepOrReplaceTheText") {
    auto r = readString(ssmlDoc(R"(<emphasis level="strong">Big</emphasis> <emphasis>news</emphasis> on <say-as interpret-as="date">2024-05-01</say-as> from the <sub alias="World Wide Web">WWW</sub>.)"));
    INFO(r.dump());
    const Behavior* s = r.beh("s1");
    REQUIRE(s != nullptr);
    CHECK(s->text == "Big news on 2024-05-01 from the World Wide Web .");
    CHECK(r.diags.size() == 0);
    REQUIRE(s->prosody.size() == 3);
    CHECK(s->prosody[0].kind == "emphasis");
    CHECK(s->prosody[0].value == "strong");
    CHECK(s->prosody[0].first_word == 0);
    CHECK(s->prosody[0].end_word == 1);
    CHECK(s->prosody[1].value == "moderate");  // the default level
    CHECK(s->prosody[2].kind == "say-as");
    CHECK(s->prosody[2].value == "date");
    CHECK(s->prosody[2].first_word == 3);
  }

  TEST_CASE("ssmlMarksCountTheWordsOfAnAliasAndSitAfterNestedSpans") {
    auto r = readString(ssmlDoc(R"(<prosody rate="fast">a <emphasis>b <mark name="m1"/>c</emphasis></prosody> <sub alias="x y">z</sub> <mark name="m2"/>d)"));
    const Behavior* s = r.beh("s1");
    REQUIRE(s != nullptr);
    REQUIRE(s->markers.size() == 2);
    CHECK(s->markers[0].word_index == 2);
    CHECK(s->markers[1].word_index == 5);
    CHECK(spanOf(s, "rate")->end_word == 3);
    CHECK(spanOf(s, "emphasis")->first_word == 1);
    CHECK(spanOf(s, "emphasis")->end_word == 3);
  }

  TEST_CASE("badSsmlValuesAreWarnedAtTheirAttributeAndIgnored") {
    // Line 3 is the <speak> line; columns count from its '<'.
    const std::string speak = R"(a <prosody rate="quick">b</prosody> <break time="5 parsecs"/>c <emphasis level="loud">d</emphasis> <prosody volume="+6">e</prosody>)";
    auto r = readString(ssmlDoc(speak), "bad.bml");
    INFO(r.dump());
    const Behavior* s = r.beh("s1");
    REQUIRE(s != nullptr);  // bad prosody does not drop the speech
    CHECK(s->text == "a b c d e");
    CHECK(r.count("SSML_BAD_VALUE") == 4);
    CHECK(r.feedbackCount() == 0);
    const size_t speak_col = std::string("<speak xmlns=\"http://www.w3.org/2001/10/synthesis\">").size() + 1;
    const Diagnostic* d = r.first("SSML_BAD_VALUE");
    REQUIRE(d != nullptr);
    CHECK(d->severity == Severity::Warning);
    CHECK(d->pos.line == 3);
    CHECK(d->pos.column == speak_col + speak.find("rate="));
    CHECK(formatDiagnostic(*d).starts_with("bad.bml:3:"));
    CHECK(spanOf(s, "rate") == nullptr);
    CHECK(spanOf(s, "break") == nullptr);
    CHECK(spanOf(s, "volume") == nullptr);
    REQUIRE(spanOf(s, "emphasis") != nullptr);  // the element stays, at its default level
    CHECK(spanOf(s, "emphasis")->value == "moderate");
  }

  TEST_CASE("unknownSsmlElementsAreWarnedAndTheirTextSpoken") {
    auto r = readString(ssmlDoc(R"(a <whisper>b c</whisper> <s>d</s> <lexicon uri="x.pls"/>e)"));
    const Behavior* s = r.beh("s1");
    REQUIRE(s != nullptr);
    CHECK(s->text == "a b c d e");
    CHECK(r.count("SSML_NOT_SUPPORTED") == 1);
    REQUIRE(r.first("SSML_NOT_SUPPORTED") != nullptr);
    CHECK(r.first("SSML_NOT_SUPPORTED")->pos.line == 3);
  }

  TEST_CASE("theHighestPrioritySsmlDescriptionIsSpokenNotTheTextNorALowerOne") {
    auto r = readString(R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="b">
<speech id="s1"><text>plain</text>
<description priority="1" type="application/ssml+xml"><speak>low <prosody rate="fast">one</prosody></speak></description>
<description priority="3" type="application/ssml+xml"><speak>high <prosody rate="slow">two</prosody></speak></description>
<description priority="9" type="audio/x-wav">unsupported</description>
</speech></bml>)");
    const Behavior* s = r.beh("s1");
    REQUIRE(s != nullptr);
    CHECK(s->text == "high two");
    REQUIRE(s->prosody.size() == 1);
    CHECK(s->prosody[0].scale == doctest::Approx(0.75));
  }

  TEST_CASE("prosodyInsideCoreTextIsOnlyText") {
    // <text> is BML's own content: an SSML-looking element there shapes nothing.
    auto r = readString(R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="b"><speech id="s1"><text>a <prosody rate="slow">b</prosody></text></speech></bml>)");
    const Behavior* s = r.beh("s1");
    REQUIRE(s != nullptr);
    CHECK(s->text == "a b");
    CHECK(s->prosody.empty());
  }
}
