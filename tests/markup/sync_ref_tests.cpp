// The sync-reference grammar: every SyncRefTest case of conformance/bml/EXPECTATIONS.md §7.
#include <doctest/doctest.h>

#include <string>

#include "markup/sync_ref.h"

using anima::markup::parseSyncRef;
using anima::markup::sameReference;
using anima::markup::SyncRef;

namespace {

SyncRef parsed(const char* text) {
  SyncRef ref;
  std::string error;
  bool ok = parseSyncRef(text, ref, error);
  INFO("reference: \"" << text << "\" error: " << error);
  CHECK(ok);
  return ref;
}

bool rejects(const char* text) {
  SyncRef ref;
  std::string error;
  bool ok = parseSyncRef(text, ref, error);
  if (!ok) CHECK_FALSE(error.empty());
  return !ok;
}

}  // namespace

TEST_SUITE("markup") {
  TEST_CASE("syncRefBareNumberIsOffsetFromBlockStart") {
    SyncRef r = parsed("0.1");
    CHECK(r.isBlockStart());
    CHECK(r.offset_s == doctest::Approx(0.1));
    CHECK(sameReference(r, parsed("bml:start+0.1")));
    CHECK(sameReference(parsed(" 2.5 "), parsed("bml : start + 2.5")));
  }

  TEST_CASE("syncRefOrdinaryReferences") {
    SyncRef a = parsed("beh1:tm");
    CHECK(a.behavior == "beh1");
    CHECK(a.sync == "tm");
    CHECK(a.block.empty());
    CHECK(a.iteration == 0);
    CHECK(a.offset_s == 0.0);
    SyncRef b = parsed("beh1:relax+2");
    CHECK(b.sync == "relax");
    CHECK(b.offset_s == doctest::Approx(2.0));
    SyncRef c = parsed("beh2:start-2");
    CHECK(c.behavior == "beh2");
    CHECK(c.offset_s == doctest::Approx(-2.0));
    CHECK(parsed("beat1:strokeStart").sync == "strokeStart");
    SyncRef d = parsed("beat5:beat3");
    CHECK(d.behavior == "beat5");
    CHECK(d.sync == "beat3");
  }

  TEST_CASE("syncRefStrokeIterationWithOffsetAndSpaces") {
    SyncRef a = parsed("beh2:stroke:2");
    CHECK(a.behavior == "beh2");
    CHECK(a.sync == "stroke");
    CHECK(a.iteration == 2);
    CHECK(a.syncKey() == "stroke:2");
    SyncRef b = parsed("beh2:stroke:2-3.1");
    CHECK(b.iteration == 2);
    CHECK(b.offset_s == doctest::Approx(-3.1));
    SyncRef c = parsed("beh2  : stroke : 2 - 3.1 ");
    CHECK(sameReference(b, c));
  }

  TEST_CASE("syncRefBlockQualified") {
    SyncRef a = parsed("bml1:beh1:stroke");
    CHECK(a.block == "bml1");
    CHECK(a.behavior == "beh1");
    CHECK(a.sync == "stroke");
    CHECK(a.iteration == 0);
    SyncRef b = parsed("bml1:beh1:stroke:1-3");
    CHECK(b.block == "bml1");
    CHECK(b.iteration == 1);
    CHECK(b.offset_s == doctest::Approx(-3.0));
  }

  TEST_CASE("syncRefIdsWithDashOrSpaceBeforeTheLastColon") {
    SyncRef a = parsed("my-beh:end+1");
    CHECK(a.behavior == "my-beh");
    CHECK(a.offset_s == doctest::Approx(1.0));
    CHECK(parsed("joint 1:end").behavior == "joint 1");
    CHECK(parsed("g1:end+1e-3").offset_s == doctest::Approx(0.001));
  }

  TEST_CASE("syncRefRejectsIterationOnAnythingButStroke") { CHECK(rejects("beh1:relax:2")); }

  TEST_CASE("syncRefReadsADashBeforeALetterAsPartOfTheSyncId") {
    SyncRef a = parsed("say-it:mark-x");
    CHECK(a.behavior == "say-it");
    CHECK(a.sync == "mark-x");
    CHECK(a.offset_s == 0.0);
    CHECK(parsed("beat1:custom-sync1").sync == "custom-sync1");
    SyncRef b = parsed("s1:mark-x-0.5");
    CHECK(b.sync == "mark-x");
    CHECK(b.offset_s == doctest::Approx(-0.5));
    CHECK(parsed("bml1:s1:mark_a-b+2").sync == "mark_a-b");
  }

  TEST_CASE("syncRefRejectsSignNotFollowedByNumber") {
    CHECK(rejects("beh2:end+x"));
    CHECK(rejects("beh2:mark-1x"));
    CHECK(rejects("beh2:end-"));
    CHECK(rejects("beh2:end- x"));
    CHECK(rejects("beh2:end+"));  // accepted by OpenBMLParser as sync id "end+"; rejected here (decision)
    CHECK(rejects("beh2:end+-2"));
  }

  TEST_CASE("syncRefRejectsBadIteration") {
    CHECK(rejects("bml1:beh1:stroke:-1"));
    CHECK(rejects("bml1:beh1:stroke:blah"));
    CHECK(rejects("beh1:stroke:0"));
  }

  TEST_CASE("syncRefRejectsMalformedShapes") {
    CHECK(rejects(":beh1:sync1"));
    CHECK(rejects("bml1:blah:beh1:stroke:2"));
    CHECK(rejects("beh1"));
    CHECK(rejects(""));
    CHECK(rejects("   "));
    CHECK(rejects("beh1:"));
    CHECK(rejects("beh1::end"));
  }

  TEST_CASE("syncRefRejectsNonFiniteAndOutOfRangeTimes") {
    CHECK(rejects("NaN"));
    CHECK(rejects("nan"));
    CHECK(rejects("inf"));
    CHECK(rejects("-inf"));
    CHECK(rejects("1e400"));
    CHECK(rejects("1e7"));
    CHECK(rejects("s1:tm1+nan"));
    CHECK(rejects("s1:tm1+inf"));
    CHECK(rejects("s1:tm1+1e300"));
    CHECK(rejects("0x10"));
  }

  TEST_CASE("syncRefEqualityDependsOnOffsetIterationAndSyncId") {
    CHECK(sameReference(parsed("beh1:stroke:1+2"), parsed("beh1 : stroke : 1 + 2")));
    CHECK_FALSE(sameReference(parsed("beh1:stroke+1"), parsed("beh1:stroke+2")));
    CHECK_FALSE(sameReference(parsed("beh1:stroke:1"), parsed("beh1:stroke:2")));
    CHECK_FALSE(sameReference(parsed("beh1:stroke"), parsed("beh1:relax")));
    CHECK_FALSE(sameReference(parsed("bml1:beh1:stroke"), parsed("beh1:stroke")));
  }

  TEST_CASE("syncRefFormatsCanonically") {
    CHECK(anima::markup::formatSyncRef(parsed("beh2  : stroke : 2 - 3.1 ")) == "beh2:stroke:2-3.1");
    CHECK(anima::markup::formatSyncRef(parsed("bml:start+0.5")) == "0.5");
  }
}
