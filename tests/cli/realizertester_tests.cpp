// The SAIBA BMLRealizerTester cases of tests/data/conformance/bml/EXPECTATIONS.md §3 and §5,
// run through `anima perform` on the virtual clock. Generic tests (A) run on bml-1, draft1 and
// viennadraft; the draft tests (D) on bml-1 and draft1.
#include <filesystem>

#include "cli/harness.h"

using anima::test::kFacePoints;
using anima::test::kGazePoints;
using anima::test::kGesturePoints;
using anima::test::kStartEnd;
using anima::test::near;
using anima::test::Run;

namespace {

const std::string kRoot = std::string(ANIMA_TEST_DATA) + "/conformance/bml/realizertester/";
const char* kDialects[] = {"bml-1", "draft1", "viennadraft"};

bool exists(const std::string& dialect, const std::string& file) {
  return std::filesystem::exists(kRoot + dialect + "/core/" + file);
}

std::string dir(const std::string& dialect) { return kRoot + dialect + "/core"; }

void clean(const Run& r) {
  CHECK(r.warnings() == 0);
  CHECK(r.noDupes());
}

}  // namespace

TEST_SUITE("cli") {

TEST_CASE("realizertester: testEmptyBlock reports start and end of bml1 only") {
  for (const char* d : kDialects) {
    CAPTURE(d);
    Run r("perform empty.xml", dir(d));
    CHECK(r.result.status == 0);
    CHECK(r.blocks(":start") == std::vector<std::string>{"bml1"});
    CHECK(r.blocks(":end") == std::vector<std::string>{"bml1"});
    clean(r);
  }
}

TEST_CASE("realizertester: testInvalidBlock (decision: PARSING_FAILURE at 13:1) drops a block without id") {
  for (const char* d : kDialects) {
    CAPTURE(d);
    Run r("perform bmlnoid.xml", dir(d));
    CHECK(r.warnings() == 1);
    CHECK(r.blocks(":start").empty());
    CHECK(r.blocks(":end").empty());
    bool any_sync = false;
    for (const auto& f : r.fb) any_sync = any_sync || f.element == "syncPointProgress";
    CHECK_FALSE(any_sync);
    if (std::string(d) == "bml-1") {
      CHECK(r.result.status == 1);
      CHECK(r.result.err.find("bmlnoid.xml:13:1: error:") != std::string::npos);
      CHECK(r.warningList()[0]->type == "PARSING_FAILURE");
    }
  }
}

TEST_CASE("realizertester: testFace reports the face points in order") {
  for (const char* d : kDialects) {
    CAPTURE(d);
    Run r("perform testface.xml", dir(d));
    CHECK(r.ordered("bml1:face1", std::string(d) == "bml-1" ? kFacePoints : kGesturePoints));
    CHECK(r.blocks(":start") == std::vector<std::string>{"bml1"});
    clean(r);
  }
}

TEST_CASE("realizertester: testBeatGesture reports the seven gesture points") {
  for (const char* d : kDialects) {
    CAPTURE(d);
    Run r("perform testbeatgesture.xml", dir(d));
    CHECK(r.ordered("bml1:g1", kGesturePoints));
    CHECK(r.blocks(":end") == std::vector<std::string>{"bml1"});
    clean(r);
  }
}

TEST_CASE("realizertester: testSpeech starts at 0") {
  for (const char* d : kDialects) {
    CAPTURE(d);
    Run r("perform testspeech.xml", dir(d));
    CHECK(r.ordered("bml1:speech1", kStartEnd));
    CHECK(near(r.time("bml1:speech1:start"), 0.0, 0.1));
    clean(r);
  }
}

TEST_CASE("realizertester: testSpeech2 starts at 6 with its marker between start and end") {
  for (const char* d : kDialects) {
    CAPTURE(d);
    Run r("perform testspeech2.xml", dir(d));
    CHECK(r.ordered("bml1:speech1", {"start", "syncstart1", "end"}));
    CHECK(near(r.time("bml1:speech1:start"), 6.0, 0.1));
    clean(r);
  }
}

TEST_CASE("realizertester: testSpeechNodTimedToSync (both orders) links the nod to the marker") {
  for (const char* file : {"testspeech_nodtimedtosync.xml", "testspeech_nodtimedtosyncinverseorder.xml"}) {
    for (const char* d : kDialects) {
      if (!exists(d, file)) continue;
      CAPTURE(d);
      CAPTURE(file);
      Run r(std::string("perform ") + file, dir(d));
      CHECK(r.ordered("bml1:speech1", {"start", "syncstart1", "end"}));
      CHECK(r.ordered("bml1:nod1", kGesturePoints));
      CHECK(near(r.time("bml1:speech1:start"), 6.0, 0.1));
      if (std::string(d) != "viennadraft") CHECK(near(r.time("bml1:nod1:end"), 9.0, 0.1));  // no end there
      CHECK(near(r.global("bml1:speech1:syncstart1"), r.global("bml1:nod1:start"), 0.1));
      clean(r);
    }
  }
}

TEST_CASE("realizertester: testSpeechGesturesSync2x chains beats and speeches") {
  for (const char* d : kDialects) {
    if (!exists(d, "testspeechgesturesync2x.xml")) continue;
    CAPTURE(d);
    Run r("perform testspeechgesturesync2x.xml", dir(d));
    CHECK(r.ordered("bml1:beat5", kGesturePoints));
    CHECK(r.ordered("bml1:beatstop", kGesturePoints));
    CHECK(r.ordered("bml1:speech1", kStartEnd));
    CHECK(r.ordered("bml1:speech2", kStartEnd));
    CHECK(near(r.global("bml1:speech1:start"), r.global("bml1:beat5:stroke"), 0.1));
    CHECK(near(r.global("bml1:speech2:start"), r.global("bml1:beatstop:end"), 0.1));
    CHECK(near(r.global("bml1:beatstop:start"), r.global("bml1:beat5:end") + 3, 0.1));
    clean(r);
  }
}

TEST_CASE("realizertester: testNod runs from 0 to 5") {
  for (const char* d : kDialects) {
    CAPTURE(d);
    Run r("perform testnodlong.xml", dir(d));
    CHECK(r.ordered("bml1:nod1", kGesturePoints));
    CHECK(near(r.time("bml1:nod1:start"), 0.0, 0.1));
    CHECK(near(r.time("bml1:nod1:end"), std::string(d) == "viennadraft" ? 10.0 : 5.0, 0.1));  // as the files say
    clean(r);
  }
}

TEST_CASE("realizertester: testGaze at bluebox from 1 to 10 (decision: NECK accepted)") {
  for (const char* d : kDialects) {
    CAPTURE(d);
    Run r("perform testgaze.xml", dir(d));
    CHECK(r.ordered("bml1:gaze1", std::string(d) == "bml-1" ? kGazePoints : kGesturePoints));
    CHECK(near(r.time("bml1:gaze1:start"), 1.0, 0.1));
    CHECK(near(r.time("bml1:gaze1:end"), 10.0, 0.1));
    clean(r);
  }
}

TEST_CASE("realizertester: testGazeOverlap (decision) drops the later gaze with one warning") {
  for (const char* d : kDialects) {
    CAPTURE(d);
    Run r("perform testgazeoverlap.xml", dir(d));
    REQUIRE(r.warnings() == 1);
    CHECK(r.warningList()[0]->id == "bml1:gaze2");
    CHECK(r.warningList()[0]->type == "IMPOSSIBLE_TO_SCHEDULE");
    CHECK_FALSE(r.hasAnyOf("bml1:gaze2"));
    CHECK(r.ordered("bml1:gaze1", std::string(d) == "bml-1" ? kGazePoints : kGesturePoints));
    CHECK(near(r.time("bml1:gaze1:start"), 1.0, 0.1));
    CHECK(near(r.time("bml1:gaze1:end"), 10.0, 0.1));
    CHECK(r.noDupes());
  }
}

TEST_CASE("realizertester: testPoint at bluebox from 1 to 10") {
  for (const char* d : kDialects) {
    CAPTURE(d);
    Run r("perform testpoint.xml", dir(d));
    CHECK(r.ordered("bml1:point1", kGesturePoints));
    CHECK(near(r.time("bml1:point1:start"), 1.0, 0.1));
    CHECK(near(r.time("bml1:point1:end"), 10.0, 0.1));
    clean(r);
  }
}

TEST_CASE("realizertester: testSpeechGestures shifts the speech so transleft starts at 0") {
  for (const char* d : kDialects) {
    CAPTURE(d);
    Run r("perform testspeechgestures.xml", dir(d));
    CHECK(r.ordered("bml1:welkom", {"start", "deicticheart1", "beat1b1", "end"}));
    for (const char* g : {"bml1:g1", "bml1:relaxleft", "bml1:transleft"}) CHECK(r.ordered(g, kGesturePoints));
    // The Vienna file halves the offsets (transleft 1 s before g1, g1 1 s long, relaxleft +0.5..+0.8).
    const bool vienna = std::string(d) == "viennadraft";
    const double g1 = vienna ? 1 : 2, len = vienna ? 1 : 2;
    CHECK(near(r.time("bml1:g1:start"), g1, 0.1));
    CHECK(near(r.time("bml1:g1:end"), g1 + len, 0.1));
    CHECK(near(r.time("bml1:welkom:deicticheart1"), g1, 0.1));
    CHECK(near(r.time("bml1:transleft:start"), 0, 0.1));
    CHECK(near(r.time("bml1:transleft:end"), g1, 0.1));
    CHECK(near(r.time("bml1:relaxleft:start"), g1 + len + 0.5, 0.1));
    CHECK(near(r.time("bml1:relaxleft:end"), g1 + len + (vienna ? 0.8 : 2.8), 0.1));
    clean(r);
  }
}

TEST_CASE("realizertester: testVeryShortBehaviour still ends the block, each point at most once") {
  for (const char* d : kDialects) {
    CAPTURE(d);
    Run r("perform testshortbeh.xml", dir(d));
    CHECK(r.blocks(":start") == std::vector<std::string>{"bml1"});
    CHECK(r.blocks(":end") == std::vector<std::string>{"bml1"});
    CHECK(r.noDupes());
    if (!r.hasAnyOf("bml1:nod1")) {
      REQUIRE(r.warnings() >= 1);
      CHECK(r.warningList()[0]->id == "bml1:nod1");
    }
  }
}

TEST_CASE("realizertester: testAppend starts bml2 when bml1 ends") {
  for (const char* d : {"bml-1", "draft1"}) {
    CAPTURE(d);
    Run r("perform testspeech.xml testspeechappend.xml", dir(d));
    CHECK(r.ordered("bml1:speech1", kStartEnd));
    CHECK(r.ordered("bml2:speech1", kStartEnd));
    CHECK(near(r.blockTime("bml2:start"), r.blockTime("bml1:end"), 0.1));
    CHECK(r.blockTime("bml1:end") > r.blockTime("bml1:start"));
    CHECK(r.blockTime("bml2:end") > r.blockTime("bml2:start"));
    CHECK(r.blocks(":start") == std::vector<std::string>{"bml1", "bml2"});
    CHECK(r.blocks(":end") == std::vector<std::string>{"bml1", "bml2"});
    clean(r);
  }
}

TEST_CASE("realizertester: testAppendReplace, and block ids reused after their block ended") {
  for (const char* d : {"bml-1", "draft1"}) {
    CAPTURE(d);
    Run phase1("perform appendandreplace/testspeech1.xml appendandreplace/testspeech2.xml appendandreplace/replace.xml@3",
               dir(d));
    CHECK(phase1.blocks(":start") == std::vector<std::string>{"bml1", "bml2", "bml3"});
    CHECK(phase1.blocks(":end") == std::vector<std::string>{"bml1", "bml2", "bml3"});
    Run both("perform appendandreplace/testspeech1.xml appendandreplace/testspeech2.xml appendandreplace/replace.xml@3 "
             "appendandreplace/testspeech1.xml@10 appendandreplace/testspeech2.xml@10",
             dir(d));
    std::vector<std::string> late_starts;
    for (const auto& f : both.fb)
      if (f.element == "blockProgress" && f.global >= 10 && f.id.size() > 6 && f.id.substr(f.id.size() - 6) == ":start")
        late_starts.push_back(f.id.substr(0, f.id.size() - 6));
    CHECK(late_starts == std::vector<std::string>{"bml1", "bml2"});
    CHECK(both.warnings() == 0);
  }
}

TEST_CASE("realizertester: testReplace ends bml1 at 0.7 before bml3 starts, the speech never starts") {
  for (const char* d : {"bml-1", "draft1"}) {
    CAPTURE(d);
    Run r("perform replace/testlongspeechandnod.xml replace/replace.xml@0.7", dir(d));
    CHECK(r.blocks(":start") == std::vector<std::string>{"bml1", "bml3"});
    CHECK(r.blocks(":end") == std::vector<std::string>{"bml1", "bml3"});
    CHECK(near(r.blockTime("bml1:end"), 0.7, 0.1));
    CHECK(r.blockTime("bml1:end") <= r.blockTime("bml3:start"));
    CHECK(r.sync("bml1:speech1:start") == nullptr);
    CHECK(r.noDupes());
  }
}

TEST_CASE("realizertester: testSpeechNodTimedToSyncConstraintSpec puts s1 at 10") {
  for (const char* d : {"bml-1", "draft1"}) {
    CAPTURE(d);
    Run r("perform testspeechandnod_synctimed.xml", dir(d));
    CHECK(r.ordered("bml1:speech1", {"start", "s1", "end"}));
    CHECK(r.ordered("bml1:nod1", kGesturePoints));
    CHECK(near(r.time("bml1:speech1:s1"), 10, 0.1));
    CHECK(near(r.global("bml1:speech1:start"), r.global("bml1:nod1:start"), 0.1));
    CHECK(r.time("bml1:speech1:start") < 10);
    CHECK(r.time("bml1:speech1:end") > 10);
    clean(r);
  }
}

TEST_CASE("realizertester: testGazeWaist ends by itself after a default duration") {
  Run r("perform testgazewaist.xml", dir("bml-1"));
  CHECK(r.ordered("bml1:gaze1", kGazePoints));
  CHECK(r.blocks(":end") == std::vector<std::string>{"bml1"});
  clean(r);
}

TEST_CASE("realizertester: testPostureShift to SITTING from 5 to 8") {
  Run r("perform testpose.xml", dir("bml-1"));
  CHECK(near(r.time("bml1:pose1:start"), 5, 0.1));
  CHECK(near(r.time("bml1:pose1:end"), 8, 0.1));
  CHECK(r.ordered("bml1:pose1", kStartEnd));
  clean(r);
}

TEST_CASE("realizertester: testGazeShift without timing reports start and end") {
  Run r("perform testgazeshift.xml", dir("bml-1"));
  CHECK(r.ordered("bml1:gaze1", kStartEnd));
  CHECK(r.blocks(":end") == std::vector<std::string>{"bml1"});
  clean(r);
}

TEST_CASE("realizertester: testPersistence (draft1) keeps the posture until a REPLACE ends it") {
  const std::string d = dir("draft1");
  Run first("perform testpersistence.xml", d);
  double stroke = first.global("bml1:pose1:stroke");
  REQUIRE(std::isfinite(stroke));
  std::string replace = std::string(ANIMA_BINARY_DIR) + "/persistence_replace.xml";
  {
    std::ofstream(replace) << "<bml id=\"bml2\" composition=\"replace\"/>";
  }
  double t = stroke + 1.0;
  Run r("perform testpersistence.xml '" + replace + "@" + std::to_string(t) + "'", d);
  for (const auto& f : r.fb)
    if (f.element == "blockProgress" && f.id.find(":end") != std::string::npos) CHECK(f.global >= t - 1e-6);
  CHECK(r.ordered("bml1:pose1", kGesturePoints));
  for (const auto& f : r.fb)
    if (f.element == "syncPointProgress") CHECK(f.time >= 0);
  CHECK(r.blocks(":start") == std::vector<std::string>{"bml1", "bml2"});
  CHECK(r.warnings() == 0);
  CHECK(r.noDupes());
}

}  // TEST_SUITE

TEST_SUITE("cli") {

TEST_CASE("realizertester: influence NECK is read as HEAD in the plan (decision)") {
  auto j = anima::test::scheduleOf("testgaze.xml", nullptr, nullptr, dir("bml-1"));
  REQUIRE(j["blocks"].size() == 1);
  const auto& gaze = j["blocks"][0]["behaviors"][0];
  CHECK(gaze["influence"] == "HEAD");
  CHECK(gaze["offsetDirection"] == "NONE");
  CHECK(gaze["offsetAngle"] == 0.0);
}

}  // TEST_SUITE
