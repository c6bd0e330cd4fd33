#pragma once
// Block composition on the realizer clock (BML 1.0 §2): MERGE starts at submission, APPEND at
// the later of its submission and the end of everything planned before it, REPLACE ends every
// running block at its submission (they report their end) and revokes blocks not yet started.
// Block ids are unique among pending and running blocks; an ended block's id may be reused.

#include <memory>
#include <vector>

#include "markup/diagnostics.h"
#include "markup/ir.h"
#include "scheduler/block_scheduler.h"
#include "scheduler/plan.h"

namespace anima::scheduler {

class Composer {
 public:
  Composer(const SpeechTiming& speech, const Scene& scene) : speech_(speech), scene_(scene) {}

  // Plans a block submitted at submitted_s (>= every earlier submission). Returns the plan, or
  // nullptr when the block was rejected or failed (diagnosed).
  const BlockPlan* submit(std::shared_ptr<const markup::Block> block, const std::string& file, double submitted_s,
                          markup::Diagnostics& diagnostics);

  // All plans in submission order, including interrupted ones (failed blocks are absent).
  const std::vector<BlockPlan>& plans() const { return plans_; }
  // The realizer-clock time at which everything planned so far has ended.
  double plannedEnd() const;
  // A live run forgets its history: drops the oldest plans that ended before before_s and are
  // no longer active, at most `limit` of them, in order (a prefix of plans()); returns how many.
  // Later blocks can no longer refer to their sync points.
  size_t forget(double before_s, size_t limit);

 private:
  void pruneActive(double now_s);

  const SpeechTiming& speech_;
  const Scene& scene_;
  std::vector<BlockPlan> plans_;
  // Indices of plans that had not ended at the latest submission: the only ones composition
  // looks at, so a long run does not rescan its whole history per block.
  std::vector<size_t> active_;
  double ended_end_s_ = 0.0;  // the latest end among plans no longer active
  int sequence_ = 0;
};

// Whether the plan's block ever started (REPLACE may revoke it before).
inline bool started(const BlockPlan& p) { return p.status != BlockStatus::Failed && !p.revoked; }

}  // namespace anima::scheduler
