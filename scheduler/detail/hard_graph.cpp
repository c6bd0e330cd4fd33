// The hard constraints of a block as a difference-constraint graph (scheduler/constraint_graph.h),
// built and solved.
#include "scheduler/detail/solver_state.h"

#include <numeric>

namespace anima::scheduler::detail {

// A binding with no offset to a point of this block (stroke="s1:tm1", start="0") makes its
// point the same time as the other: both are one node of the graph, so the equality's two
// edges, and their relaxations in every solve, go. The system is the same, and so is its least
// solution; only a cycle would name other owners (the merged equalities have none), so a hard
// solve that fails is done again on the unmerged graph (solveHard). Not for documents whose
// bare times are relative to a free origin (shiftsToOrigin): the origin is not bounded by the
// block start, so merging a point into it would change the system.
void buildHard(SolverState& s, ConstraintGraph& g, bool merge, bool speech_bounds) {
  s.origin = 0;
  if (s.shiftsToOrigin()) s.origin = g.addNode(ConstraintGraph::kNoOwner);
  // Every kept behaviour's points at once, then each run given its owner.
  int points = 0;
  for (BehaviorState& st : s.states)
    if (!st.dropped) st.first_node = g.nodeCount() + points, points += static_cast<int>(st.key_count);
  g.addNodes(points, ConstraintGraph::kNoOwner);
  for (size_t i = 0; i < s.states.size(); ++i) {
    const BehaviorState& st = s.states[i];
    if (!st.dropped) g.setBoundOwner(st.first_node, static_cast<int>(st.key_count), s.owners.internal(static_cast<int>(i)));
  }
  std::vector<int>& node = s.scratch.node;
  node.resize(static_cast<size_t>(g.nodeCount()));
  std::iota(node.begin(), node.end(), 0);
  // The node a binding's point is tied to, and the offset.
  auto targetOf = [&](const ResolvedBinding& r, const markup::SyncBinding& bind, double& offset) {
    offset = bind.ref.offset_s;
    if (r.target == ResolvedBinding::kAtStart) return s.origin;
    if (r.target == ResolvedBinding::kExternal) {
      offset += r.absolute;
      return 0;
    }
    return s.states[static_cast<size_t>(r.target)].first_node + r.target_key;
  };
  auto mergeable = [&](const ResolvedBinding& r, double offset) {
    return merge && offset == 0.0 && r.target != ResolvedBinding::kExternal;
  };
  if (merge) {
    // Union-find over the points, the block start (node 0) always a root.
    std::vector<int>& merged = s.scratch.merged;
    merged.clear();
    auto root = [&](int v) {
      while (node[static_cast<size_t>(v)] != v) {
        node[static_cast<size_t>(v)] = node[static_cast<size_t>(node[static_cast<size_t>(v)])];
        v = node[static_cast<size_t>(v)];
      }
      return v;
    };
    for (size_t i = 0; i < s.states.size(); ++i) {
      if (s.states[i].dropped) continue;
      const ResolvedBinding* resolved = s.scratch.bindings.data() + s.states[i].first_binding;
      for (const auto& bind : s.block.behaviors[i].syncs) {
        const ResolvedBinding& r = *resolved++;
        double offset = 0.0;
        const int target = targetOf(r, bind, offset);
        if (!mergeable(r, offset)) continue;
        const int a = root(s.states[i].first_node + r.own_key), b = root(target);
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
  layOutSoft(s, g, next_soft);
  for (size_t i = 0; i < s.states.size(); ++i) {
    const BehaviorState& st = s.states[i];
    if (st.dropped || st.key_count == 0) continue;
    const int owner = s.owners.internal(static_cast<int>(i));
    // Locals: the graph's stores might otherwise change them, as far as the compiler knows.
    Segment* seg = s.scratch.segments.data() + st.first_segment;
    Segment* const end = seg + (st.key_count - 1);
    for (int from = st.first_node; seg != end; ++seg, ++from) {
      const int a = s.nodeFor(from), b = s.nodeFor(from + 1);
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
  for (size_t i = 0; i < s.states.size(); ++i) {
    if (s.states[i].dropped) continue;
    int b = static_cast<int>(i);
    const ResolvedBinding* resolved = s.scratch.bindings.data() + s.states[i].first_binding;
    for (const auto& bind : s.block.behaviors[i].syncs) {
      const ResolvedBinding& r = *resolved++;
      double offset = 0.0;
      const int target = targetOf(r, bind, offset);
      if (mergeable(r, offset)) continue;  // one node already
      g.addEquality(s.nodeFor(s.states[i].first_node + r.own_key), s.nodeFor(target), offset, s.owners.binding(b));
    }
  }
  for (size_t c = 0; c < s.block.constraints.size(); ++c) {
    if (s.scratch.constraint_dropped[c]) continue;
    addConstraintEdges(s, g, c, [&](const markup::SyncRef& r, Term& out_term) {
      double offset = r.offset_s;
      const int n = nodeOf(s, r, offset);
      if (n < 0) return false;
      out_term = {s.nodeFor(n), offset};
      return true;
    });
  }
}

bool solveHard(SolverState& s, ConstraintGraph& g, bool& speech_on) {
  // Merged first when merging applies; unmerged after a failure, or at once when it does not.
  const bool can_merge = s.options.merge_bound_points && !s.shiftsToOrigin();
  for (bool merge : {true, false}) {
    if (merge && !can_merge) continue;
    // Speech defaults almost always fit (speech stretches, what is tied to it follows): solve
    // with them at once, and only when that fails without them, as the tiers would. With its
    // defaults on, a speech's bounds say nothing more (every default lies within them, and a
    // default once on stays on): the graph is built without them, and again with them when
    // the defaults do not fit.
    const bool try_speech = !s.options.one_default_at_a_time;
    const bool bounds = !try_speech || !s.options.omit_implied_speech_bounds;
    g.reset();
    buildHard(s, g, merge, bounds);
    speech_on = false;
    if (try_speech) {
      std::vector<int>& speech = s.scratch.soft;
      speech.clear();
      for (int e = s.tier_first_edge[kSpeechTier]; e < s.tier_end_edge[kSpeechTier]; e += 2) speech.push_back(e);
      if (!speech.empty()) {
        speech_on = g.solveWith(speech);
        if (speech_on) return true;
        if (!bounds) {
          s.work += g.work();
          g.reset();
          buildHard(s, g, merge, true);
        }
      }
    }
    if (g.solve()) return true;
    s.work += g.work();
  }
  return false;
}

}  // namespace anima::scheduler::detail
