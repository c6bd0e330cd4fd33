#pragma once
// Private to markup/: SMIL-style time bases for the FML and MPML readers (`seq`/`par` trees).
//
// A time base is a "frontier": the set of points whose latest time is where the next item
// starts (the ends of a `par`'s children, or the block start). An item placed on a frontier of
// one point is linked to it (a SyncBinding, start == point + offset); on a frontier of several
// points it gets one After constraint per point and the scheduler's earliest placement puts it
// at their maximum. A frontier wider than kMaxFrontier is first joined by a zero-length `wait`
// behaviour, so the number of constraints stays linear in the document size.

#include <string>
#include <vector>

#include "markup/ir.h"

namespace anima::markup::detail {

inline constexpr size_t kMaxFrontier = 16;

using Frontier = std::vector<SyncRef>;

inline SyncRef blockStartRef(double offset_s) {
  SyncRef r;
  r.offset_s = offset_s;
  return r;
}

inline SyncRef pointRef(const std::string& behavior, const std::string& sync, double offset_s = 0.0) {
  SyncRef r;
  r.behavior = behavior;
  r.sync = sync;
  r.offset_s = offset_s;
  return r;
}

inline bool samePoint(const SyncRef& a, const SyncRef& b) {
  return a.behavior == b.behavior && a.sync == b.sync && a.iteration == b.iteration;
}

inline Frontier shifted(const Frontier& f, double offset_s) {
  Frontier out = f;
  for (auto& r : out) r.offset_s += offset_s;
  return out;
}

// Union; for the same point keeps the larger offset.
inline void mergeInto(Frontier& into, const Frontier& from) {
  for (const auto& r : from) {
    bool found = false;
    for (auto& q : into) {
      if (samePoint(q, r)) {
        if (r.offset_s > q.offset_s) q.offset_s = r.offset_s;
        found = true;
        break;
      }
    }
    if (!found) into.push_back(r);
  }
}

// Binds `sync` of behaviour b (not yet in the block) to the frontier plus offset_s.
inline void anchorAt(Behavior& b, const std::string& sync, const Frontier& f, double offset_s,
                     Block& block) {
  if (f.size() == 1) {
    SyncBinding binding;
    binding.sync = sync;
    binding.ref = f.front();
    binding.ref.offset_s += offset_s;
    binding.pos = b.pos;
    b.syncs.push_back(std::move(binding));
    return;
  }
  for (const auto& r : f) {
    Constraint c;
    c.kind = ConstraintKind::After;
    c.has_ref = true;
    c.ref = r;
    c.ref.offset_s += offset_s;
    c.terms.push_back(pointRef(b.id, sync));
    c.pos = b.pos;
    block.constraints.push_back(std::move(c));
  }
}

// own:sync == own:from + offset_s (e.g. end = start + 1.5).
inline void bindOwn(Behavior& b, const std::string& sync, const std::string& from, double offset_s) {
  SyncBinding binding;
  binding.sync = sync;
  binding.ref = pointRef(b.id, from, offset_s);
  binding.pos = b.pos;
  b.syncs.push_back(std::move(binding));
}

// b:sync == ref.
inline void bindTo(Behavior& b, const std::string& sync, const SyncRef& ref) {
  SyncBinding binding;
  binding.sync = sync;
  binding.ref = ref;
  binding.pos = b.pos;
  b.syncs.push_back(std::move(binding));
}

// Returns a frontier of at most kMaxFrontier points, joining a wider one with a zero-length
// wait behaviour named join_id (appended to the block).
inline Frontier joined(const Frontier& f, const std::string& join_id, SourcePos pos, Block& block) {
  if (f.size() <= kMaxFrontier) return f;
  Behavior w;
  w.id = join_id;
  w.type = BehaviorType::Wait;
  w.pos = pos;
  anchorAt(w, "start", f, 0.0, block);
  bindOwn(w, "end", "start", 0.0);
  block.behaviors.push_back(std::move(w));
  return Frontier{pointRef(join_id, "end")};
}

}  // namespace anima::markup::detail
