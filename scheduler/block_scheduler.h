#pragma once
// Scheduling one block: IR -> sync-point constraint graph -> solved times (scheduler/plan.h).
//
// Nodes are sync points; edges are the markup's equalities with offsets, before/after
// relations, every behaviour's phase order with min/max durations (scheduler/lexicon.h), the
// speech timing model's segment lengths, and "no point before the block start". Hard
// constraints are solved first; a conflict drops the fewest behaviours it can (never a
// required one: then the block fails). Default phase lengths are then kept where they fit, in
// three tiers (speech, motion phases, holds), so holds stretch and strokes land on markers.
// The least solution places every under-constrained point as early as possible.

#include <functional>
#include <memory>
#include <optional>

#include "markup/diagnostics.h"
#include "markup/ir.h"
#include "scheduler/plan.h"
#include "scheduler/scene.h"
#include "scheduler/speech_timing.h"

namespace anima::scheduler {

struct BlockContext {
  const SpeechTiming* speech = nullptr;
  const Scene* scene = nullptr;
  std::string file;
  double block_start_s = 0.0;  // realizer clock
  // Realizer-clock time of a point in another block (cross-block reference); nullopt when
  // the block or point is unknown.
  std::function<std::optional<double>(const markup::SyncRef&)> external;
  // Tries every phase default alone, in tier, behaviour and phase order, with none of the
  // shortcuts (speech defaults in the hard solve, tiers at once, mayFit()). That is the
  // definition of which defaults are kept; tests check the fast path against it.
  bool one_default_at_a_time = false;
  // Points bound to another point of the block with no offset share one graph node (the same
  // system with fewer edges). Off: each point its own node, as the markup names them; tests
  // check that both give the same plans.
  bool merge_bound_points = true;
  // While the speech defaults are tried with the hard constraints, the speech phases' minimum
  // and maximum lengths stay out of the graph: every default lies within them, so the system
  // and the times are the same (a phase shorter than 1 us keeps them: there the tolerance of
  // the relaxation could tell). Off: they are always in; tests check that both give the same
  // plans.
  bool omit_implied_speech_bounds = true;
};

// Fills out (behaviours, syncs, planned_end_s relative to the block start in planned_end_s).
// Returns false when the block as a whole cannot be scheduled (a required constraint fails).
bool scheduleBlock(std::shared_ptr<const markup::Block> block, const BlockContext& context,
                   BlockPlan& out, markup::Diagnostics& diagnostics);

// Sync keys of a behaviour in order (default points, head iterations, speech markers).
std::vector<std::string> syncKeys(const markup::Behavior& behavior, const SpeechTiming& speech);

}  // namespace anima::scheduler
