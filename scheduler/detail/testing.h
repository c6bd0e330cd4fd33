#pragma once
// For tests only: scheduleBlock with the solver's switches set (solver_options.h).

#include <memory>

#include "markup/diagnostics.h"
#include "markup/ir.h"
#include "scheduler/block_scheduler.h"
#include "scheduler/detail/solver_options.h"
#include "scheduler/plan.h"

namespace anima::scheduler::detail {

bool scheduleBlockWith(std::shared_ptr<const markup::Block> block, const BlockContext& context,
                       const SolverOptions& options, BlockPlan& out, markup::Diagnostics& diagnostics);

}  // namespace anima::scheduler::detail
