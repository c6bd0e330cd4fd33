// iFACE FML reader: tests/data/conformance/fml/EXPECTATIONS.md at IR level, plus the rules for
// unseen files (legacy spellings, events from outside, loops, templates, limits).
#include <doctest/doctest.h>

#include "lang_timing.h"
#include "markup/vocabulary.h"

using namespace anima::markup;
using namespace anima::markup::testing;

namespace {

const Param& param(const Behavior& b, std::string_view name) {
  const Param* p = b.param(name);
  REQUIRE_MESSAGE(p, "no param " << name);
  return *p;
}

Block onlyBlock(const Document& doc) {
  REQUIRE(doc.blocks.size() == 1);
  return doc.blocks.front();
}

}  // namespace

TEST_SUITE("markup") {

TEST_CASE("fml 01_minimal_talk: one speech at 0, no diagnostics") {
  Diagnostics d;
  Document doc = readConformance("fml/01_minimal_talk.fml", d);
  CHECK_MESSAGE(d.size() == 0, dump(d));
  CHECK(doc.language == Language::Fml);
  Block block = onlyBlock(doc);
  CHECK(block.composition == Composition::Merge);
  CHECK(block.id == "fml1");
  REQUIRE(block.behaviors.size() == 1);
  const Behavior& s = block.behaviors[0];
  CHECK(s.type == BehaviorType::Speech);
  CHECK(s.pos.line == 6);
  CHECK(s.text == "Hello, my name is Ken.");
  Timing t(block);
  CHECK(t.at(s.id) == doctest::Approx(0.0));
}

TEST_CASE("fml 03_seq_default_container: act is sequential, seq inside par") {
  Diagnostics d;
  Block block = onlyBlock(readConformance("fml/03_seq_default_container.fml", d));
  CHECK_MESSAGE(d.size() == 0, dump(d));
  REQUIRE(block.behaviors.size() == 4);
  Timing t(block);
  const Behavior* pitch = behaviorAtLine(block, 7, BehaviorType::HeadDirectionShift);
  const Behavior* surprise = behaviorAtLine(block, 10, BehaviorType::FaceLexeme);
  const Behavior* joy = behaviorAtLine(block, 11, BehaviorType::FaceLexeme);
  const Behavior* roll = behaviorAtLine(block, 13, BehaviorType::HeadDirectionShift);
  REQUIRE((pitch && surprise && joy && roll));
  CHECK(param(*pitch, "axis").text == "PITCH");
  CHECK(param(*pitch, "angle").number == doctest::Approx(-10));
  CHECK(surprise->lexeme == "SURPRISE");
  CHECK(param(*surprise, "amount").number == doctest::Approx(0.5));
  CHECK(joy->lexeme == "JOY");
  CHECK(param(*joy, "amount").number == doctest::Approx(0.4));
  CHECK(param(*roll, "axis").text == "ROLL");
  CHECK(param(*roll, "angle").number == doctest::Approx(8));
  CHECK(t.at(pitch->id) == doctest::Approx(0.0));
  CHECK(t.end(pitch->id) == doctest::Approx(0.5));
  CHECK(t.at(surprise->id) == doctest::Approx(0.5));
  CHECK(t.end(surprise->id) == doctest::Approx(1.3));
  CHECK(t.at(joy->id) == doctest::Approx(1.5));
  CHECK(t.end(joy->id) == doctest::Approx(2.3));
  CHECK(t.at(roll->id) == doctest::Approx(0.6));
  CHECK(t.end(roll->id) == doctest::Approx(1.7));
  CHECK(t.blockEnd() == doctest::Approx(2.3));
}

TEST_CASE("fml 05_excl_repeat_until_event: empty choice, loop warning at the repeat attribute") {
  Diagnostics d;
  Document doc = readConformance("fml/05_excl_repeat_until_event.fml", d);
  Block block = onlyBlock(doc);
  REQUIRE_MESSAGE(d.size() == 1, dump(d));
  CHECK(hasDiag(d, Severity::Warning, 15, 45, "LOOP_NEEDS_EVENT"));
  CHECK_FALSE(d.hasErrors());
  REQUIRE(doc.events.size() == 1);
  CHECK(doc.events[0].name == "kbd");
  CHECK(doc.events[0].value == "");
  REQUIRE(block.behaviors.size() == 2);
  const Behavior* yaw = behaviorAtLine(block, 12, BehaviorType::HeadDirectionShift);
  const Behavior* joy = behaviorAtLine(block, 13, BehaviorType::FaceLexeme);
  REQUIRE((yaw && joy));
  CHECK(param(*yaw, "axis").text == "YAW");
  CHECK(param(*yaw, "angle").number == doctest::Approx(10));
  CHECK(param(*joy, "amount").number == doctest::Approx(-0.3));
  Timing t(block);
  CHECK(t.end(yaw->id) == doctest::Approx(1.0));
  CHECK(t.end(joy->id) == doctest::Approx(1.0));
  CHECK(t.blockEnd() == doctest::Approx(1.0));
}

TEST_CASE("fml 05 with --event kbd=F6_up@0 plays the F6 branch once after the par (decision: loop warned)") {
  Diagnostics d;
  ReadOptions o;
  o.events.push_back({"kbd", "F6_up", 0.0});
  Block block = onlyBlock(readConformance("fml/05_excl_repeat_until_event.fml", d, o));
  REQUIRE(block.behaviors.size() == 3);
  const Behavior* turn = behaviorAtLine(block, 16, BehaviorType::HeadDirectionShift);
  REQUIRE(turn);
  Timing t(block);
  CHECK(t.at(turn->id) == doctest::Approx(1.0));
  CHECK(t.end(turn->id) == doctest::Approx(2.5));
  CHECK(hasDiag(d, Severity::Warning, 15, 45, "LOOP_NEEDS_EVENT"));
}

TEST_CASE("fml repeat until an event: iterations follow the outside values, then stop") {
  Diagnostics d;
  ReadOptions o;
  o.events = {{"kbd", "F6_up", 0.0}, {"kbd", "F7_up", 2.6}, {"kbd", "F5_up", 3.0}};
  Block block = onlyBlock(readConformance("fml/05_excl_repeat_until_event.fml", d, o));
  CHECK_MESSAGE(d.size() == 0, dump(d));
  // 1.0-2.5: F6 branch (value F6_up at 1.0); 2.5-4.0: F7 branch? no: at 2.5 the value is still
  // F6_up, so F6 again; at 4.0 kbd is F5_up and the loop ends.
  REQUIRE(block.behaviors.size() == 4);
  Timing t(block);
  CHECK(t.at(block.behaviors[2].id) == doctest::Approx(1.0));
  CHECK(t.at(block.behaviors[3].id) == doctest::Approx(2.5));
  CHECK(param(block.behaviors[3], "angle").number == doctest::Approx(35));
}

TEST_CASE("fml an excl waits for a later event that selects a branch") {
  Diagnostics d;
  ReadOptions o;
  o.events = {{"kbd", "F7_up", 4.0}};
  Block block = onlyBlock(readConformance("fml/05_excl_repeat_until_event.fml", d, o));
  REQUIRE(block.behaviors.size() == 3);
  Timing t(block);
  CHECK(param(block.behaviors[2], "angle").number == doctest::Approx(-35));
  CHECK(t.at(block.behaviors[2].id) == doctest::Approx(4.0));
}

TEST_CASE("fml events are relative to the document's submission time") {
  Diagnostics d;
  ReadOptions o;
  o.submitted_s = 10.0;
  o.events = {{"kbd", "F7_up", 5.0}};
  Block block = onlyBlock(readConformance("fml/05_excl_repeat_until_event.fml", d, o));
  REQUIRE(block.behaviors.size() == 3);
  Timing t(block);
  CHECK(t.at(block.behaviors[2].id) == doctest::Approx(1.0));
}

TEST_CASE("fml 07_template_behavior: the template expands in place with its own lines") {
  Diagnostics d;
  Block block = onlyBlock(readConformance("fml/07_template_behavior.fml", d));
  CHECK_MESSAGE(d.size() == 0, dump(d));
  REQUIRE(block.behaviors.size() == 4);
  const Behavior* hi = behaviorAtLine(block, 8, BehaviorType::Speech);
  const Behavior* joy = behaviorAtLine(block, 9, BehaviorType::FaceLexeme);
  const Behavior* pitch = behaviorAtLine(block, 10, BehaviorType::HeadDirectionShift);
  const Behavior* welcome = behaviorAtLine(block, 17, BehaviorType::Speech);
  REQUIRE((hi && joy && pitch && welcome));
  CHECK(hi->text == "Hi!");
  CHECK(param(*joy, "amount").number == doctest::Approx(0.6));
  CHECK(param(*pitch, "angle").number == doctest::Approx(8));
  CHECK(welcome->text == "Welcome to the demo.");
  Timing t(block);
  CHECK(t.end(joy->id) == doctest::Approx(1.2));
  CHECK(t.end(pitch->id) == doctest::Approx(0.4));
  CHECK(t.at(welcome->id) == doctest::Approx(std::max(t.speechDuration("Hi!"), 1.2)));
  // Long speech in the template: the welcome waits for it instead.
  Timing slow(block, 2.0);
  CHECK(slow.at(welcome->id) == doctest::Approx(2.0));
}

TEST_CASE("fml 09_multiple_acts: the second act starts at the first speech's end, linked") {
  Diagnostics d;
  Block block = onlyBlock(readConformance("fml/09_multiple_acts.fml", d));
  CHECK_MESSAGE(d.size() == 0, dump(d));
  REQUIRE(block.behaviors.size() == 3);
  const Behavior& first = block.behaviors[0];
  const Behavior* second = behaviorAtLine(block, 10, BehaviorType::Speech);
  const Behavior* joy = behaviorAtLine(block, 11, BehaviorType::FaceLexeme);
  REQUIRE((second && joy));
  for (const Behavior* b : {second, joy}) {
    REQUIRE(!b->syncs.empty());
    CHECK(b->syncs[0].sync == "start");
    CHECK(b->syncs[0].ref.behavior == first.id);
    CHECK(b->syncs[0].ref.sync == "end");
  }
  Timing t(block);
  double d1 = t.speechDuration("First act.");
  CHECK(t.at(second->id) == doctest::Approx(d1));
  CHECK(t.end(joy->id) == doctest::Approx(d1 + 2.0));
}

TEST_CASE("fml 11_invalid_cases: five warnings in document order, no behaviour") {
  Diagnostics d;
  Block block = onlyBlock(readConformance("fml/11_invalid_cases.fml", d));
  CHECK(block.behaviors.empty());
  CHECK_FALSE(d.hasErrors());
  REQUIRE_MESSAGE(d.size() == 5, dump(d));
  const uint32_t expected[5][2] = {{8, 24}, {8, 49}, {9, 13}, {10, 13}, {11, 9}};
  for (size_t i = 0; i < 5; ++i) {
    CHECK(d.items()[i].severity == Severity::Warning);
    CHECK(d.items()[i].pos.line == expected[i][0]);
    CHECK(d.items()[i].pos.column == expected[i][1]);
  }
  CHECK(d.items()[0].code == "VALUE_CLAMPED");
  CHECK(d.items()[3].code == "EVENT_UNDECLARED");
  CHECK(d.items()[4].code == "EXCL_CHILD_UNGUARDED");
}

TEST_CASE("fml legacy spellings are read without a diagnostic") {
  Diagnostics d;
  Document doc = readText(R"(<fml><model><event id="k" val="a"/></model>
<act><hdmv dir="1" val="12" end="300"/><hdmv type="2" value="-5"/>
<excl ev_name="k"><expr type="fear" val="20" ev_val="b|a"/></excl></act></fml>)", d);
  CHECK_MESSAGE(d.size() == 0, dump(d));
  Block block = onlyBlock(doc);
  REQUIRE(block.behaviors.size() == 3);
  CHECK(param(block.behaviors[0], "axis").text == "PITCH");
  CHECK(param(block.behaviors[0], "angle").number == doctest::Approx(12));
  CHECK(param(block.behaviors[1], "axis").text == "ROLL");
  CHECK(block.behaviors[2].lexeme == "FEAR");
}

TEST_CASE("fml fap by number or name becomes a face behaviour") {
  Diagnostics d;
  Block block = onlyBlock(readText(
      R"(<fml><act><par><fap type="3" value="200" end="500"/><fap type="raise_l_i_eyebrow" value="50"/><fap type="99" value="1"/></par></act></fml>)", d));
  REQUIRE(block.behaviors.size() == 2);
  CHECK(block.behaviors[0].type == BehaviorType::Face);
  CHECK(param(block.behaviors[0], "fap").number == doctest::Approx(3));
  CHECK(param(block.behaviors[0], "fap").text == "open_jaw");
  CHECK(param(block.behaviors[0], "value").number == doctest::Approx(200));
  CHECK(param(block.behaviors[1], "fap").number == doctest::Approx(31));
  REQUIRE(d.size() == 1);
  CHECK(d.items()[0].code == "CANNOT_CREATE_BEHAVIOR");
}

TEST_CASE("fml a time that is not a number is an error at the attribute and drops the move") {
  Diagnostics d;
  Block block = onlyBlock(readText("<fml><act>\n  <expr type=\"joy\" value=\"10\" begin=\"soon\"/></act></fml>", d));
  CHECK(block.behaviors.empty());
  CHECK(d.hasErrors());
  CHECK(hasDiag(d, Severity::Error, 2, 31, "PARSING_FAILURE"));
}

TEST_CASE("fml repeat=N plays N iterations back to back, huge counts are bounded") {
  Diagnostics d;
  Block block = onlyBlock(readText(R"(<fml><act><seq repeat="3"><hdmv type="yaw" value="5" end="200"/></seq></act></fml>)", d));
  REQUIRE(block.behaviors.size() == 3);
  Timing t(block);
  CHECK(t.at(block.behaviors[2].id) == doctest::Approx(0.4));
  Diagnostics d2;
  Block big = onlyBlock(readText(R"(<fml><act><seq repeat="999999999"><seq repeat="999999999"><hdmv type="yaw" value="5" end="1"/></seq></seq></act></fml>)", d2));
  CHECK(big.behaviors.size() <= 20000);
  CHECK(d2.size() >= 2);
}

TEST_CASE("fml recursive and unknown templates are diagnosed, never loop") {
  Diagnostics d;
  Block block = onlyBlock(readText(R"(<fml><model><template name="a"><talk>x</talk><behavior template="a"/></template></model>
<act><behavior template="a"/><behavior template="zzz"/></act></fml>)", d));
  CHECK(block.behaviors.size() == 1);
  bool recursion = false, unknown = false;
  for (const auto& x : d.items()) {
    recursion |= x.code == "TEMPLATE_RECURSION";
    unknown |= x.code == "UNKNOWN_TEMPLATE";
  }
  CHECK(recursion);
  CHECK(unknown);
}

TEST_CASE("fml a wide par is joined so constraints stay linear") {
  std::string doc = "<fml><act><par>";
  for (int i = 0; i < 40; ++i) doc += "<hdmv type=\"yaw\" value=\"1\" end=\"" + std::to_string(100 + i) + "\"/>";
  doc += "</par><talk>after</talk></act></fml>";
  Diagnostics d;
  Block block = onlyBlock(readText(doc, d));
  CHECK(block.constraints.size() <= 40);
  Timing t(block);
  CHECK(t.at(block.behaviors.back().id) == doctest::Approx(0.139));
}

TEST_CASE("fml the seed lecture example: yaw 15 and joy in parallel over 0-2 s, then the chosen turn") {
  std::string path = std::string(ANIMA_SOURCE_DIR) + "/examples/seed_fml.fml";
  std::string bytes = readFile(path);
  REQUIRE(!bytes.empty());
  ReadOptions o;
  o.file = "seed_fml.fml";
  o.events = {{"kbd", "F1_up", 0.0}};
  Diagnostics d;
  Block block = onlyBlock(readDocument(bytes, o, d));
  CHECK_FALSE(d.hasErrors());
  REQUIRE(block.behaviors.size() == 3);
  Timing t(block);
  CHECK(block.behaviors[0].type == BehaviorType::HeadDirectionShift);
  CHECK(param(block.behaviors[0], "angle").number == doctest::Approx(15));
  CHECK(block.behaviors[1].lexeme == "JOY");
  CHECK(param(block.behaviors[1], "amount").number == doctest::Approx(0.6));
  CHECK(t.end(block.behaviors[0].id) == doctest::Approx(2.0));
  CHECK(t.end(block.behaviors[1].id) == doctest::Approx(2.0));
  CHECK(param(block.behaviors[2], "angle").number == doctest::Approx(40));
  CHECK(t.at(block.behaviors[2].id) == doctest::Approx(2.0));
  CHECK(t.end(block.behaviors[2].id) == doctest::Approx(4.0));
}

TEST_CASE("fml vocabulary lists every element the reader understands") {
  std::vector<std::string_view> want = {"fml", "model", "event", "template", "story", "act", "action",
                                        "seq", "par", "excl", "behavior", "talk", "expr", "hdmv", "fap"};
  auto vocab = readerVocabulary();
  for (auto w : want) {
    bool found = false;
    for (const auto& e : vocab) found |= e.language == "fml" && e.kind == "element" && e.name == w;
    CHECK_MESSAGE(found, w);
  }
}

}  // TEST_SUITE

// ---- through `anima schedule` (the real scheduler and speech model) ----

TEST_SUITE("markup") {

TEST_CASE("fml cli 01_minimal_talk: speech from 0, block end = speech end, exit 0") {
  CliRun r = schedule("fml/01_minimal_talk.fml");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto& block = r.plan["blocks"][0];
  const auto* s = planned(block, 6, "speech");
  REQUIRE(s);
  CHECK((*s)["text"] == "Hello, my name is Ken.");
  CHECK(syncAt(*s, "start") == doctest::Approx(0.0).epsilon(0.001));
  CHECK(block["end"].get<double>() == doctest::Approx(syncAt(*s, "end")));
  CHECK(r.plan["diagnostics"].empty());
}

TEST_CASE("fml cli 03_seq_default_container: the table's times") {
  CliRun r = schedule("fml/03_seq_default_container.fml");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto& block = r.plan["blocks"][0];
  struct Row { int line; const char* type; double start, end; } rows[] = {
      {7, "headDirectionShift", 0.0, 0.5}, {10, "faceLexeme", 0.5, 1.3},
      {11, "faceLexeme", 1.5, 2.3}, {13, "headDirectionShift", 0.6, 1.7}};
  for (const auto& row : rows) {
    const auto* b = planned(block, row.line, row.type);
    REQUIRE_MESSAGE(b, row.line);
    CHECK(syncAt(*b, "start") == doctest::Approx(row.start));
    CHECK(syncAt(*b, "end") == doctest::Approx(row.end));
  }
  CHECK(block["end"].get<double>() == doctest::Approx(2.3));
  CHECK(r.plan["diagnostics"].empty());
}

TEST_CASE("fml cli 05_excl_repeat_until_event: two moves, one warning at 15:45, end 1.0") {
  CliRun r = schedule("fml/05_excl_repeat_until_event.fml");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto& block = r.plan["blocks"][0];
  CHECK(block["behaviors"].size() == 2);
  CHECK(block["end"].get<double>() == doctest::Approx(1.0));
  CHECK(planDiagnostics(r.plan) == std::vector<std::string>{"15:45:warning"});
}

TEST_CASE("fml cli 05 with --event kbd=F7_up@0: the F7 turn after the par") {
  CliRun r = schedule("--event kbd=F7_up@0 fml/05_excl_repeat_until_event.fml");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto* turn = planned(r.plan["blocks"][0], 17, "headDirectionShift");
  REQUIRE(turn);
  CHECK(syncAt(*turn, "start") == doctest::Approx(1.0));
  CHECK(syncAt(*turn, "end") == doctest::Approx(2.5));
}

TEST_CASE("fml cli 07_template_behavior: the welcome starts at max(d(Hi!), 1.2)") {
  CliRun r = schedule("fml/07_template_behavior.fml");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto& block = r.plan["blocks"][0];
  const auto* hi = planned(block, 8, "speech");
  const auto* joy = planned(block, 9, "faceLexeme");
  const auto* pitch = planned(block, 10, "headDirectionShift");
  const auto* welcome = planned(block, 17, "speech");
  REQUIRE((hi && joy && pitch && welcome));
  CHECK(syncAt(*joy, "end") == doctest::Approx(1.2));
  CHECK(syncAt(*pitch, "end") == doctest::Approx(0.4));
  CHECK(syncAt(*welcome, "start") == doctest::Approx(std::max(syncAt(*hi, "end"), 1.2)));
  CHECK(r.plan["diagnostics"].empty());
}

TEST_CASE("fml cli 09_multiple_acts: the second act starts at d1") {
  CliRun r = schedule("fml/09_multiple_acts.fml");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto& block = r.plan["blocks"][0];
  const auto* first = planned(block, 6, "speech");
  const auto* second = planned(block, 10, "speech");
  const auto* joy = planned(block, 11, "faceLexeme");
  REQUIRE((first && second && joy));
  double d1 = syncAt(*first, "end");
  CHECK(syncAt(*second, "start") == doctest::Approx(d1));
  CHECK(syncAt(*joy, "start") == doctest::Approx(d1));
  CHECK(syncAt(*joy, "end") == doctest::Approx(d1 + 2.0));
  CHECK(block["end"].get<double>() == doctest::Approx(std::max(syncAt(*second, "end"), d1 + 2.0)));
}

TEST_CASE("fml cli 11_invalid_cases: five warnings, no behaviour, empty block, exit 0") {
  CliRun r = schedule("fml/11_invalid_cases.fml");
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto& block = r.plan["blocks"][0];
  CHECK(block["behaviors"].empty());
  CHECK(block["end"].get<double>() == doctest::Approx(0.0));
  CHECK(planDiagnostics(r.plan) ==
        std::vector<std::string>{"8:24:warning", "8:49:warning", "9:13:warning", "10:13:warning", "11:9:warning"});
}

TEST_CASE("fml cli seed example with kbd=F2_up: yaw 15 and joy over 0-2 s, then the -40 turn 2-4 s") {
  std::string file = "'" + std::string(ANIMA_SOURCE_DIR) + "/examples/seed_fml.fml'";
  CliRun r = schedule("--event kbd=F2_up@0 " + file);
  CHECK(r.status == 0);
  REQUIRE(!r.plan.is_null());
  const auto& bs = r.plan["blocks"][0]["behaviors"];
  REQUIRE(bs.size() == 3);
  CHECK(syncAt(bs[0], "end") == doctest::Approx(2.0));
  CHECK(syncAt(bs[1], "end") == doctest::Approx(2.0));
  CHECK(bs[2]["line"] == 15);  // the F2_up hdmv (-40)
  CHECK(syncAt(bs[2], "start") == doctest::Approx(2.0));
  CHECK(syncAt(bs[2], "end") == doctest::Approx(4.0));
}

}  // TEST_SUITE
