// Stage one of a block's solve: every behaviour's sync keys in order and the segments between
// them, from the lexicon's phases and the speech timing model (scheduler/lexicon.h).
#include "scheduler/detail/solver_state.h"

#include <algorithm>
#include <numeric>

#include "markup/sync_ref.h"
#include "scheduler/lexicon.h"

namespace anima::scheduler::detail {
namespace {

// "stroke:1" ... "stroke:999": head iterations (markup::strokeCycles), built once so that keys
// are views and no block allocates them.
std::string_view iterationKey(int r) {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k(markup::kMaxStrokeCycles);
    for (int i = 1; i < markup::kMaxStrokeCycles; ++i) k[static_cast<size_t>(i)] = "stroke:" + std::to_string(i);
    return k;
  }();
  return keys[static_cast<size_t>(r)];
}

// Where "stroke" is among a head's default points (only a head has iterations): found once.
size_t headStroke() {
  static const size_t stroke = [] {
    const auto points = markup::defaultSyncPoints(BehaviorType::Head);
    size_t p = 0;
    while (p < points.size() && !sameName(points[p], "stroke")) ++p;
    return p;
  }();
  return stroke;
}

// The segment of phase p of a lexicon entry (the last phase stands for any further ones).
Segment phaseSegment(const LexiconEntry& lex, size_t p) {
  const PhaseSpec& ph = lex.phases[std::min(p, static_cast<size_t>(lex.phase_count - 1))];
  return {ph.min_s, ph.default_s, ph.max_s, ph.kind == PhaseKind::Hold ? kHoldTier : kMotionTier, -1};
}

// A lexicon entry's segments between its type's default points, as layOutSegments() makes them for a
// behaviour without head iterations or a wait duration, and how many fall in each tier: made
// once per entry, copied per behaviour.
struct EntrySegments {
  static constexpr size_t kMax = 8;
  Segment segments[kMax];
  size_t count = 0;
  uint32_t tier_count[kTierCount] = {};
};

const EntrySegments& entrySegments(const LexiconEntry& lex) {
  static const std::vector<EntrySegments> table = [] {
    const auto entries = lexiconEntries();
    std::vector<EntrySegments> t(entries.size());
    for (size_t i = 0; i < entries.size(); ++i) {
      const LexiconEntry& e = entries[i];
      EntrySegments& out = t[i];
      // A type with more points than kMax + 1 has no template (count 0): layOutSegments() makes its
      // segments one by one.
      const size_t count = markup::defaultSyncPoints(e.type).size() - 1;
      if (count > EntrySegments::kMax) continue;
      out.count = count;
      for (size_t p = 0; p < out.count; ++p) {
        out.segments[p] = phaseSegment(e, p);
        ++out.tier_count[out.segments[p].tier];
      }
    }
    return t;
  }();
  return table[static_cast<size_t>(&lex - lexiconEntries().data())];
}

}  // namespace

void layOutSegments(SolverState& s) {
  const auto& behs = s.block.behaviors;
  s.states.assign(behs.size(), {});
  s.scratch.keys.clear();
  s.scratch.segments.clear();
  s.scratch.constraint_dropped.assign(s.block.constraints.size(), 0);
  // Behaviour ids (views into the IR, which outlives the solver) sorted for binary search when
  // the block is large (s.findBehavior() scans a small one); the first behaviour with an id
  // wins, as in the reader.
  constexpr size_t kIndexFrom = 16;
  s.scratch.index.clear();
  if (behs.size() >= kIndexFrom) {
    for (size_t i = 0; i < behs.size(); ++i) s.scratch.index.emplace_back(behs[i].id, static_cast<int>(i));
    std::sort(s.scratch.index.begin(), s.scratch.index.end());  // (id, index): ties keep document order
  }
  BehaviorState* current = nullptr;
  auto segment = [&](double min_s, double default_s, double max_s, int tier) {
    s.scratch.segments.push_back({min_s, default_s, max_s, tier, -1});
    ++current->tier_segments[tier];
  };
  size_t binding_count = 0;
  for (size_t i = 0; i < behs.size(); ++i) {
    s.states[i].first_binding = static_cast<uint32_t>(binding_count);
    binding_count += behs[i].syncs.size();
  }
  s.scratch.bindings.resize(binding_count);
  for (size_t i = 0; i < behs.size(); ++i) {
    const auto& beh = behs[i];
    BehaviorState& st = s.states[i];
    current = &st;
    st.first_key = static_cast<uint32_t>(s.scratch.keys.size());
    st.first_segment = static_cast<uint32_t>(s.scratch.segments.size());
    const LexiconEntry* lex = findLexiconEntry(beh.type, beh.lexeme);
    if (!lex) {
      s.drop(static_cast<int>(i), BmlWarning::CANNOT_CREATE_BEHAVIOR, markup::Severity::Warning, beh.pos,
             std::string(markup::behaviorTypeName(beh.type)) + " " + beh.id + ": lexeme '" + beh.lexeme +
                 "' is not in the lexicon; behaviour dropped");
      continue;
    }
    if (const markup::Param* target = beh.param("target"); target && s.ctx.scene && !s.ctx.scene->has(target->text)) {
      s.drop(static_cast<int>(i), BmlWarning::NO_SUCH_TARGET, markup::Severity::Warning, beh.pos,
             beh.id + ": no target named '" + target->text + "' in the scene; behaviour dropped");
      continue;
    }
    if (beh.type == BehaviorType::Speech) {
      SpeechTimes& times = s.scratch.speech;
      s.ctx.speech->time(beh, times);
      auto& order = s.scratch.order;
      order.resize(beh.markers.size());
      std::iota(order.begin(), order.end(), 0);
      // Markers usually come in time order already.
      if (!std::is_sorted(times.marker_s.begin(), times.marker_s.end()))
        std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t c) { return times.marker_s[a] < times.marker_s[c]; });
      s.scratch.keys.push_back("start");
      double prev = 0.0;
      auto speechSegment = [&](double d) {
        d = std::max(0.0, d);
        segment(d * kSpeechMinStretch, d, d * kSpeechMaxStretch, kSpeechTier);
      };
      for (size_t k : order) {
        double t = std::min(times.marker_s[k], times.duration_s);
        speechSegment(t - prev);
        prev = t;
        s.scratch.keys.push_back(beh.markers[k].id);
      }
      speechSegment(times.duration_s - prev);
      s.scratch.keys.push_back("end");
      st.key_count = static_cast<uint32_t>(s.scratch.keys.size()) - st.first_key;
      continue;
    }
    auto points = markup::defaultSyncPoints(beh.type);
    const int reps = markup::strokeCycles(beh);
    // Head iterations follow the stroke, among the keys and among the segments.
    const size_t stroke = reps > 1 ? headStroke() : points.size();
    s.scratch.keys.insert(s.scratch.keys.end(), points.begin(), points.begin() + std::min(stroke + 1, points.size()));
    for (int r = 1; r < reps && stroke < points.size(); ++r) s.scratch.keys.push_back(iterationKey(r));
    if (stroke < points.size()) s.scratch.keys.insert(s.scratch.keys.end(), points.begin() + stroke + 1, points.end());
    st.key_count = static_cast<uint32_t>(s.scratch.keys.size()) - st.first_key;
    // Segments follow the lexicon's phases; head iterations sit inside the stroke.
    if (const EntrySegments& from = entrySegments(*lex);
        stroke == points.size() && beh.type != BehaviorType::Wait && from.count + 1 == points.size()) {
      s.scratch.segments.insert(s.scratch.segments.end(), from.segments, from.segments + from.count);
      for (int tier = 0; tier < kTierCount; ++tier) st.tier_segments[tier] = from.tier_count[tier];
      continue;
    }
    const double wait = beh.type == BehaviorType::Wait ? std::max(0.0, beh.number("duration", beh.number("max-wait", 0.0))) : 0.0;
    for (size_t p = 0; p + 1 < points.size(); ++p) {
      const Segment phase = phaseSegment(*lex, p);
      segment(phase.min_s, beh.type == BehaviorType::Wait ? wait : phase.default_s, phase.max_s, phase.tier);
      if (p == stroke)
        for (int r = 1; r < reps; ++r) segment(lex->cycle_s * 0.25, lex->cycle_s, 1e9, kMotionTier);
    }
  }
}

}  // namespace anima::scheduler::detail
