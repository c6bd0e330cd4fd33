// MPML3D tasks on the realizer clock (tests/data/conformance/mpml/EXPECTATIONS.md, "MPML3D"):
// a Task started by `--event TASK=VALUE@T` is submitted at T (Block::submit_delay_s), and
// `priority` orders pre-emption: a higher-priority task interrupts the running lower one at the
// event time (the interrupted block reports its end then, before the new block starts), a lower
// one waits for it, an equal one runs with it. Pending task blocks are submitted in time order
// across the documents of a run.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cli/harness.h"
#include "realizer/session.h"

using anima::test::near;
using anima::test::Run;
using anima::test::scheduleOf;

namespace {

// One folder per test process: ctest runs the cases side by side, and several write the same
// file names.
const std::string kDir = std::string(ANIMA_BINARY_DIR) + "/mpml_tasks_tests/" + std::to_string(::getpid());

// A lecture (started at load) and an alarm whose priority is the parameter, started only by an
// event. The lecture's speech lasts several seconds; its gesture follows it.
std::string tasksDocument(int alarm_priority) {
  return R"(<?xml version="1.0"?>
<MPML3D version="1.0">
  <Head>
    <Entities>
      <Entity type="human" name="ken" resourcePath="boy"/>
      <Entity type="human" name="yuuki" resourcePath="girl"/>
    </Entities>
  </Head>
  <Body startImmediately="lecture">
    <Task name="lecture" priority="1">
      <Sequential>
        <Action>ken.speak("Today we look at the long history of markup languages for animated characters.")</Action>
        <Action>ken.gesture("BEAT_SINGLE")</Action>
      </Sequential>
    </Task>
    <Task name="alarm" priority=")" +
         std::to_string(alarm_priority) + R"(">
      <Action>yuuki.speak("Look out!")</Action>
    </Task>
  </Body>
</MPML3D>
)";
}

std::string writeFile(const std::string& name, const std::string& text) {
  std::filesystem::create_directories(kDir);
  std::ofstream(kDir + "/" + name) << text;
  return name;
}

// Index of the feedback line with this element and id; -1 when absent.
int lineOf(const Run& r, const std::string& element, const std::string& id) {
  for (size_t i = 0; i < r.fb.size(); ++i)
    if (r.fb[i].element == element && r.fb[i].id == id) return static_cast<int>(i);
  return -1;
}

const nlohmann::json* blockOf(const nlohmann::json& schedule, const std::string& id) {
  for (const auto& b : schedule["blocks"])
    if (b["id"] == id) return &b;
  return nullptr;
}

}  // namespace

TEST_SUITE("cli") {

TEST_CASE("mpml tasks: without the event only the started task plays, to its natural end") {
  const std::string file = writeFile("high.mpml", tasksDocument(5));
  Run r("perform " + file, kDir);
  CHECK(r.result.status == 0);
  CHECK(r.blocks(":start") == std::vector<std::string>{"lecture"});
  CHECK(r.blocks(":end") == std::vector<std::string>{"lecture"});
  CHECK(r.warnings() == 0);
  CHECK(r.noDupes());
  CHECK(r.blockTime("lecture:end") > 4.0);
  const auto schedule = scheduleOf(file, nullptr, nullptr, kDir);
  REQUIRE(schedule["blocks"].size() == 1);
  CHECK(schedule["blocks"][0]["status"] == "DONE");
  const std::string speech_id = schedule["blocks"][0]["behaviors"][0]["id"];
  CHECK(r.ordered("lecture:" + speech_id, anima::test::kStartEnd));
}

TEST_CASE("mpml tasks: a higher-priority task started by an event interrupts the lower one at the event time") {
  const std::string file = writeFile("high.mpml", tasksDocument(5));
  Run r("perform --event alarm=go@1.5 " + file, kDir);
  CHECK(r.result.status == 0);
  CHECK(r.blocks(":start") == std::vector<std::string>{"lecture", "alarm"});
  CHECK(r.blocks(":end") == std::vector<std::string>{"lecture", "alarm"});
  CHECK(r.noDupes());
  CHECK(r.warnings() == 0);
  // The interrupted block reports its end at the event time, before the new block starts.
  CHECK(near(r.blockTime("lecture:start"), 0.0, 1e-6));
  CHECK(near(r.blockTime("lecture:end"), 1.5, 1e-6));
  CHECK(near(r.blockTime("alarm:start"), 1.5, 1e-6));
  const int lecture_end = lineOf(r, "blockProgress", "lecture:end");
  const int alarm_start = lineOf(r, "blockProgress", "alarm:start");
  REQUIRE((lecture_end >= 0 && alarm_start >= 0));
  CHECK(lecture_end < alarm_start);
  // The running speech winds down at the interruption; the gesture after it never starts.
  const auto schedule = scheduleOf("--event alarm=go@1.5 " + file, nullptr, nullptr, kDir);
  const auto* lecture = blockOf(schedule, "lecture");
  const auto* alarm = blockOf(schedule, "alarm");
  REQUIRE((lecture && alarm));
  CHECK((*lecture)["status"] == "INTERRUPTED");
  CHECK((*lecture)["end"].get<double>() == doctest::Approx(1.5));
  CHECK((*alarm)["composition"] == "REPLACE");
  CHECK((*alarm)["submitted"].get<double>() == doctest::Approx(1.5));
  CHECK((*alarm)["start"].get<double>() == doctest::Approx(1.5));
  REQUIRE((*lecture)["behaviors"].size() == 2);
  const std::string speech_id = (*lecture)["behaviors"][0]["id"];
  const std::string gesture_id = (*lecture)["behaviors"][1]["id"];
  CHECK(near(r.global("lecture:" + speech_id + ":start"), 0.0, 1e-6));
  CHECK(near(r.global("lecture:" + speech_id + ":end"), 1.5, 1e-6));
  CHECK_FALSE(r.hasAnyOf("lecture:" + gesture_id));
  const int speech_end = lineOf(r, "syncPointProgress", "lecture:" + speech_id + ":end");
  CHECK((speech_end >= 0 && speech_end < lecture_end));
  const std::string alarm_speech = (*alarm)["behaviors"][0]["id"];
  CHECK(near(r.global("alarm:" + alarm_speech + ":start"), 1.5, 1e-6));
  CHECK(r.ordered("alarm:" + alarm_speech, anima::test::kStartEnd));
}

TEST_CASE("mpml tasks: the event time counts on the realizer clock, from the document's @T") {
  const std::string file = writeFile("high.mpml", tasksDocument(5));
  Run r("perform --event alarm=go@3.0 " + file + "@1.0", kDir);
  CHECK(r.result.status == 0);
  CHECK(near(r.blockTime("lecture:start"), 1.0, 1e-6));
  CHECK(near(r.blockTime("lecture:end"), 3.0, 1e-6));
  CHECK(near(r.blockTime("alarm:start"), 3.0, 1e-6));
  // An event set before the document arrives starts the task with it (at the document's time):
  // equal submission times, so it merges with nothing to interrupt yet.
  Run early("perform --event alarm=go@0.5 " + file + "@1.0", kDir);
  CHECK(near(early.blockTime("alarm:start"), 1.0, 1e-6));
  CHECK(early.noDupes());
}

TEST_CASE("mpml tasks: a lower-priority task waits for the running one (APPEND), an equal one runs with it (MERGE)") {
  const std::string low = writeFile("low.mpml", tasksDocument(0));
  const auto s_low = scheduleOf("--event alarm=go@1.5 " + low, nullptr, nullptr, kDir);
  const auto* lecture = blockOf(s_low, "lecture");
  const auto* alarm = blockOf(s_low, "alarm");
  REQUIRE((lecture && alarm));
  CHECK((*lecture)["status"] == "DONE");
  CHECK((*alarm)["composition"] == "APPEND");
  CHECK((*alarm)["submitted"].get<double>() == doctest::Approx(1.5));
  CHECK((*alarm)["start"].get<double>() == doctest::Approx((*lecture)["end"].get<double>()));
  Run r_low("perform --event alarm=go@1.5 " + low, kDir);
  CHECK(lineOf(r_low, "blockProgress", "lecture:end") < lineOf(r_low, "blockProgress", "alarm:start"));
  CHECK(r_low.noDupes());

  const std::string equal = writeFile("equal.mpml", tasksDocument(1));
  const auto s_eq = scheduleOf("--event alarm=go@1.5 " + equal, nullptr, nullptr, kDir);
  lecture = blockOf(s_eq, "lecture");
  alarm = blockOf(s_eq, "alarm");
  REQUIRE((lecture && alarm));
  CHECK((*lecture)["status"] == "DONE");
  CHECK((*alarm)["composition"] == "MERGE");
  CHECK((*alarm)["start"].get<double>() == doctest::Approx(1.5));
  CHECK((*lecture)["end"].get<double>() > 4.0);
}

TEST_CASE("mpml tasks: a pending task is submitted after documents that come before its time") {
  const std::string file = writeFile("high.mpml", tasksDocument(5));
  // A BML block at 2.0 lies between the document (0) and the alarm (3.0): it is composed before
  // the alarm, which then interrupts both running blocks at 3.0.
  writeFile("talk.bml", R"(<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="talk">
  <speech id="s1"><text>This sentence keeps going for quite a while, long past the alarm.</text></speech>
</bml>
)");
  Run r("perform --event alarm=go@3.0 " + file + " talk.bml@2.0", kDir);
  CHECK(r.result.status == 0);
  CHECK(r.blocks(":start") == std::vector<std::string>{"lecture", "talk", "alarm"});
  CHECK(near(r.blockTime("talk:start"), 2.0, 1e-6));
  CHECK(near(r.blockTime("talk:end"), 3.0, 1e-6));
  CHECK(near(r.blockTime("lecture:end"), 3.0, 1e-6));
  CHECK(near(r.blockTime("alarm:start"), 3.0, 1e-6));
  CHECK(lineOf(r, "blockProgress", "talk:end") < lineOf(r, "blockProgress", "alarm:start"));
  CHECK(r.noDupes());
  const auto schedule = scheduleOf("--event alarm=go@3.0 " + file + " talk.bml@2.0", nullptr, nullptr, kDir);
  REQUIRE(schedule["blocks"].size() == 3);
  CHECK(schedule["blocks"][0]["id"] == "lecture");
  CHECK(schedule["blocks"][1]["id"] == "talk");
  CHECK(schedule["blocks"][2]["id"] == "alarm");
  CHECK(schedule["blocks"][1]["status"] == "INTERRUPTED");
  // Feedback stays in time order.
  double last = -1.0;
  bool ordered = true;
  for (const auto& f : r.fb)
    if (std::isfinite(f.global)) {
      ordered = ordered && f.global >= last - 1e-9;
      last = f.global;
    }
  CHECK(ordered);
}

TEST_CASE("mpml tasks: the conformance files play their started task as one block from 0") {
  const std::string dir = std::string(ANIMA_TEST_DATA) + "/conformance/mpml";
  for (const char* f : {"01_hello_task.mpml", "03_nested_containers_strings.mpml"}) {
    CAPTURE(f);
    // An event for a task that does not exist starts nothing.
    Run r(std::string("perform --event nosuchtask=x@1 ") + f, dir);
    CHECK(r.result.status == 0);
    CHECK(r.blocks(":start").size() == 1);
    CHECK(r.blocks(":end") == r.blocks(":start"));
    CHECK(near(r.blockTime(r.blocks(":start")[0] + ":start"), 0.0, 1e-6));
    CHECK(r.noDupes());
  }
}

TEST_CASE("mpml tasks: the Session queues an event-started task until the clock reaches it") {
  anima::realizer::SessionOptions options;
  options.events = {{"alarm", "go", 1.5}};
  anima::realizer::Session session(std::move(options));
  session.submit(tasksDocument(5), "high.mpml", ".", 0.0);
  CHECK(session.pendingBlocks() == 1);  // the alarm; the lecture is planned at once
  session.advanceTo(1.0);
  CHECK(session.pendingBlocks() == 1);
  session.advanceTo(1.5);
  CHECK(session.pendingBlocks() == 0);
  const auto& plans = session.plans();
  REQUIRE(plans.size() == 2);
  CHECK(plans[0].block->id == "lecture");
  CHECK(plans[0].end_s == doctest::Approx(1.5));
  CHECK(plans[1].block->id == "alarm");
  CHECK(plans[1].submitted_s == doctest::Approx(1.5));
  CHECK(plans[1].block->submitted_s == doctest::Approx(1.5));

  // Reading the results plans what is still queued.
  anima::realizer::SessionOptions later;
  later.events = {{"alarm", "go", 9.0}};
  anima::realizer::Session lazy(std::move(later));
  lazy.submit(tasksDocument(5), "high.mpml", ".", 0.0);
  CHECK(lazy.pendingBlocks() == 1);
  CHECK(lazy.plans().size() == 2);
  CHECK(lazy.pendingBlocks() == 0);
  CHECK_FALSE(lazy.hasErrors());
}

TEST_CASE("mpml tasks: Session::finish plans what is queued and returns the run the accessors show") {
  anima::realizer::SessionOptions options;
  options.events = {{"alarm", "go", 9.0}};
  anima::realizer::Session session(std::move(options));
  session.submit(tasksDocument(5), "high.mpml", ".", 0.0);
  REQUIRE(session.pendingBlocks() == 1);
  const anima::realizer::SessionResult result = session.finish();
  CHECK(session.pendingBlocks() == 0);
  REQUIRE(result.plans.size() == 2);
  CHECK(result.plans[1].block->id == "alarm");
  CHECK(result.plans[1].submitted_s == doctest::Approx(9.0));
  CHECK(result.plans.size() == session.plans().size());
  CHECK(result.issues.size() == session.issues().size());
  CHECK(result.hasErrors() == session.hasErrors());
  const auto feedback = session.feedback();
  REQUIRE(result.feedback.size() == feedback.size());
  for (size_t i = 0; i < feedback.size(); ++i) CHECK(result.feedback[i].line == feedback[i].line);
  CHECK(!result.feedback.empty());
}

}  // TEST_SUITE
