// Block composition on the realizer clock: MERGE, APPEND, REPLACE and priority-composed tasks.
#include <doctest/doctest.h>

#include <memory>

#include "scheduler/composer.h"

using namespace anima;

namespace {

// A block with one wait from its start to `length` seconds.
std::shared_ptr<const markup::Block> block(const std::string& id, double length, markup::Composition c,
                                           int priority = 0, bool by_priority = false) {
  markup::Block b;
  b.id = id;
  b.composition = c;
  b.priority = priority;
  b.compose_by_priority = by_priority;
  markup::Behavior w;
  w.id = "w";
  w.type = markup::BehaviorType::Wait;
  markup::SyncRef end;
  end.offset_s = length;
  w.syncs.push_back({"end", end, {}});
  b.behaviors.push_back(w);
  return std::make_shared<const markup::Block>(std::move(b));
}

struct Fixture {
  scheduler::TextSpeechModel speech;
  scheduler::Scene scene = scheduler::defaultScene();
  scheduler::Composer composer{speech, scene};
  markup::Diagnostics diags;
  const scheduler::BlockPlan* submit(std::shared_ptr<const markup::Block> b, double t) {
    return composer.submit(std::move(b), "t", t, diags);
  }
};

}  // namespace

TEST_SUITE("scheduler") {

TEST_CASE("appendStartsWhenEverythingPlannedHasEnded") {
  Fixture f;
  f.submit(block("a", 3, markup::Composition::Merge), 0);
  auto* p = f.submit(block("b", 1, markup::Composition::Append), 1);
  REQUIRE(p);
  CHECK(p->start_s == doctest::Approx(3));
  CHECK(p->end_s == doctest::Approx(4));
}

TEST_CASE("replaceEndsRunningBlocksAndRevokesPendingOnes") {
  Fixture f;
  f.submit(block("a", 3, markup::Composition::Merge), 0);
  f.submit(block("b", 1, markup::Composition::Append), 0);  // would start at 3
  f.submit(block("c", 1, markup::Composition::Replace), 2);
  const auto& plans = f.composer.plans();
  REQUIRE(plans.size() == 3);
  CHECK(plans[0].status == scheduler::BlockStatus::Interrupted);
  CHECK(plans[0].end_s == doctest::Approx(2));
  CHECK_FALSE(plans[0].revoked);
  CHECK(plans[1].revoked);
  CHECK(plans[2].start_s == doctest::Approx(2));
}

TEST_CASE("blockIdInUseIsRejectedUntilTheBlockEnds") {
  Fixture f;
  f.submit(block("a", 3, markup::Composition::Merge), 0);
  CHECK(f.submit(block("a", 1, markup::Composition::Merge), 1) == nullptr);
  CHECK(f.diags.size() == 1);
  CHECK(f.submit(block("a", 1, markup::Composition::Merge), 3.5) != nullptr);
}

TEST_CASE("priorityTaskComparesWithWhatRunsAtItsSubmission") {
  Fixture f;
  f.submit(block("A", 2, markup::Composition::Merge, 5), 0);
  f.submit(block("B", 8, markup::Composition::Merge, 1), 0);
  // At 4, A (priority 5) has ended; only B (1) runs, so C (3) pre-empts it.
  auto* c = f.submit(block("C", 1, markup::Composition::Merge, 3, true), 4);
  REQUIRE(c);
  CHECK(c->composition == markup::Composition::Replace);
  CHECK(f.composer.plans()[1].end_s == doctest::Approx(4));
  // D (2) meets C (3): it waits.
  auto* d = f.submit(block("D", 1, markup::Composition::Merge, 2, true), 4.5);
  REQUIRE(d);
  CHECK(d->composition == markup::Composition::Append);
  CHECK(d->start_s == doctest::Approx(5));
  // E (2) at 10 meets nothing: it just starts.
  auto* e = f.submit(block("E", 1, markup::Composition::Merge, 2, true), 10);
  REQUIRE(e);
  CHECK(e->composition == markup::Composition::Merge);
}

}  // TEST_SUITE
