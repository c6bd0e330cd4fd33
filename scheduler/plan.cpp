// The plan's helpers (scheduler/plan.h).
#include "scheduler/plan.h"

#include <limits>

namespace anima::scheduler {

std::string_view blockStatusName(BlockStatus status) {
  switch (status) {
    case BlockStatus::Pending: return "PENDING";
    case BlockStatus::Done: return "DONE";
    case BlockStatus::Interrupted: return "INTERRUPTED";
    case BlockStatus::Failed: return "FAILED";
  }
  return "DONE";
}

double BlockPlan::timeOf(std::string_view behavior_id, std::string_view key) const {
  for (const auto& b : behaviors) {
    if (ir(b).id != behavior_id) continue;
    for (uint32_t k = 0; k < b.sync_count; ++k)
      if (syncs[b.first_sync + k].key == key) return syncs[b.first_sync + k].time_s;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace anima::scheduler
