// The OpenBMLParser files of tests/data/conformance/bml/EXPECTATIONS.md §6 through
// `anima schedule` (equations within 0.001 s) and `anima perform` (realization rules).
#include "cli/harness.h"

using anima::test::at;
using anima::test::kGesturePoints;
using anima::test::near;
using anima::test::Run;
using anima::test::scheduleOf;

namespace {

const std::string kDir = std::string(ANIMA_TEST_DATA) + "/conformance/bml/openbmlparser";
constexpr double kEps = 1e-3;

struct Sched {
  nlohmann::json j;
  int status = -1;
  std::string err;
  explicit Sched(const std::string& file) { j = scheduleOf(file, &status, &err, kDir); }
  double operator()(const std::string& beh, const std::string& sync) const { return at(j, beh, sync); }
  size_t behaviorCount() const {
    size_t n = 0;
    for (const auto& b : j["blocks"]) n += b["behaviors"].size();
    return n;
  }
};

// The default realization rules: one block that starts and ends once, no warnings, exit 0.
void cleanRun(const std::string& file, const std::string& block = "bml1") {
  Run r("perform " + file, kDir);
  CHECK(r.result.status == 0);
  CHECK(r.warnings() == 0);
  CHECK(r.blocks(":start") == std::vector<std::string>{block});
  CHECK(r.blocks(":end") == std::vector<std::string>{block});
  CHECK(r.noDupes());
}

}  // namespace

TEST_SUITE("cli") {

TEST_CASE("openbmlparser: every valid file realizes cleanly") {
  for (const char* f :
       {"empty.xml", "after.xml", "after2.xml", "after_required.xml", "afterunify.xml", "afterunify_offset.xml",
        "before.xml", "testnod_offset.xml", "testspeech_synctimed.xml", "testspeech_synctimed2x.xml",
        "testspeech_synctimed2x_required.xml", "testspeechandnod_synctimed.xml", "waitdoublesync.xml", "testabs.xml",
        "testbeatandnod.xml", "testnodandbeat.xml", "testnodandbeat_switchedorder.xml", "testbeatreadytimed.xml",
        "testgazereadytimed.xml", "testgazeshift.xml", "testpostureshift.xml", "testnod.xml", "testnod_absolute.xml",
        "testnod2x_absolute.xml", "testnods.xml", "testoffset.xml", "testoffset2.xml", "testoffset3.xml",
        "testoffsetchain.xml", "testoffsetchainreversed.xml", "testoffsetchainneg.xml", "testrequiredbeh.xml",
        "testoffsetgaze.xml", "testoffsetgaze2.xml", "testspeech3x.xml", "testspeech_2linked.xml",
        "testspeech_endtimed.xml", "testspeech_nodtimedtosync.xml", "testspeech_nodtimedtosyncinverseorder.xml",
        "testspeech_nodtimedtosyncoffset.xml", "testspeech_syncatstart.xml", "testspeech_syncatstartandtobeat.xml",
        "testspeechgestures.xml", "testspeechrel_offsets.xml", "testtimeshift.xml"}) {
    CAPTURE(f);
    cleanRun(f);
  }
  cleanRun("testspeech_gesturestart.xml", "bml2");
  cleanRun("testspeech_nodtimedtosync_capitalization.xml", "BMLWithCapitalizedStuff");
}

TEST_CASE("openbmlparser: after and before constraints hold") {
  Sched a("after.xml");
  CHECK(a("nod1", "stroke") >= a("speech1", "sync4") - kEps);
  CHECK(a("beat1", "stroke") + 2 >= a("speech1", "sync4") - kEps);
  Sched a2("after2.xml");
  CHECK(a2("nod1", "stroke") >= a2("speech1", "sync4") + 1 - kEps);
  CHECK(a2("beat1", "stroke") + 2 >= a2("speech1", "sync4") + 1 - kEps);
  Sched ar("after_required.xml");
  CHECK(ar("nod1", "stroke") >= ar("speech1", "sync4") - kEps);
  CHECK(ar("beat1", "stroke") + 2 >= ar("speech1", "sync4") - kEps);
  Sched au("afterunify.xml");
  double s4 = au("speech1", "sync4");
  CHECK(au("beat1", "stroke") + 2 >= s4 - kEps);
  CHECK(au("nod1", "stroke") >= s4 - kEps);
  CHECK(au("beat1", "end") + 5 >= s4 - kEps);
  CHECK(au("nod1", "end") + 6 >= s4 - kEps);
  Sched auo("afterunify_offset.xml");
  s4 = auo("speech1", "sync4");
  CHECK(auo("beat1", "stroke") + 2 >= s4 - kEps);
  CHECK(auo("nod1", "stroke") >= s4 - kEps);
  CHECK(auo("beat1", "end") >= s4 + 5 - kEps);
  CHECK(auo("nod1", "end") + 1 >= s4 + 5 - kEps);
  Sched b("before.xml");
  CHECK(b("beat1", "stroke") + 2 <= b("speech1", "sync4") + kEps);
  CHECK(b("nod1", "stroke") <= b("speech1", "sync4") + kEps);
}

TEST_CASE("openbmlparser: synchronize constraints and absolute times") {
  Sched o("testnod_offset.xml");
  CHECK(near(o("nod1", "start") + 1, o("nod2", "start") - 1, kEps));
  CHECK(near(o("nod1", "start"), 0, kEps));
  CHECK(near(o("nod2", "start"), 2, kEps));
  Sched st("testspeech_synctimed.xml");
  CHECK(near(st("speech1", "s1"), 10, kEps));
  CHECK(st("speech1", "start") < 10);
  Sched s2("testspeech_synctimed2x.xml");
  CHECK(near(s2("speech1", "s1"), 10, kEps));
  CHECK(near(s2("speech2", "s1"), 20, kEps));
  CHECK(s2("speech2", "start") < 20);
  Sched s2r("testspeech_synctimed2x_required.xml");
  CHECK(near(s2r("speech1", "s1"), 10, kEps));
  CHECK(near(s2r("speech2", "s1"), 20, kEps));
  Sched sn("testspeechandnod_synctimed.xml");
  CHECK(near(sn("nod1", "start"), sn("speech1", "start"), kEps));
  CHECK(near(sn("speech1", "s1"), 10, kEps));
  CHECK(sn("speech1", "end") > 10);
  Sched w("waitdoublesync.xml");
  CHECK(near(w("w1", "start"), w("speech1", "start"), kEps));
  CHECK(near(w("w1", "end"), w("speech1", "end"), kEps));
  CHECK(near(w("speech1", "end"), w("speech2", "start"), kEps));
  CHECK(near(w("w1", "start"), 0, kEps));
  Sched ab("testabs.xml");
  for (const char* beh : {"nod1", "g1", "speech1"}) CHECK(near(ab(beh, "start"), 1, kEps));
}

TEST_CASE("openbmlparser: timing through attributes") {
  Sched bn("testbeatandnod.xml");
  CHECK(near(bn("beat1", "start"), 3, kEps));
  CHECK(near(bn("beat1", "end"), 7, kEps));
  CHECK(near(bn("nod1", "start"), bn("beat1", "strokeEnd"), kEps));
  for (const char* f : {"testnodandbeat.xml", "testnodandbeat_switchedorder.xml"}) {
    Sched nb(f);
    CHECK(near(nb("nod1", "start"), 3, kEps));
    CHECK(near(nb("nod1", "end"), 5, kEps));
    CHECK(near(nb("beat1", "start"), nb("nod1", "stroke"), kEps));
  }
  Sched br("testbeatreadytimed.xml");
  CHECK(near(br("beat1", "start"), 1, kEps));
  CHECK(near(br("beat1", "ready"), 2, kEps));
  Sched gr("testgazereadytimed.xml");
  CHECK(near(gr("gaze1", "ready"), 3, kEps));
  CHECK(near(gr("gaze1", "end"), 10, kEps));
  for (const char* f : {"testgazeshift.xml", "testpostureshift.xml"}) {
    Sched sh(f);
    CHECK(near(sh("shift1", "start"), 0, kEps));
    CHECK(near(sh("shift1", "end"), 3, kEps));
  }
  CHECK(near(Sched("testnod.xml")("nod1", "start"), 0, kEps));
  Sched na("testnod_absolute.xml");
  CHECK(near(na("nod1", "start"), 0, kEps));
  CHECK(near(na("nod1", "end"), 2, kEps));
  Sched n2("testnod2x_absolute.xml");
  CHECK(near(n2("nod1", "start"), 1, kEps));
  CHECK(near(n2("nod2", "start"), 3, kEps));
  Sched ns("testnods.xml");
  CHECK(near(ns("nod1", "start"), 1, kEps));
  CHECK(near(ns("tilt1", "start"), ns("nod1", "end") + 1, kEps));
  CHECK(ns("nod1", "end") > ns("nod1", "start"));
}

TEST_CASE("openbmlparser: offset chains") {
  Sched o1("testoffset.xml");
  CHECK(near(o1("g2", "start"), 3, kEps));
  CHECK(near(o1("g2", "end"), 4, kEps));
  CHECK(near(o1("g1", "start"), 4, kEps));
  CHECK(near(o1("h1", "start"), o1("g1", "end"), kEps));
  CHECK(o1("h1", "start") > 4);
  Sched o2("testoffset2.xml");
  CHECK(near(o2("g2", "end"), 5, kEps));
  CHECK(near(o2("g1", "start"), 4, kEps));
  CHECK(near(o2("h1", "start"), o2("g1", "end"), kEps));
  Sched o3("testoffset3.xml");
  CHECK(near(o3("g2", "start"), 3, kEps));
  CHECK(near(o3("g2", "end"), 5, kEps));
  CHECK(near(o3("g1", "start"), 4, kEps));
  CHECK(near(o3("gaze1", "start"), 1, kEps));
  CHECK(near(o3("h1", "start"), o3("g1", "end"), kEps));
  CHECK(near(o3("gaze1", "end") - 3, o3("g1", "end"), kEps));
  for (const char* f : {"testoffsetchain.xml", "testoffsetchainreversed.xml", "testrequiredbeh.xml"}) {
    CAPTURE(f);
    Sched c(f);
    CHECK(near(c("h1", "start"), 4, kEps));
    CHECK(near(c("h2", "start"), 6, kEps));
    CHECK(near(c("h3", "start"), 8, kEps));
    CHECK(near(c("h4", "start"), 10, kEps));
  }
  Sched neg("testoffsetchainneg.xml");
  CHECK(near(neg("speech1", "start"), 0, kEps));
  CHECK(near(neg("h1", "start"), neg("speech1", "s1"), kEps));
  CHECK(near(neg("h2", "start"), neg("h1", "end"), kEps));
  CHECK(near(neg("h3", "start"), neg("h2", "end"), kEps));
  CHECK(near(neg("h4", "start"), neg("h3", "end"), kEps));
  for (const char* h : {"h1", "h2", "h3", "h4"}) CHECK(neg(h, "end") > neg(h, "start"));
  for (const char* f : {"testoffsetgaze.xml", "testoffsetgaze2.xml"}) {
    Sched g(f);
    CHECK(near(g("gaze1", "start"), 2, kEps));
    CHECK(near(g("speech1", "start"), g("gaze1", "ready"), kEps));
    CHECK(g("speech1", "start") > 2);
  }
}

TEST_CASE("openbmlparser: speech timing") {
  Sched s3("testspeech3x.xml");
  CHECK(near(s3("speech10", "start"), 4, kEps));
  CHECK(near(s3("speech11", "start"), s3("speech10", "end") + 4, kEps));
  CHECK(near(s3("speech12", "start"), s3("speech11", "end") + 4, kEps));
  Sched l("testspeech_2linked.xml");
  CHECK(near(l("speech2", "start"), l("speech1", "end"), kEps));
  CHECK(near(l("speech1", "start"), 0, kEps));
  Sched e("testspeech_endtimed.xml");
  CHECK(near(e("speech1", "end"), 5, kEps));
  CHECK(e("speech1", "start") > 0);
  Sched gs("testspeech_gesturestart.xml");
  CHECK(near(gs("g1", "stroke"), gs("speech1", "this"), kEps));
  CHECK(near(gs("g1", "start"), 0, kEps));
  CHECK(near(gs("speech1", "start"), gs("speech1", "this"), kEps));
  CHECK(gs("speech1", "start") > 0);
  for (const char* f : {"testspeech_nodtimedtosync.xml", "testspeech_nodtimedtosyncinverseorder.xml"}) {
    Sched n(f);
    CHECK(near(n("speech1", "start"), 6, kEps));
    CHECK(near(n("nod1", "start"), n("speech1", "syncstart1"), kEps));
    CHECK(near(n("nod1", "end"), 9, kEps));
  }
  Sched no("testspeech_nodtimedtosyncoffset.xml");
  CHECK(near(no("speech1", "start"), 6, kEps));
  CHECK(near(no("nod1", "start"), no("speech1", "syncstart1") + 1, kEps));
  CHECK(near(no("nod1", "end"), 9, kEps));
  Sched cap("testspeech_nodtimedtosync_capitalization.xml");
  CHECK(near(cap("speech1WithCapitalizedStuff", "start"), 6, kEps));
  CHECK(near(cap("nod1WithCapitalizedStuff", "start"), cap("speech1WithCapitalizedStuff", "syncStart_1"), kEps));
  CHECK(near(cap("nod1WithCapitalizedStuff", "end"), 9, kEps));
  Sched sa("testspeech_syncatstart.xml");
  CHECK(near(sa("welkom", "start"), 0, kEps));
  CHECK(near(sa("welkom", "deicticheart1"), sa("welkom", "start"), kEps));
  Sched sb("testspeech_syncatstartandtobeat.xml");
  CHECK(near(sb("welkom", "start"), 0, kEps));
  CHECK(near(sb("g1", "start"), sb("welkom", "deicticheart1"), kEps));
  CHECK(near(sb("g1", "end"), sb("g1", "start") + 2, kEps));
  Sched sg("testspeechgestures.xml");
  double g1 = sg("g1", "start");
  CHECK(near(g1, sg("welkom", "deicticheart1"), kEps));
  CHECK(near(g1, sg("transleft", "start") + 1, kEps));
  CHECK(near(g1, sg("transleft", "end") - 1, kEps));
  CHECK(near(g1, sg("g1", "end") - 2, kEps));
  CHECK(near(g1, sg("relaxleft", "start") - 2.5, kEps));
  CHECK(near(g1, sg("relaxleft", "end") - 4.8, kEps));
  Sched ro("testspeechrel_offsets.xml");
  CHECK(near(ro("speech1", "start"), 4, kEps));
  CHECK(near(ro("nod2", "start"), 2, kEps));
  CHECK(near(ro("speech2", "start"), ro("speech1", "end") + 5, kEps));
  CHECK(near(ro("nod2", "end"), ro("speech2", "end") + 3, kEps));
  CHECK(std::isfinite(ro("nod2", "stroke:19")));
  CHECK(std::isnan(ro("nod2", "stroke:20")));
  Sched ts("testtimeshift.xml");
  CHECK(near(ts("nod1", "end"), ts("speech1", "start"), kEps));
  CHECK(near(ts("nod1", "start"), 0, kEps));
}

TEST_CASE("openbmlparser: impossible timing drops the behaviour with one IMPOSSIBLE_TO_SCHEDULE warning") {
  struct Case {
    const char* file;
    const char* beh;
    int line;
  };
  for (const Case& c : {Case{"testnod_invalidtime.xml", "nod1", 17}, Case{"testspeech_invalidtime.xml", "speech1", 17},
                        Case{"testspeech_endtimed2.xml", "speech1", 8}, Case{"testspeech_invalidtimesync.xml", "speech1", 15},
                        Case{"testspeech_invalidtimesync2.xml", "speech1", 16}}) {
    CAPTURE(c.file);
    Run r(std::string("perform ") + c.file, kDir);
    REQUIRE(r.warnings() == 1);
    CHECK(r.warningList()[0]->type == "IMPOSSIBLE_TO_SCHEDULE");
    CHECK(r.warningList()[0]->id == std::string("bml1:") + c.beh);
    CHECK_FALSE(r.hasAnyOf(std::string("bml1:") + c.beh));
    CHECK(r.blocks(":start") == std::vector<std::string>{"bml1"});
    CHECK(r.blocks(":end") == std::vector<std::string>{"bml1"});
    CHECK(r.result.err.find(std::string(c.file) + ":" + std::to_string(c.line) + ":") != std::string::npos);
  }
}

TEST_CASE("openbmlparser: invalid input gives a diagnostic at its position and never a crash") {
  struct Case {
    const char* file;
    const char* pos;
    const char* warning_id;
    int status;
  };
  for (const Case& c : {Case{"testinvalidxml.xml", ":26:1:", "", 1}, Case{"testinvalidxml2.xml", ":23:9:", "bml1:speech1", 1},
                        Case{"testspeech_unknownbehavior.xml", ":10:25:", "bml1:welkom", 1},
                        Case{"testspeech_unknownsync.xml", ":15:31:", "bml1:nod1", 1},
                        Case{"testnod_unknownattributes.xml", ":12:31:", "bml1:nod1", 0}}) {
    CAPTURE(c.file);
    Run r(std::string("perform ") + c.file, kDir);
    CHECK(r.result.status == c.status);
    CHECK(r.result.err.find(std::string(c.file) + c.pos) != std::string::npos);
    REQUIRE(r.warnings() == 1);
    if (*c.warning_id) CHECK(r.warningList()[0]->id == c.warning_id);
  }
  Run bad("perform testinvalidxml.xml", kDir);
  CHECK(bad.warningList()[0]->type == "PARSING_FAILURE");
  CHECK(bad.blocks(":start").empty());
  Run inv2("perform testinvalidxml2.xml", kDir);
  CHECK(inv2.ordered("bml1:nod1", kGesturePoints));
  CHECK_FALSE(inv2.hasAnyOf("bml1:speech1"));
  Run unk("perform testspeech_unknownsync.xml", kDir);
  CHECK(unk.hasAnyOf("bml1:speech1"));
  CHECK_FALSE(unk.hasAnyOf("bml1:nod1"));
  Run attr("perform testnod_unknownattributes.xml", kDir);
  CHECK(attr.warningList()[0]->type == "CUSTOM_ATTRIBUTE_NOT_SUPPORTED");
  CHECK(near(attr.time("bml1:nod1:start"), 0, 0.1));
  Run self("perform testhead_selftimed.xml", kDir);
  REQUIRE(self.warnings() == 1);
  CHECK(self.warningList()[0]->type == "CANNOT_CREATE_BEHAVIOR");
  CHECK(self.result.err.find("testhead_selftimed.xml:14:") != std::string::npos);
}

}  // TEST_SUITE
