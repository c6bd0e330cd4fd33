#pragma once
// Private to scheduler/ and its tests: three ways to compute the same plan. The defaults are the
// fast path every caller of scheduleBlock gets; tests switch each one off to check that the plan
// is the same (tests/scheduler/defaults_order_tests.cpp), through scheduleBlockWith (testing.h).

namespace anima::scheduler::detail {

struct SolverOptions {
  // Tries every phase default alone, in tier, behaviour and phase order, with none of the
  // shortcuts (speech defaults in the hard solve, tiers at once, mayFit()). That is the
  // definition of which defaults are kept.
  bool one_default_at_a_time = false;
  // Points bound to another point of the block with no offset share one graph node (the same
  // system with fewer edges). Off: each point its own node, as the markup names them.
  bool merge_bound_points = true;
  // While the speech defaults are tried with the hard constraints, the speech phases' minimum
  // and maximum lengths stay out of the graph: every default lies within them, so the system
  // and the times are the same (a phase shorter than 1 us keeps them: there the tolerance of
  // the relaxation could tell). Off: they are always in.
  bool omit_implied_speech_bounds = true;
};

}  // namespace anima::scheduler::detail
