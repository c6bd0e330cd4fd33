#include "scheduler/block_scheduler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "markup/names.h"
#include "scheduler/constraint_graph.h"
#include "scheduler/lexicon.h"

namespace anima::scheduler {
namespace {

using markup::BehaviorType;
using markup::BmlWarning;
using markup::SourcePos;
using markup::sameName;

enum Tier { kSpeechTier = 0, kMotionTier = 1, kHoldTier = 2, kTierCount = 3 };

// Relaxations the soft tiers may spend on retries (a few seconds at worst).
constexpr uint64_t kSoftWorkBudget = 200'000'000;

struct Segment {
  double min_s, default_s, max_s;
  int tier;
  int soft_edge;  // the first of the default's two soft edges in the graph
};

// Keys and segments of every behaviour live in two flat arrays (Scratch): behaviour b owns
// keys [first_key, first_key + key_count) and the key_count - 1 segments between them from
// first_segment on. Key k of a kept behaviour is graph node first_node + k.
struct BehaviorState {
  bool dropped = false;
  uint32_t first_key = 0, key_count = 0, first_segment = 0;
  uint32_t first_binding = 0;  // into Scratch::bindings, one per Behavior::syncs entry
  uint32_t tier_segments[kTierCount] = {};  // its segments per tier (layOutSoft)
  int first_node = 0;
};

// A timing attribute resolved by cascade(), so that building the graph looks nothing up.
struct ResolvedBinding {
  int own_key;      // key index of the attribute's own sync point
  int target;       // behaviour index; kAtStart for a bare time, kExternal for another block
  int target_key;   // key index in the target behaviour
  double absolute;  // kExternal: the other block's point, relative to this block's start
  static constexpr int kAtStart = -1, kExternal = -2;
};

// "stroke:1" ... "stroke:999": head iterations (repetition is capped at 1000), built once so
// that keys are views and no block allocates them.
std::string_view iterationKey(int r) {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k(1000);
    for (int i = 1; i < 1000; ++i) k[static_cast<size_t>(i)] = "stroke:" + std::to_string(i);
    return k;
  }();
  return keys[static_cast<size_t>(r)];
}

// key is the sync point ref names ("stroke:2" for sync "stroke", iteration 2), without
// building the name.
bool sameKey(std::string_view key, const markup::SyncRef& ref) {
  if (ref.iteration <= 0) return sameName(key, ref.sync);
  const std::string_view sync = ref.sync;
  if (key.size() <= sync.size() + 1 || key.substr(0, sync.size()) != sync || key[sync.size()] != ':') return false;
  int n = 0;
  for (char c : key.substr(sync.size() + 1)) {
    if (c < '0' || c > '9' || n > 100'000'000) return false;
    n = n * 10 + (c - '0');
  }
  return n == ref.iteration && key[sync.size() + 1] != '0';
}

// A constraint's term in a graph: t[node] + offset.
struct Term {
  int node;
  double offset;
};

// Part of a target behaviour's phase chain copied into a behaviour's own graph.
struct LocalSpan {
  int behavior, first_key, last_key;
  int base;  // node of first_key in the local graph; -1 when not copied
};

// Working memory of the solver, one per thread, reused block after block so that scheduling
// does not allocate in the steady state.
struct Scratch {
  std::vector<BehaviorState> state;
  std::vector<std::string_view> keys;
  std::vector<Segment> segments;
  std::vector<ResolvedBinding> bindings;
  std::vector<int> node;  // per point (graph node): the node that stands for it (buildHard)
  std::vector<int> merged;  // buildHard: the points merged into another
  std::vector<uint8_t> constraint_dropped;
  std::vector<std::pair<std::string_view, int>> index;
  std::vector<size_t> order;
  std::vector<int> soft;  // soft edges being tried
  SpeechTimes speech;
  ConstraintGraph graph;
  ConstraintGraph local;  // one behaviour or constraint and what it names (breakLocalConflicts)
  std::vector<LocalSpan> local_spans;
  std::vector<int> local_named;
  std::vector<Term> terms;
  std::vector<std::vector<int>> dependents;  // per behaviour, who refers to it (dropCost)
  std::vector<uint8_t> seen;  // dropCost: all clear between calls
  std::vector<int> marked;
};

// Edge owners: behaviour b internal = 2b, behaviour b's own timing attributes = 2b+1,
// constraint c = 2n+c.
struct Owners {
  int n;
  int internal(int b) const { return 2 * b; }
  int binding(int b) const { return 2 * b + 1; }
  int constraint(int c) const { return 2 * n + c; }
};

int headRepetition(const markup::Behavior& b) {
  double r = b.number("repetition", 1.0);
  if (!std::isfinite(r) || r < 1.0) return 1;
  return static_cast<int>(std::min(r, 1000.0));
}

std::string qualified(const markup::Block& block, const markup::Behavior& b) { return block.id + ":" + b.id; }

// Older dialects report the seven gesture points for more types (draft 1.0: face, gaze and
// posture; the Vienna draft: every type). They are aliases of the BML 1.0 points: the stroke
// of a face is its attack peak, of a gaze or posture the moment it is reached.
// The behaviour's points are syncs[first, last); returns how many were inserted there.
size_t addDialectAliases(const markup::Block& block, const markup::Behavior& beh, std::vector<SyncTime>& syncs,
                         size_t first, size_t last) {
  auto find = [&](std::string_view key) -> int {
    for (size_t i = first; i < last; ++i)
      if (syncs[i].key == key) return static_cast<int>(i);
    return -1;
  };
  if (find("stroke") >= 0) return 0;  // already a gesture-like list
  const bool face = beh.type == BehaviorType::FaceLexeme || beh.type == BehaviorType::FaceFacs ||
                    beh.type == BehaviorType::Face;
  const bool held = beh.type == BehaviorType::Gaze || beh.type == BehaviorType::Posture;
  if (!face && !held && block.dialect != markup::BmlDialect::Vienna) return 0;
  const char* anchor = face ? "attackPeak" : held ? "ready" : "start";
  int a = find(anchor);
  if (a < 0) return 0;
  const double t = syncs[a].time_s;
  SyncTime extra[4];
  size_t count = 0;
  for (const char* k : {"ready", "strokeStart", "stroke", "strokeEnd"})
    if (find(k) < 0) extra[count++] = {k, t};
  syncs.insert(syncs.begin() + a + 1, extra, extra + count);
  last += count;
  if (find("relax") < 0) {
    int e = find("end");
    if (e >= 0) {
      syncs.insert(syncs.begin() + e, SyncTime{"relax", syncs[e].time_s});
      ++count;
    }
  }
  return count;
}

// Where "stroke" is among a head's default points (only a head has iterations): found once.
size_t headStroke() {
  static const size_t stroke = [] {
    const auto points = markup::defaultSyncPoints(BehaviorType::Head);
    size_t p = 0;
    while (p < points.size() && !sameName(points[p], "stroke")) ++p;
    return p;
  }();
  return stroke;
}

// The segment of phase p of a lexicon entry (the last phase stands for any further ones).
Segment phaseSegment(const LexiconEntry& lex, size_t p) {
  const PhaseSpec& ph = lex.phases[std::min(p, static_cast<size_t>(lex.phase_count - 1))];
  return {ph.min_s, ph.default_s, ph.max_s, ph.kind == PhaseKind::Hold ? kHoldTier : kMotionTier, -1};
}

// A lexicon entry's segments between its type's default points, as prepare() makes them for a
// behaviour without head iterations or a wait duration, and how many fall in each tier: made
// once per entry, copied per behaviour.
struct EntrySegments {
  static constexpr size_t kMax = 8;
  Segment segments[kMax];
  size_t count = 0;
  uint32_t tier_count[kTierCount] = {};
};

const EntrySegments& entrySegments(const LexiconEntry& lex) {
  static const std::vector<EntrySegments> table = [] {
    const auto entries = lexiconEntries();
    std::vector<EntrySegments> t(entries.size());
    for (size_t i = 0; i < entries.size(); ++i) {
      const LexiconEntry& e = entries[i];
      EntrySegments& out = t[i];
      // A type with more points than kMax + 1 has no template (count 0): prepare() makes its
      // segments one by one.
      const size_t count = markup::defaultSyncPoints(e.type).size() - 1;
      if (count > EntrySegments::kMax) continue;
      out.count = count;
      for (size_t p = 0; p < out.count; ++p) {
        out.segments[p] = phaseSegment(e, p);
        ++out.tier_count[out.segments[p].tier];
      }
    }
    return t;
  }();
  return table[static_cast<size_t>(&lex - lexiconEntries().data())];
}

class BlockSolver {
 public:
  // block outlives the solver (the caller's plan holds it).
  BlockSolver(const markup::Block& block, const BlockContext& ctx, markup::Diagnostics& diag, Scratch& scratch)
      : b_(block), ctx_(ctx), diag_(diag), owners_{static_cast<int>(b_.behaviors.size())},
        x_(scratch), state_(scratch.state) {}

  bool run(BlockPlan& out);

 private:
  void prepare();
  bool cascade();
  // merge: points bound to each other with no offset share one node (see buildHard); not
  // for a block whose bare times are relative to a free origin (shiftsToOrigin).
  // speech_bounds: with the speech segments' min and max edges; without, those of the segments
  // whose default implies them (BlockContext::omit_implied_speech_bounds) are left out.
  void buildHard(ConstraintGraph& g, bool merge, bool speech_bounds);
  // Builds the graph and solves it with the hard edges (and the speech defaults when they
  // fit: *speech_on). False when the hard edges cannot all be met; the graph is then the
  // unmerged one, whose cycle names the edges' owners.
  bool solveHard(ConstraintGraph& g, bool& speech_on);
  // The graph node of point v (the point's own node, or the one it was merged into).
  int nodeFor(int v) const { return x_.node[static_cast<size_t>(v)]; }
  void layOutSoft(ConstraintGraph& g, int (&next)[kTierCount]);
  void addSoft(ConstraintGraph& g, int first_tier);
  // Fills out's behaviours and sync times from the solution t; returns the latest time.
  double output(const std::vector<double>& t, BlockPlan& out) const;
  bool dropForCycle(const std::vector<int>& owners);
  int dropCost(int v, int limit);
  bool dependents_built_ = false;
  struct Located {
    int behavior;  // or ResolvedBinding::kAtStart / kExternal
    int key;
    double absolute_s;
  };
  bool locate(const markup::SyncRef& ref, Located& out) const;
  template <class Resolve>
  void addConstraint(ConstraintGraph& g, size_t c, Resolve resolve);
  bool breakLocalConflicts();
  void localBegin();
  void localInclude(int beh, int first_key, int last_key);
  void localMaterialize(int whole);
  int localNode(const Located& at, double& offset);
  void localBindings(int beh);
  int local_origin_ = 0;
  bool channelConflicts(const std::vector<double>& t);
  int nodeOf(const markup::SyncRef& ref, double& offset) const;
  int findBehavior(std::string_view id) const {
    if (x_.index.empty()) {  // a small block: no index, the first behaviour with the id
      const auto& behs = b_.behaviors;
      for (size_t i = 0; i < behs.size(); ++i)
        if (sameName(behs[i].id, id)) return static_cast<int>(i);
      return -1;
    }
    auto it = std::lower_bound(x_.index.begin(), x_.index.end(), id,
                               [](const std::pair<std::string_view, int>& e, std::string_view k) { return e.first < k; });
    return it == x_.index.end() || it->first != id ? -1 : it->second;
  }
  std::span<const std::string_view> keys(int beh) const {
    return {x_.keys.data() + state_[beh].first_key, state_[beh].key_count};
  }
  int keyIndex(int beh, std::string_view key) const {
    auto k = keys(beh);
    for (size_t i = 0; i < k.size(); ++i)
      if (sameName(k[i], key)) return static_cast<int>(i);
    return -1;
  }
  int keyIndex(int beh, const markup::SyncRef& ref) const {
    if (ref.iteration <= 0) return keyIndex(beh, std::string_view(ref.sync));  // as sameKey() would
    auto k = keys(beh);
    for (size_t i = 0; i < k.size(); ++i)
      if (sameKey(k[i], ref)) return static_cast<int>(i);
    return -1;
  }
  std::span<const Segment> segments(int beh) const {
    const BehaviorState& st = state_[beh];
    return {x_.segments.data() + st.first_segment, st.key_count == 0 ? 0 : st.key_count - 1};
  }
  void drop(int b, BmlWarning type, markup::Severity severity, SourcePos pos, std::string message) {
    state_[b].dropped = true;
    required_dropped_ = required_dropped_ || b_.behaviors[b].required;
    diag_.report(severity, type, {}, ctx_.file, pos, std::move(message), qualified(b_, b_.behaviors[b]));
  }
  // A required behaviour was dropped (for any reason, also as a dependent of a dropped one):
  // the block fails, as the reader fails it for a required behaviour it cannot read.
  bool failRequired() {
    diag_.report(markup::Severity::Warning, BmlWarning::IMPOSSIBLE_TO_SCHEDULE, {}, ctx_.file, b_.pos,
                 "block " + b_.id + ": a required behaviour cannot be scheduled; block dropped", b_.id);
    return false;
  }
  bool required_dropped_ = false;
  int tier_first_edge_[kTierCount] = {}, tier_end_edge_[kTierCount] = {};  // layOutSoft()
  uint64_t work_ = 0;  // solver work of the failed attempts and local graphs so far

  const markup::Block& b_;
  const BlockContext& ctx_;
  markup::Diagnostics& diag_;
  Owners owners_;
  Scratch& x_;
  std::vector<BehaviorState>& state_;
  // Node that bare times are relative to: the block start, or for Greta documents (negative
  // start times) a free origin placed as early as every point >= the block start allows, so the
  // block shifts instead of dropping what lies before 0 (bml-1.0.md §7, §12).
  int origin_ = 0;
  bool shiftsToOrigin() const { return b_.dialect == markup::BmlDialect::Mindmakers; }
};

void BlockSolver::prepare() {
  const auto& behs = b_.behaviors;
  state_.assign(behs.size(), {});
  x_.keys.clear();
  x_.segments.clear();
  x_.constraint_dropped.assign(b_.constraints.size(), 0);
  // Behaviour ids (views into the IR, which outlives the solver) sorted for binary search when
  // the block is large (findBehavior() scans a small one); the first behaviour with an id
  // wins, as in the reader.
  constexpr size_t kIndexFrom = 16;
  x_.index.clear();
  if (behs.size() >= kIndexFrom) {
    for (size_t i = 0; i < behs.size(); ++i) x_.index.emplace_back(behs[i].id, static_cast<int>(i));
    std::sort(x_.index.begin(), x_.index.end());  // (id, index): ties keep document order
  }
  BehaviorState* current = nullptr;
  auto segment = [&](double min_s, double default_s, double max_s, int tier) {
    x_.segments.push_back({min_s, default_s, max_s, tier, -1});
    ++current->tier_segments[tier];
  };
  size_t binding_count = 0;
  for (size_t i = 0; i < behs.size(); ++i) {
    state_[i].first_binding = static_cast<uint32_t>(binding_count);
    binding_count += behs[i].syncs.size();
  }
  x_.bindings.resize(binding_count);
  for (size_t i = 0; i < behs.size(); ++i) {
    const auto& beh = behs[i];
    BehaviorState& st = state_[i];
    current = &st;
    st.first_key = static_cast<uint32_t>(x_.keys.size());
    st.first_segment = static_cast<uint32_t>(x_.segments.size());
    const LexiconEntry* lex = findLexiconEntry(beh.type, beh.lexeme);
    if (!lex) {
      drop(static_cast<int>(i), BmlWarning::CANNOT_CREATE_BEHAVIOR, markup::Severity::Warning, beh.pos,
           std::string(markup::behaviorTypeName(beh.type)) + " " + beh.id + ": lexeme '" + beh.lexeme +
               "' is not in the lexicon; behaviour dropped");
      continue;
    }
    if (const markup::Param* target = beh.param("target"); target && ctx_.scene && !ctx_.scene->has(target->text)) {
      drop(static_cast<int>(i), BmlWarning::NO_SUCH_TARGET, markup::Severity::Warning, beh.pos,
           beh.id + ": no target named '" + target->text + "' in the scene; behaviour dropped");
      continue;
    }
    if (beh.type == BehaviorType::Speech) {
      SpeechTimes& times = x_.speech;
      ctx_.speech->time(beh, times);
      auto& order = x_.order;
      order.resize(beh.markers.size());
      std::iota(order.begin(), order.end(), 0);
      // Markers usually come in time order already.
      if (!std::is_sorted(times.marker_s.begin(), times.marker_s.end()))
        std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t c) { return times.marker_s[a] < times.marker_s[c]; });
      x_.keys.push_back("start");
      double prev = 0.0;
      auto speechSegment = [&](double d) {
        d = std::max(0.0, d);
        segment(d * kSpeechMinStretch, d, d * kSpeechMaxStretch, kSpeechTier);
      };
      for (size_t k : order) {
        double t = std::min(times.marker_s[k], times.duration_s);
        speechSegment(t - prev);
        prev = t;
        x_.keys.push_back(beh.markers[k].id);
      }
      speechSegment(times.duration_s - prev);
      x_.keys.push_back("end");
      st.key_count = static_cast<uint32_t>(x_.keys.size()) - st.first_key;
      continue;
    }
    auto points = markup::defaultSyncPoints(beh.type);
    const int reps = beh.type == BehaviorType::Head ? headRepetition(beh) : 1;
    // Head iterations follow the stroke, among the keys and among the segments.
    const size_t stroke = reps > 1 ? headStroke() : points.size();
    x_.keys.insert(x_.keys.end(), points.begin(), points.begin() + std::min(stroke + 1, points.size()));
    for (int r = 1; r < reps && stroke < points.size(); ++r) x_.keys.push_back(iterationKey(r));
    if (stroke < points.size()) x_.keys.insert(x_.keys.end(), points.begin() + stroke + 1, points.end());
    st.key_count = static_cast<uint32_t>(x_.keys.size()) - st.first_key;
    // Segments follow the lexicon's phases; head iterations sit inside the stroke.
    if (const EntrySegments& from = entrySegments(*lex);
        stroke == points.size() && beh.type != BehaviorType::Wait && from.count + 1 == points.size()) {
      x_.segments.insert(x_.segments.end(), from.segments, from.segments + from.count);
      for (int tier = 0; tier < kTierCount; ++tier) st.tier_segments[tier] = from.tier_count[tier];
      continue;
    }
    const double wait = beh.type == BehaviorType::Wait ? std::max(0.0, beh.number("duration", beh.number("max-wait", 0.0))) : 0.0;
    for (size_t p = 0; p + 1 < points.size(); ++p) {
      const Segment s = phaseSegment(*lex, p);
      segment(s.min_s, beh.type == BehaviorType::Wait ? wait : s.default_s, s.max_s, s.tier);
      if (p == stroke)
        for (int r = 1; r < reps; ++r) segment(lex->cycle_s * 0.25, lex->cycle_s, 1e9, kMotionTier);
    }
  }
}

// Drops behaviours whose timing refers to something that does not exist or was dropped, to a
// fixed point. Returns true when anything changed.
bool BlockSolver::cascade() {
  bool any = false;
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t i = 0; i < b_.behaviors.size(); ++i) {
      if (state_[i].dropped) continue;
      const auto& beh = b_.behaviors[i];
      ResolvedBinding* resolved = x_.bindings.data() + state_[i].first_binding;
      for (const auto& bind : beh.syncs) {
        ResolvedBinding& r = *resolved++;
        r.own_key = keyIndex(static_cast<int>(i), bind.sync);
        if (r.own_key < 0) {
          drop(static_cast<int>(i), BmlWarning::PARSING_FAILURE, markup::Severity::Error, bind.pos,
               beh.id + " has no sync point '" + bind.sync + "'; behaviour dropped");
          break;
        }
        const auto& ref = bind.ref;
        if (ref.isBlockStart()) {
          if (ref.offset_s < 0 && !shiftsToOrigin()) {
            drop(static_cast<int>(i), BmlWarning::IMPOSSIBLE_TO_SCHEDULE, markup::Severity::Warning, bind.pos,
                 beh.id + ":" + bind.sync + " lies before the block start; behaviour dropped");
            break;
          }
          r.target = ResolvedBinding::kAtStart;
          continue;
        }
        if (!ref.block.empty() && ref.block != b_.id) {
          std::optional<double> t = ctx_.external ? ctx_.external(ref) : std::nullopt;
          if (!t) {
            drop(static_cast<int>(i), BmlWarning::PARSING_FAILURE, markup::Severity::Error, ref.pos,
                 beh.id + " refers to " + ref.block + ":" + ref.behavior + ":" + ref.syncKey() +
                     ", which no known block has; behaviour dropped");
            break;
          }
          if (*t + ref.offset_s < ctx_.block_start_s - 1e-9) {
            drop(static_cast<int>(i), BmlWarning::IMPOSSIBLE_TO_SCHEDULE, markup::Severity::Warning, ref.pos,
                 beh.id + " refers to a time before its block's start; behaviour dropped");
            break;
          }
          r.target = ResolvedBinding::kExternal;
          r.absolute = *t - ctx_.block_start_s;
          continue;
        }
        int target = findBehavior(ref.behavior);
        if (target < 0) {
          drop(static_cast<int>(i), BmlWarning::PARSING_FAILURE, markup::Severity::Error, ref.pos,
               beh.id + " refers to unknown behaviour '" + ref.behavior + "'; behaviour dropped");
          break;
        }
        if (state_[target].dropped) {
          drop(static_cast<int>(i), BmlWarning::IMPOSSIBLE_TO_SCHEDULE, markup::Severity::Warning, ref.pos,
               beh.id + " refers to " + ref.behavior + ", which was dropped; behaviour dropped");
          break;
        }
        r.target = target;
        r.target_key = keyIndex(target, ref);
        if (r.target_key < 0) {
          drop(static_cast<int>(i), BmlWarning::PARSING_FAILURE, markup::Severity::Error, ref.pos,
               beh.id + " refers to " + ref.behavior + ":" + ref.syncKey() + ", which is not a sync point of " +
                   ref.behavior + "; behaviour dropped");
          break;
        }
      }
      if (state_[i].dropped) changed = any = true;
    }
  }
  return any;
}

// Where a reference points: a behaviour and key index, or (behavior kAtStart) the block
// start, or (kExternal) another block's point, absolute_s after this block's start. False
// when it cannot be resolved (unknown, or dropped).
bool BlockSolver::locate(const markup::SyncRef& ref, Located& out) const {
  out = {ResolvedBinding::kAtStart, 0, 0.0};
  if (ref.isBlockStart()) return true;
  if (!ref.block.empty() && ref.block != b_.id) {
    std::optional<double> t = ctx_.external ? ctx_.external(ref) : std::nullopt;
    if (!t) return false;
    out = {ResolvedBinding::kExternal, 0, *t - ctx_.block_start_s};
    return true;
  }
  int target = findBehavior(ref.behavior);
  if (target < 0 || state_[target].dropped) return false;
  int k = keyIndex(target, ref);
  if (k < 0) return false;
  out = {target, k, 0.0};
  return true;
}

// Node of a reference in the block's graph, adding to offset the other block's time for a
// cross-block one; -1 when it cannot be resolved.
int BlockSolver::nodeOf(const markup::SyncRef& ref, double& offset) const {
  Located at;
  if (!locate(ref, at)) return -1;
  if (at.behavior == ResolvedBinding::kAtStart) return origin_;
  if (at.behavior == ResolvedBinding::kExternal) {
    offset += at.absolute_s;
    return 0;
  }
  return state_[at.behavior].first_node + at.key;
}

// A binding with no offset to a point of this block (stroke="s1:tm1", start="0") makes its
// point the same time as the other: both are one node of the graph, so the equality's two
// edges, and their relaxations in every solve, go. The system is the same, and so is its least
// solution; only a cycle would name other owners (the merged equalities have none), so a hard
// solve that fails is done again on the unmerged graph (solveHard). Not for documents whose
// bare times are relative to a free origin (shiftsToOrigin): the origin is not bounded by the
// block start, so merging a point into it would change the system.
void BlockSolver::buildHard(ConstraintGraph& g, bool merge, bool speech_bounds) {
  origin_ = 0;
  if (shiftsToOrigin()) origin_ = g.addNode(ConstraintGraph::kNoOwner);
  // Every kept behaviour's points at once, then each run given its owner.
  int points = 0;
  for (BehaviorState& st : state_)
    if (!st.dropped) st.first_node = g.nodeCount() + points, points += static_cast<int>(st.key_count);
  g.addNodes(points, ConstraintGraph::kNoOwner);
  for (size_t i = 0; i < state_.size(); ++i) {
    const BehaviorState& st = state_[i];
    if (!st.dropped) g.setBoundOwner(st.first_node, static_cast<int>(st.key_count), owners_.internal(static_cast<int>(i)));
  }
  std::vector<int>& node = x_.node;
  node.resize(static_cast<size_t>(g.nodeCount()));
  std::iota(node.begin(), node.end(), 0);
  // The node a binding's point is tied to, and the offset.
  auto targetOf = [&](const ResolvedBinding& r, const markup::SyncBinding& bind, double& offset) {
    offset = bind.ref.offset_s;
    if (r.target == ResolvedBinding::kAtStart) return origin_;
    if (r.target == ResolvedBinding::kExternal) {
      offset += r.absolute;
      return 0;
    }
    return state_[static_cast<size_t>(r.target)].first_node + r.target_key;
  };
  auto mergeable = [&](const ResolvedBinding& r, double offset) {
    return merge && offset == 0.0 && r.target != ResolvedBinding::kExternal;
  };
  if (merge) {
    // Union-find over the points, the block start (node 0) always a root.
    std::vector<int>& merged = x_.merged;
    merged.clear();
    auto root = [&](int v) {
      while (node[static_cast<size_t>(v)] != v) {
        node[static_cast<size_t>(v)] = node[static_cast<size_t>(node[static_cast<size_t>(v)])];
        v = node[static_cast<size_t>(v)];
      }
      return v;
    };
    for (size_t i = 0; i < state_.size(); ++i) {
      if (state_[i].dropped) continue;
      const ResolvedBinding* resolved = x_.bindings.data() + state_[i].first_binding;
      for (const auto& bind : b_.behaviors[i].syncs) {
        const ResolvedBinding& r = *resolved++;
        double offset = 0.0;
        const int target = targetOf(r, bind, offset);
        if (!mergeable(r, offset)) continue;
        const int a = root(state_[i].first_node + r.own_key), b = root(target);
        if (a == b) continue;
        const int child = a == 0 ? b : a;
        node[static_cast<size_t>(child)] = a == 0 ? a : b;
        merged.push_back(child);
      }
    }
    // Only a point given a parent above can be below a root: each now points at its root.
    for (int v : merged) node[static_cast<size_t>(v)] = root(v);
  }
  // Each segment's min and max edges, and its default as a soft equality in its tier's run.
  int next_soft[kTierCount];
  layOutSoft(g, next_soft);
  for (size_t i = 0; i < state_.size(); ++i) {
    const BehaviorState& st = state_[i];
    if (st.dropped || st.key_count == 0) continue;
    const int owner = owners_.internal(static_cast<int>(i));
    // Locals: the graph's stores might otherwise change them, as far as the compiler knows.
    Segment* seg = x_.segments.data() + st.first_segment;
    Segment* const end = seg + (st.key_count - 1);
    for (int from = st.first_node; seg != end; ++seg, ++from) {
      const int a = nodeFor(from), b = nodeFor(from + 1);
      // A default of 0 gives the bounds' own times; one of at least 1 us lies further inside
      // them than the relaxation's tolerance, so they never decide a time. A default between
      // keeps them.
      if (speech_bounds || seg->tier != kSpeechTier || (seg->default_s != 0.0 && seg->default_s < 1e-6)) {
        g.addEdge(a, b, seg->min_s, owner);
        if (seg->max_s < 1e8) g.addEdge(b, a, -seg->max_s, owner);
      }
      int& id = next_soft[seg->tier];
      seg->soft_edge = id;
      g.setSoftEquality(id, b, a, seg->default_s, owner);
      id += 2;
    }
  }
  for (size_t i = 0; i < state_.size(); ++i) {
    if (state_[i].dropped) continue;
    int b = static_cast<int>(i);
    const ResolvedBinding* resolved = x_.bindings.data() + state_[i].first_binding;
    for (const auto& bind : b_.behaviors[i].syncs) {
      const ResolvedBinding& r = *resolved++;
      double offset = 0.0;
      const int target = targetOf(r, bind, offset);
      if (mergeable(r, offset)) continue;  // one node already
      g.addEquality(nodeFor(state_[i].first_node + r.own_key), nodeFor(target), offset, owners_.binding(b));
    }
  }
  for (size_t c = 0; c < b_.constraints.size(); ++c) {
    if (x_.constraint_dropped[c]) continue;
    addConstraint(g, c, [&](const markup::SyncRef& r, Term& out_term) {
      double offset = r.offset_s;
      const int n = nodeOf(r, offset);
      if (n < 0) return false;
      out_term = {nodeFor(n), offset};
      return true;
    });
  }
}

bool BlockSolver::solveHard(ConstraintGraph& g, bool& speech_on) {
  // Merged first when merging applies; unmerged after a failure, or at once when it does not.
  const bool can_merge = ctx_.merge_bound_points && !shiftsToOrigin();
  for (bool merge : {true, false}) {
    if (merge && !can_merge) continue;
    // Speech defaults almost always fit (speech stretches, what is tied to it follows): solve
    // with them at once, and only when that fails without them, as the tiers would. With its
    // defaults on, a speech's bounds say nothing more (every default lies within them, and a
    // default once on stays on): the graph is built without them, and again with them when
    // the defaults do not fit.
    const bool try_speech = !ctx_.one_default_at_a_time;
    const bool bounds = !try_speech || !ctx_.omit_implied_speech_bounds;
    g.reset();
    buildHard(g, merge, bounds);
    speech_on = false;
    if (try_speech) {
      std::vector<int>& speech = x_.soft;
      speech.clear();
      for (int e = tier_first_edge_[kSpeechTier]; e < tier_end_edge_[kSpeechTier]; e += 2) speech.push_back(e);
      if (!speech.empty()) {
        speech_on = g.solveWith(speech);
        if (speech_on) return true;
        if (!bounds) {
          work_ += g.work();
          g.reset();
          buildHard(g, merge, true);
        }
      }
    }
    if (g.solve()) return true;
    work_ += g.work();
  }
  return false;
}

// The edges of constraint c; resolve maps a reference to a node of g and an offset.
template <class Resolve>
void BlockSolver::addConstraint(ConstraintGraph& g, size_t c, Resolve resolve) {
  const auto& con = b_.constraints[c];
  std::vector<Term>& terms = x_.terms;
  terms.clear();
  for (const auto& t : con.terms) {
    Term term;
    if (resolve(t, term)) terms.push_back(term);
  }
  int owner = owners_.constraint(static_cast<int>(c));
  if (con.kind == markup::ConstraintKind::Synchronize) {
    Term anchor;
    size_t first = 0;
    if (con.has_ref) {
      if (!resolve(con.ref, anchor)) return;
    } else {
      if (terms.empty()) return;
      anchor = terms[0];
      first = 1;
    }
    for (size_t k = first; k < terms.size(); ++k)
      g.addEquality(terms[k].node, anchor.node, anchor.offset - terms[k].offset, owner);
  } else {
    Term ref;
    if (!con.has_ref || !resolve(con.ref, ref)) return;
    for (const Term& t : terms) {
      if (con.kind == markup::ConstraintKind::Before)
        g.addEdge(t.node, ref.node, t.offset - ref.offset, owner);  // t + o <= ref + o_r
      else
        g.addEdge(ref.node, t.node, ref.offset - t.offset, owner);  // t + o >= ref + o_r
    }
  }
}

// Each tier's soft equalities are one run of edge ids (every other id: an equality is two
// edges), in behaviour and segment order: the runs are laid out from the behaviours' segment
// counts per tier, then filled by buildHard() in its pass over the segments (next: each
// tier's next id).
void BlockSolver::layOutSoft(ConstraintGraph& g, int (&next)[kTierCount]) {
  int count[kTierCount] = {};
  for (const BehaviorState& st : state_)
    if (!st.dropped)
      for (int tier = 0; tier < kTierCount; ++tier) count[tier] += static_cast<int>(st.tier_segments[tier]);
  int edge = g.addSoftEqualities(count[kSpeechTier] + count[kMotionTier] + count[kHoldTier]);
  for (int tier = 0; tier < kTierCount; ++tier) {
    tier_first_edge_[tier] = next[tier] = edge;
    edge += 2 * count[tier];
    tier_end_edge_[tier] = edge;
  }
}

double BlockSolver::output(const std::vector<double>& t, BlockPlan& out) const {
  size_t kept = 0, points = 0;
  for (const BehaviorState& st : state_)
    if (!st.dropped) ++kept, points += st.key_count;
  // The sync times first, as they were when this was a push_back loop: in the 10 MB benchmark
  // with glibc's default trimming, allocating them after the behaviours left a heap that
  // faulted 25% more pages back in (ANIMA_BENCH_TRIM=1: 272 ms against 337 ms).
  out.syncs.resize(points);
  out.behaviors.resize(kept);
  // Through plain pointers and locals: with push_back the compiler keeps the loop's counters in
  // memory, as the vector's stores might change them.
  PlannedBehavior* pb = out.behaviors.data();
  SyncTime* sync = out.syncs.data();
  const std::string_view* names = x_.keys.data();
  double end = 0.0;
  for (size_t i = 0; i < state_.size(); ++i) {
    const BehaviorState& st = state_[i];
    if (st.dropped) continue;
    pb->ir_index = static_cast<int>(i);
    pb->first_sync = static_cast<uint32_t>(sync - out.syncs.data());
    pb->sync_count = st.key_count;
    const int* node = x_.node.data() + st.first_node;
    for (uint32_t k = 0; k < st.key_count; ++k, ++sync) {
      const double time = t[static_cast<size_t>(node[k])];
      sync->key = names[st.first_key + k];
      sync->time_s = time;
      end = std::max(end, time);
    }
    ++pb;
  }
  if (b_.dialect == markup::BmlDialect::Draft1 || b_.dialect == markup::BmlDialect::Vienna) {
    // Aliases are inserted behaviour by behaviour, from the last, so earlier ranges stand;
    // then the ranges are renumbered.
    for (size_t j = out.behaviors.size(); j-- > 0;) {
      PlannedBehavior& b = out.behaviors[j];
      b.sync_count += static_cast<uint32_t>(addDialectAliases(b_, b_.behaviors[static_cast<size_t>(b.ir_index)],
                                                              out.syncs, b.first_sync, b.first_sync + b.sync_count));
    }
    uint32_t first = 0;
    for (PlannedBehavior& b : out.behaviors) {
      b.first_sync = first;
      first += b.sync_count;
    }
  }
  return end;
}

void BlockSolver::addSoft(ConstraintGraph& g, int first_tier) {
  // Per tier: all segments of the tier at once (the usual case: they fit, one pass over the
  // graph); on a conflict per behaviour, then per segment for the behaviours that conflict. A
  // segment whose default does not fit stays flexible. The outcome is the one of trying each
  // segment alone in order (a set that fits as a whole fits one by one); the grouping only
  // saves work. The retries are bounded by a work budget so that a huge conflicting document
  // still finishes: past it, defaults that do not fit at once are left flexible.
  // Segments that mayFit() rules out are skipped: they would fail alone, so also after the
  // segments accepted before them. The outcome is unchanged and a tier is usually tried once.
  std::vector<int>& soft = x_.soft;
  auto collect = [&](size_t i, int tier) {
    for (const Segment& seg : segments(static_cast<int>(i)))
      if (seg.tier == tier && g.mayFit(seg.soft_edge)) soft.push_back(seg.soft_edge);
  };
  for (int tier = first_tier; tier < kTierCount; ++tier) {
    soft.clear();
    g.appendMayFit(tier_first_edge_[tier], tier_end_edge_[tier], soft);
    // The last tier, kept whole, asks mayFit() nothing more: its groups are not recorded. Not
    // kept, it joined no group either, and the retries below record theirs.
    const auto groups = tier == kTierCount - 1 ? ConstraintGraph::Groups::kSkip : ConstraintGraph::Groups::kRecord;
    if (soft.empty() || g.enable(soft, false, groups)) continue;
    for (size_t i = 0; i < state_.size(); ++i) {
      if (state_[i].dropped || g.work() > kSoftWorkBudget) continue;
      soft.clear();
      collect(i, tier);
      if (soft.empty() || g.enable(soft) || soft.size() == 1) continue;
      for (const Segment& seg : segments(static_cast<int>(i))) {
        if (g.work() > kSoftWorkBudget) break;
        if (seg.tier != tier || !g.mayFit(seg.soft_edge)) continue;
        g.enable(std::span<const int>(&seg.soft_edge, 1));
      }
    }
  }
}

// After a failed solve of the whole block, conflicts that lie within one behaviour and what
// it refers to (start="2" end="1"; stroke and relax on one marker; start and end on another
// behaviour's end and start), or within one constraint and the behaviours it names, are each
// found in a small graph of just those parts, and all are broken at once, by the same rule as
// a cycle of the whole graph (dropForCycle; the owners are the block's). Cycle by cycle, each
// would cost a solve of the whole block: thousands of such conflicts took minutes. A block
// that fits pays nothing.
void BlockSolver::localBegin() {
  x_.local.reset();
  x_.local_spans.clear();
  local_origin_ = shiftsToOrigin() ? x_.local.addNode(ConstraintGraph::kNoOwner) : 0;
}

// Asks for behaviour beh's keys first_key..last_key in the local graph.
void BlockSolver::localInclude(int beh, int first_key, int last_key) {
  for (LocalSpan& sp : x_.local_spans)
    if (sp.behavior == beh) {
      sp.first_key = std::min(sp.first_key, first_key);
      sp.last_key = std::max(sp.last_key, last_key);
      return;
    }
  x_.local_spans.push_back({beh, first_key, last_key, -1});
}

// Creates the chains asked for: a span longer than kMaxLocalSpan (a long speech) is not
// copied, its points then are free nodes.
void BlockSolver::localMaterialize(int whole) {
  constexpr int kMaxLocalSpan = 64;
  ConstraintGraph& lg = x_.local;
  for (LocalSpan& sp : x_.local_spans) {
    if (sp.behavior != whole && sp.last_key - sp.first_key > kMaxLocalSpan) continue;
    const int owner = owners_.internal(sp.behavior);
    sp.base = lg.addNodes(sp.last_key - sp.first_key + 1, owner);
    auto segs = segments(sp.behavior);
    for (int k = sp.first_key; k < sp.last_key; ++k) {
      const int from = sp.base + (k - sp.first_key);
      lg.addEdge(from, from + 1, segs[static_cast<size_t>(k)].min_s, owner);
      if (segs[static_cast<size_t>(k)].max_s < 1e8) lg.addEdge(from + 1, from, -segs[static_cast<size_t>(k)].max_s, owner);
    }
  }
}

// Node of a located point in the local graph, and the offset to add for fixed points.
int BlockSolver::localNode(const Located& at, double& offset) {
  if (at.behavior == ResolvedBinding::kAtStart) return local_origin_;
  if (at.behavior == ResolvedBinding::kExternal) {
    offset += at.absolute_s;
    return 0;
  }
  for (const LocalSpan& sp : x_.local_spans)
    if (sp.behavior == at.behavior && sp.base >= 0 && at.key >= sp.first_key && at.key <= sp.last_key)
      return sp.base + (at.key - sp.first_key);
  return x_.local.addNode(ConstraintGraph::kNoOwner);  // a free point
}

void BlockSolver::localBindings(int beh) {
  const ResolvedBinding* resolved = x_.bindings.data() + state_[beh].first_binding;
  for (const auto& bind : b_.behaviors[beh].syncs) {
    const ResolvedBinding& r = *resolved++;
    double offset = bind.ref.offset_s, own_offset = 0.0;
    const int own = localNode({beh, r.own_key, 0.0}, own_offset);
    const int target = localNode({r.target, r.target_key, r.absolute}, offset);
    x_.local.addEquality(own, target, offset, owners_.binding(beh));
  }
}

bool BlockSolver::breakLocalConflicts() {
  bool any = false;
  // One behaviour with its timing attributes: its whole chain and the parts of its targets'.
  for (size_t i = 0; i < state_.size(); ++i) {
    const int b = static_cast<int>(i);
    const markup::Behavior& beh = b_.behaviors[i];
    if (state_[i].dropped || beh.syncs.empty()) continue;
    const ResolvedBinding* resolved = x_.bindings.data() + state_[i].first_binding;
    bool self = false;
    for (size_t k = 0; k < beh.syncs.size(); ++k) self = self || resolved[k].target == b;
    if (beh.syncs.size() < 2 && !self) continue;  // one equality to the outside closes no cycle
    localBegin();
    localInclude(b, 0, static_cast<int>(state_[i].key_count) - 1);
    for (size_t k = 0; k < beh.syncs.size(); ++k)
      if (resolved[k].target >= 0) localInclude(resolved[k].target, resolved[k].target_key, resolved[k].target_key);
    localMaterialize(b);
    localBindings(b);
    const bool fits = x_.local.solve();
    work_ += x_.local.work();
    if (fits) continue;
    if (!dropForCycle(x_.local.cycleOwners())) return any;  // a required conflict: the block fails
    any = true;
  }
  // One constraint with the behaviours it names, their timing attributes among themselves.
  for (size_t c = 0; c < b_.constraints.size(); ++c) {
    if (x_.constraint_dropped[c]) continue;
    const auto& con = b_.constraints[c];
    auto& named = x_.local_named;
    named.clear();
    auto note = [&](const markup::SyncRef& r) {
      Located at;
      if (!locate(r, at)) return;  // the whole-graph build skips it too
      if (at.behavior >= 0 && std::find(named.begin(), named.end(), at.behavior) == named.end())
        named.push_back(at.behavior);
    };
    for (const auto& t : con.terms) note(t);
    if (con.has_ref) note(con.ref);
    if (named.empty()) continue;
    localBegin();
    for (int m : named) localInclude(m, 0, static_cast<int>(state_[m].key_count) - 1);
    localMaterialize(-1);
    for (int m : named) localBindings(m);
    addConstraint(x_.local, c, [&](const markup::SyncRef& r, Term& out_term) {
      Located at;
      if (!locate(r, at)) return false;
      double offset = r.offset_s;
      out_term.node = localNode(at, offset);
      out_term.offset = offset;
      return true;
    });
    const bool fits = x_.local.solve();
    work_ += x_.local.work();
    if (fits) continue;
    if (!dropForCycle(x_.local.cycleOwners())) return any;
    any = true;
  }
  return any;
}

// What dropping behaviour v costs: v and every behaviour that refers to it, directly or not
// (they cascade); kRequiredCost when a required behaviour is among them (the block would fail).
// The count stops past limit: only whether v beats a candidate that costs limit matters.
int BlockSolver::dropCost(int v, int limit) {
  constexpr int kRequiredCost = std::numeric_limits<int>::max();
  auto& dependents = x_.dependents;
  if (!dependents_built_) {
    // Who refers to whom, from the timing attributes resolved by cascade(); built on the first
    // conflict only.
    dependents.assign(state_.size(), {});
    for (size_t i = 0; i < state_.size(); ++i) {
      if (state_[i].dropped) continue;
      const ResolvedBinding* r = x_.bindings.data() + state_[i].first_binding;
      for (size_t k = 0; k < b_.behaviors[i].syncs.size(); ++k)
        if (r[k].target >= 0 && r[k].target != static_cast<int>(i)) dependents[static_cast<size_t>(r[k].target)].push_back(static_cast<int>(i));
    }
    dependents_built_ = true;
  }
  // seen is all clear between calls: only what this walk marks is cleared after it, so a
  // cycle costs its candidates' closures, not a pass over every behaviour.
  auto& seen = x_.seen;
  seen.resize(state_.size(), 0);
  auto& marked = x_.marked;
  marked.assign(1, v);
  seen[static_cast<size_t>(v)] = 1;
  int cost = 0;
  for (size_t next = 0; next < marked.size(); ++next) {
    const int u = marked[next];
    if (state_[u].dropped) continue;
    if (b_.behaviors[u].required) {
      cost = kRequiredCost;
      break;
    }
    if (++cost > limit) break;
    for (int d : dependents[static_cast<size_t>(u)])
      if (!seen[static_cast<size_t>(d)]) seen[static_cast<size_t>(d)] = 1, marked.push_back(d);
  }
  for (int u : marked) seen[static_cast<size_t>(u)] = 0;
  return cost;
}

// Breaks a positive cycle: drops the behaviour on it whose loss costs fewest behaviours (itself
// and those that refer to it), preferring one whose own timing attributes are on the cycle over
// one whose phases are, then the latest; else a non-required constraint on it; else, when only
// behaviours whose loss fails the block are left, the latest of those (the block then fails).
// False when nothing on the cycle may go.
bool BlockSolver::dropForCycle(const std::vector<int>& owners) {
  constexpr int kRequiredCost = std::numeric_limits<int>::max();
  const int n = owners_.n;
  int victim = -1, victim_cost = 0;
  bool victim_binding = false;
  for (int o : owners) {
    if (o < 0 || o >= 2 * n) continue;
    const int v = o / 2;
    const bool binding = (o & 1) != 0;
    if (b_.behaviors[v].required || state_[v].dropped) continue;
    const int cost = dropCost(v, victim < 0 ? kRequiredCost - 1 : victim_cost);
    const bool better = victim < 0 || cost < victim_cost ||
                        (cost == victim_cost && (binding > victim_binding || (binding == victim_binding && v > victim)));
    if (better) victim = v, victim_cost = cost, victim_binding = binding;
  }
  auto dropVictim = [&] {
    drop(victim, BmlWarning::IMPOSSIBLE_TO_SCHEDULE, markup::Severity::Warning, b_.behaviors[victim].pos,
         b_.behaviors[victim].id + ": its timing contradicts other constraints of block " + b_.id +
             "; behaviour dropped");
    return true;
  };
  if (victim >= 0 && victim_cost != kRequiredCost) return dropVictim();
  for (int o : owners) {
    if (o >= 2 * n && !b_.constraints[o - 2 * n].required) {
      x_.constraint_dropped[o - 2 * n] = true;
      diag_.report(markup::Severity::Warning, BmlWarning::IMPOSSIBLE_TO_SCHEDULE, {}, ctx_.file,
                   b_.constraints[o - 2 * n].pos, "constraint cannot be satisfied; constraint dropped", b_.id);
      return true;
    }
  }
  if (victim >= 0) return dropVictim();
  return false;
}

// Two temporary gazes of one character over the same span fight for the eyes: keep the first.
bool BlockSolver::channelConflicts(const std::vector<double>& t) {
  bool any = false;
  for (size_t i = 0; i < state_.size(); ++i) {
    const auto& bi = b_.behaviors[i];
    if (state_[i].dropped || bi.type != BehaviorType::Gaze) continue;
    const int first_i = state_[i].first_node, last_i = first_i + static_cast<int>(state_[i].key_count) - 1;
    double si = t[static_cast<size_t>(nodeFor(first_i))], ei = t[static_cast<size_t>(nodeFor(last_i))];
    for (size_t j = 0; j < i; ++j) {
      const auto& bj = b_.behaviors[j];
      if (state_[j].dropped || bj.type != BehaviorType::Gaze || bj.character != bi.character) continue;
      const int first_j = state_[j].first_node, last_j = first_j + static_cast<int>(state_[j].key_count) - 1;
      double sj = t[static_cast<size_t>(nodeFor(first_j))], ej = t[static_cast<size_t>(nodeFor(last_j))];
      if (std::min(ei, ej) - std::max(si, sj) > 1e-6) {
        drop(static_cast<int>(i), BmlWarning::IMPOSSIBLE_TO_SCHEDULE, markup::Severity::Warning, bi.pos,
             bi.id + " overlaps " + bj.id + " on the same channel; " + bi.id + " dropped");
        any = true;
        break;
      }
    }
  }
  return any;
}

bool BlockSolver::run(BlockPlan& out) {
  prepare();
  const size_t limit = b_.behaviors.size() + b_.constraints.size() + 2;
  bool self_checked = false;
  for (size_t attempt = 0; attempt <= limit; ++attempt) {
    cascade();
    if (required_dropped_) return failRequired();
    // One graph per thread, reused block after block so its buffers keep their capacity.
    ConstraintGraph& g = x_.graph;
    bool speech_on = false;
    if (!solveHard(g, speech_on)) {
      if (!self_checked) {
        self_checked = true;
        if (breakLocalConflicts()) continue;
        // The failed solve's cycle is still the one to break.
      }
      if (dropForCycle(g.cycleOwners())) continue;
      diag_.report(markup::Severity::Warning, BmlWarning::IMPOSSIBLE_TO_SCHEDULE, {}, ctx_.file, b_.pos,
                   "block " + b_.id + ": its required behaviours and constraints cannot all be met; block dropped",
                   b_.id);
      return false;
    }
    if (ctx_.one_default_at_a_time) {
      for (int tier = 0; tier < kTierCount; ++tier)
        for (size_t i = 0; i < state_.size(); ++i)
          if (!state_[i].dropped)
            for (const Segment& seg : segments(static_cast<int>(i)))
              if (seg.tier == tier) g.enable(std::span<const int>(&seg.soft_edge, 1));
    } else {
      addSoft(g, speech_on ? kSpeechTier + 1 : kSpeechTier);
    }
    const std::vector<double>& t = g.times();
    if (channelConflicts(t)) {
      work_ += g.work();
      continue;
    }
    if (required_dropped_) return failRequired();
    out.planned_end_s = output(t, out);
    out.solver_work = work_ + g.work();
    return true;
  }
  diag_.report(markup::Severity::Warning, BmlWarning::IMPOSSIBLE_TO_SCHEDULE, {}, ctx_.file, b_.pos,
               "block " + b_.id + " could not be scheduled; block dropped", b_.id);
  return false;
}

}  // namespace

std::vector<std::string> syncKeys(const markup::Behavior& behavior, const SpeechTiming& speech) {
  markup::Block block;
  block.behaviors.push_back(behavior);
  auto shared = std::make_shared<const markup::Block>(std::move(block));
  markup::Diagnostics ignored;
  BlockContext ctx;
  ctx.speech = &speech;
  BlockPlan plan;
  if (!scheduleBlock(shared, ctx, plan, ignored) || plan.behaviors.empty()) return {};
  std::vector<std::string> keys;
  for (const auto& s : plan.syncs) keys.emplace_back(s.key);
  return keys;
}

bool scheduleBlock(std::shared_ptr<const markup::Block> block, const BlockContext& context, BlockPlan& out,
                   markup::Diagnostics& diagnostics) {
  out.block = std::move(block);
  thread_local Scratch scratch;
  BlockSolver solver(*out.block, context, diagnostics, scratch);
  return solver.run(out);
}

std::string_view blockStatusName(BlockStatus status) {
  switch (status) {
    case BlockStatus::Pending: return "PENDING";
    case BlockStatus::Done: return "DONE";
    case BlockStatus::Interrupted: return "INTERRUPTED";
    case BlockStatus::Failed: return "FAILED";
  }
  return "DONE";
}

double BlockPlan::timeOf(std::string_view behavior_id, std::string_view key) const {
  for (const auto& b : behaviors) {
    if (ir(b).id != behavior_id) continue;
    for (uint32_t k = 0; k < b.sync_count; ++k)
      if (syncs[b.first_sync + k].key == key) return syncs[b.first_sync + k].time_s;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace anima::scheduler
