// Phase defaults as soft equalities, kept tier by tier (speech, motion phases, holds) where they fit.
#include "scheduler/detail/solver_state.h"

namespace anima::scheduler::detail {

// Each tier's soft equalities are one run of edge ids (every other id: an equality is two
// edges), in behaviour and segment order: the runs are laid out from the behaviours' segment
// counts per tier, then filled by buildHard() in its pass over the segments (next: each
// tier's next id).
void layOutSoft(SolverState& s, ConstraintGraph& g, int (&next)[kTierCount]) {
  int count[kTierCount] = {};
  for (const BehaviorState& st : s.states)
    if (!st.dropped)
      for (int tier = 0; tier < kTierCount; ++tier) count[tier] += static_cast<int>(st.tier_segments[tier]);
  int edge = g.addSoftEqualities(count[kSpeechTier] + count[kMotionTier] + count[kHoldTier]);
  for (int tier = 0; tier < kTierCount; ++tier) {
    s.tier_first_edge[tier] = next[tier] = edge;
    edge += 2 * count[tier];
    s.tier_end_edge[tier] = edge;
  }
}

void addSoft(SolverState& s, ConstraintGraph& g, int first_tier) {
  // Per tier: all segments of the tier at once (the usual case: they fit, one pass over the
  // graph); on a conflict per behaviour, then per segment for the behaviours that conflict. A
  // segment whose default does not fit stays flexible. The outcome is the one of trying each
  // segment alone in order (a set that fits as a whole fits one by one); the grouping only
  // saves work. The retries are bounded by a work budget so that a huge conflicting document
  // still finishes: past it, defaults that do not fit at once are left flexible.
  // Segments that mayFit() rules out are skipped: they would fail alone, so also after the
  // segments accepted before them. The outcome is unchanged and a tier is usually tried once.
  std::vector<int>& soft = s.scratch.soft;
  auto collect = [&](size_t i, int tier) {
    for (const Segment& seg : s.segments(static_cast<int>(i)))
      if (seg.tier == tier && g.mayFit(seg.soft_edge)) soft.push_back(seg.soft_edge);
  };
  for (int tier = first_tier; tier < kTierCount; ++tier) {
    soft.clear();
    g.appendMayFit(s.tier_first_edge[tier], s.tier_end_edge[tier], soft);
    // The last tier, kept whole, asks mayFit() nothing more: its groups are not recorded. Not
    // kept, it joined no group either, and the retries below record theirs.
    const auto groups = tier == kTierCount - 1 ? ConstraintGraph::Groups::kSkip : ConstraintGraph::Groups::kRecord;
    if (soft.empty() || g.enable(soft, false, groups)) continue;
    for (size_t i = 0; i < s.states.size(); ++i) {
      if (s.states[i].dropped || g.work() > kSoftWorkBudget) continue;
      soft.clear();
      collect(i, tier);
      if (soft.empty() || g.enable(soft) || soft.size() == 1) continue;
      for (const Segment& seg : s.segments(static_cast<int>(i))) {
        if (g.work() > kSoftWorkBudget) break;
        if (seg.tier != tier || !g.mayFit(seg.soft_edge)) continue;
        g.enable(std::span<const int>(&seg.soft_edge, 1));
      }
    }
  }
}

}  // namespace anima::scheduler::detail
