// The solved times written out as a BlockPlan (scheduler/plan.h), with the sync-point aliases
// the older dialects report.
#include "scheduler/detail/solver_state.h"

#include <algorithm>

namespace anima::scheduler::detail {
namespace {

// Older dialects report the seven gesture points for more types (draft 1.0: face, gaze and
// posture; the Vienna draft: every type). They are aliases of the BML 1.0 points: the stroke
// of a face is its attack peak, of a gaze or posture the moment it is reached.
// The behaviour's points are syncs[first, last); returns how many were inserted there.
size_t addDialectAliases(const markup::Block& block, const markup::Behavior& beh, std::vector<SyncTime>& syncs,
                         size_t first, size_t last) {
  auto find = [&](std::string_view key) -> int {
    for (size_t i = first; i < last; ++i)
      if (syncs[i].key == key) return static_cast<int>(i);
    return -1;
  };
  if (find("stroke") >= 0) return 0;  // already a gesture-like list
  const bool face = beh.type == BehaviorType::FaceLexeme || beh.type == BehaviorType::FaceFacs ||
                    beh.type == BehaviorType::Face;
  const bool held = beh.type == BehaviorType::Gaze || beh.type == BehaviorType::Posture;
  if (!face && !held && block.dialect != markup::BmlDialect::Vienna) return 0;
  const char* anchor = face ? "attackPeak" : held ? "ready" : "start";
  int a = find(anchor);
  if (a < 0) return 0;
  const double t = syncs[a].time_s;
  SyncTime extra[4];
  size_t count = 0;
  for (const char* k : {"ready", "strokeStart", "stroke", "strokeEnd"})
    if (find(k) < 0) extra[count++] = {k, t};
  syncs.insert(syncs.begin() + a + 1, extra, extra + count);
  last += count;
  if (find("relax") < 0) {
    int e = find("end");
    if (e >= 0) {
      syncs.insert(syncs.begin() + e, SyncTime{"relax", syncs[e].time_s});
      ++count;
    }
  }
  return count;
}

}  // namespace

double writePlan(const SolverState& s, const std::vector<double>& t, BlockPlan& out) {
  size_t kept = 0, points = 0;
  for (const BehaviorState& st : s.states)
    if (!st.dropped) ++kept, points += st.key_count;
  // The sync times before the behaviours: the other order leaves a heap that faults more pages
  // back in on large documents (docs/BENCHMARKS.md, allocation order).
  out.syncs.resize(points);
  out.behaviors.resize(kept);
  // Through plain pointers and locals: with push_back the compiler keeps the loop's counters in
  // memory, as the vector's stores might change them.
  PlannedBehavior* pb = out.behaviors.data();
  SyncTime* sync = out.syncs.data();
  const std::string_view* names = s.scratch.keys.data();
  double end = 0.0;
  for (size_t i = 0; i < s.states.size(); ++i) {
    const BehaviorState& st = s.states[i];
    if (st.dropped) continue;
    pb->ir_index = static_cast<int>(i);
    pb->first_sync = static_cast<uint32_t>(sync - out.syncs.data());
    pb->sync_count = st.key_count;
    const int* node = s.scratch.node.data() + st.first_node;
    for (uint32_t k = 0; k < st.key_count; ++k, ++sync) {
      const double time = t[static_cast<size_t>(node[k])];
      sync->key = names[st.first_key + k];
      sync->time_s = time;
      end = std::max(end, time);
    }
    ++pb;
  }
  if (s.block.dialect == markup::BmlDialect::Draft1 || s.block.dialect == markup::BmlDialect::Vienna) {
    // Aliases are inserted behaviour by behaviour, from the last, so earlier ranges stand;
    // then the ranges are renumbered.
    for (size_t j = out.behaviors.size(); j-- > 0;) {
      PlannedBehavior& b = out.behaviors[j];
      b.sync_count += static_cast<uint32_t>(addDialectAliases(s.block, s.block.behaviors[static_cast<size_t>(b.ir_index)],
                                                              out.syncs, b.first_sync, b.first_sync + b.sync_count));
    }
    uint32_t first = 0;
    for (PlannedBehavior& b : out.behaviors) {
      b.first_sync = first;
      first += b.sync_count;
    }
  }
  return end;
}

}  // namespace anima::scheduler::detail
