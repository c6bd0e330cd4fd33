// Conflicts broken by dropping the cheapest part: positive cycles of the graph, found whole or in
// small local graphs, and two gazes of one character at once.
#include "scheduler/detail/solver_state.h"

#include <algorithm>
#include <limits>

namespace anima::scheduler::detail {
namespace {

void localBegin(SolverState& s) {
  s.scratch.local.reset();
  s.scratch.local_spans.clear();
  s.local_origin = s.shiftsToOrigin() ? s.scratch.local.addNode(ConstraintGraph::kNoOwner) : 0;
}

// Asks for behaviour beh's keys first_key..last_key in the local graph.
void localInclude(SolverState& s, int beh, int first_key, int last_key) {
  for (LocalSpan& sp : s.scratch.local_spans)
    if (sp.behavior == beh) {
      sp.first_key = std::min(sp.first_key, first_key);
      sp.last_key = std::max(sp.last_key, last_key);
      return;
    }
  s.scratch.local_spans.push_back({beh, first_key, last_key, -1});
}

// Creates the chains asked for: a span longer than kMaxLocalSpan (a long speech) is not
// copied, its points then are free nodes.
void localMaterialize(SolverState& s, int whole) {
  constexpr int kMaxLocalSpan = 64;
  ConstraintGraph& lg = s.scratch.local;
  for (LocalSpan& sp : s.scratch.local_spans) {
    if (sp.behavior != whole && sp.last_key - sp.first_key > kMaxLocalSpan) continue;
    const int owner = s.owners.internal(sp.behavior);
    sp.base = lg.addNodes(sp.last_key - sp.first_key + 1, owner);
    auto segs = s.segments(sp.behavior);
    for (int k = sp.first_key; k < sp.last_key; ++k) {
      const int from = sp.base + (k - sp.first_key);
      lg.addEdge(from, from + 1, segs[static_cast<size_t>(k)].min_s, owner);
      if (segs[static_cast<size_t>(k)].max_s < 1e8) lg.addEdge(from + 1, from, -segs[static_cast<size_t>(k)].max_s, owner);
    }
  }
}

// Node of a located point in the local graph, and the offset to add for fixed points.
int localNode(SolverState& s, const Located& at, double& offset) {
  if (at.behavior == ResolvedBinding::kAtStart) return s.local_origin;
  if (at.behavior == ResolvedBinding::kExternal) {
    offset += at.absolute_s;
    return 0;
  }
  for (const LocalSpan& sp : s.scratch.local_spans)
    if (sp.behavior == at.behavior && sp.base >= 0 && at.key >= sp.first_key && at.key <= sp.last_key)
      return sp.base + (at.key - sp.first_key);
  return s.scratch.local.addNode(ConstraintGraph::kNoOwner);  // a free point
}

void localBindings(SolverState& s, int beh) {
  const ResolvedBinding* resolved = s.scratch.bindings.data() + s.states[beh].first_binding;
  for (const auto& bind : s.block.behaviors[beh].syncs) {
    const ResolvedBinding& r = *resolved++;
    double offset = bind.ref.offset_s, own_offset = 0.0;
    const int own = localNode(s, {beh, r.own_key, 0.0}, own_offset);
    const int target = localNode(s, {r.target, r.target_key, r.absolute}, offset);
    s.scratch.local.addEquality(own, target, offset, s.owners.binding(beh));
  }
}

// What dropping behaviour v costs: v and every behaviour that refers to it, directly or not
// (they cascade); kRequiredCost when a required behaviour is among them (the block would fail).
// The count stops past limit: only whether v beats a candidate that costs limit matters.
int dropCost(SolverState& s, int v, int limit) {
  constexpr int kRequiredCost = std::numeric_limits<int>::max();
  auto& dependents = s.scratch.dependents;
  if (!s.dependents_built) {
    // Who refers to whom, from the timing attributes resolveBindings() resolved; built on the
    // first conflict only.
    dependents.assign(s.states.size(), {});
    for (size_t i = 0; i < s.states.size(); ++i) {
      if (s.states[i].dropped) continue;
      const ResolvedBinding* r = s.scratch.bindings.data() + s.states[i].first_binding;
      for (size_t k = 0; k < s.block.behaviors[i].syncs.size(); ++k)
        if (r[k].target >= 0 && r[k].target != static_cast<int>(i)) dependents[static_cast<size_t>(r[k].target)].push_back(static_cast<int>(i));
    }
    s.dependents_built = true;
  }
  // seen is all clear between calls: only what this walk marks is cleared after it, so a
  // cycle costs its candidates' closures, not a pass over every behaviour.
  auto& seen = s.scratch.seen;
  seen.resize(s.states.size(), 0);
  auto& marked = s.scratch.marked;
  marked.assign(1, v);
  seen[static_cast<size_t>(v)] = 1;
  int cost = 0;
  for (size_t next = 0; next < marked.size(); ++next) {
    const int u = marked[next];
    if (s.states[u].dropped) continue;
    if (s.block.behaviors[u].required) {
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

}  // namespace

// After a failed solve of the whole block, conflicts that lie within one behaviour and what
// it refers to (start="2" end="1"; stroke and relax on one marker; start and end on another
// behaviour's end and start), or within one constraint and the behaviours it names, are each
// found in a small graph of just those parts, and all are broken at once, by the same rule as
// a cycle of the whole graph (dropForCycle; the owners are the block's). Cycle by cycle, each
// would cost a solve of the whole block: thousands of such conflicts took minutes. A block
// that fits pays nothing.
bool breakLocalConflicts(SolverState& s) {
  bool any = false;
  // One behaviour with its timing attributes: its whole chain and the parts of its targets'.
  for (size_t i = 0; i < s.states.size(); ++i) {
    const int b = static_cast<int>(i);
    const markup::Behavior& beh = s.block.behaviors[i];
    if (s.states[i].dropped || beh.syncs.empty()) continue;
    const ResolvedBinding* resolved = s.scratch.bindings.data() + s.states[i].first_binding;
    bool self = false;
    for (size_t k = 0; k < beh.syncs.size(); ++k) self = self || resolved[k].target == b;
    if (beh.syncs.size() < 2 && !self) continue;  // one equality to the outside closes no cycle
    localBegin(s);
    localInclude(s, b, 0, static_cast<int>(s.states[i].key_count) - 1);
    for (size_t k = 0; k < beh.syncs.size(); ++k)
      if (resolved[k].target >= 0) localInclude(s, resolved[k].target, resolved[k].target_key, resolved[k].target_key);
    localMaterialize(s, b);
    localBindings(s, b);
    const bool fits = s.scratch.local.solve();
    s.work += s.scratch.local.work();
    if (fits) continue;
    if (!dropForCycle(s, s.scratch.local.cycleOwners())) return any;  // a required conflict: the block fails
    any = true;
  }
  // One constraint with the behaviours it names, their timing attributes among themselves.
  for (size_t c = 0; c < s.block.constraints.size(); ++c) {
    if (s.scratch.constraint_dropped[c]) continue;
    const auto& con = s.block.constraints[c];
    auto& named = s.scratch.local_named;
    named.clear();
    auto note = [&](const markup::SyncRef& r) {
      Located at;
      if (!locate(s, r, at)) return;  // the whole-graph build skips it too
      if (at.behavior >= 0 && std::find(named.begin(), named.end(), at.behavior) == named.end())
        named.push_back(at.behavior);
    };
    for (const auto& t : con.terms) note(t);
    if (con.has_ref) note(con.ref);
    if (named.empty()) continue;
    localBegin(s);
    for (int m : named) localInclude(s, m, 0, static_cast<int>(s.states[m].key_count) - 1);
    localMaterialize(s, -1);
    for (int m : named) localBindings(s, m);
    addConstraintEdges(s, s.scratch.local, c, [&](const markup::SyncRef& r, Term& out_term) {
      Located at;
      if (!locate(s, r, at)) return false;
      double offset = r.offset_s;
      out_term.node = localNode(s, at, offset);
      out_term.offset = offset;
      return true;
    });
    const bool fits = s.scratch.local.solve();
    s.work += s.scratch.local.work();
    if (fits) continue;
    if (!dropForCycle(s, s.scratch.local.cycleOwners())) return any;
    any = true;
  }
  return any;
}

// Breaks a positive cycle: drops the behaviour on it whose loss costs fewest behaviours (itself
// and those that refer to it), preferring one whose own timing attributes are on the cycle over
// one whose phases are, then the latest; else a non-required constraint on it; else, when only
// behaviours whose loss fails the block are left, the latest of those (the block then fails).
// False when nothing on the cycle may go.
bool dropForCycle(SolverState& s, const std::vector<int>& owners) {
  constexpr int kRequiredCost = std::numeric_limits<int>::max();
  const int n = s.owners.n;
  int victim = -1, victim_cost = 0;
  bool victim_binding = false;
  for (int o : owners) {
    if (o < 0 || o >= 2 * n) continue;
    const int v = o / 2;
    const bool binding = (o & 1) != 0;
    if (s.block.behaviors[v].required || s.states[v].dropped) continue;
    const int cost = dropCost(s, v, victim < 0 ? kRequiredCost - 1 : victim_cost);
    const bool better = victim < 0 || cost < victim_cost ||
                        (cost == victim_cost && (binding > victim_binding || (binding == victim_binding && v > victim)));
    if (better) victim = v, victim_cost = cost, victim_binding = binding;
  }
  auto dropVictim = [&] {
    s.drop(victim, BmlWarning::IMPOSSIBLE_TO_SCHEDULE, markup::Severity::Warning, s.block.behaviors[victim].pos,
           s.block.behaviors[victim].id + ": its timing contradicts other constraints of block " + s.block.id +
               "; behaviour dropped");
    return true;
  };
  if (victim >= 0 && victim_cost != kRequiredCost) return dropVictim();
  for (int o : owners) {
    if (o >= 2 * n && !s.block.constraints[o - 2 * n].required) {
      s.scratch.constraint_dropped[o - 2 * n] = true;
      s.diag.report(markup::Severity::Warning, BmlWarning::IMPOSSIBLE_TO_SCHEDULE, {}, s.ctx.file,
                     s.block.constraints[o - 2 * n].pos, "constraint cannot be satisfied; constraint dropped", s.block.id);
      return true;
    }
  }
  if (victim >= 0) return dropVictim();
  return false;
}

// Two temporary gazes of one character over the same span fight for the eyes: keep the first.
bool channelConflicts(SolverState& s, const std::vector<double>& t) {
  bool any = false;
  for (size_t i = 0; i < s.states.size(); ++i) {
    const auto& bi = s.block.behaviors[i];
    if (s.states[i].dropped || bi.type != BehaviorType::Gaze) continue;
    const int first_i = s.states[i].first_node, last_i = first_i + static_cast<int>(s.states[i].key_count) - 1;
    double si = t[static_cast<size_t>(s.nodeFor(first_i))], ei = t[static_cast<size_t>(s.nodeFor(last_i))];
    for (size_t j = 0; j < i; ++j) {
      const auto& bj = s.block.behaviors[j];
      if (s.states[j].dropped || bj.type != BehaviorType::Gaze || bj.character != bi.character) continue;
      const int first_j = s.states[j].first_node, last_j = first_j + static_cast<int>(s.states[j].key_count) - 1;
      double sj = t[static_cast<size_t>(s.nodeFor(first_j))], ej = t[static_cast<size_t>(s.nodeFor(last_j))];
      if (std::min(ei, ej) - std::max(si, sj) > 1e-6) {
        s.drop(static_cast<int>(i), BmlWarning::IMPOSSIBLE_TO_SCHEDULE, markup::Severity::Warning, bi.pos,
               bi.id + " overlaps " + bj.id + " on the same channel; " + bi.id + " dropped");
        any = true;
        break;
      }
    }
  }
  return any;
}

}  // namespace anima::scheduler::detail
