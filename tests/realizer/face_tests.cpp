// The face on realized documents: expressions in proportion to amount, envelopes on their sync
// points, speech that opens and closes the mouth, blinks, and channels a character lacks.
#include <doctest/doctest.h>

#include <algorithm>
#include <map>

#include "character/gltf_reader.h"
#include "tests/realizer/harness.h"

using namespace anima;
using namespace anima::test;

namespace {

// Weight of a morph target at every frame (largest over the meshes that have it).
std::vector<float> morph(const Sampled& s, const character::Character& ch, const std::string& name) {
  const auto& a = s.realized.animation;
  std::vector<float> out(a.frames, 0.0f);
  for (const auto& track : a.morphs) {
    const auto& names = ch.meshes[static_cast<size_t>(track.mesh)].target_names;
    auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) continue;
    const size_t k = static_cast<size_t>(it - names.begin());
    for (size_t f = 0; f < a.frames; ++f) out[f] = std::max(out[f], track.weights[f * names.size() + k]);
  }
  return out;
}

std::vector<float> morph(const Sampled& s, const std::string& name) { return morph(s, character::defaultCharacter(), name); }

}  // namespace

TEST_SUITE("realizer") {

TEST_CASE("aFullSmileHoldsAboveHalfBetweenAttackPeakAndRelaxAndFadesAfterItsEnd") {
  realizer::RealizeOptions o;
  o.idle = false;
  const Sampled s = realizeDefault(bml(R"(<faceLexeme id="f1" lexeme="RAISE_MOUTH_CORNERS" amount="1" start="0.2" attackPeak="0.6" relax="2.0" end="2.4"/>)"), o);
  const auto smile = morph(s, "mouthSmileLeft"), smile_r = morph(s, "mouthSmileRight");
  for (size_t f = s.frameAt(0.6); f <= s.frameAt(2.0); ++f) {
    CHECK(smile[f] > 0.5f);
    CHECK(smile_r[f] > 0.5f);
  }
  CHECK(smile[s.frameAt(0.1)] < 0.02f);
  for (size_t f = s.frameAt(2.45); f < s.frames(); ++f) CHECK(smile[f] < 0.02f);
  // Continuous: no jump above 0.35 per frame.
  for (size_t f = 1; f < s.frames(); ++f) CHECK(std::abs(smile[f] - smile[f - 1]) <= 0.35f);
}

TEST_CASE("amountScalesTheExpressionAndAu4LowersTheBrows") {
  realizer::RealizeOptions o;
  o.idle = false;
  const std::string doc = R"(<faceLexeme id="f1" lexeme="RAISE_BROWS" amount="AMOUNT" start="0.2" attackPeak="0.5" relax="1.5" end="1.8"/>)";
  auto at = [&](const std::string& amount) {
    std::string d = doc;
    d.replace(d.find("AMOUNT"), 6, amount);
    const Sampled s = realizeDefault(bml(d), o);
    return morph(s, "browInnerUp")[s.frameAt(1.0)];
  };
  const float weak = at("0.3"), strong = at("1.0");
  CHECK(strong > 0.6f);
  CHECK(weak < 0.6f * strong);
  CHECK(weak > 0.1f);
  const Sampled facs = realizeDefault(bml(R"(<faceFacs id="f1" au="4" amount="1" start="0.2" attackPeak="0.5" relax="1.5" end="1.8"/>)"), o);
  CHECK(morph(facs, "browDownLeft")[facs.frameAt(1.0)] > 0.5f);
  CHECK(morph(facs, "browDownRight")[facs.frameAt(1.0)] > 0.5f);
  CHECK(morph(facs, "browInnerUp")[facs.frameAt(1.0)] < 0.05f);
}

TEST_CASE("speechOpensTheMouthAboutOncePerSyllableAndClosesItAfterwards") {
  realizer::RealizeOptions o;
  o.idle = false;
  // 12 syllables.
  const Sampled s = realizeDefault(bml(R"(<speech id="s1"><text>Today we will talk about the weather and the sea.</text></speech>)"), o);
  const auto jaw = morph(s, "jawOpen");
  // Openings: maxima that rise 0.05 above the preceding minimum and fall 0.05 below them again.
  const int opens = countPeaks(jaw, 0.05f);
  float widest = 0;
  for (float w : jaw) widest = std::max(widest, w);
  CHECK(widest > 0.35f);
  CHECK(opens >= 8);
  CHECK(opens <= 16);
  const double end = s.sync("s1", "end");
  for (size_t f = s.frameAt(end + 0.25); f < s.frames(); ++f) {
    CHECK(jaw[f] < 0.05f);
    for (const char* v : {"viseme_aa", "viseme_O", "viseme_E", "viseme_PP"}) CHECK(morph(s, v)[f] < 0.05f);
  }
  // The timeline lists visemes with times inside the speech.
  REQUIRE(!s.realized.visemes.empty());
  CHECK(s.realized.visemes.front().time_s >= s.sync("s1", "start") - 1e-9);
  CHECK(s.realized.visemes.back().time_s <= end);
}

TEST_CASE("pAndBAndMCloseTheLips") {
  realizer::RealizeOptions o;
  o.idle = false;
  const Sampled s = realizeDefault(bml(R"(<speech id="s1"><text>Mama bought a map.</text></speech>)"), o);
  const auto pp = morph(s, "viseme_PP");
  float best = 0;
  for (float w : pp) best = std::max(best, w);
  CHECK(best > 0.6f);
}

TEST_CASE("blinksComeAtAConversationalRateAndStopWithoutIdle") {
  const Sampled s = realizeDefault(bml(R"(<wait id="w1" start="0" end="60"/><gaze id="z1" target="left" start="20" end="22"/>)"));
  const auto blink = morph(s, "eyeBlinkLeft");
  int blinks = 0;
  bool closed = false;
  for (float w : blink) {
    if (!closed && w > 0.8f) ++blinks, closed = true;
    if (closed && w < 0.2f) closed = false;
  }
  CHECK(blinks >= 18);
  CHECK(blinks <= 36);
  realizer::RealizeOptions o;
  o.idle = false;
  const Sampled still = realizeDefault(bml(R"(<wait id="w1" start="0" end="10"/>)"), o);
  for (float w : morph(still, "eyeBlinkLeft")) CHECK(w == 0.0f);
}

TEST_CASE("aCharacterWithoutTheShapesGetsOneWarningAndTheRestRuns") {
  auto ch = character::loadCharacter(std::string(ANIMA_TEST_DATA) + "/assets/RobotExpressive.glb");
  REQUIRE(ch);
  const Sampled s = realizeOn(ch.value(), bml(R"(<faceLexeme id="f1" lexeme="RAISE_BROWS" amount="1" start="0.2" end="1.5"/>
                                                 <head id="h1" lexeme="NOD" start="0.2"/>)"));
  int lacks = 0;
  for (const auto& d : s.diagnostics.items()) lacks += d.code == "CHARACTER_LACKS_CHANNEL" ? 1 : 0;
  CHECK(lacks == 1);
  CHECK(s.realized.realized == 2);
}

TEST_CASE("emotionsFromFmlVhmlAndMpmlShowOnTheFace") {
  realizer::RealizeOptions o;
  o.idle = false;
  for (const char* lexeme : {"JOY", "ANGER", "SADNESS", "SURPRISE", "THINKING", "CONFUSION"}) {
    CAPTURE(lexeme);
    const Sampled s = realizeDefault(bml(std::string("<faceLexeme id=\"f1\" lexeme=\"") + lexeme + "\" amount=\"1\" start=\"0.2\" attackPeak=\"0.5\" relax=\"1.5\" end=\"1.8\"/>"), o);
    CHECK(s.diagnostics.size() == 0);
    float any = 0;
    for (const auto& track : s.realized.animation.morphs)
      for (size_t k = 0; k < track.weights.size(); ++k) any = std::max(any, track.weights[k]);
    CHECK(any > 0.3f);
  }
}

}  // TEST_SUITE

TEST_SUITE("realizer") {

TEST_CASE("usctIctSpeechOutputsLipsAreRealizedAsTheSpeechsVisemes") {
  const std::string doc = R"(<bml>
  <speech id="sp1"><text>Hello</text></speech>
  <lips viseme="Eh" articulation="1.0" start="0.17" ready="0.17" relax="0.31" end="0.31" />
  <lips viseme="L" articulation="1.0" start="0.31" ready="0.31" relax="0.4" end="0.4" />
  <lips viseme="Ow" articulation="1.0" start="0.4" ready="0.4" relax="0.62" end="0.62" />
  <lips viseme="BMP" articulation="1.0" start="0.62" ready="0.62" relax="0.7" end="0.7" />
</bml>)";
  realizer::RealizeOptions o;
  o.idle = false;
  const Sampled s = realizeDefault(doc, o);
  int unsupported = 0;
  for (const auto& d : s.diagnostics.items()) unsupported += d.code == "BEHAVIOR_TYPE_NOT_SUPPORTED" ? 1 : 0;
  CHECK(unsupported == 0);
  // Exactly the markup's visemes, at the markup's times (the speech's own are not added).
  REQUIRE(s.realized.visemes.size() == 4);
  const char* want[] = {"E", "nn", "oh", "PP"};
  const double at[] = {0.17, 0.31, 0.4, 0.62};
  for (size_t i = 0; i < 4; ++i) {
    CHECK(s.realized.visemes[i].viseme == want[i]);
    CHECK(s.realized.visemes[i].time_s == doctest::Approx(at[i]).epsilon(1e-6));
  }
  const auto pp = morph(s, "viseme_PP"), close = morph(s, "mouthClose");
  const size_t f = s.frameAt(0.66);
  CHECK(pp[f] > 0.6f);
  CHECK(close[f] > 0.5f);
}

}  // TEST_SUITE

TEST_SUITE("realizer") {

TEST_CASE("aCharacterWithoutTheBonesABehaviourNeedsGetsOneWarning") {
  auto ch = character::loadCharacter(std::string(ANIMA_TEST_DATA) + "/fuzz/gltf/skinned_triangle_morph.glb");
  REQUIRE(ch);
  const Sampled s = realizeOn(ch.value(), bml(R"(<gesture id="g1" lexeme="BEAT" start="0.2"/><head id="h1" lexeme="NOD" start="0.5"/>)"));
  int lacks = 0;
  for (const auto& d : s.diagnostics.items())
    if (d.code == "CHARACTER_LACKS_BONE") {
      ++lacks;
      CHECK(d.message.find("rightUpperArm") != std::string::npos);
      CHECK(d.message.find("head") != std::string::npos);
    }
  CHECK(lacks == 1);
  // The default character has them all: no such warning.
  const Sampled full = realizeDefault(bml(R"(<gesture id="g1" lexeme="BEAT" start="0.2"/>)"));
  for (const auto& d : full.diagnostics.items()) CHECK(d.code != "CHARACTER_LACKS_BONE");
}

}  // TEST_SUITE
