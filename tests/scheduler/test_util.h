// Shared helpers for the scheduler tests: blocks made by hand, scheduled with the text speech
// model and the default scene.
#pragma once

#include <memory>
#include <string>

#include "markup/diagnostics.h"
#include "markup/ir.h"
#include "scheduler/block_scheduler.h"
#include "scheduler/plan.h"
#include "scheduler/scene.h"
#include "scheduler/speech_timing.h"

namespace anima::scheduler::test {

inline markup::SyncRef blockAt(double t) {
  markup::SyncRef r;
  r.offset_s = t;
  return r;
}
inline markup::SyncRef ref(const std::string& beh, const std::string& sync, double offset = 0) {
  markup::SyncRef r;
  r.behavior = beh;
  r.sync = sync;
  r.offset_s = offset;
  return r;
}
inline markup::Behavior behavior(const std::string& id, markup::BehaviorType type, const std::string& lexeme = "") {
  markup::Behavior b;
  b.id = id;
  b.type = type;
  b.lexeme = lexeme;
  return b;
}
inline void bind(markup::Behavior& b, const std::string& sync, markup::SyncRef r) { b.syncs.push_back({sync, r, {}}); }

struct Solved {
  bool ok = false;
  scheduler::BlockPlan plan;
  markup::Diagnostics diags;
  double at(const std::string& beh, const std::string& key) const { return plan.timeOf(beh, key); }
};

inline Solved solve(markup::Block block) {
  static scheduler::TextSpeechModel speech;
  static scheduler::Scene scene = scheduler::defaultScene();
  block.id = "bml1";
  Solved s;
  scheduler::BlockContext ctx;
  ctx.speech = &speech;
  ctx.scene = &scene;
  ctx.file = "t.bml";
  s.ok = scheduler::scheduleBlock(std::make_shared<const markup::Block>(std::move(block)), ctx, s.plan, s.diags);
  return s;
}

}  // namespace anima::scheduler::test
