#pragma once
// Private to scheduler/: what the stages of one block's solve share (scheduler/block_scheduler.h
// says what the solve does). block_scheduler.cpp drives the stages; each is a function over one
// SolverState, in its own file of scheduler/detail/:
//   layout.cpp          every kept behaviour's sync keys and the segments between them
//   bindings.cpp        timing attributes looked up as keys (the reader resolved them)
//   hard_graph.cpp      the graph of hard constraints, built and solved
//   soft_defaults.cpp   phase defaults kept where they fit, tier by tier
//   conflicts.cpp       positive cycles and channel overlaps broken by dropping the cheapest part
//   plan_output.cpp     the solution written out as a BlockPlan

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "markup/diagnostics.h"
#include "markup/ir.h"
#include "markup/names.h"
#include "scheduler/block_scheduler.h"
#include "scheduler/constraint_graph.h"
#include "scheduler/detail/solver_options.h"
#include "scheduler/plan.h"
#include "scheduler/speech_timing.h"

namespace anima::scheduler::detail {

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

// A timing attribute resolved by resolveBindings(), so that building the graph looks nothing up.
struct ResolvedBinding {
  int own_key;      // key index of the attribute's own sync point
  int target;       // behaviour index; kAtStart for a bare time, kExternal for another block
  int target_key;   // key index in the target behaviour
  double absolute;  // kExternal: the other block's point, relative to this block's start
  static constexpr int kAtStart = -1, kExternal = -2;
};

// key is the sync point ref names ("stroke:2" for sync "stroke", iteration 2), without
// building the name.
inline bool sameKey(std::string_view key, const markup::SyncRef& ref) {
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

// Where a reference points (locate): a behaviour and key index, or (behavior kAtStart) the
// block start, or (kExternal) another block's point, absolute_s after this block's start.
struct Located {
  int behavior;  // or ResolvedBinding::kAtStart / kExternal
  int key;
  double absolute_s;
};

// One block's solve: its input, the scratch memory it works in, and what the stages found.
struct SolverState {
  // block and ctx outlive the state (the caller's plan holds the block).
  SolverState(const markup::Block& b, const BlockContext& c, const SolverOptions& o, markup::Diagnostics& d, Scratch& x)
      : block(b), ctx(c), options(o), diag(d), owners{static_cast<int>(b.behaviors.size())}, scratch(x), states(x.state) {}

  const markup::Block& block;
  const BlockContext& ctx;
  const SolverOptions& options;
  markup::Diagnostics& diag;
  Owners owners;
  Scratch& scratch;
  std::vector<BehaviorState>& states;  // per behaviour of block (scratch.state)
  // Node that bare times are relative to: the block start, or for Greta documents (negative
  // start times) a free origin placed as early as every point >= the block start allows, so the
  // block shifts instead of dropping what lies before 0 (bml-1.0.md §7, §12).
  int origin = 0;
  int local_origin = 0;  // origin's node in scratch.local (conflicts.cpp)
  bool required_dropped = false;
  bool dependents_built = false;  // scratch.dependents is filled (dropCost)
  int tier_first_edge[kTierCount] = {}, tier_end_edge[kTierCount] = {};  // layOutSoft()
  uint64_t work = 0;  // solver work of the failed attempts and local graphs so far

  bool shiftsToOrigin() const { return block.dialect == markup::BmlDialect::Mindmakers; }
  // The graph node of point v (the point's own node, or the one it was merged into).
  int nodeFor(int v) const { return scratch.node[static_cast<size_t>(v)]; }
  int findBehavior(std::string_view id) const {
    if (scratch.index.empty()) {  // a small block: no index, the first behaviour with the id
      const auto& behs = block.behaviors;
      for (size_t i = 0; i < behs.size(); ++i)
        if (sameName(behs[i].id, id)) return static_cast<int>(i);
      return -1;
    }
    auto it = std::lower_bound(scratch.index.begin(), scratch.index.end(), id,
                               [](const std::pair<std::string_view, int>& e, std::string_view k) { return e.first < k; });
    return it == scratch.index.end() || it->first != id ? -1 : it->second;
  }
  std::span<const std::string_view> keys(int beh) const {
    return {scratch.keys.data() + states[beh].first_key, states[beh].key_count};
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
    const BehaviorState& st = states[beh];
    return {scratch.segments.data() + st.first_segment, st.key_count == 0 ? 0 : st.key_count - 1};
  }
  void drop(int b, BmlWarning type, markup::Severity severity, SourcePos pos, std::string message) {
    states[b].dropped = true;
    required_dropped = required_dropped || block.behaviors[b].required;
    diag.report(severity, type, {}, ctx.file, pos, std::move(message), block.id + ":" + block.behaviors[b].id);
  }
  // A required behaviour was dropped (for any reason, also as a dependent of a dropped one):
  // the block fails, as the reader fails it for a required behaviour it cannot read.
  bool failRequired() {
    diag.report(markup::Severity::Warning, BmlWarning::IMPOSSIBLE_TO_SCHEDULE, {}, ctx.file, block.pos,
                "block " + block.id + ": a required behaviour cannot be scheduled; block dropped", block.id);
    return false;
  }
};

// The stages, in the order solveBlock (block_scheduler.cpp) runs them.

// layout.cpp: states, keys and segments of every behaviour; drops what the lexicon or the
// scene cannot realize.
void layOutSegments(SolverState& s);
// bindings.cpp: looks every timing attribute up (scratch.bindings), dropping behaviours whose
// timing refers to another block's point that is not planned or to a behaviour dropped here, to
// a fixed point. True when anything was dropped.
bool resolveBindings(SolverState& s);
// False when ref names another block's point that is not planned, or a behaviour dropped here.
bool locate(const SolverState& s, const markup::SyncRef& ref, Located& out);
// Node of a reference in the block's graph, adding to offset the other block's time for a
// cross-block one; -1 when it cannot be resolved.
int nodeOf(const SolverState& s, const markup::SyncRef& ref, double& offset);
// hard_graph.cpp
// merge: points bound to each other with no offset share one node; not for a block whose bare
// times are relative to a free origin (shiftsToOrigin). speech_bounds: with the speech
// segments' min and max edges; without, those whose default implies them are left out.
void buildHard(SolverState& s, ConstraintGraph& g, bool merge, bool speech_bounds);
// Builds the graph and solves it with the hard edges (and the speech defaults when they fit:
// speech_on). False when the hard edges cannot all be met; the graph is then the unmerged one,
// whose cycle names the edges' owners.
bool solveHard(SolverState& s, ConstraintGraph& g, bool& speech_on);
// soft_defaults.cpp
void layOutSoft(SolverState& s, ConstraintGraph& g, int (&next)[kTierCount]);
void addSoft(SolverState& s, ConstraintGraph& g, int first_tier);
// conflicts.cpp
bool breakLocalConflicts(SolverState& s);
bool dropForCycle(SolverState& s, const std::vector<int>& owners);
bool channelConflicts(SolverState& s, const std::vector<double>& t);
// plan_output.cpp: fills out's behaviours and sync times from the solution t; returns the
// latest time.
double writePlan(const SolverState& s, const std::vector<double>& t, BlockPlan& out);

// The edges of constraint c; resolve maps a reference to a node of g and an offset.
template <class Resolve>
void addConstraintEdges(SolverState& s, ConstraintGraph& g, size_t c, Resolve resolve) {
  const auto& con = s.block.constraints[c];
  std::vector<Term>& terms = s.scratch.terms;
  terms.clear();
  for (const auto& t : con.terms) {
    Term term;
    if (resolve(t, term)) terms.push_back(term);
  }
  int owner = s.owners.constraint(static_cast<int>(c));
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

}  // namespace anima::scheduler::detail
