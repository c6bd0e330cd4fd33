// MPML and MPML3D readers: tests/data/conformance/mpml/EXPECTATIONS.md at IR level, plus the
// call grammar, the method table, tasks started by events and lower-case MPML 1.0 nesting.
#include <doctest/doctest.h>

#include "lang_timing.h"
#include "markup/detail/mpml_call.h"
#include "markup/vocabulary.h"

using namespace anima::markup;
using namespace anima::markup::testing;

namespace {

Block onlyBlock(const Document& doc) {
  REQUIRE(doc.blocks.size() == 1);
  return doc.blocks.front();
}

std::string boundTo(const Behavior& b, std::string_view sync) {
  for (const auto& s : b.syncs)
    if (s.sync == sync) return s.ref.behavior + ":" + s.ref.sync;
  return "";
}

}  // namespace

TEST_SUITE("markup") {

TEST_CASE("mpml 01_hello_task: one block for the started task, ken speaks at 0") {
  Diagnostics d;
  Document doc = readConformance("mpml/01_hello_task.mpml", d);
  CHECK_MESSAGE(d.size() == 0, dump(d));
  CHECK(doc.language == Language::Mpml3d);
  Block block = onlyBlock(doc);
  CHECK(block.id == "intro");
  CHECK(block.composition == Composition::Merge);
  REQUIRE(block.behaviors.size() == 1);
  const Behavior& s = block.behaviors[0];
  CHECK(s.type == BehaviorType::Speech);
  CHECK(s.pos.line == 14);
  CHECK(s.character == "ken");
  CHECK(s.text == "Hi, I am Ken.");
  REQUIRE(s.param("voice"));
  CHECK(s.param("voice")->text == "male1");
  Timing t(block);
  CHECK(t.at(s.id) == doctest::Approx(0.0));
}

TEST_CASE("mpml 03_nested_containers_strings: commas, escapes and entities inside strings") {
  Diagnostics d;
  Block block = onlyBlock(readConformance("mpml/03_nested_containers_strings.mpml", d));
  CHECK_MESSAGE(d.size() == 0, dump(d));
  CHECK(block.id == "t");
  REQUIRE(block.behaviors.size() == 3);
  const Behavior* s1 = behaviorAtLine(block, 10, BehaviorType::Speech);
  const Behavior* s2 = behaviorAtLine(block, 11, BehaviorType::Speech);
  const Behavior* g = behaviorAtLine(block, 13, BehaviorType::Gesture);
  REQUIRE((s1 && s2 && g));
  CHECK(s1->text == "Hello, world!");
  CHECK(s2->text == "She said \"hi\" & left.");
  CHECK(g->lexeme == "HELLO");
  for (const Behavior* b : {s1, s2, g}) CHECK(b->character == "yuuki");
  CHECK(boundTo(*s2, "start") == s1->id + ":end");
  Timing t(block);
  CHECK(t.at(g->id) == doctest::Approx(0.0));
  CHECK(t.at(s1->id) == doctest::Approx(0.0));
}

TEST_CASE("mpml 05_bad_calls: one speech survives, five diagnostics in order, one error") {
  Diagnostics d;
  Block block = onlyBlock(readConformance("mpml/05_bad_calls.mpml", d));
  REQUIRE(block.behaviors.size() == 1);
  const Behavior& s = block.behaviors[0];
  CHECK(s.pos.line == 12);
  CHECK(s.text == "curly quotes");
  CHECK(s.character == "ken");
  Timing t(block);
  CHECK(t.at(s.id) == doctest::Approx(0.0));
  REQUIRE_MESSAGE(d.size() == 5, dump(d));
  const uint32_t lines[5] = {9, 10, 11, 12, 13};
  const Severity sev[5] = {Severity::Warning, Severity::Error, Severity::Warning, Severity::Warning, Severity::Warning};
  for (size_t i = 0; i < 5; ++i) {
    CHECK(d.items()[i].pos.line == lines[i]);
    CHECK(d.items()[i].pos.column == 9);
    CHECK(d.items()[i].severity == sev[i]);
  }
  CHECK(d.items()[1].code == "PARSING_FAILURE");
  CHECK(d.items()[3].code == "TYPOGRAPHIC_QUOTES");
  CHECK(d.items()[4].code == "EMPTY_ACTION");
}

TEST_CASE("mpml 07_emotion_think_consult: faceShift and speech at 0, five warnings") {
  Diagnostics d;
  Document doc = readConformance("mpml/07_emotion_think_consult.mpml", d);
  CHECK(doc.language == Language::Mpml);
  Block block = onlyBlock(doc);
  REQUIRE(block.behaviors.size() == 2);
  const Behavior* shift = behaviorAtLine(block, 11, BehaviorType::FaceShift);
  const Behavior* s = behaviorAtLine(block, 12, BehaviorType::Speech);
  REQUIRE((shift && s));
  CHECK(shift->lexeme == "JOY");
  CHECK(shift->number("amount", 0) == doctest::Approx(0.6));
  CHECK(shift->character == "genie");
  CHECK(s->text == "You won chips!");
  CHECK(s->character == "genie");
  Timing t(block);
  CHECK(t.at(shift->id) == doctest::Approx(0.0));
  CHECK(t.at(s->id) == doctest::Approx(0.0));
  CHECK_FALSE(d.hasErrors());
  REQUIRE_MESSAGE(d.size() == 5, dump(d));
  const uint32_t expected[5][2] = {{12, 38}, {13, 9}, {14, 9}, {18, 9}, {19, 9}};
  for (size_t i = 0; i < 5; ++i) {
    CHECK(d.items()[i].severity == Severity::Warning);
    CHECK(d.items()[i].pos.line == expected[i][0]);
    CHECK(d.items()[i].pos.column == expected[i][1]);
  }
}

TEST_CASE("mpml the seed lecture example: ken's head turn, yuuki's speech, ken's beat, in order") {
  std::string bytes = readFile(std::string(ANIMA_SOURCE_DIR) + "/examples/seed_mpml.mpml");
  REQUIRE(!bytes.empty());
  Diagnostics d;
  ReadOptions o;
  o.file = "seed_mpml.mpml";
  Block block = onlyBlock(readDocument(bytes, o, d));
  CHECK_MESSAGE(d.size() == 0, dump(d));
  REQUIRE(block.behaviors.size() == 3);
  const Behavior& head = block.behaviors[0];
  const Behavior& speech = block.behaviors[1];
  const Behavior& beat = block.behaviors[2];
  CHECK(head.type == BehaviorType::Head);
  CHECK(head.lexeme == "TURN_LEFT");
  CHECK(head.character == "ken");
  CHECK(head.number("angle", 0) == doctest::Approx(10));
  CHECK(speech.text == "How're you doing?");
  CHECK(speech.character == "yuuki");
  CHECK(beat.lexeme == "BEAT_SINGLE");
  CHECK(beat.character == "ken");
  Timing t(block);
  CHECK(t.at(head.id, "ready") == doctest::Approx(0.2));
  CHECK(t.at(head.id, "relax") == doctest::Approx(0.5));
  CHECK(t.end(head.id) == doctest::Approx(0.7));
  CHECK(t.at(speech.id) == doctest::Approx(0.7));
  CHECK(t.at(beat.id) == doctest::Approx(t.end(speech.id)));
  CHECK(t.at(beat.id, "strokeStart") == doctest::Approx(t.at(beat.id) + 0.2));
  CHECK(t.at(beat.id, "strokeEnd") == doctest::Approx(t.at(beat.id) + 0.8));
}

TEST_CASE("mpml3d call grammar: numbers, strings, identifiers, optional semicolon, errors") {
  using namespace anima::markup::detail;
  std::string why;
  auto c = parseCall("  a.b ( 1, -2.5e1 , \"x\\\\y\\\"\", id ) ; ", why);
  REQUIRE(c);
  CHECK(c->target == "a");
  CHECK(c->method == "b");
  REQUIRE(c->args.size() == 4);
  CHECK(c->args[1].number == doctest::Approx(-25));
  CHECK(c->args[2].text == "x\\y\"");
  CHECK(c->args[3].kind == CallArgKind::Ident);
  for (const char* bad : {"", "a", "a.b", "a.b(", "a.b(\"x)", "a.b(1,)", "a.b(1) x", "1.b()", "a.b(1 2)"})
    CHECK_MESSAGE(!parseCall(bad, why), bad);
  std::string q = "ken.speak(\xE2\x80\x9Chi\xE2\x80\x9D, \xE2\x80\xB3x\xE2\x80\xB3)";
  CHECK(normaliseQuotes(q));
  CHECK(q == "ken.speak(\"hi\", \"x\")");
}

TEST_CASE("mpml3d methods: unknown method, write, wrong types and extra arguments") {
  Diagnostics d;
  Block block = onlyBlock(readText(R"(<MPML3D><Head><Entities><Entity name="k"/></Entities></Head>
<Body startImmediately="t"><Task name="t"><Sequential>
<Action>k.dance()</Action>
<Action>k.write("chat")</Action>
<Action>k.turnHead("left")</Action>
<Action>k.nod(0.3, 2, 7)</Action>
<Action>k.wait(1.5)</Action>
<Action>k.look(user)</Action>
<Action>k.expression(smile, 0.8, 2)</Action>
</Sequential></Task></Body></MPML3D>)", d));
  std::vector<std::string> codes;
  for (const auto& x : d.items()) codes.push_back(x.code);
  REQUIRE_MESSAGE(codes.size() == 4, dump(d));
  CHECK(codes[0] == "BEHAVIOR_TYPE_NOT_SUPPORTED");
  CHECK(codes[1] == "BEHAVIOR_TYPE_NOT_SUPPORTED");
  CHECK(codes[2] == "CANNOT_CREATE_BEHAVIOR");
  CHECK(codes[3] == "EXTRA_ARGUMENT");
  REQUIRE(block.behaviors.size() == 4);
  CHECK(block.behaviors[0].lexeme == "NOD");
  CHECK(block.behaviors[0].number("repetition", 0) == doctest::Approx(2));
  CHECK(block.behaviors[1].type == BehaviorType::Wait);
  CHECK(block.behaviors[2].param("target")->text == "user");
  CHECK(block.behaviors[3].lexeme == "SMILE");
  Timing t(block);
  CHECK(t.at(block.behaviors[2].id) == doctest::Approx(t.end(block.behaviors[0].id) + 1.5));
  CHECK(t.end(block.behaviors[3].id) == doctest::Approx(t.at(block.behaviors[3].id) + 2.0));
}

TEST_CASE("mpml3d tasks: unstarted tasks play nothing, an event starts one, higher priority pre-empts (decision)") {
  const char* doc = R"(<MPML3D><Head><Entities><Entity name="k"/></Entities></Head>
<Body startImmediately="main"><Task name="main" priority="0"><Action>k.speak("long talk")</Action></Task>
<Task name="alarm" priority="5"><Action>k.speak("look out")</Action></Task>
<Task name="idle" priority="-1"><Action>k.nod()</Action></Task></Body></MPML3D>)";
  Diagnostics d;
  Document plain = readText(doc, d);
  REQUIRE(plain.blocks.size() == 1);
  CHECK(plain.blocks[0].id == "main");
  ReadOptions o;
  o.events = {{"alarm", "start", 2.0}, {"idle", "start", 3.0}};
  Document evented = readText(doc, d, o);
  REQUIRE(evented.blocks.size() == 3);
  CHECK(evented.blocks[1].id == "alarm");
  CHECK(evented.blocks[1].submit_delay_s == doctest::Approx(2.0));
  // Event-started tasks are composed by priority against what runs at their event time
  // (scheduler/composer.cpp; tests/cli/mpml_tasks_tests.cpp checks the REPLACE and APPEND).
  CHECK(evented.blocks[1].compose_by_priority);
  CHECK(evented.blocks[1].priority == 5);
  CHECK(evented.blocks[2].compose_by_priority);
  CHECK(evented.blocks[2].priority == -1);
  CHECK_FALSE(evented.blocks[0].compose_by_priority);
  CHECK(d.size() == 0);
}

TEST_CASE("mpml 1.0 nesting: agent by enclosing <agent>, play, move, par, pause") {
  Diagnostics d;
  Block block = onlyBlock(readText(R"(<mpml><head><title>t</title></head><body>
<agent id="genie"><speak>Hello.</speak><par><play act="wave"/><move spot="door"/></par>
<pause time="2s"/><speak agent="merlin">Hi.</speak></agent></body></mpml>)", d));
  CHECK_MESSAGE(d.size() == 0, dump(d));
  REQUIRE(block.behaviors.size() == 4);
  CHECK(block.behaviors[0].character == "genie");
  CHECK(block.behaviors[1].lexeme == "WAVE");
  CHECK(block.behaviors[2].type == BehaviorType::Locomotion);
  CHECK(block.behaviors[2].param("target")->text == "door");
  CHECK(block.behaviors[3].character == "merlin");
  Timing t(block);
  double par_end = std::max(t.end(block.behaviors[1].id), t.end(block.behaviors[2].id));
  CHECK(t.at(block.behaviors[1].id) == doctest::Approx(t.end(block.behaviors[0].id)));
  CHECK(t.at(block.behaviors[3].id) == doctest::Approx(par_end + 2.0));
}

TEST_CASE("mpml vocabulary lists every MPML3D method and the main elements") {
  auto vocab = readerVocabulary();
  for (std::string_view m : {"speak", "write", "gesture", "turnHead", "nod", "shake", "look", "gaze", "point",
                             "walk", "move", "expression", "emotion", "wait"}) {
    bool found = false;
    for (const auto& e : vocab) found |= e.language == "mpml3d" && e.kind == "method" && e.name == m;
    CHECK_MESSAGE(found, m);
  }
  for (std::string_view el : {"speak", "act", "play", "move", "emotion", "think", "seq", "par", "page", "scene", "pause", "wait"}) {
    bool found = false;
    for (const auto& e : vocab) found |= e.language == "mpml" && e.kind == "element" && e.name == el;
    CHECK_MESSAGE(found, el);
  }
}

}  // TEST_SUITE

// ---- through `anima schedule` (the real scheduler and speech model) ----

TEST_SUITE("markup") {

TEST_CASE("mpml cli 01: ken speaks from 0") {
  CliRun r = schedule("mpml/01_hello_task.mpml");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto* s = planned(r.plan["blocks"][0], 14, "speech");
  REQUIRE(s);
  CHECK((*s)["character"] == "ken");
  CHECK(syncAt(*s, "start") == doctest::Approx(0.0));
  CHECK(r.plan["diagnostics"].empty());
}

// The lexicon offers the gesture (EXPECTATIONS: "the lexicon must offer ...").
TEST_CASE("mpml cli 03: the second speech follows the first, the gesture at 0") {
  CliRun r = schedule("mpml/03_nested_containers_strings.mpml");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto& block = r.plan["blocks"][0];
  const auto* s1 = planned(block, 10, "speech");
  const auto* s2 = planned(block, 11, "speech");
  const auto* g = planned(block, 13, "gesture");
  REQUIRE((s1 && s2 && g));
  CHECK((*s2)["text"] == "She said \"hi\" & left.");
  CHECK(syncAt(*s2, "start") == doctest::Approx(syncAt(*s1, "end")));
  CHECK(syncAt(*g, "start") == doctest::Approx(0.0));
  CHECK(block["end"].get<double>() == doctest::Approx(std::max(syncAt(*s2, "end"), syncAt(*g, "end"))));
}

TEST_CASE("mpml cli 05: one speech at 0, five diagnostics, exit 1") {
  CliRun r = schedule("mpml/05_bad_calls.mpml");
  CHECK(r.status == 1);
  REQUIRE(!r.plan.is_null());
  const auto& block = r.plan["blocks"][0];
  REQUIRE(block["behaviors"].size() == 1);
  CHECK(syncAt(block["behaviors"][0], "start") == doctest::Approx(0.0));
  CHECK(planDiagnostics(r.plan) ==
        std::vector<std::string>{"9:9:warning", "10:9:error", "11:9:warning", "12:9:warning", "13:9:warning"});
}

TEST_CASE("mpml cli 07: faceShift and speech at 0, five warnings, exit 0") {
  CliRun r = schedule("mpml/07_emotion_think_consult.mpml");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto& block = r.plan["blocks"][0];
  const auto* shift = planned(block, 11, "faceShift");
  const auto* s = planned(block, 12, "speech");
  REQUIRE((shift && s));
  CHECK((*shift)["amount"].get<double>() == doctest::Approx(0.6));
  CHECK(syncAt(*shift, "start") == doctest::Approx(0.0));
  CHECK(syncAt(*s, "start") == doctest::Approx(0.0));
  CHECK(planDiagnostics(r.plan) ==
        std::vector<std::string>{"12:38:warning", "13:9:warning", "14:9:warning", "18:9:warning", "19:9:warning"});
}

// The lexicon offers the gesture (EXPECTATIONS: "the lexicon must offer ...").
TEST_CASE("mpml cli seed example: head turn, then yuuki's speech, then ken's beat") {
  CliRun r = schedule("'" + std::string(ANIMA_SOURCE_DIR) + "/examples/seed_mpml.mpml'");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto& bs = r.plan["blocks"][0]["behaviors"];
  REQUIRE(bs.size() == 3);
  CHECK(bs[0]["character"] == "ken");
  CHECK(syncAt(bs[0], "ready") == doctest::Approx(0.2));
  CHECK(syncAt(bs[0], "relax") == doctest::Approx(0.5));
  CHECK(syncAt(bs[0], "end") == doctest::Approx(0.7));
  CHECK(bs[1]["character"] == "yuuki");
  CHECK(syncAt(bs[1], "start") == doctest::Approx(0.7));
  CHECK(syncAt(bs[2], "start") == doctest::Approx(syncAt(bs[1], "end")));
  CHECK(syncAt(bs[2], "strokeStart") == doctest::Approx(syncAt(bs[2], "start") + 0.2));
  CHECK(syncAt(bs[2], "strokeEnd") == doctest::Approx(syncAt(bs[2], "strokeStart") + 0.6));
}

}  // TEST_SUITE
