// Timing attributes resolved to sync keys (BML 1.0 §6). Whether a reference names a behaviour
// of its block and a sync point of it is the reader's to decide (markup/bml_constraints.cpp
// diagnoses and drops what does not), so here the references are only looked up; what is
// dropped here is what only the run can tell (other blocks' points, behaviours the scheduler
// dropped itself).
#include "scheduler/detail/solver_state.h"

#include <optional>

namespace anima::scheduler::detail {

// Drops behaviours whose timing refers to a point of another block that is not planned or lies
// before this block's start, or to a behaviour dropped here (by the lexicon, the scene or a
// conflict), to a fixed point. Returns true when anything changed.
bool resolveBindings(SolverState& s) {
  bool any = false;
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t i = 0; i < s.block.behaviors.size(); ++i) {
      if (s.states[i].dropped) continue;
      const auto& beh = s.block.behaviors[i];
      ResolvedBinding* resolved = s.scratch.bindings.data() + s.states[i].first_binding;
      for (const auto& bind : beh.syncs) {
        ResolvedBinding& r = *resolved++;
        const auto& ref = bind.ref;
        r.own_key = s.keyIndex(static_cast<int>(i), bind.sync);
        bool found = r.own_key >= 0;
        if (ref.isBlockStart()) {
          r.target = ResolvedBinding::kAtStart;
        } else if (!ref.block.empty() && ref.block != s.block.id) {
          std::optional<double> t = s.ctx.external ? s.ctx.external(ref) : std::nullopt;
          if (!t) {
            s.drop(static_cast<int>(i), BmlWarning::PARSING_FAILURE, markup::Severity::Error, ref.pos,
                   beh.id + " refers to " + ref.block + ":" + ref.behavior + ":" + ref.syncKey() +
                       ", which no known block has; behaviour dropped");
            break;
          }
          if (*t + ref.offset_s < s.ctx.block_start_s - 1e-9) {
            s.drop(static_cast<int>(i), BmlWarning::IMPOSSIBLE_TO_SCHEDULE, markup::Severity::Warning, ref.pos,
                   beh.id + " refers to a time before its block's start; behaviour dropped");
            break;
          }
          r.target = ResolvedBinding::kExternal;
          r.absolute = *t - s.ctx.block_start_s;
        } else {
          r.target = s.findBehavior(ref.behavior);
          r.target_key = r.target < 0 ? -1 : s.keyIndex(r.target, ref);
          found = found && r.target_key >= 0 && !s.states[r.target].dropped;
        }
        if (found) continue;
        // A target dropped here; or, in a block that breaks scheduleBlock's precondition (no
        // reader made it), a point that is not in the block, taken for a dropped one.
        s.drop(static_cast<int>(i), BmlWarning::IMPOSSIBLE_TO_SCHEDULE, markup::Severity::Warning, ref.pos,
               beh.id + " refers to " + ref.behavior + ", which was dropped; behaviour dropped");
        break;
      }
      if (s.states[i].dropped) changed = any = true;
    }
  }
  return any;
}

// Where a reference points: a behaviour and key index, or (behavior kAtStart) the block
// start, or (kExternal) another block's point, absolute_s after this block's start. False
// for another block's point that is not planned and for a behaviour dropped here.
bool locate(const SolverState& s, const markup::SyncRef& ref, Located& out) {
  out = {ResolvedBinding::kAtStart, 0, 0.0};
  if (ref.isBlockStart()) return true;
  if (!ref.block.empty() && ref.block != s.block.id) {
    std::optional<double> t = s.ctx.external ? s.ctx.external(ref) : std::nullopt;
    if (!t) return false;
    out = {ResolvedBinding::kExternal, 0, *t - s.ctx.block_start_s};
    return true;
  }
  int target = s.findBehavior(ref.behavior);
  if (target < 0 || s.states[target].dropped) return false;
  int k = s.keyIndex(target, ref);
  if (k < 0) return false;
  out = {target, k, 0.0};
  return true;
}

// Node of a reference in the block's graph, adding to offset the other block's time for a
// cross-block one; -1 when it cannot be resolved.
int nodeOf(const SolverState& s, const markup::SyncRef& ref, double& offset) {
  Located at;
  if (!locate(s, ref, at)) return -1;
  if (at.behavior == ResolvedBinding::kAtStart) return s.origin;
  if (at.behavior == ResolvedBinding::kExternal) {
    offset += at.absolute_s;
    return 0;
  }
  return s.states[at.behavior].first_node + at.key;
}

}  // namespace anima::scheduler::detail
