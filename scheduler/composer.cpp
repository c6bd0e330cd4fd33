#include "scheduler/composer.h"

#include <algorithm>
#include <cmath>

namespace anima::scheduler {
namespace {
constexpr double kEps = 1e-9;
}

double Composer::plannedEnd() const {
  double end = 0.0;
  for (const auto& p : plans_)
    if (started(p)) end = std::max(end, p.end_s);
  return end;
}

const BlockPlan* Composer::submit(std::shared_ptr<const markup::Block> block, const std::string& file,
                                  double submitted_s, markup::Diagnostics& diagnostics) {
  const markup::Block& b = *block;
  double start = submitted_s;
  markup::Composition composition = b.composition;
  if (b.compose_by_priority) {
    bool any_running = false;
    int highest = 0;
    for (const auto& p : plans_) {
      if (!started(p) || p.end_s <= submitted_s + kEps) continue;
      highest = any_running ? std::max(highest, p.block->priority) : p.block->priority;
      any_running = true;
    }
    composition = !any_running || b.priority == highest ? markup::Composition::Merge
                  : b.priority > highest               ? markup::Composition::Replace
                                                       : markup::Composition::Append;
  }
  for (const auto& p : plans_) {
    bool active = started(p) && p.end_s > submitted_s + kEps;
    if (active && p.block->id == b.id && composition != markup::Composition::Replace) {
      diagnostics.report(markup::Severity::Error, markup::BmlWarning::PARSING_FAILURE, {}, file, b.pos,
                         "block id '" + b.id + "' is already used by a pending or running block; block dropped", b.id);
      return nullptr;
    }
  }
  switch (composition) {
    case markup::Composition::Merge: break;
    case markup::Composition::Append: start = std::max(submitted_s, plannedEnd()); break;
    case markup::Composition::Replace:
      for (auto& p : plans_) {
        if (!started(p) || p.end_s <= submitted_s + kEps) continue;
        p.revoked = p.start_s > submitted_s + kEps;  // planned but not started: it never will
        p.end_s = submitted_s;
        p.status = BlockStatus::Interrupted;
      }
      break;
  }

  BlockPlan plan;
  plan.file = file;
  plan.sequence = sequence_++;
  plan.composition = composition;
  plan.submitted_s = submitted_s;
  plan.start_s = start;
  BlockContext ctx;
  ctx.speech = &speech_;
  ctx.scene = &scene_;
  ctx.file = file;
  ctx.block_start_s = start;
  ctx.external = [this](const markup::SyncRef& ref) -> std::optional<double> {
    for (auto it = plans_.rbegin(); it != plans_.rend(); ++it) {
      if (it->block->id != ref.block) continue;
      double t = it->timeOf(ref.behavior, ref.syncKey());
      if (std::isnan(t)) return std::nullopt;
      return it->start_s + t;
    }
    return std::nullopt;
  };
  if (!scheduleBlock(block, ctx, plan, diagnostics)) return nullptr;
  plan.end_s = start + plan.planned_end_s;
  plan.status = BlockStatus::Done;
  plans_.push_back(std::move(plan));
  return &plans_.back();
}

}  // namespace anima::scheduler
