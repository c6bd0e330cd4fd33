// The peer suites' files (tests/data/conformance/bml, EXPECTATIONS.md §3-§6) read into the IR
// the constraints and bindings ParserTest derives, and the older dialects read into the same
// structure as their BML 1.0 counterparts.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "bml_test_util.h"

using namespace anima::markup;
using anima::markup::test::binding;
using anima::markup::test::readConformance;

namespace {

std::vector<std::string> filesUnder(const std::string& rel) {
  std::vector<std::string> out;
  std::string root = test::conformancePath(rel);
  for (const auto& e : std::filesystem::recursive_directory_iterator(root))
    if (e.path().extension() == ".xml") out.push_back(rel + "/" + std::filesystem::relative(e.path(), root).string());
  std::sort(out.begin(), out.end());
  return out;
}

void checkRef(const SyncRef& ref, const char* behavior, const char* sync, double offset_s) {
  CHECK(ref.behavior == behavior);
  CHECK(ref.sync == sync);
  CHECK(ref.offset_s == doctest::Approx(offset_s));
}

void checkBinding(const test::ReadResult& r, const char* beh, const char* sync, const char* ref_beh,
                  const char* ref_sync, double offset_s) {
  INFO(beh << ":" << sync);
  const SyncBinding* b = binding(r.beh(beh), sync);
  REQUIRE(b != nullptr);
  checkRef(b->ref, ref_beh, ref_sync, offset_s);
}

// Files whose EXPECTATIONS entry is a diagnostic, with the BML warning types they must give.
bool expectedFeedback(const std::string& rel, BmlWarning type) {
  if (rel.find("/bmlnoid.xml") != std::string::npos) return type == BmlWarning::PARSING_FAILURE;
  if (rel.find("openbmlparser/testinvalid") == 0) return type == BmlWarning::PARSING_FAILURE;
  if (rel == "openbmlparser/testspeech_unknownbehavior.xml" || rel == "openbmlparser/testspeech_unknownsync.xml")
    return type == BmlWarning::PARSING_FAILURE;
  if (rel == "openbmlparser/testnod_unknownattributes.xml") return type == BmlWarning::CUSTOM_ATTRIBUTE_NOT_SUPPORTED;
  if (rel == "realizertester/viennadraft/core/testpersistence.xml") return type == BmlWarning::BEHAVIOR_TYPE_NOT_SUPPORTED;
  bool extension = rel.find("/core/") == std::string::npos && rel.find("openbmlparser/") != 0;
  if (extension)
    return type == BmlWarning::CUSTOM_BEHAVIOUR_NOT_SUPPORTED || type == BmlWarning::CUSTOM_ATTRIBUTE_NOT_SUPPORTED ||
           type == BmlWarning::IMPOSSIBLE_TO_SCHEDULE;
  return false;
}

}  // namespace

TEST_SUITE("markup") {
  TEST_CASE("everyConformanceFileReadsWithOnlyItsExpectedDiagnostics") {
    std::vector<std::string> files = filesUnder("openbmlparser");
    for (const std::string& f : filesUnder("realizertester")) files.push_back(f);
    CHECK(files.size() == 182);
    for (const std::string& rel : files) {
      INFO(rel);
      auto r = readConformance(rel);
      for (const Diagnostic& d : r.diags.items()) {
        INFO(formatDiagnostic(d));
        CHECK(d.pos.line > 0);
        CHECK(d.pos.column > 0);
        CHECK(d.file.size() > 0);
        if (d.bml_type != BmlWarning::None) CHECK(expectedFeedback(rel, d.bml_type));
        else CHECK(d.severity == Severity::Warning);
      }
      bool dropped = rel.find("bmlnoid.xml") != std::string::npos || rel == "openbmlparser/testinvalidxml.xml";
      CHECK(r.doc.blocks.size() == (dropped ? 0u : 1u));
      CHECK(r.diags.hasErrors() == (expectedFeedback(rel, BmlWarning::PARSING_FAILURE)));
    }
  }

  TEST_CASE("extensionBehavioursGiveOneWarningEachNamingThem") {
    auto r = readConformance("realizertester/bml-1/asap/interruptbehavior/testspeechinterrupt.xml");
    CHECK(r.count("CUSTOM_BEHAVIOUR_NOT_SUPPORTED") == 3);
    auto m = readConformance("realizertester/bml-1/murml/murmlhandlocation.xml");
    CHECK(m.count("CUSTOM_BEHAVIOUR_NOT_SUPPORTED") == 1);
    CHECK(m.first("CUSTOM_BEHAVIOUR_NOT_SUPPORTED")->feedback_id == "bml1:gesture1");
    CHECK(m.doc.blocks[0].behaviors.empty());
    auto i = readConformance("realizertester/bml-1/asap/interrupt/testspeechinterrupt.xml");
    CHECK(i.count("IMPOSSIBLE_TO_SCHEDULE") == 1);
    CHECK(i.first("IMPOSSIBLE_TO_SCHEDULE")->feedback_id == "bml2:speech1");
  }

  TEST_CASE("afterConstraintKeepsOffsetsOnBothSides") {
    auto r = readConformance("openbmlparser/after2.xml");
    const Block& b = r.doc.blocks[0];
    REQUIRE(b.constraints.size() == 1);
    const Constraint& c = b.constraints[0];
    CHECK(c.kind == ConstraintKind::After);
    CHECK(c.id == "synchronize_example");
    REQUIRE(c.has_ref);
    checkRef(c.ref, "speech1", "sync4", 1.0);
    REQUIRE(c.terms.size() == 2);
    checkRef(c.terms[0], "beat1", "stroke", 2.0);
    checkRef(c.terms[1], "nod1", "stroke", 0.0);
  }

  TEST_CASE("afterUnifyFilesHoldTwoAfterConstraintsOnTheSameReference") {
    auto r = readConformance("openbmlparser/afterunify.xml");
    const auto& cs = r.doc.blocks[0].constraints;
    REQUIRE(cs.size() == 2);
    for (const Constraint& c : cs) {
      CHECK(c.kind == ConstraintKind::After);
      checkRef(c.ref, "speech1", "sync4", 0.0);
    }
    checkRef(cs[1].terms[0], "beat1", "end", 5.0);
    checkRef(cs[1].terms[1], "nod1", "end", 6.0);
    auto o = readConformance("openbmlparser/afterunify_offset.xml");
    const auto& co = o.doc.blocks[0].constraints;
    REQUIRE(co.size() == 2);
    checkRef(co[1].ref, "speech1", "sync4", 5.0);
    checkRef(co[1].terms[1], "nod1", "end", 1.0);
  }

  TEST_CASE("requiredAfterConstraintIsMarkedRequired") {
    auto r = readConformance("openbmlparser/after_required.xml");
    const auto& cs = r.doc.blocks[0].constraints;
    REQUIRE(cs.size() == 2);
    CHECK_FALSE(cs[0].required);
    CHECK(cs[1].required);
    checkRef(cs[1].terms[0], "nod1", "stroke", 0.0);
  }

  TEST_CASE("beforeConstraintIsBefore") {
    auto r = readConformance("openbmlparser/before.xml");
    const auto& cs = r.doc.blocks[0].constraints;
    REQUIRE(cs.size() == 1);
    CHECK(cs[0].kind == ConstraintKind::Before);
    checkRef(cs[0].terms[0], "beat1", "stroke", 2.0);
  }

  TEST_CASE("synchronizeConstraintsWithBareTimesAndRequired") {
    auto r = readConformance("openbmlparser/testspeech_synctimed2x_required.xml");
    const auto& cs = r.doc.blocks[0].constraints;
    REQUIRE(cs.size() == 2);
    CHECK(cs[0].kind == ConstraintKind::Synchronize);
    CHECK_FALSE(cs[0].has_ref);
    CHECK_FALSE(cs[0].required);
    checkRef(cs[0].terms[0], "speech1", "s1", 0.0);
    CHECK(cs[0].terms[1].isBlockStart());
    CHECK(cs[0].terms[1].offset_s == doctest::Approx(10.0));
    CHECK(cs[1].required);
    checkRef(cs[1].terms[0], "speech2", "s1", 0.0);
    checkRef(cs[1].terms[1], "speech1", "s1", 10.0);
    auto n = readConformance("openbmlparser/testnod_offset.xml");
    checkRef(n.doc.blocks[0].constraints[0].terms[0], "nod1", "start", 1.0);
    checkRef(n.doc.blocks[0].constraints[0].terms[1], "nod2", "start", -1.0);
    auto d = readConformance("realizertester/draft1/core/testspeechandnod_synctimed.xml");
    const Constraint& dc = d.doc.blocks[0].constraints[0];
    REQUIRE(dc.has_ref);
    checkRef(dc.ref, "speech1", "s1", 0.0);
    CHECK(dc.terms[0].offset_s == doctest::Approx(10.0));
  }

  TEST_CASE("speechGesturesBindingsCarryTheirOffsets") {
    auto r = readConformance("realizertester/bml-1/core/testspeechgestures.xml");
    checkBinding(r, "g1", "start", "welkom", "deicticheart1", 0.0);
    checkBinding(r, "g1", "end", "welkom", "deicticheart1", 2.0);
    checkBinding(r, "relaxleft", "start", "g1", "end", 0.5);
    checkBinding(r, "relaxleft", "end", "g1", "end", 2.8);
    checkBinding(r, "transleft", "start", "g1", "start", -2.0);
    checkBinding(r, "transleft", "end", "g1", "start", 0.0);
    const Behavior* w = r.beh("welkom");
    REQUIRE(w->markers.size() == 2);
    CHECK(w->markers[0].id == "deicticheart1");
    CHECK(w->markers[0].word_index == 0);
    CHECK(w->markers[1].id == "beat1b1");
    CHECK(w->text.starts_with("Welcome! I am Griet"));
    CHECK(w->text.find("  ") == std::string::npos);
    CHECK(r.beh("g1")->param("mode")->text == "RIGHT_HAND");
  }

  TEST_CASE("absoluteAndSelfTimedBindings") {
    auto r = readConformance("openbmlparser/testabs.xml");
    for (const char* id : {"nod1", "g1", "speech1"}) {
      const SyncBinding* b = binding(r.beh(id), "start");
      REQUIRE(b != nullptr);
      CHECK(b->ref.isBlockStart());
      CHECK(b->ref.offset_s == doctest::Approx(1.0));
    }
    auto s = readConformance("openbmlparser/testhead_selftimed.xml");
    checkBinding(s, "shake1", "end", "shake1", "start", 1.0);
    CHECK(s.beh("shake1")->lexeme == "Y");
    auto g = readConformance("openbmlparser/testgazereadytimed.xml");
    REQUIRE(binding(g.beh("gaze1"), "ready") != nullptr);
    CHECK(binding(g.beh("gaze1"), "ready")->ref.offset_s == doctest::Approx(3.0));
  }

  TEST_CASE("headParamsAndDefaults") {
    auto r = readConformance("openbmlparser/testspeechrel_offsets.xml");
    const Behavior* nod = r.beh("nod2");
    CHECK(nod->number("repetition", 0) == 20);
    CHECK(nod->number("amount", 0) == doctest::Approx(0.5));
    checkBinding(r, "nod2", "start", "speech1", "start", -2.0);
    checkBinding(r, "nod2", "end", "speech2", "end", 3.0);
    auto g = readConformance("realizertester/bml-1/core/testgazeshift.xml");
    const Behavior* gaze = g.beh("gaze1");
    CHECK(gaze->type == BehaviorType::GazeShift);
    CHECK(gaze->param("influence")->text == "HEAD");  // NECK read as HEAD (EXPECTATIONS §1, decision)
    CHECK(gaze->param("offsetDirection")->text == "NONE");
    CHECK(gaze->number("offsetAngle", 1) == 0.0);
    CHECK(gaze->param("target")->text == "bluebox");
    auto p = readConformance("realizertester/bml-1/core/testpose.xml");
    CHECK(p.beh("pose1")->param("stance")->text == "SITTING");
    auto w = readConformance("openbmlparser/waitdoublesync.xml");
    CHECK(w.beh("w1")->type == BehaviorType::Wait);
    checkBinding(w, "w1", "end", "speech1", "end", 0.0);
  }

  TEST_CASE("capitalisedIdsKeepTheirSpelling") {
    auto r = readConformance("openbmlparser/testspeech_nodtimedtosync_capitalization.xml");
    REQUIRE(r.doc.blocks.size() == 1);
    CHECK(r.doc.blocks[0].id == "BMLWithCapitalizedStuff");
    checkBinding(r, "nod1WithCapitalizedStuff", "start", "speech1WithCapitalizedStuff", "syncStart_1", 0.0);
  }

  TEST_CASE("draftAndViennaFilesHaveTheStructureOfTheirBml1Counterparts") {
    // Where the dialect file's markup itself differs from the bml-1 one, the difference is listed.
    const std::set<std::string> type_differs = {"testface.xml"};  // FACS AU 1 vs faceLexeme
    const std::set<std::string> lexeme_differs = {"draft1/core/testspeech_nodtimedtosync.xml",
                                                  "draft1/core/testspeech_nodtimedtosyncinverseorder.xml",
                                                  "draft1/core/testface.xml", "viennadraft/core/testface.xml"};
    const std::set<std::string> timing_differs = {"viennadraft/core/testnodlong.xml",
                                                  "viennadraft/core/testspeech_nodtimedtosync.xml",
                                                  "viennadraft/core/testspeech_nodtimedtosyncinverseorder.xml",
                                                  "viennadraft/core/testspeechgestures.xml"};
    int compared = 0;
    for (const char* dialect : {"draft1", "viennadraft"}) {
      for (const std::string& rel : filesUnder(std::string("realizertester/") + dialect + "/core")) {
        std::string base = rel.substr(rel.find("/core/") + 1);
        std::string name = base.substr(base.rfind('/') + 1);
        std::string ref_path = "realizertester/bml-1/" + base;
        if (!std::filesystem::exists(test::conformancePath(ref_path))) continue;
        INFO(rel);
        auto d = readConformance(rel);
        auto b = readConformance(ref_path);
        CHECK(d.feedbackCount() == b.feedbackCount());
        REQUIRE(d.doc.blocks.size() == b.doc.blocks.size());
        if (b.doc.blocks.empty()) continue;
        const Block& db = d.doc.blocks[0];
        const Block& bb = b.doc.blocks[0];
        CHECK(db.id == bb.id);
        CHECK(db.composition == bb.composition);
        CHECK(db.constraints.size() == bb.constraints.size());
        REQUIRE(db.behaviors.size() == bb.behaviors.size());
        std::string key = std::string(dialect) + "/" + base;
        for (size_t i = 0; i < bb.behaviors.size(); ++i) {
          const Behavior& x = db.behaviors[i];
          const Behavior& y = bb.behaviors[i];
          INFO(y.id);
          CHECK(x.id == y.id);
          if (!type_differs.count(name)) CHECK(x.type == y.type);
          if (!lexeme_differs.count(key)) CHECK(x.lexeme == y.lexeme);
          if (key != "draft1/core/testspeechgesturesync2x.xml") CHECK(x.text == y.text);  // "great !" vs "great!"
          REQUIRE(x.markers.size() == y.markers.size());
          for (size_t m = 0; m < y.markers.size(); ++m) {
            CHECK(x.markers[m].id == y.markers[m].id);
            CHECK(x.markers[m].word_index == y.markers[m].word_index);
          }
          if (timing_differs.count(key)) continue;
          REQUIRE(x.syncs.size() == y.syncs.size());
          for (size_t s = 0; s < y.syncs.size(); ++s) {
            CHECK(x.syncs[s].sync == y.syncs[s].sync);
            CHECK(x.syncs[s].ref.behavior == y.syncs[s].ref.behavior);
            CHECK(x.syncs[s].ref.sync == y.syncs[s].ref.sync);
            CHECK(x.syncs[s].ref.offset_s == doctest::Approx(y.syncs[s].ref.offset_s));
          }
        }
        ++compared;
      }
    }
    CHECK(compared == 34);
  }

  TEST_CASE("dialectRewritesAreSilentForBmlClientsAndReportedOncePerKind") {
    auto r = readConformance("realizertester/draft1/core/testgazeoverlap.xml");
    CHECK(r.feedbackCount() == 0);
    CHECK(r.doc.blocks[0].dialect == BmlDialect::Draft1);
    CHECK(r.count("DIALECT_DRAFT1") == 2);  // no namespace; gaze type/modality (once for two gazes)
    const Behavior* g = r.beh("gaze2");
    CHECK(g->param("influence")->text == "HEAD");  // modality NECK read as HEAD (decision)
    auto v = readConformance("realizertester/viennadraft/core/testspeechgestures.xml");
    CHECK(v.feedbackCount() == 0);
    CHECK(v.count("DIALECT_VIENNA") >= 3);  // namespace, <tm>, raw text, type=
    for (const Diagnostic& d : v.diags.items()) CHECK(d.bml_type == BmlWarning::None);
    auto p = readConformance("realizertester/draft1/core/testpoint.xml");
    CHECK(p.beh("point1")->type == BehaviorType::Pointing);
    CHECK(p.beh("point1")->param("target")->text == "bluebox");
    auto f = readConformance("realizertester/draft1/core/testface.xml");
    const Behavior* face = f.beh("face1");
    CHECK(face->type == BehaviorType::FaceFacs);
    CHECK(face->number("au", 0) == 1);
    CHECK(face->param("side")->text == "RIGHT");
    CHECK(face->number("amount", 0) == 1);
    auto h = readConformance("realizertester/viennadraft/core/testnodlong.xml");
    CHECK(h.beh("nod1")->lexeme == "NOD");
    auto s = readConformance("realizertester/draft1/core/testpersistence.xml");
    CHECK(s.beh("pose1")->param("stance")->text == "STANDING");
  }
}
