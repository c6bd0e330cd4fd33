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
};

// Fills out (behaviours, syncs, and planned_end_s, relative to the block start).
// Returns false when the block as a whole cannot be scheduled (a required constraint fails).
// The block is as a markup reader leaves it: every timing attribute is one of its behaviour's
// sync points, and every reference within the block names a behaviour of it and a sync point
// of that behaviour (markup::strokeCycles for head iterations). Readers diagnose and drop what
// does not, once; here a point the block does not have counts as one of a dropped behaviour.
bool scheduleBlock(std::shared_ptr<const markup::Block> block, const BlockContext& context,
                   BlockPlan& out, markup::Diagnostics& diagnostics);

}  // namespace anima::scheduler
