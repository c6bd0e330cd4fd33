#pragma once
// `anima schedule` output: {"anima":"schedule/1","blocks":[...],"diagnostics":[...]} (DESIGN.md).

#include <string>

#include "realizer/session.h"

namespace anima::realizer {

// The session's plan and diagnostics as schedule/1 JSON (pretty-printed, trailing newline).
std::string scheduleJson(const Session& session);
// One block's object of that "blocks" array, on one line.
std::string blockPlanJson(const scheduler::BlockPlan& plan);

}  // namespace anima::realizer
