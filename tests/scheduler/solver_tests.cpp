// The sync-point solver: least solutions of difference constraints, cycles, and the block
// scheduler's rules (holds stretch, defaults kept, conflicts drop the fewest behaviours).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "scheduler/block_scheduler.h"
#include "scheduler/constraint_graph.h"
#include "scheduler/lexicon.h"
#include "scheduler/speech_timing.h"
#include "test_util.h"

using namespace anima;
using namespace anima::scheduler::test;
using scheduler::ConstraintGraph;

TEST_SUITE("scheduler") {

TEST_CASE("constraintGraphFindsLeastSolution") {
  ConstraintGraph g;
  int a = g.addNode(), b = g.addNode(), c = g.addNode();
  g.addEdge(0, a, 1.0, 0);      // a >= 1
  g.addEdge(a, b, 2.0, 0);      // b >= a + 2
  g.addEquality(c, b, 0.5, 0);  // c == b + 0.5
  REQUIRE(g.solve());
  CHECK(g.times()[a] == doctest::Approx(1.0));
  CHECK(g.times()[b] == doctest::Approx(3.0));
  CHECK(g.times()[c] == doctest::Approx(3.5));
}

TEST_CASE("constraintGraphReportsPositiveCycleWithItsOwners") {
  ConstraintGraph g;
  int a = g.addNode(), b = g.addNode();
  g.addEdge(0, a, 0.0, 7);   // nodes are reached from the block start
  g.addEdge(a, b, 1.0, 7);   // b >= a + 1
  g.addEdge(b, a, -0.5, 9);  // a >= b - 0.5  -> contradiction
  CHECK_FALSE(g.solve());
  CHECK(g.cycleOwners() == std::vector<int>{7, 9});
}

TEST_CASE("constraintGraphSoftEdgesRejectConflictAndRestore") {
  ConstraintGraph g;
  int a = g.addNode(), b = g.addNode(), c = g.addNode();
  g.addEquality(a, 0, 2.0, 0);                  // a == 2
  g.addEdge(0, b, 0.0, 0);                      // b and c are reached from the start
  g.addEdge(0, c, 0.0, 0);
  g.addEdge(b, c, 1.0, 0);                      // c >= b + 1
  g.addEdge(c, 0, -5.0, 0);                     // c <= 5
  const int fits = g.addSoftEquality(b, a, 1.5, 1);   // b == a + 1.5: c >= 4.5, fits
  const int clash = g.addSoftEquality(b, a, 3.0, 2);  // b == a + 3: c >= 6, does not
  REQUIRE(g.solve());
  CHECK(g.times()[b] == doctest::Approx(0.0));  // soft edges start switched off
  CHECK_FALSE(g.mayFit(clash));  // c would pass its bound of 5
  CHECK(g.mayFit(fits));
  const int off[1] = {clash};
  CHECK_FALSE(g.enable(off));
  CHECK(g.times()[a] == doctest::Approx(2.0));
  CHECK(g.times()[b] == doctest::Approx(0.0));
  CHECK(g.times()[c] == doctest::Approx(1.0));
  const int on[1] = {fits};
  REQUIRE(g.enable(on));
  CHECK(g.times()[b] == doctest::Approx(3.5));
  CHECK(g.times()[c] == doctest::Approx(4.5));
  // The rejected edges stay off: a fresh solve gives the same times.
  REQUIRE(g.solve());
  CHECK(g.times()[b] == doctest::Approx(3.5));
}

// Soft equalities declared out of id order (addSoftEqualities, then setSoftEquality in any
// order) make the graph that addSoftEquality() in id order makes: same ids, same answers.
TEST_CASE("constraintGraphSoftEqualitiesDeclaredOutOfOrderMatchInOrder") {
  struct Soft {
    int a, b;
    double offset;
  };
  const Soft soft[] = {{2, 1, 1.5}, {3, 2, 0.5}, {3, 1, 3.0}, {2, 1, 0.25}};
  auto build = [&](ConstraintGraph& g, bool out_of_order) {
    for (int i = 0; i < 3; ++i) g.addNode(0);
    g.addEdge(1, 2, 0.5, 0);
    g.addEdge(2, 3, 0.5, 0);
    g.addEdge(3, 0, -4.0, 0);  // 3 <= 4
    std::vector<int> ids;
    if (out_of_order) {
      const int first = g.addSoftEqualities(4);
      for (int k : {2, 0, 3, 1}) g.setSoftEquality(first + 2 * k, soft[k].a, soft[k].b, soft[k].offset, 10 + k);
      for (int k = 0; k < 4; ++k) ids.push_back(first + 2 * k);
    } else {
      for (int k = 0; k < 4; ++k) ids.push_back(g.addSoftEquality(soft[k].a, soft[k].b, soft[k].offset, 10 + k));
    }
    return ids;
  };
  ConstraintGraph in_order, out_of_order;
  const std::vector<int> ids = build(in_order, false);
  REQUIRE(build(out_of_order, true) == ids);
  REQUIRE(in_order.solve());
  REQUIRE(out_of_order.solve());
  for (int id : ids) {
    CAPTURE(id);
    CHECK(in_order.mayFit(id) == out_of_order.mayFit(id));
    const int one[1] = {id};
    const bool fits = in_order.enable(one);
    CHECK(out_of_order.enable(one) == fits);
    CHECK(in_order.times() == out_of_order.times());
  }
  // 2 == 1 + 1.5 and 3 == 2 + 0.5 fit; 3 == 1 + 3 then contradicts them, 2 == 1 + 0.25 too.
  CHECK(in_order.times()[3] == doctest::Approx(2.0));
  CHECK(in_order.work() == out_of_order.work());
}

TEST_CASE("constraintGraphRulesOutSoftEqualitiesAgainstRigidGroups") {
  // p and q are tied at distance 1 and nothing bounds them from above: only the rigid group
  // tells that a default of 2 cannot fit.
  ConstraintGraph g;
  int p = g.addNode(), q = g.addNode(), r = g.addNode();
  g.addEdge(0, p, 0.0, 0);
  g.addEdge(0, q, 0.0, 0);
  g.addEdge(0, r, 0.0, 0);
  g.addEquality(p, q, 1.0, 0);
  const int wrong = g.addSoftEquality(p, q, 2.0, 1);
  const int same = g.addSoftEquality(p, q, 1.0, 2);
  const int chained = g.addSoftEquality(r, p, 0.5, 3);  // r == p + 0.5
  const int against = g.addSoftEquality(r, q, 1.0, 4);  // r == q + 1, but q + 1.5 once chained is on
  REQUIRE(g.solve());
  CHECK(g.latest()[p] == std::numeric_limits<double>::infinity());
  CHECK_FALSE(g.mayFit(wrong));
  CHECK(g.mayFit(same));
  CHECK(g.mayFit(against));  // not yet tied
  const int on[1] = {chained};
  REQUIRE(g.enable(on));
  CHECK_FALSE(g.mayFit(against));
  const int off[1] = {against};
  CHECK_FALSE(g.enable(off));  // the test agrees with the solver
  CHECK(g.times()[r] == doctest::Approx(1.5));
}

TEST_CASE("constraintGraphEnableWithoutGroupsLeavesTheRigidGroupsAsTheyWere") {
  // r == p + 0.5 switched on with Groups::kSkip: the solution is the same, but r and p stay in
  // groups of their own, so mayFit() no longer rules out r == q + 1 (true says nothing) while
  // enable() still refuses it.
  for (auto groups : {ConstraintGraph::Groups::kRecord, ConstraintGraph::Groups::kSkip}) {
    ConstraintGraph g;
    const int p = g.addNode(0), q = g.addNode(0), r = g.addNode(0);
    g.addEquality(p, q, 1.0, 0);
    const int chained = g.addSoftEquality(r, p, 0.5, 1);
    const int against = g.addSoftEquality(r, q, 1.0, 2);
    REQUIRE(g.solve());
    const int on[1] = {chained};
    REQUIRE(g.enable(on, false, groups));
    CHECK(g.times()[r] == doctest::Approx(1.5));
    CHECK(g.mayFit(against) == (groups == ConstraintGraph::Groups::kSkip));
    const int off[1] = {against};
    CHECK_FALSE(g.enable(off));
    CHECK(g.times()[r] == doctest::Approx(1.5));
  }
}

TEST_CASE("constraintGraphRigidGroupOffsetsHoldThroughDeepUnions") {
  // Equalities tie a chain of points one root under another, so the first point ends up three
  // links below its group's root. Its offset must still be taken to the root: a default that
  // agrees with the chain fits, one that does not is ruled out, and both agree with enable().
  ConstraintGraph g;
  const int a = g.addNode(0), b = g.addNode(0), c = g.addNode(0), d = g.addNode(0), e = g.addNode(0);
  g.addEquality(a, b, 1.0, 0);  // a == b + 1
  g.addEquality(b, c, 1.0, 0);  // b == c + 1
  g.addEquality(c, d, 1.0, 0);  // c == d + 1
  g.addEquality(d, e, 0.5, 0);  // d == e + 0.5: a == e + 3.5
  const int agrees = g.addSoftEquality(a, e, 3.5, 1);
  const int disagrees = g.addSoftEquality(a, e, 3.0, 2);
  const int agrees_again = g.addSoftEquality(b, e, 2.5, 3);
  REQUIRE(g.solve());
  CHECK(g.times()[a] == doctest::Approx(3.5));
  CHECK(g.mayFit(agrees));
  CHECK_FALSE(g.mayFit(disagrees));
  CHECK(g.mayFit(agrees_again));  // asked again after the paths were shortened
  const int on[1] = {agrees};
  CHECK(g.enable(on));
  const int off[1] = {disagrees};
  CHECK_FALSE(g.enable(off));
  // A new point tied to the deep one: the offsets united with stay right.
  const int f = g.addNode(0);
  g.addEquality(f, a, 1.0, 0);  // f == a + 1 == e + 4.5
  const int f_agrees = g.addSoftEquality(f, e, 4.5, 4);
  const int f_disagrees = g.addSoftEquality(f, e, 4.0, 5);
  REQUIRE(g.solve());
  CHECK(g.mayFit(f_agrees));
  CHECK_FALSE(g.mayFit(f_disagrees));
}

TEST_CASE("constraintGraphPlacesUnboundedPointsAcrossQueueWords") {
  // 150 nodes span three words of the pass queues; every seventh is made without the bound
  // t >= 0 (7, 63, 70, 126, 147 among them), the others with it. The last node (in the last,
  // partial word) starts queued like any bounded node and raises node 1 in the next pass.
  ConstraintGraph g;
  for (int v = 1; v < 150; ++v) CHECK((v % 7 == 0 ? g.addNode() : g.addNode(v)) == v);
  g.addEdge(148, 149, 0.5, 1);  // 149 >= 0.5
  g.addEdge(149, 1, 2.0, 1);    // 1 >= 2.5
  g.addEdge(2, 7, -1.5, 2);     // 7 is reached from a point at 0: it may start before the block
  g.addEdge(126, 127, 1.0, 3);  // 126 is never reached: 127 stays at its own bound
  REQUIRE(g.solve());
  CHECK(g.times()[0] == 0.0);
  CHECK(g.times()[149] == doctest::Approx(0.5));
  CHECK(g.times()[1] == doctest::Approx(2.5));
  CHECK(g.times()[7] == doctest::Approx(-1.5));
  for (int v : {14, 63, 70, 126, 147}) CHECK(g.times()[v] == 0.0);  // unreached: at the start
  CHECK(g.times()[127] == 0.0);
  CHECK(g.times()[148] == 0.0);
}

TEST_CASE("constraintGraphCountsRaisesPerRun") {
  // b is raised once by solve() and once more by enable(). A point raised for the second time
  // in one run has its predecessors walked (a loop there is a positive cycle); raises of an
  // earlier run must not count, or the enable below would walk b, a, 0 as well.
  ConstraintGraph g;
  const int a = g.addNode(0), b = g.addNode(0);
  g.addEdge(a, b, 1.0, 0);                       // b >= a + 1
  const int at2 = g.addSoftEquality(a, 0, 2.0, 1);  // a == 2
  REQUIRE(g.solve());
  CHECK(g.times()[b] == doctest::Approx(1.0));
  CHECK(g.work() == 1);  // a -> b
  const int on[1] = {at2};
  REQUIRE(g.enable(on));
  CHECK(g.times()[b] == doctest::Approx(3.0));
  CHECK(g.work() == 1 + 3);  // 0 -> a, a -> b, a -> 0: edges scanned, no predecessor walked
}

TEST_CASE("constraintGraphRestoresSmallAndLargeGraphsAfterAFailedEnable") {
  // enable() saves a small graph's solution whole and logs a large one's raises: either way a
  // failed enable leaves the solution exactly as it was, and the next one starts from it.
  for (int size : {20, 400})
    for (bool want_cycle : {false, true}) {
      CAPTURE(size);
      CAPTURE(want_cycle);
      ConstraintGraph g;
      const int first = g.addNodes(size, 0), last = first + size - 1;
      for (int v = first; v < last; ++v) g.addEdge(v, v + 1, 0.1, 0);
      g.addEdge(last, 0, -(0.1 * size + 1.0), 1);  // last <= 0.1 * size + 1
      const int too_long = g.addSoftEquality(first + 1, first, 5.0, 2);
      const int fits = g.addSoftEquality(first + 1, first, 0.5, 3);
      REQUIRE(g.solve());
      const std::vector<double> before = g.times();
      CHECK_FALSE(g.enable(std::span<const int>(&too_long, 1), want_cycle));
      CHECK(g.times() == before);
      CHECK(g.cycleOwners().empty() != want_cycle);
      REQUIRE(g.enable(std::span<const int>(&fits, 1), want_cycle));
      CHECK(g.times()[first + 1] == doctest::Approx(0.5));
      CHECK(g.times()[last] == doctest::Approx(0.5 + 0.1 * (size - 2)));
    }
}

TEST_CASE("constraintGraphReusedAfterResetSolvesAsAFreshOne") {
  // A graph reused after failed solves and failed enables (raise counts, queues and the undo
  // log left mid-run) must give exactly what a fresh graph gives: times, work, cycles, tests.
  struct Outcome {
    std::vector<bool> results;
    std::vector<double> times;
    std::vector<int> cycle;
    uint64_t work = 0;
  };
  auto play = [](ConstraintGraph& g, int size) {
    Outcome out;
    std::vector<int> soft;
    for (int i = 0; i < size; ++i) {
      const int first = g.addNodes(3, i);
      g.addEdge(first, first + 1, 0.2, i);
      g.addEdge(first + 1, first + 2, 0.3, i);
      g.addEdge(first + 2, first, -2.0, i);  // a behaviour lasts 2 s at most
      if (i > 0) g.addEdge(first - 1, first, 0.1 * (i % 3), i);
      soft.push_back(g.addSoftEquality(first + 1, first, 0.5 + 0.25 * (i % 4), i));
      soft.push_back(g.addSoftEquality(first + 2, first + 1, 1.6, i));  // too long with the first
    }
    out.results.push_back(g.solve());
    for (size_t k = 0; k < soft.size(); ++k) {
      out.results.push_back(g.mayFit(soft[k]));
      out.results.push_back(g.enable(std::span<const int>(&soft[k], 1), k % 3 == 0));
      out.cycle.insert(out.cycle.end(), g.cycleOwners().begin(), g.cycleOwners().end());
    }
    g.addEdge(1, 0, 0.1, 99);  // t[0] >= t[1] + 0.1: the first point before the block start
    out.results.push_back(g.solve());
    out.cycle.insert(out.cycle.end(), g.cycleOwners().begin(), g.cycleOwners().end());
    out.times = g.times();
    out.work = g.work();
    return out;
  };
  ConstraintGraph fresh;
  const Outcome want = play(fresh, 30);
  CHECK(want.results.front());
  CHECK_FALSE(want.results.back());
  CHECK(std::find(want.results.begin(), want.results.end(), false) != want.results.end());
  ConstraintGraph reused;
  play(reused, 90);  // larger: more queue words than the second play needs
  reused.reset();
  const Outcome got = play(reused, 30);
  CHECK(got.results == want.results);
  CHECK(got.times == want.times);
  CHECK(got.cycle == want.cycle);
  CHECK(got.work == want.work);
}

TEST_CASE("constraintGraphOneWordQueuesMatchTheGeneralQueues") {
  // A graph of up to 64 nodes keeps its queues in registers. Padded with unreached nodes past
  // 64 (queue words in memory) and past 128 (an undo log instead of a copy), the same system
  // must give the same answers, times and cycles, and the same work in every run that succeeds
  // (a run that fails may stop elsewhere: its limits grow with the node count). Each solution
  // must meet every constraint switched on.
  struct Constraint {
    int from, to;
    double weight;
  };
  struct Outcome {
    std::vector<bool> results;
    std::vector<double> times;
    std::vector<int> cycles;
    std::vector<uint64_t> work;  // of each run that succeeds
    int violated = 0;
  };
  auto play = [](uint32_t seed, int padding) {
    std::mt19937 rng(seed);
    auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<uint32_t>(n)); };
    auto length = [&] { return 0.25 * pick(12); };  // exact sums: no cycle within kEps of 0
    ConstraintGraph g;
    std::vector<Constraint> on;
    const int nodes = 8 + pick(56);
    g.addNodes(nodes - 1, 0);
    for (int k = 0, edges = nodes + pick(nodes); k < edges; ++k) {
      const int a = pick(nodes), b = pick(nodes), lo = std::min(a, b), hi = std::max(a, b);
      // Mostly forward, as a block's phases; some upper bounds back, as maximum durations.
      on.push_back(pick(4) == 0 ? Constraint{hi, lo, -length() - 3.0} : Constraint{lo, hi, length()});
      g.addEdge(on.back().from, on.back().to, on.back().weight, k);
    }
    std::vector<int> soft;
    std::vector<Constraint> equalities;  // t[to] == t[from] + weight
    for (int k = 0, count = pick(2 * nodes); k < count; ++k) {
      equalities.push_back({pick(nodes), pick(nodes), length()});
      soft.push_back(g.addSoftEquality(equalities.back().to, equalities.back().from, equalities.back().weight, k));
    }
    for (int k = 0; k < padding; ++k) g.addNode();
    Outcome out;
    uint64_t work = 0;
    auto note = [&](bool result) {
      out.results.push_back(result);
      out.cycles.insert(out.cycles.end(), g.cycleOwners().begin(), g.cycleOwners().end());
      out.work.push_back(result ? g.work() - work : 0);
      work = g.work();
      if (!result) return;
      for (const Constraint& c : on) out.violated += g.times()[c.to] < g.times()[c.from] + c.weight - 1e-6;
    };
    note(g.solve());
    if (!out.results.back()) return out;
    for (size_t k = 0; k < soft.size();) {
      const size_t end = std::min(soft.size(), k + 1 + static_cast<size_t>(pick(4)));
      std::vector<int> set;
      std::vector<Constraint> edges;
      for (; k < end; ++k)
        if (g.mayFit(soft[k])) {
          set.push_back(soft[k]);
          const Constraint& q = equalities[k];
          edges.push_back(q);
          edges.push_back({q.to, q.from, -q.weight});
        }
      const bool ok = g.enable(set, pick(2) == 0);
      if (ok) on.insert(on.end(), edges.begin(), edges.end());
      note(ok);
    }
    out.times.assign(g.times().begin(), g.times().begin() + nodes);
    return out;
  };
  int enables = 0, failed = 0;
  for (uint32_t seed = 1; seed <= 400; ++seed) {
    CAPTURE(seed);
    const Outcome want = play(seed, 0);
    CHECK(want.violated == 0);
    for (int padding : {80, 160}) {
      CAPTURE(padding);
      const Outcome got = play(seed, padding);
      CHECK(got.results == want.results);
      CHECK(got.times == want.times);
      CHECK(got.cycles == want.cycles);
      CHECK(got.work == want.work);
      CHECK(got.violated == 0);
    }
    enables += static_cast<int>(want.results.size()) - 1;
    failed += static_cast<int>(std::count(want.results.begin(), want.results.end(), false));
  }
  // The random graphs exercise both outcomes.
  CHECK(enables > 1000);
  CHECK(failed > 100);
}

TEST_CASE("unconstrainedGestureStartsAtBlockStartWithDefaultPhases") {
  markup::Block b;
  b.behaviors.push_back(behavior("g1", markup::BehaviorType::Gesture, "BEAT"));
  Solved s = solve(b);
  REQUIRE(s.ok);
  const auto* lex = scheduler::findLexiconEntry(markup::BehaviorType::Gesture, "BEAT");
  CHECK(s.at("g1", "start") == doctest::Approx(0.0));
  CHECK(s.at("g1", "ready") == doctest::Approx(lex->phases[0].default_s));
}

TEST_CASE("strokeOnMarkerStretchesTheHoldNotThePreparation") {
  markup::Block b;
  auto g = behavior("g1", markup::BehaviorType::Gesture, "BEAT");
  bind(g, "stroke", blockAt(3.0));
  bind(g, "start", blockAt(0.0));
  b.behaviors.push_back(g);
  Solved s = solve(b);
  REQUIRE(s.ok);
  const auto* lex = scheduler::findLexiconEntry(markup::BehaviorType::Gesture, "BEAT");
  CHECK(s.at("g1", "stroke") == doctest::Approx(3.0));
  CHECK(s.at("g1", "ready") == doctest::Approx(lex->phases[0].default_s));
  CHECK(s.at("g1", "strokeStart") == doctest::Approx(3.0 - lex->phases[2].default_s));
}

TEST_CASE("headRepetitionAddsIterationStrokes") {
  markup::Block b;
  auto h = behavior("h1", markup::BehaviorType::Head, "NOD");
  h.params.push_back({"repetition", "3", 3, true});
  b.behaviors.push_back(h);
  Solved s = solve(b);
  REQUIRE(s.ok);
  CHECK(s.at("h1", "stroke:1") > s.at("h1", "stroke"));
  CHECK(s.at("h1", "stroke:2") > s.at("h1", "stroke:1"));
  CHECK(std::isnan(s.at("h1", "stroke:3")));
  CHECK(s.at("h1", "strokeEnd") > s.at("h1", "stroke:2"));
}

TEST_CASE("speechEndTimedStartsItsDurationEarlier") {
  markup::Block b;
  auto sp = behavior("s1", markup::BehaviorType::Speech);
  sp.text = "Welcome to my humble abode";
  bind(sp, "end", blockAt(5.0));
  b.behaviors.push_back(sp);
  Solved s = solve(b);
  REQUIRE(s.ok);
  double d = scheduler::TextSpeechModel::wordStarts(sp.text).back();
  CHECK(s.at("s1", "start") == doctest::Approx(5.0 - d));
}

TEST_CASE("endBeforeStartDropsOnlyThatBehaviour") {
  markup::Block b;
  auto h = behavior("nod1", markup::BehaviorType::Head, "NOD");
  bind(h, "start", blockAt(2.0));
  bind(h, "end", blockAt(0.0));
  b.behaviors.push_back(h);
  b.behaviors.push_back(behavior("g1", markup::BehaviorType::Gesture, "BEAT"));
  Solved s = solve(b);
  REQUIRE(s.ok);
  REQUIRE(s.plan.behaviors.size() == 1);
  CHECK(s.plan.ir(s.plan.behaviors[0]).id == "g1");
  REQUIRE(s.diags.size() == 1);
  CHECK(s.diags.items()[0].bml_type == markup::BmlWarning::IMPOSSIBLE_TO_SCHEDULE);
  CHECK(s.diags.items()[0].feedback_id == "bml1:nod1");
}

TEST_CASE("impossibleRequiredFailsTheBlock") {
  markup::Block b;
  auto h = behavior("nod1", markup::BehaviorType::Head, "NOD");
  h.required = true;
  bind(h, "start", blockAt(2.0));
  bind(h, "end", blockAt(1.0));
  b.behaviors.push_back(h);
  Solved s = solve(b);
  CHECK_FALSE(s.ok);
  REQUIRE(s.diags.size() == 1);
  CHECK(s.diags.items()[0].feedback_id == "bml1");
}

TEST_CASE("timingCycleIsFoundAndBroken") {
  markup::Block b;
  auto g1 = behavior("g1", markup::BehaviorType::Gesture, "BEAT");
  auto g2 = behavior("g2", markup::BehaviorType::Gesture, "BEAT");
  bind(g1, "start", ref("g2", "end", 1.0));
  bind(g2, "start", ref("g1", "end", 1.0));
  b.behaviors.push_back(g1);
  b.behaviors.push_back(g2);
  Solved s = solve(b);
  REQUIRE(s.ok);
  // Dropping either one leaves the other referring to a dropped behaviour: both go, each named.
  CHECK(s.plan.behaviors.empty());
  REQUIRE(s.diags.size() == 2);
  CHECK(s.diags.items()[0].bml_type == markup::BmlWarning::IMPOSSIBLE_TO_SCHEDULE);
  CHECK(s.diags.items()[0].feedback_id != s.diags.items()[1].feedback_id);
}

TEST_CASE("dependentOfDroppedBehaviourIsDroppedToo") {
  markup::Block b;
  auto g = behavior("g1", markup::BehaviorType::Gesture, "NO_SUCH_LEXEME");
  auto h = behavior("h1", markup::BehaviorType::Head, "NOD");
  bind(h, "start", ref("g1", "stroke"));
  b.behaviors.push_back(g);
  b.behaviors.push_back(h);
  Solved s = solve(b);
  REQUIRE(s.ok);
  CHECK(s.plan.behaviors.empty());
  REQUIRE(s.diags.size() == 2);
  CHECK(s.diags.items()[0].bml_type == markup::BmlWarning::CANNOT_CREATE_BEHAVIOR);
  CHECK(s.diags.items()[1].bml_type == markup::BmlWarning::IMPOSSIBLE_TO_SCHEDULE);
}

TEST_CASE("unknownTargetIsNoSuchTarget") {
  markup::Block b;
  auto g = behavior("gaze1", markup::BehaviorType::Gaze);
  g.params.push_back({"target", "nowhere", 0, false});
  b.behaviors.push_back(g);
  Solved s = solve(b);
  REQUIRE(s.ok);
  CHECK(s.plan.behaviors.empty());
  REQUIRE(s.diags.size() == 1);
  CHECK(s.diags.items()[0].bml_type == markup::BmlWarning::NO_SUCH_TARGET);
}

TEST_CASE("textModelCountsSyllablesAndPauses") {
  CHECK(scheduler::TextSpeechModel::syllables("welcome") == 2);
  CHECK(scheduler::TextSpeechModel::syllables("humble") == 2);
  CHECK(scheduler::TextSpeechModel::syllables("abode") == 2);
  auto plain = scheduler::TextSpeechModel::wordStarts("one two");
  auto comma = scheduler::TextSpeechModel::wordStarts("one, two");
  CHECK(comma[1] - plain[1] == doctest::Approx(scheduler::TextSpeechModel::kCommaPause_s));
}

}  // TEST_SUITE

TEST_SUITE("scheduler") {

TEST_CASE("longChainOfReferencesIsSolvedExactly") {
  // 5000 beats, each starting 0.1 s after the previous one ends. Settles in one pass of the
  // index-ordered relaxation (a FIFO queue needed one pass per link).
  markup::Block b;
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    auto g = behavior("g" + std::to_string(i), markup::BehaviorType::Gesture, "BEAT");
    if (i > 0) bind(g, "start", ref("g" + std::to_string(i - 1), "end", 0.1));
    b.behaviors.push_back(g);
  }
  Solved s = solve(b);
  REQUIRE(s.ok);
  double len = s.at("g0", "end") - s.at("g0", "start");
  CHECK(len > 0);
  CHECK(s.at("g4999", "start") == doctest::Approx((n - 1) * (len + 0.1)));
  // Linear work, not quadratic: a bounded number of edge scans and predecessor steps per point
  // (a FIFO queue, or full predecessor walks at every second raise, cost O(n) per point here).
  const uint64_t points = static_cast<uint64_t>(n) * 7;
  CHECK(s.plan.solver_work < 400 * points);  // 156 per point today; the quadratic forms were 40,000
}

}  // TEST_SUITE

TEST_SUITE("scheduler") {

TEST_CASE("gretaNegativeStartShiftsTheBlockInsteadOfDropping") {
  markup::Block b;
  b.dialect = markup::BmlDialect::Mindmakers;
  auto g = behavior("g1", markup::BehaviorType::Gesture, "BEAT");
  bind(g, "start", blockAt(-1.0));
  bind(g, "end", blockAt(1.0));
  auto h = behavior("h1", markup::BehaviorType::Head, "NOD");
  bind(h, "start", blockAt(0.0));
  b.behaviors.push_back(g);
  b.behaviors.push_back(h);
  Solved s = solve(b);
  REQUIRE(s.ok);
  CHECK(s.diags.size() == 0);
  CHECK(s.at("g1", "start") == doctest::Approx(0.0));
  CHECK(s.at("g1", "end") == doctest::Approx(2.0));
  CHECK(s.at("h1", "start") == doctest::Approx(1.0));
}

TEST_CASE("bml10NegativeStartIsDropped") {
  // The reader reports such a time and drops the behaviour; a block made by hand that has one is
  // still not planned: no point lies before the block start.
  markup::Block b;
  auto g = behavior("g1", markup::BehaviorType::Gesture, "BEAT");
  bind(g, "start", blockAt(-1.0));
  b.behaviors.push_back(g);
  Solved s = solve(b);
  REQUIRE(s.ok);
  CHECK(s.plan.behaviors.empty());
  REQUIRE(s.diags.size() == 1);
  CHECK(s.diags.items()[0].bml_type == markup::BmlWarning::IMPOSSIBLE_TO_SCHEDULE);
}

}  // TEST_SUITE

TEST_SUITE("scheduler") {

TEST_CASE("selfContradictingBehavioursAreDroppedTogetherAndTheRestKept") {
  // Stroke and relax on one point (no room for the post-stroke phases), and start/end on
  // another behaviour's end/start: each contradicts itself, whatever else the block holds.
  markup::Block b;
  b.behaviors.push_back(behavior("g0", markup::BehaviorType::Gesture, "BEAT"));
  constexpr int kCount = 200;
  for (int i = 1; i <= kCount; ++i) {
    auto g = behavior("g" + std::to_string(i), markup::BehaviorType::Gesture, "BEAT");
    bind(g, "stroke", ref("g0", "end", 0.1 * i));
    bind(g, "relax", ref("g0", "end", 0.1 * i));
    b.behaviors.push_back(g);
  }
  auto h = behavior("h1", markup::BehaviorType::Head, "NOD");
  bind(h, "start", ref("g0", "end"));
  bind(h, "end", ref("g0", "start"));
  b.behaviors.push_back(h);
  auto fine = behavior("h2", markup::BehaviorType::Head, "NOD");
  bind(fine, "start", ref("g0", "end"));
  b.behaviors.push_back(fine);
  Solved s = solve(b);
  REQUIRE(s.ok);
  REQUIRE(s.plan.behaviors.size() == 2);
  CHECK(s.plan.ir(s.plan.behaviors[0]).id == "g0");
  CHECK(s.plan.ir(s.plan.behaviors[1]).id == "h2");
  REQUIRE(s.diags.size() == kCount + 1);
  for (const auto& d : s.diags.items()) {
    CHECK(d.bml_type == markup::BmlWarning::IMPOSSIBLE_TO_SCHEDULE);
    CHECK(d.feedback_id != "bml1:g0");
    CHECK(d.feedback_id != "bml1:h2");
  }
  CHECK(s.plan.timeOf("h2", "start") == doctest::Approx(s.plan.timeOf("g0", "end")));
}

// Pairs g_i (starting at 0.5 i) and h_i (starting at g_i's end); conflict makes each pair
// contradict itself: by a before-constraint (h_i ends before g_i starts), or by h_i's own end
// (at g_i's start).
namespace {
enum class PairConflict { Constraint, OwnEnd };
markup::Block conflictingPairs(int pairs, PairConflict conflict) {
  markup::Block b;
  for (int i = 0; i < pairs; ++i) {
    const std::string n = std::to_string(i);
    auto g = behavior("g" + n, markup::BehaviorType::Gesture, "BEAT");
    bind(g, "start", blockAt(0.5 * i));
    b.behaviors.push_back(g);
    auto h = behavior("h" + n, markup::BehaviorType::Head, "NOD");
    bind(h, "start", ref("g" + n, "end"));
    if (conflict == PairConflict::OwnEnd) bind(h, "end", ref("g" + n, "start"));
    b.behaviors.push_back(h);
    if (conflict != PairConflict::Constraint) continue;
    markup::Constraint c;
    c.kind = markup::ConstraintKind::Before;
    c.has_ref = true;
    c.ref = ref("g" + n, "start");
    c.terms.push_back(ref("h" + n, "end"));
    b.constraints.push_back(c);
  }
  return b;
}
}  // namespace

TEST_CASE("manyConstraintConflictsAreBrokenTogetherByTheCycleRule") {
  // Each pair: h ends before g starts, but h starts at g's end. The cycle rule drops the
  // behaviour whose own timing attribute is on the cycle (h), never g, and never a constraint.
  constexpr int kPairs = 100;
  Solved s = solve(conflictingPairs(kPairs, PairConflict::Constraint));
  REQUIRE(s.ok);
  REQUIRE(s.plan.behaviors.size() == kPairs);
  for (const auto& pb : s.plan.behaviors) CHECK(s.plan.ir(pb).id[0] == 'g');
  REQUIRE(s.diags.size() == kPairs);
  for (const auto& d : s.diags.items()) CHECK(d.feedback_id.rfind("bml1:h", 0) == 0);
  CHECK(s.plan.timeOf("g7", "start") == doctest::Approx(3.5));
}

TEST_CASE("speechDefaultThatCannotFitIsDroppedAloneTheRestOfTheSpeechKeepsItsLength") {
  // The first speech segment is forced to 0.3 s (within its stretch limits, not its default):
  // the hard solve with every speech default fails and the tiers decide, segment by segment.
  markup::Block b;
  auto sp = behavior("s1", markup::BehaviorType::Speech);
  sp.text = "Welcome ladies and gentlemen";
  sp.markers.push_back({"tm1", 1, std::numeric_limits<double>::quiet_NaN(), {}});
  bind(sp, "start", blockAt(0.0));
  b.behaviors.push_back(sp);
  auto g = behavior("g1", markup::BehaviorType::Gesture, "BEAT");
  bind(g, "stroke", blockAt(0.3));
  b.behaviors.push_back(g);
  markup::Constraint c;
  c.terms = {ref("s1", "tm1"), ref("g1", "stroke")};
  b.constraints.push_back(c);
  Solved s = solve(b);
  REQUIRE(s.ok);
  CHECK(s.diags.size() == 0);
  const auto starts = scheduler::TextSpeechModel::wordStarts(sp.text);
  REQUIRE(starts[1] != doctest::Approx(0.3));  // the default does not fit
  CHECK(s.at("s1", "tm1") == doctest::Approx(0.3));
  CHECK(s.at("s1", "end") - s.at("s1", "tm1") == doctest::Approx(starts.back() - starts[1]));
}

TEST_CASE("manyConflictsCostWorkLinearInTheirNumber") {
  // Each conflict, broken one solve of the whole block at a time, costs a solve per conflict:
  // work quadratic in their number. Broken together, twice as many cost about twice the work.
  auto work = [](int pairs) {
    Solved s = solve(conflictingPairs(pairs, PairConflict::OwnEnd));
    REQUIRE(s.ok);
    CHECK(s.plan.behaviors.size() == static_cast<size_t>(pairs));
    return static_cast<double>(s.plan.solver_work);
  };
  const double small = work(200), large = work(400);
  CHECK(large < 2.5 * small);
}

TEST_CASE("aRequiredSelfContradictionStillFailsTheBlock") {
  markup::Block b;
  b.behaviors.push_back(behavior("g0", markup::BehaviorType::Gesture, "BEAT"));
  auto h = behavior("h1", markup::BehaviorType::Head, "NOD");
  h.required = true;
  bind(h, "start", ref("g0", "end"));
  bind(h, "end", ref("g0", "start"));
  b.behaviors.push_back(h);
  Solved s = solve(b);
  CHECK_FALSE(s.ok);
}

}  // TEST_SUITE
