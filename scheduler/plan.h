#pragma once
// The solved plan: a time for every sync point of every kept behaviour, per block, on the
// realizer clock. Immutable once built; flat arrays (syncs of all behaviours in one vector).

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "markup/ir.h"

namespace anima::scheduler {

enum class BlockStatus : uint8_t { Pending, Done, Interrupted, Failed };
std::string_view blockStatusName(BlockStatus status);  // "PENDING", "DONE", ...

struct SyncTime {
  // "start", "stroke:2", "tm1": a view into static names or into the block's IR, which the plan
  // keeps alive (BlockPlan::block), so a plan and its copies never dangle.
  std::string_view key;
  double time_s = 0.0;  // relative to the block start
};

struct PlannedBehavior {
  int ir_index = 0;         // index into BlockPlan::block->behaviors
  uint32_t first_sync = 0;  // into BlockPlan::syncs, in sync order (start first, end last)
  uint32_t sync_count = 0;
};

struct BlockPlan {
  std::shared_ptr<const markup::Block> block;  // the IR it was built from
  std::string file;
  int sequence = 0;  // submission order within a run
  markup::Composition composition = markup::Composition::Merge;  // as applied (see Block::compose_by_priority)
  double submitted_s = 0.0;
  double start_s = 0.0;     // realizer clock
  double end_s = 0.0;       // realizer clock; the interruption time when interrupted
  double planned_end_s = 0.0;  // relative to start_s (not the realizer clock): the solved length
  BlockStatus status = BlockStatus::Pending;
  bool revoked = false;  // REPLACE came before it started: it never starts
  std::vector<PlannedBehavior> behaviors;  // kept behaviours, document order
  std::vector<SyncTime> syncs;
  // ConstraintGraph::work() of every solve that built the plan (failed attempts and the small
  // graphs that find local conflicts included): a deterministic cost measure.
  uint64_t solver_work = 0;

  const markup::Behavior& ir(const PlannedBehavior& b) const { return block->behaviors[b.ir_index]; }
  // Block-relative time of beh:key, NaN when there is no such point.
  double timeOf(std::string_view behavior_id, std::string_view key) const;
};

}  // namespace anima::scheduler
