// The block scheduler keeps phase defaults by one rule: try each alone, in tier, behaviour and
// phase order, and keep it when it fits with those kept before it. The fast path (speech
// defaults in the hard solve, whole tiers at once, defaults ruled out by mayFit()) must reach
// the same plan; SolverOptions::one_default_at_a_time runs the rule itself. Random blocks tie
// behaviours to markers, to each other (chains of groups, nested three and more deep) and to
// bare times, feasible and conflicting alike.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <random>
#include <string>
#include <vector>

#include "markup/reader.h"
#include "scheduler/block_scheduler.h"
#include "scheduler/detail/testing.h"

using namespace anima;

namespace {

struct Pick {
  std::mt19937 rng;
  // Portable: the standard distributions differ between libraries.
  int below(int n) { return static_cast<int>(rng() % static_cast<uint32_t>(n)); }
  bool chance(int percent) { return below(100) < percent; }
};

struct Kind {
  markup::BehaviorType type;
  const char* lexeme;
  std::vector<std::string> points;
};

const std::vector<Kind>& kinds() {
  static const std::vector<std::string> gesture = {"start", "ready", "strokeStart", "stroke", "strokeEnd", "relax", "end"};
  static const std::vector<Kind> k = {
      {markup::BehaviorType::Gesture, "BEAT", gesture},
      {markup::BehaviorType::Gesture, "CONDUIT", gesture},
      {markup::BehaviorType::Head, "NOD", gesture},
      {markup::BehaviorType::Gaze, "", {"start", "ready", "relax", "end"}},
      {markup::BehaviorType::FaceLexeme, "RAISE_BROWS", {"start", "attackPeak", "relax", "end"}},
      {markup::BehaviorType::Posture, "", {"start", "ready", "relax", "end"}},
      {markup::BehaviorType::Wait, "", {"start", "end"}},
  };
  return k;
}

markup::SyncRef pointOf(const std::string& behavior, const std::string& sync, double offset) {
  markup::SyncRef r;
  r.behavior = behavior;
  r.sync = sync;
  r.offset_s = offset;
  return r;
}

double anOffset(Pick& p) {
  static const double offsets[] = {0.0, 0.0, 0.0, 0.1, 0.25, -0.1, 0.5, -0.3, 1.0};
  return offsets[p.below(9)];
}

markup::Block randomBlock(Pick& p) {
  markup::Block block;
  block.id = "bml1";
  static const char* words[] = {"hello", "world,", "this", "is", "a", "sentence.", "with", "many", "syllables", "ok"};
  markup::Behavior speech;
  speech.id = "s1";
  speech.type = markup::BehaviorType::Speech;
  const int word_count = 3 + p.below(20);
  for (int w = 0; w < word_count; ++w) speech.text += std::string(w ? " " : "") + words[p.below(10)];
  const int marker_count = 1 + p.below(5);
  for (int m = 0; m < marker_count; ++m) {
    markup::SpeechMarker marker;
    marker.id = "tm" + std::to_string(m);
    marker.word_index = static_cast<uint32_t>(p.below(word_count + 1));
    speech.markers.push_back(marker);
  }
  block.behaviors.push_back(speech);
  struct Made {
    std::string id;
    const Kind* kind;
  };
  std::vector<Made> made;
  const int count = 1 + p.below(7);
  for (int b = 0; b < count; ++b) {
    const Kind& kind = kinds()[static_cast<size_t>(p.below(static_cast<int>(kinds().size())))];
    markup::Behavior beh;
    beh.id = "b" + std::to_string(b);
    beh.type = kind.type;
    beh.lexeme = kind.lexeme;
    if (kind.type == markup::BehaviorType::Head && p.chance(50)) {
      markup::Param rep;
      rep.name = "repetition";
      rep.number = 1 + p.below(3);
      rep.numeric = true;
      rep.text = std::to_string(static_cast<int>(rep.number));
      beh.params.push_back(rep);
    }
    const int bindings = p.below(4);
    std::vector<std::string> used;
    for (int k = 0; k < bindings; ++k) {
      const std::string& own = kind.points[static_cast<size_t>(p.below(static_cast<int>(kind.points.size())))];
      bool twice = false;
      for (const auto& u : used) twice = twice || u == own;
      if (twice) continue;
      used.push_back(own);
      markup::SyncRef target;
      const int where = p.below(10);
      if (where < 4) {
        target = pointOf("s1", speech.markers[static_cast<size_t>(p.below(marker_count))].id, anOffset(p));
      } else if (where < 5) {
        target = pointOf("s1", p.chance(50) ? "start" : "end", anOffset(p));
      } else if (where < 8 && !made.empty()) {
        // Mostly the previous behaviour's end or another of its points: chains of groups.
        const Made& other = p.chance(70) ? made.back() : made[static_cast<size_t>(p.below(static_cast<int>(made.size())))];
        const std::string& sync = p.chance(60) ? other.kind->points.back()
                                               : other.kind->points[static_cast<size_t>(p.below(static_cast<int>(other.kind->points.size())))];
        target = pointOf(other.id, sync, anOffset(p));
      } else {
        target.offset_s = 0.25 * p.below(12);
      }
      beh.syncs.push_back({own, target, {}});
    }
    made.push_back({beh.id, &kind});
    block.behaviors.push_back(beh);
  }
  if (p.chance(30) && made.size() >= 2) {
    markup::Constraint c;
    c.kind = static_cast<markup::ConstraintKind>(p.below(3));
    c.has_ref = true;
    c.ref = pointOf(made[0].id, made[0].kind->points.back(), 0.0);
    const Made& other = made[1 + static_cast<size_t>(p.below(static_cast<int>(made.size()) - 1))];
    c.terms.push_back(pointOf(other.id, other.kind->points.front(), anOffset(p)));
    block.constraints.push_back(c);
  }
  return block;
}

struct Result {
  bool ok = false;
  scheduler::BlockPlan plan;
};

// Same kept behaviours, same keys, same times.
bool samePlan(const Result& a, const Result& b) {
  if (a.ok != b.ok) return false;
  if (!a.ok) return true;
  if (a.plan.behaviors.size() != b.plan.behaviors.size() || a.plan.syncs.size() != b.plan.syncs.size()) return false;
  for (size_t i = 0; i < a.plan.behaviors.size(); ++i)
    if (a.plan.behaviors[i].ir_index != b.plan.behaviors[i].ir_index) return false;
  for (size_t k = 0; k < a.plan.syncs.size(); ++k)
    if (a.plan.syncs[k].key != b.plan.syncs[k].key || std::abs(a.plan.syncs[k].time_s - b.plan.syncs[k].time_s) >= 1e-6)
      return false;
  return true;
}

Result schedule(const std::shared_ptr<const markup::Block>& block, bool one_at_a_time, bool merge = true,
                markup::Diagnostics* diagnostics = nullptr, bool omit_speech_bounds = true) {
  static scheduler::TextSpeechModel speech;
  static scheduler::Scene scene = scheduler::defaultScene();
  scheduler::BlockContext ctx;
  ctx.speech = &speech;
  ctx.scene = &scene;
  ctx.file = "random.bml";
  scheduler::detail::SolverOptions options;
  options.one_default_at_a_time = one_at_a_time;
  options.merge_bound_points = merge;
  options.omit_implied_speech_bounds = omit_speech_bounds;
  Result r;
  markup::Diagnostics ignored;
  r.ok = scheduler::detail::scheduleBlockWith(block, ctx, options, r.plan, diagnostics ? *diagnostics : ignored);
  return r;
}

// What the scheduler reported, in order.
std::vector<std::string> lines(const markup::Diagnostics& d) {
  std::vector<std::string> out;
  for (const auto& item : d.items()) out.push_back(markup::formatDiagnostic(item));
  return out;
}

// Merged bound points (SolverOptions::merge_bound_points) give the same plan and the same
// reports, conflicts included, as one node per point.
void checkMergeChangesNothing(const std::shared_ptr<const markup::Block>& block) {
  markup::Diagnostics merged_diags, plain_diags;
  const Result merged = schedule(block, false, true, &merged_diags);
  const Result plain = schedule(block, false, false, &plain_diags);
  CHECK(samePlan(merged, plain));
  CHECK(lines(merged_diags) == lines(plain_diags));
}

// Calls check on every block of every BML document in tests/data (cross-block references left
// unresolved, the same way in every run); returns how many there were.
template <class Check>
int forEachTestBlock(Check check) {
  int blocks = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(ANIMA_TEST_DATA)) {
    const auto ext = entry.path().extension();
    if (!entry.is_regular_file() || (ext != ".bml" && ext != ".xml")) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    markup::Diagnostics ignored;
    markup::ReadOptions options;
    options.file = entry.path().string();
    markup::Document doc = markup::readDocument(bytes.str(), options, ignored);
    for (auto& b : doc.blocks) {
      auto block = std::make_shared<const markup::Block>(std::move(b));
      INFO(entry.path().string() << " block " << block->id);
      check(block);
      ++blocks;
    }
  }
  return blocks;
}

}  // namespace

TEST_SUITE("scheduler") {

TEST_CASE("fastPathKeepsTheDefaultsThatTryingEachAloneKeeps") {
  Pick p{std::mt19937(20261212)};
  constexpr int n_blocks = 10000;
  int compared = 0, dropped = 0;
  for (int n = 0; n < n_blocks; ++n) {
    auto block = std::make_shared<const markup::Block>(randomBlock(p));
    const Result fast = schedule(block, false), rule = schedule(block, true);
    INFO("block " << n << " of the random sequence");
    REQUIRE(samePlan(fast, rule));
    if (!fast.ok) continue;
    ++compared;
    dropped += fast.plan.behaviors.size() < block->behaviors.size() ? 1 : 0;
  }
  // The sequence schedules most blocks, and conflicts drop behaviours in some.
  CHECK(compared > n_blocks / 2);
  CHECK(dropped > compared / 20);
}

TEST_CASE("fastPathKeepsTheDefaultsThatTryingEachAloneKeepsInTheTestDocuments") {
  const int blocks = forEachTestBlock([](const std::shared_ptr<const markup::Block>& block) {
    CHECK(samePlan(schedule(block, false), schedule(block, true)));
  });
  CHECK(blocks > 100);
}

TEST_CASE("mergedBoundPointsScheduleAsOneNodePerPoint") {
  Pick p{std::mt19937(1212)};
  int merged_any = 0;
  for (int n = 0; n < 5000; ++n) {
    auto block = std::make_shared<const markup::Block>(randomBlock(p));
    INFO("block " << n << " of the random sequence");
    checkMergeChangesNothing(block);
    for (const auto& b : block->behaviors)
      for (const auto& bind : b.syncs) merged_any += bind.ref.offset_s == 0.0 && !bind.ref.behavior.empty() ? 1 : 0;
  }
  CHECK(merged_any > 1000);  // the sequence has points to merge
}

TEST_CASE("mergedBoundPointsScheduleAsOneNodePerPointInTheTestDocuments") {
  CHECK(forEachTestBlock(checkMergeChangesNothing) > 100);
}

// Speech bounds left out while the speech defaults are on (SolverOptions::
// omit_implied_speech_bounds) give the same plans to the last bit and the same reports.
void checkSpeechBoundsChangeNothing(const std::shared_ptr<const markup::Block>& block) {
  markup::Diagnostics without_diags, with_diags;
  const Result without = schedule(block, false, true, &without_diags, true);
  const Result with = schedule(block, false, true, &with_diags, false);
  REQUIRE(without.ok == with.ok);
  REQUIRE(without.plan.behaviors.size() == with.plan.behaviors.size());
  REQUIRE(without.plan.syncs.size() == with.plan.syncs.size());
  for (size_t k = 0; k < with.plan.syncs.size(); ++k) {
    CHECK(without.plan.syncs[k].key == with.plan.syncs[k].key);
    CHECK(without.plan.syncs[k].time_s == with.plan.syncs[k].time_s);
  }
  CHECK(lines(without_diags) == lines(with_diags));
}

TEST_CASE("speechBoundsLeftOutUnderItsDefaultsChangeNoTime") {
  // The random blocks, their speech given explicit marker times some of the time (phases of
  // 0, a fraction of the relaxation's tolerance, and up) and its start or end pinned.
  Pick p{std::mt19937(121226)};
  static const double gaps[] = {0.0, 1e-10, 5e-9, 3e-7, 2e-6, 0.2, 0.5};
  int timed = 0;
  for (int n = 0; n < 4000; ++n) {
    markup::Block b = randomBlock(p);
    markup::Behavior& speech = b.behaviors[0];
    if (p.chance(50)) {
      double t = 0.1 * p.below(10);
      for (auto& m : speech.markers) {
        t += gaps[p.below(7)];
        m.time_s = t;
        ++timed;
      }
    }
    if (p.chance(30)) {
      markup::SyncRef at;
      at.offset_s = 0.5 * p.below(10);
      speech.syncs.push_back({p.chance(50) ? "end" : "start", at, {}});
    }
    INFO("block " << n << " of the random sequence");
    checkSpeechBoundsChangeNothing(std::make_shared<const markup::Block>(std::move(b)));
  }
  CHECK(timed > 1000);
}

TEST_CASE("speechBoundsLeftOutUnderItsDefaultsChangeNoTimeInTheTestDocuments") {
  CHECK(forEachTestBlock(checkSpeechBoundsChangeNothing) > 100);
}

}  // TEST_SUITE
