// Scheduling one block (scheduler/block_scheduler.h): the driver that runs the stages of
// scheduler/detail/ over one SolverState until the block fits or cannot.
#include "scheduler/block_scheduler.h"

#include "scheduler/detail/solver_state.h"
#include "scheduler/detail/testing.h"

namespace anima::scheduler {
namespace detail {
namespace {

// Lays the block out once; then, until it fits: resolves the bindings (dropping what cannot
// resolve), solves the hard constraints (a conflict drops the cheapest part and starts over),
// keeps the defaults that fit, and breaks channel conflicts.
bool solveBlock(SolverState& s, BlockPlan& out) {
  layOutSegments(s);
  const size_t limit = s.block.behaviors.size() + s.block.constraints.size() + 2;
  bool self_checked = false;
  for (size_t attempt = 0; attempt <= limit; ++attempt) {
    resolveBindings(s);
    if (s.required_dropped) return s.failRequired();
    // One graph per thread, reused block after block so its buffers keep their capacity.
    ConstraintGraph& g = s.scratch.graph;
    bool speech_on = false;
    if (!solveHard(s, g, speech_on)) {
      if (!self_checked) {
        self_checked = true;
        if (breakLocalConflicts(s)) continue;
        // The failed solve's cycle is still the one to break.
      }
      if (dropForCycle(s, g.cycleOwners())) continue;
      s.diag.report(markup::Severity::Warning, BmlWarning::IMPOSSIBLE_TO_SCHEDULE, {}, s.ctx.file, s.block.pos,
                   "block " + s.block.id + ": its required behaviours and constraints cannot all be met; block dropped",
                   s.block.id);
      return false;
    }
    if (s.options.one_default_at_a_time) {
      for (int tier = 0; tier < kTierCount; ++tier)
        for (size_t i = 0; i < s.states.size(); ++i)
          if (!s.states[i].dropped)
            for (const Segment& seg : s.segments(static_cast<int>(i)))
              if (seg.tier == tier) g.enable(std::span<const int>(&seg.soft_edge, 1));
    } else {
      addSoft(s, g, speech_on ? kSpeechTier + 1 : kSpeechTier);
    }
    const std::vector<double>& t = g.times();
    if (channelConflicts(s, t)) {
      s.work += g.work();
      continue;
    }
    if (s.required_dropped) return s.failRequired();
    out.planned_end_s = writePlan(s, t, out);
    out.solver_work = s.work + g.work();
    return true;
  }
  s.diag.report(markup::Severity::Warning, BmlWarning::IMPOSSIBLE_TO_SCHEDULE, {}, s.ctx.file, s.block.pos,
               "block " + s.block.id + " could not be scheduled; block dropped", s.block.id);
  return false;
}

}  // namespace

bool scheduleBlockWith(std::shared_ptr<const markup::Block> block, const BlockContext& context,
                       const SolverOptions& options, BlockPlan& out, markup::Diagnostics& diagnostics) {
  out.block = std::move(block);
  thread_local Scratch scratch;
  SolverState state(*out.block, context, options, diagnostics, scratch);
  return solveBlock(state, out);
}

}  // namespace detail

bool scheduleBlock(std::shared_ptr<const markup::Block> block, const BlockContext& context, BlockPlan& out,
                   markup::Diagnostics& diagnostics) {
  static const detail::SolverOptions kDefaults;
  return detail::scheduleBlockWith(std::move(block), context, kDefaults, out, diagnostics);
}

}  // namespace anima::scheduler
