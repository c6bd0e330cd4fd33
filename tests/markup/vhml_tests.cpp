// VHML reader: tests/data/conformance/vhml/EXPECTATIONS.md at IR level, plus the rules for
// unseen files (DMML templates, unknown tags, jaw-close, clamping, nesting).
#include <doctest/doctest.h>

#include <fstream>

#include "lang_timing.h"

using namespace anima::markup;
using namespace anima::markup::testing;

namespace {

Block onlyBlock(const Document& doc) {
  REQUIRE(doc.blocks.size() == 1);
  return doc.blocks.front();
}

const Behavior& speech(const Block& b, int nth) {
  const Behavior* s = nullptr;
  for (const auto& x : b.behaviors)
    if (x.type == BehaviorType::Speech && nth-- == 0) { s = &x; break; }
  REQUIRE(s);
  return *s;
}

double num(const Behavior& b, std::string_view name) {
  const Param* p = b.param(name);
  REQUIRE_MESSAGE(p, "no param " << name);
  return p->number;
}
std::string text(const Behavior& b, std::string_view name) {
  const Param* p = b.param(name);
  REQUIRE_MESSAGE(p, "no param " << name);
  return p->text;
}

// The sync a behaviour's own point is bound to, as "beh:sync".
std::string boundTo(const Behavior& b, std::string_view sync) {
  for (const auto& s : b.syncs)
    if (s.sync == sync) return s.ref.behavior + ":" + s.ref.sync;
  return "";
}

const SpeechMarker* markerBefore(const Behavior& s, std::string_view word) {
  std::vector<std::string> words;
  std::string w;
  for (char c : s.text + " ") {
    if (c == ' ') { if (!w.empty()) words.push_back(w); w.clear(); }
    else w += c;
  }
  for (const auto& m : s.markers)
    if (m.word_index < words.size() && words[m.word_index] == word) return &m;
  return nullptr;
}

}  // namespace

TEST_SUITE("markup") {

TEST_CASE("vhml 01_person_disposition_nested_emotion: SAD until [but], HAPPY to the end") {
  Diagnostics d;
  Block block = onlyBlock(readConformance("vhml/01_person_disposition_nested_emotion.vhml", d));
  CHECK_MESSAGE(d.size() == 0, dump(d));
  CHECK(block.id == "vhml1");
  const Behavior& a = speech(block, 0);
  CHECK(a.text == "I lost my keys again this morning, but then I found them in the fridge.");
  CHECK(a.pos.line == 5);
  REQUIRE(a.markers.size() == 1);
  const SpeechMarker* but = markerBefore(a, "but");
  REQUIRE(but);
  const Behavior* sad = behaviorAtLine(block, 5, BehaviorType::FaceLexeme);
  const Behavior* happy = behaviorAtLine(block, 7, BehaviorType::FaceLexeme);
  REQUIRE((sad && happy));
  CHECK(block.behaviors.size() == 3);
  CHECK(sad->lexeme == "SAD");
  CHECK(num(*sad, "amount") == doctest::Approx(0.5));
  CHECK(happy->lexeme == "HAPPY");
  CHECK(num(*happy, "amount") == doctest::Approx(0.6));
  CHECK(boundTo(*sad, "start") == a.id + ":start");
  CHECK(boundTo(*sad, "end") == a.id + ":" + but->id);
  CHECK(boundTo(*happy, "start") == a.id + ":" + but->id);
  CHECK(boundTo(*happy, "end") == a.id + ":end");
}

TEST_CASE("vhml 03_faml_look_wait: the wait of look-up delays part B, gaze channel cut") {
  Diagnostics d;
  Block block = onlyBlock(readConformance("vhml/03_faml_look_wait.vhml", d));
  CHECK_MESSAGE(d.size() == 0, dump(d));
  const Behavior& a = speech(block, 0);
  const Behavior& b = speech(block, 1);
  CHECK(a.text == "Let me think about that.");
  CHECK(b.text == "Interesting! Maybe.");
  CHECK(b.pos.line == 5);
  const Behavior* up = behaviorAtLine(block, 7, BehaviorType::Gaze, 0);
  const Behavior* down = behaviorAtLine(block, 7, BehaviorType::Gaze, 1);
  const Behavior* brows = behaviorAtLine(block, 8, BehaviorType::FaceLexeme);
  const Behavior* blink1 = behaviorAtLine(block, 9, BehaviorType::FaceFacs, 0);
  const Behavior* blink2 = behaviorAtLine(block, 9, BehaviorType::FaceFacs, 1);
  const Behavior* tilt = behaviorAtLine(block, 10, BehaviorType::Head);
  REQUIRE((up && down && brows && blink1 && blink2 && tilt));
  CHECK(block.behaviors.size() == 8);
  CHECK(text(*up, "influence") == "HEAD");
  CHECK(text(*up, "offsetDirection") == "UP");
  CHECK(num(*up, "offsetAngle") == doctest::Approx(15));
  CHECK(text(*down, "offsetDirection") == "DOWN");
  CHECK(brows->lexeme == "RAISE_BROWS");
  CHECK(num(*brows, "amount") == doctest::Approx(0.5));
  CHECK(num(*blink1, "au") == doctest::Approx(45));
  CHECK(text(*blink1, "side") == "BOTH");
  CHECK(tilt->lexeme == "TILT_LEFT");
  CHECK(num(*tilt, "amount") == doctest::Approx(0.4));
  CHECK(boundTo(*up, "start") == a.id + ":end");
  CHECK(boundTo(*down, "start") == b.id + ":start");
  CHECK(boundTo(*brows, "start") == b.id + ":start");
  const SpeechMarker* maybe = markerBefore(b, "Maybe.");
  REQUIRE(maybe);
  CHECK(boundTo(*blink1, "start") == b.id + ":" + maybe->id);
  CHECK(boundTo(*blink2, "start") == blink1->id + ":end");
  CHECK(boundTo(*tilt, "start") == b.id + ":" + maybe->id);
  Timing t(block);
  CHECK(t.at(b.id) == doctest::Approx(t.end(a.id) + 0.8));
  CHECK(t.end(brows->id) == doctest::Approx(t.at(brows->id) + 1.0));
  CHECK(t.end(tilt->id) == doctest::Approx(t.at(tilt->id) + 0.6));
  CHECK(t.end(up->id) <= t.at(down->id) + 1e-9);
}

TEST_CASE("vhml 05_gml_gestures: one part, gestures at word markers, channel cuts") {
  Diagnostics d;
  Block block = onlyBlock(readConformance("vhml/05_gml_gestures.vhml", d));
  CHECK_MESSAGE(d.size() == 0, dump(d));
  const Behavior& a = speech(block, 0);
  CHECK(a.text == "Yes, that is right. But not that part. Let me work it out. There it is. Who knows. Long day. This matters.");
  CHECK(block.behaviors.size() == 7);
  const Behavior* nod = behaviorAtLine(block, 6, BehaviorType::Head);
  const Behavior* shake = behaviorAtLine(block, 7, BehaviorType::Head);
  const Behavior* conc = behaviorAtLine(block, 8, BehaviorType::FaceLexeme);
  const Behavior* smile = behaviorAtLine(block, 9, BehaviorType::FaceLexeme);
  const Behavior* shrug = behaviorAtLine(block, 10, BehaviorType::Gesture);
  const Behavior* sigh = behaviorAtLine(block, 11, BehaviorType::Gesture);
  REQUIRE((nod && shake && conc && smile && shrug && sigh));
  CHECK(nod->lexeme == "NOD");
  CHECK(num(*nod, "repetition") == doctest::Approx(2));
  CHECK(num(*nod, "amount") == doctest::Approx(0.5));
  CHECK(shake->lexeme == "SHAKE");
  CHECK(num(*shake, "amount") == doctest::Approx(0.6));
  CHECK(conc->lexeme == "LOWER_BROWS");
  CHECK(smile->lexeme == "RAISE_MOUTH_CORNERS");
  CHECK(shrug->lexeme == "SHRUG");
  CHECK(sigh->lexeme == "SIGH");
  CHECK(boundTo(*nod, "start") == a.id + ":start");
  CHECK(boundTo(*shake, "start") == a.id + ":" + markerBefore(a, "But")->id);
  CHECK(boundTo(*conc, "start") == a.id + ":" + markerBefore(a, "Let")->id);
  CHECK(boundTo(*smile, "start") == a.id + ":" + markerBefore(a, "There")->id);
  CHECK(boundTo(*shrug, "start") == a.id + ":" + markerBefore(a, "Who")->id);
  CHECK(boundTo(*sigh, "start") == a.id + ":" + markerBefore(a, "Long")->id);
  Timing t(block, 0.3, 5.0);
  CHECK(t.end(conc->id) == doctest::Approx(t.at(conc->id) + 1.5));
  CHECK(t.end(smile->id) == doctest::Approx(t.at(smile->id) + 2.0));
  CHECK(t.end(nod->id) <= t.at(shake->id) + 1e-9);
  CHECK(t.end(shrug->id) <= t.at(sigh->id) + 1e-9);
  bool emphasis = false;
  for (const auto& p : a.prosody) emphasis |= p.kind == "emphasis" && p.first_word == 20 && p.end_word == 21;
  CHECK(emphasis);
}

TEST_CASE("vhml 07_mark_embed_paragraph: p1end between the paragraphs, embed warned") {
  Diagnostics d;
  Block block = onlyBlock(readConformance("vhml/07_mark_embed_paragraph.vhml", d));
  REQUIRE_MESSAGE(d.size() == 1, dump(d));
  CHECK(hasDiag(d, Severity::Warning, 8, 39));
  CHECK_FALSE(d.hasErrors());
  REQUIRE(block.behaviors.size() == 1);
  const Behavior& a = speech(block, 0);
  CHECK(a.text == "First paragraph. Second paragraph with a sound.");
  CHECK(a.pos.line == 4);
  REQUIRE(a.markers.size() == 1);
  CHECK(a.markers[0].id == "p1end");
  CHECK(a.markers[0].word_index == 2);
}

TEST_CASE("vhml 09_sml_sable_like: prosody spans, break gives B at A:end + 0.5") {
  Diagnostics d;
  Block block = onlyBlock(readConformance("vhml/09_sml_sable_like.vhml", d));
  CHECK_MESSAGE(d.size() == 0, dump(d));
  REQUIRE(block.behaviors.size() == 2);
  const Behavior& a = speech(block, 0);
  const Behavior& b = speech(block, 1);
  CHECK(a.text == "Slowly now. Higher and wider. Louder!");
  CHECK(b.text == "2001-11-20");
  CHECK(b.pos.line == 4);
  Timing t(block);
  CHECK(t.at(b.id) == doctest::Approx(t.end(a.id) + 0.5));
  bool rate = false, pitch = false, range = false, volume = false;
  for (const auto& p : a.prosody) {
    rate |= p.kind == "rate" && p.value == "-20%" && p.first_word == 0 && p.end_word == 2 && std::abs(p.scale - 0.8) < 1e-9;
    pitch |= p.kind == "pitch" && p.value == "+10%" && std::abs(p.scale - 1.1) < 1e-9;
    range |= p.kind == "range" && p.value == "+20%";
    volume |= p.kind == "volume" && p.value == "loud" && p.first_word == 5;
  }
  CHECK(rate);
  CHECK(pitch);
  CHECK(range);
  CHECK(volume);
  bool say_as = false;
  for (const auto& p : b.prosody) say_as |= p.kind == "say-as" && p.value == "date";
  CHECK(say_as);
}

TEST_CASE("vhml the seed lecture example: angry over the first part, surprise over the last words") {
  std::string bytes = readFile(std::string(ANIMA_SOURCE_DIR) + "/examples/seed_vhml.vhml");
  REQUIRE(!bytes.empty());
  Diagnostics d;
  ReadOptions o;
  o.file = "seed_vhml.vhml";
  Block block = onlyBlock(readDocument(bytes, o, d));
  CHECK_MESSAGE(d.size() == 0, dump(d));
  const Behavior& a = speech(block, 0);
  const Behavior& b = speech(block, 1);
  CHECK(a.text == "First I speak with an angry voice and look very angry,");
  CHECK(b.text == "but suddenly I change to look more surprised.");
  const Behavior* angry = behaviorAtLine(block, 6, BehaviorType::FaceLexeme);
  const Behavior* surprised = behaviorAtLine(block, 8, BehaviorType::FaceLexeme);
  REQUIRE((angry && surprised));
  CHECK(angry->lexeme == "ANGRY");
  CHECK(surprised->lexeme == "SURPRISED");
  CHECK(num(*surprised, "amount") == doctest::Approx(0.5));
  CHECK(boundTo(*angry, "end") == a.id + ":end");
  CHECK(boundTo(*surprised, "start") == b.id + ":start");
  CHECK(boundTo(*surprised, "end") == b.id + ":end");
  Timing t(block);
  CHECK(t.at(b.id) == doctest::Approx(t.end(a.id) + 0.25));
  bool angry_voice = false;
  for (const auto& p : a.prosody) angry_voice |= p.kind == "emotion" && p.value == "ANGRY";
  CHECK(angry_voice);
}

TEST_CASE("vhml persons and outside runs follow each other, names become characters") {
  Diagnostics d;
  Block block = onlyBlock(readText(R"(<vhml>Hello there.
<person name="anna" gender="female">I am Anna. <smile/></person>
<p>Goodbye.</p></vhml>)", d));
  CHECK_MESSAGE(d.size() == 0, dump(d));
  const Behavior& s1 = speech(block, 0);
  const Behavior& s2 = speech(block, 1);
  const Behavior& s3 = speech(block, 2);
  CHECK(s1.pos.line == 1);
  CHECK(s2.character == "anna");
  CHECK(s2.param("gender")->text == "female");
  CHECK(s3.pos.line == 3);
  CHECK(s3.character.empty());
  CHECK(boundTo(s2, "start") == s1.id + ":end");
  CHECK(boundTo(s3, "start") == s2.id + ":end");
  const Behavior* smile = behaviorAtLine(block, 2, BehaviorType::FaceLexeme);
  REQUIRE(smile);
  CHECK(smile->character == "anna");
  CHECK(boundTo(*smile, "start") == s2.id + ":end");
}

TEST_CASE("vhml dmml: only template content is spoken, one warning") {
  Diagnostics d;
  Block block = onlyBlock(readText(R"(<vhml><dmml><category><pattern>HI</pattern><template>Hello <happy>friend</happy></template></category></dmml></vhml>)", d));
  REQUIRE(d.size() == 1);
  CHECK(d.items()[0].code == "DMML_NOT_INTERPRETED");
  CHECK(speech(block, 0).text == "Hello friend");
  CHECK(behaviorAtLine(block, 1, BehaviorType::FaceLexeme));
}

TEST_CASE("vhml unknown tags keep their text, empty emotions and bad values are diagnosed") {
  Diagnostics d;
  Block block = onlyBlock(readText(R"(<vhml><b>bold</b> words <angry/> <happy intensity="150">yes</happy> <look-left duration="x"/></vhml>)", d));
  CHECK(speech(block, 0).text == "bold words yes");
  std::vector<std::string> codes;
  for (const auto& x : d.items()) codes.push_back(x.code);
  REQUIRE(codes.size() == 4);
  CHECK(codes[0] == "BEHAVIOR_TYPE_NOT_SUPPORTED");
  CHECK(codes[1] == "EMPTY_EMOTION");
  CHECK(codes[2] == "VALUE_CLAMPED");
  CHECK(codes[3] == "PARSING_FAILURE");
  CHECK(d.hasErrors());
  const Behavior* happy = behaviorAtLine(block, 1, BehaviorType::FaceLexeme);
  REQUIRE(happy);
  CHECK(num(*happy, "amount") == doctest::Approx(1.0));
}

TEST_CASE("vhml jaw-close ends the running jaw-open, wink defaults to the right eye") {
  Diagnostics d;
  Block block = onlyBlock(readText(R"(<vhml>Say <jaw-open/> aah <jaw-close/> done <wink/> <eyebrow-down which="left"/>.</vhml>)", d));
  CHECK_MESSAGE(d.size() == 0, dump(d));
  const Behavior& s = speech(block, 0);
  const Behavior* jaw = behaviorAtLine(block, 1, BehaviorType::FaceLexeme, 0);
  const Behavior* brow = behaviorAtLine(block, 1, BehaviorType::FaceLexeme, 1);
  const Behavior* wink = behaviorAtLine(block, 1, BehaviorType::FaceFacs);
  REQUIRE((jaw && wink && brow));
  CHECK(jaw->lexeme == "OPEN_MOUTH");
  CHECK(boundTo(*jaw, "end") == s.id + ":" + markerBefore(s, "done")->id);
  CHECK(text(*wink, "side") == "RIGHT");
  CHECK(num(*wink, "au") == doctest::Approx(46));
  CHECK(brow->lexeme == "LOWER_LEFT_BROW");
}

TEST_CASE("vhml nested emotions resume the outer one after the inner span") {
  Diagnostics d;
  Block block = onlyBlock(readText(R"(<vhml><person disposition="sad">one <happy>two <neutral>three</neutral> four</happy> five</person></vhml>)", d));
  CHECK_MESSAGE(d.size() == 0, dump(d));
  std::vector<std::string> lex;
  for (const auto& b : block.behaviors)
    if (b.type == BehaviorType::FaceLexeme) lex.push_back(b.lexeme);
  REQUIRE(lex.size() == 4);
  // Segments in the order they close: sad(one), happy(two), happy(four), sad(five).
  CHECK(lex[0] == "SAD");
  CHECK(lex[1] == "HAPPY");
  CHECK(lex[2] == "HAPPY");
  CHECK(lex[3] == "SAD");
  Timing t(block);
  double prev_end = -1;
  for (const auto& b : block.behaviors) {
    if (b.type != BehaviorType::FaceLexeme) continue;
    CHECK(t.at(b.id) >= prev_end - 1e-9);
    prev_end = t.end(b.id);
  }
}

}  // TEST_SUITE

// ---- through `anima schedule` (the real scheduler and speech model) ----

TEST_SUITE("markup") {

TEST_CASE("vhml cli 01: SAD to [but] == HAPPY start, HAPPY to the end") {
  CliRun r = schedule("vhml/01_person_disposition_nested_emotion.vhml");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto& block = r.plan["blocks"][0];
  const auto* a = planned(block, 5, "speech");
  const auto* sad = planned(block, 5, "faceLexeme");
  const auto* happy = planned(block, 7, "faceLexeme");
  REQUIRE((a && sad && happy));
  CHECK(syncAt(*sad, "start") == doctest::Approx(0.0));
  CHECK(syncAt(*sad, "end") == doctest::Approx(syncAt(*happy, "start")));
  CHECK(syncAt(*sad, "end") > 0.0);
  CHECK(syncAt(*happy, "end") == doctest::Approx(syncAt(*a, "end")));
  CHECK((*a)["sync"].size() == 3);
  CHECK(r.plan["diagnostics"].empty());
}

TEST_CASE("vhml cli 03: B starts 0.8 s after A, blinks back to back, tilt with the first blink") {
  CliRun r = schedule("vhml/03_faml_look_wait.vhml");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto& block = r.plan["blocks"][0];
  const auto* a = planned(block, 5, "speech", 0);
  const auto* b = planned(block, 5, "speech", 1);
  const auto* up = planned(block, 7, "gaze", 0);
  const auto* down = planned(block, 7, "gaze", 1);
  const auto* brows = planned(block, 8, "faceLexeme");
  const auto* blink1 = planned(block, 9, "faceFacs", 0);
  const auto* blink2 = planned(block, 9, "faceFacs", 1);
  const auto* tilt = planned(block, 10, "head");
  REQUIRE((a && b && up && down && brows && blink1 && blink2 && tilt));
  CHECK(syncAt(*up, "start") == doctest::Approx(syncAt(*a, "end")));
  CHECK(syncAt(*b, "start") == doctest::Approx(syncAt(*a, "end") + 0.8));
  CHECK(syncAt(*down, "start") == doctest::Approx(syncAt(*b, "start")));
  CHECK(syncAt(*up, "end") <= syncAt(*down, "start") + 1e-6);
  CHECK(syncAt(*brows, "end") == doctest::Approx(syncAt(*brows, "start") + 1.0));
  CHECK(syncAt(*blink2, "start") == doctest::Approx(syncAt(*blink1, "end")));
  CHECK(syncAt(*tilt, "start") == doctest::Approx(syncAt(*blink1, "start")));
  CHECK(syncAt(*tilt, "end") == doctest::Approx(syncAt(*tilt, "start") + 0.6));
  CHECK(syncAt(*blink1, "start") > syncAt(*b, "start"));
}

// The lexicon offers the gesture (EXPECTATIONS: "the lexicon must offer ...").
TEST_CASE("vhml cli 05: gestures at their words, head and gesture channels cut") {
  CliRun r = schedule("vhml/05_gml_gestures.vhml");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto& block = r.plan["blocks"][0];
  const auto* nod = planned(block, 6, "head");
  const auto* shake = planned(block, 7, "head");
  const auto* conc = planned(block, 8, "faceLexeme");
  const auto* smile = planned(block, 9, "faceLexeme");
  const auto* shrug = planned(block, 10, "gesture");
  const auto* sigh = planned(block, 11, "gesture");
  REQUIRE((nod && shake && conc && smile && shrug && sigh));
  CHECK(syncAt(*nod, "start") == doctest::Approx(0.0));
  CHECK(syncAt(*nod, "end") <= syncAt(*shake, "start") + 1e-6);
  CHECK(syncAt(*conc, "end") == doctest::Approx(syncAt(*conc, "start") + 1.5));
  CHECK(syncAt(*smile, "end") == doctest::Approx(syncAt(*smile, "start") + 2.0));
  CHECK(syncAt(*shrug, "end") <= syncAt(*sigh, "start") + 1e-6);
  CHECK(syncAt(*shake, "start") < syncAt(*conc, "start"));
  CHECK(syncAt(*smile, "start") < syncAt(*shrug, "start"));
  CHECK(r.plan["diagnostics"].empty());
}

TEST_CASE("vhml cli 07: p1end between start and end, one warning at 8:39") {
  CliRun r = schedule("vhml/07_mark_embed_paragraph.vhml");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto* a = planned(r.plan["blocks"][0], 4, "speech");
  REQUIRE(a);
  CHECK(syncAt(*a, "start") < syncAt(*a, "p1end"));
  CHECK(syncAt(*a, "p1end") < syncAt(*a, "end"));
  CHECK(planDiagnostics(r.plan) == std::vector<std::string>{"8:39:warning"});
}

TEST_CASE("vhml cli 09: B at A:end + 0.5") {
  CliRun r = schedule("vhml/09_sml_sable_like.vhml");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto* a = planned(r.plan["blocks"][0], 4, "speech", 0);
  const auto* b = planned(r.plan["blocks"][0], 4, "speech", 1);
  REQUIRE((a && b));
  CHECK(syncAt(*b, "start") == doctest::Approx(syncAt(*a, "end") + 0.5));
  CHECK(r.plan["diagnostics"].empty());
}

// EXPECTATIONS 09: "At -20 % rate, "Slowly now." lasts longer than at the default rate." The same
// text with and without the <rate> element, each with a mark before "Higher": the slowed words
// last 1/0.8 as long, the rest is unchanged, and the conformance file's A matches the variant.
TEST_CASE("vhml cli 09: rate -20 percent stretches Slowly now. by 1/0.8, the rest unchanged") {
  auto variant = [](const std::string& name, const std::string& first) {
    std::string path = std::string(ANIMA_BINARY_DIR) + "/vhml09_" + name + ".vhml";
    std::ofstream(path) << "<vhml>\n  <person>\n    " << first
                        << "<mark name=\"m\"/><pitch middle=\"+10%\" range=\"+20%\">Higher and wider.</pitch>\n"
                           "    <volume level=\"loud\">Louder!</volume>\n  </person>\n</vhml>\n";
    return path;
  };
  CliRun plain = schedule("'" + variant("plain", "Slowly now.") + "'");
  CliRun slow = schedule("'" + variant("slow", "<rate speed=\"-20%\">Slowly now.</rate>") + "'");
  CliRun conf = schedule("vhml/09_sml_sable_like.vhml");
  REQUIRE((!plain.plan.is_null() && !slow.plan.is_null() && !conf.plan.is_null()));
  CHECK((plain.status == 0 && slow.status == 0 && conf.status == 0));
  const auto* p = planned(plain.plan["blocks"][0], 2, "speech");
  const auto* s = planned(slow.plan["blocks"][0], 2, "speech");
  const auto* a = planned(conf.plan["blocks"][0], 4, "speech", 0);
  REQUIRE((p && s && a));
  CHECK((*a)["text"] == (*s)["text"]);
  const double slowed = syncAt(*p, "m") - syncAt(*p, "start");
  CHECK(slowed > 0.0);
  CHECK(syncAt(*s, "m") - syncAt(*s, "start") == doctest::Approx(slowed / 0.8));
  CHECK(syncAt(*s, "end") - syncAt(*s, "m") == doctest::Approx(syncAt(*p, "end") - syncAt(*p, "m")));
  const double d_plain = syncAt(*p, "end") - syncAt(*p, "start");
  const double d_conf = syncAt(*a, "end") - syncAt(*a, "start");
  CHECK(d_conf > d_plain);
  CHECK(d_conf == doctest::Approx(syncAt(*s, "end") - syncAt(*s, "start")));
  CHECK(d_conf == doctest::Approx(d_plain + slowed * (1.0 / 0.8 - 1.0)));
}

TEST_CASE("vhml cli seed example: angry over the first words, short pause, surprise to the end") {
  CliRun r = schedule("'" + std::string(ANIMA_SOURCE_DIR) + "/examples/seed_vhml.vhml'");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto& block = r.plan["blocks"][0];
  const auto* a = planned(block, 6, "speech", 0);
  const auto* b = planned(block, 6, "speech", 1);
  const auto* angry = planned(block, 6, "faceLexeme");
  const auto* surprised = planned(block, 8, "faceLexeme");
  REQUIRE((a && b && angry && surprised));
  CHECK(syncAt(*b, "start") == doctest::Approx(syncAt(*a, "end") + 0.25));
  CHECK(syncAt(*angry, "end") == doctest::Approx(syncAt(*a, "end")));
  CHECK(syncAt(*surprised, "start") == doctest::Approx(syncAt(*b, "start")));
  CHECK(syncAt(*surprised, "end") == doctest::Approx(syncAt(*b, "end")));
  CHECK((*surprised)["amount"].get<double>() == doctest::Approx(0.5));
}

}  // TEST_SUITE
