#include "scheduler/composer.h"

#include <algorithm>
#include <cmath>

namespace anima::scheduler {
namespace {
constexpr double kEps = 1e-9;
}

double Composer::plannedEnd() const {
  double end = ended_end_s_;
  for (size_t i : active_)
    if (started(plans_[i])) end = std::max(end, plans_[i].end_s);
  return end;
}

size_t Composer::forget(double before_s, size_t limit) {
  pruneActive(before_s);
  size_t n = 0;
  const size_t first_active = active_.empty() ? plans_.size() : active_.front();
  while (n < limit && n < first_active && n < plans_.size() && plans_[n].end_s < before_s) ++n;
  if (n == 0) return 0;
  for (size_t k = 0; k < n; ++k)
    if (started(plans_[k])) ended_end_s_ = std::max(ended_end_s_, plans_[k].end_s);
  plans_.erase(plans_.begin(), plans_.begin() + static_cast<std::ptrdiff_t>(n));
  for (size_t& i : active_) i -= n;
  return n;
}

void Composer::pruneActive(double now_s) {
  std::erase_if(active_, [&](size_t i) {
    const BlockPlan& p = plans_[i];
    if (started(p) && p.end_s > now_s + kEps) return false;
    if (started(p)) ended_end_s_ = std::max(ended_end_s_, p.end_s);
    return true;
  });
}

const BlockPlan* Composer::submit(std::shared_ptr<const markup::Block> block, const std::string& file,
                                  double submitted_s, markup::Diagnostics& diagnostics) {
  const markup::Block& b = *block;
  pruneActive(submitted_s);
  double start = submitted_s;
  markup::Composition composition = b.composition;
  if (b.compose_by_priority) {
    bool any_running = false;
    int highest = 0;
    for (size_t i : active_) {
      const BlockPlan& p = plans_[i];
      highest = any_running ? std::max(highest, p.block->priority) : p.block->priority;
      any_running = true;
    }
    composition = !any_running || b.priority == highest ? markup::Composition::Merge
                  : b.priority > highest               ? markup::Composition::Replace
                                                       : markup::Composition::Append;
  }
  for (size_t i : active_) {
    const BlockPlan& p = plans_[i];
    if (p.block->id == b.id && composition != markup::Composition::Replace) {
      diagnostics.report(markup::Severity::Error, markup::BmlWarning::PARSING_FAILURE, {}, file, b.pos,
                         "block id '" + b.id + "' is already used by a pending or running block; block dropped", b.id);
      return nullptr;
    }
  }
  switch (composition) {
    case markup::Composition::Merge: break;
    case markup::Composition::Append: start = std::max(submitted_s, plannedEnd()); break;
    case markup::Composition::Replace:
      for (size_t i : active_) {
        BlockPlan& p = plans_[i];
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
  active_.push_back(plans_.size() - 1);
  return &plans_.back();
}

}  // namespace anima::scheduler
