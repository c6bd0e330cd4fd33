#include "scheduler/block_scheduler.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "scheduler/constraint_graph.h"
#include "scheduler/lexicon.h"

namespace anima::scheduler {
namespace {

using markup::BehaviorType;
using markup::BmlWarning;
using markup::SourcePos;

enum Tier { kSpeechTier = 0, kMotionTier = 1, kHoldTier = 2, kTierCount = 3 };

// Relaxations the soft tiers may spend on retries (a few seconds at worst).
constexpr uint64_t kSoftWorkBudget = 200'000'000;

struct Segment {
  double min_s, default_s, max_s;
  int tier;
};

struct BehaviorState {
  bool dropped = false;
  std::vector<std::string> keys;
  std::vector<Segment> segments;  // between keys[i] and keys[i+1]
  int first_node = 0;
};

// Edge owners: behaviour b internal = 2b, behaviour b's own timing attributes = 2b+1,
// constraint c = 2n+c.
struct Owners {
  int n;
  int internal(int b) const { return 2 * b; }
  int binding(int b) const { return 2 * b + 1; }
  int constraint(int c) const { return 2 * n + c; }
};

int headRepetition(const markup::Behavior& b) {
  double r = b.number("repetition", 1.0);
  if (!std::isfinite(r) || r < 1.0) return 1;
  return static_cast<int>(std::min(r, 1000.0));
}

std::string qualified(const markup::Block& block, const markup::Behavior& b) { return block.id + ":" + b.id; }

// Older dialects report the seven gesture points for more types (draft 1.0: face, gaze and
// posture; the Vienna draft: every type). They are aliases of the BML 1.0 points: the stroke
// of a face is its attack peak, of a gaze or posture the moment it is reached.
void addDialectAliases(const markup::Block& block, const markup::Behavior& beh, std::vector<SyncTime>& syncs,
                       size_t first) {
  if (block.dialect != "draft1" && block.dialect != "vienna") return;
  auto find = [&](std::string_view key) -> int {
    for (size_t i = first; i < syncs.size(); ++i)
      if (syncs[i].key == key) return static_cast<int>(i);
    return -1;
  };
  if (find("stroke") >= 0) return;  // already a gesture-like list
  const bool face = beh.type == BehaviorType::FaceLexeme || beh.type == BehaviorType::FaceFacs ||
                    beh.type == BehaviorType::Face;
  const bool held = beh.type == BehaviorType::Gaze || beh.type == BehaviorType::Posture;
  if (!face && !held && block.dialect != "vienna") return;
  const char* anchor = face ? "attackPeak" : held ? "ready" : "start";
  int a = find(anchor);
  if (a < 0) return;
  const double t = syncs[a].time_s;
  std::vector<SyncTime> extra;
  for (const char* k : {"ready", "strokeStart", "stroke", "strokeEnd"})
    if (find(k) < 0) extra.push_back({k, t});
  syncs.insert(syncs.begin() + a + 1, extra.begin(), extra.end());
  if (find("relax") < 0) {
    int e = find("end");
    if (e >= 0) syncs.insert(syncs.begin() + e, SyncTime{"relax", syncs[e].time_s});
  }
}

class BlockSolver {
 public:
  BlockSolver(std::shared_ptr<const markup::Block> block, const BlockContext& ctx, markup::Diagnostics& diag)
      : block_(std::move(block)), b_(*block_), ctx_(ctx), diag_(diag), owners_{static_cast<int>(b_.behaviors.size())} {}

  bool run(BlockPlan& out);

 private:
  void prepare();
  bool cascade();
  void buildHard(ConstraintGraph& g);
  void addSoft(ConstraintGraph& g);
  bool dropForCycle(const std::vector<int>& owners);
  bool channelConflicts(const std::vector<double>& t);
  int nodeOf(const markup::SyncRef& ref, bool& external_ok, double& external_offset) const;
  int findBehavior(std::string_view id) const {
    auto it = std::lower_bound(index_.begin(), index_.end(), id,
                               [](const std::pair<std::string_view, int>& e, std::string_view k) { return e.first < k; });
    return it == index_.end() || it->first != id ? -1 : it->second;
  }
  int keyIndex(int beh, std::string_view key) const {
    const auto& keys = state_[beh].keys;
    for (size_t i = 0; i < keys.size(); ++i)
      if (keys[i] == key) return static_cast<int>(i);
    return -1;
  }
  void drop(int b, BmlWarning type, markup::Severity severity, SourcePos pos, std::string message) {
    state_[b].dropped = true;
    diag_.report(severity, type, {}, ctx_.file, pos, std::move(message), qualified(b_, b_.behaviors[b]));
  }

  std::shared_ptr<const markup::Block> block_;
  const markup::Block& b_;
  const BlockContext& ctx_;
  markup::Diagnostics& diag_;
  Owners owners_;
  std::vector<BehaviorState> state_;
  std::vector<bool> constraint_dropped_;
  // Behaviour ids (views into the IR, which outlives the solver) sorted for binary search; the
  // first behaviour with an id wins, as in the reader.
  std::vector<std::pair<std::string_view, int>> index_;
  // Node that bare times are relative to: the block start, or for Greta documents (negative
  // start times) a free origin placed as early as every point >= the block start allows, so the
  // block shifts instead of dropping what lies before 0 (bml-1.0.md §7, §12).
  int origin_ = 0;
  bool shiftsToOrigin() const { return b_.dialect == "mindmakers"; }
};

void BlockSolver::prepare() {
  const auto& behs = b_.behaviors;
  state_.resize(behs.size());
  constraint_dropped_.assign(b_.constraints.size(), false);
  index_.reserve(behs.size());
  for (size_t i = 0; i < behs.size(); ++i) index_.emplace_back(behs[i].id, static_cast<int>(i));
  std::stable_sort(index_.begin(), index_.end(), [](const auto& a, const auto& c) { return a.first < c.first; });
  for (size_t i = 0; i < behs.size(); ++i) {
    const auto& beh = behs[i];
    BehaviorState& st = state_[i];
    const LexiconEntry* lex = findLexiconEntry(beh.type, beh.lexeme);
    if (!lex) {
      drop(static_cast<int>(i), BmlWarning::CANNOT_CREATE_BEHAVIOR, markup::Severity::Warning, beh.pos,
           std::string(markup::behaviorTypeName(beh.type)) + " " + beh.id + ": lexeme '" + beh.lexeme +
               "' is not in the lexicon; behaviour dropped");
      continue;
    }
    if (const markup::Param* target = beh.param("target"); target && ctx_.scene && !ctx_.scene->has(target->text)) {
      drop(static_cast<int>(i), BmlWarning::NO_SUCH_TARGET, markup::Severity::Warning, beh.pos,
           beh.id + ": no target named '" + target->text + "' in the scene; behaviour dropped");
      continue;
    }
    if (beh.type == BehaviorType::Speech) {
      SpeechTimes times = ctx_.speech->time(beh);
      std::vector<size_t> order(beh.markers.size());
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t c) { return times.marker_s[a] < times.marker_s[c]; });
      st.keys.push_back("start");
      double prev = 0.0;
      auto speechSegment = [&](double d) {
        d = std::max(0.0, d);
        st.segments.push_back({d * kSpeechMinStretch, d, d * kSpeechMaxStretch, kSpeechTier});
      };
      for (size_t k : order) {
        double t = std::min(times.marker_s[k], times.duration_s);
        speechSegment(t - prev);
        prev = t;
        st.keys.push_back(beh.markers[k].id);
      }
      speechSegment(times.duration_s - prev);
      st.keys.push_back("end");
      continue;
    }
    auto points = markup::defaultSyncPoints(beh.type);
    int reps = beh.type == BehaviorType::Head ? headRepetition(beh) : 1;
    for (size_t p = 0; p < points.size(); ++p) {
      st.keys.emplace_back(points[p]);
      if (points[p] == "stroke")
        for (int r = 1; r < reps; ++r) st.keys.push_back("stroke:" + std::to_string(r));
    }
    // Segments follow the lexicon's phases; head iterations sit inside the stroke.
    for (size_t p = 0; p + 1 < points.size(); ++p) {
      const PhaseSpec& ph = lex->phases[std::min<size_t>(p, static_cast<size_t>(lex->phase_count - 1))];
      double def = ph.default_s;
      if (beh.type == BehaviorType::Wait) {
        def = std::max(0.0, beh.number("duration", beh.number("max-wait", 0.0)));
      }
      int tier = ph.kind == PhaseKind::Hold ? kHoldTier : kMotionTier;
      st.segments.push_back({ph.min_s, def, ph.max_s, tier});
      if (points[p] == "stroke")
        for (int r = 1; r < reps; ++r)
          st.segments.push_back({lex->cycle_s * 0.25, lex->cycle_s, 1e9, kMotionTier});
    }
  }
}

// Drops behaviours whose timing refers to something that does not exist or was dropped, to a
// fixed point. Returns true when anything changed.
bool BlockSolver::cascade() {
  bool any = false;
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t i = 0; i < b_.behaviors.size(); ++i) {
      if (state_[i].dropped) continue;
      const auto& beh = b_.behaviors[i];
      for (const auto& bind : beh.syncs) {
        if (keyIndex(static_cast<int>(i), bind.sync) < 0) {
          drop(static_cast<int>(i), BmlWarning::PARSING_FAILURE, markup::Severity::Error, bind.pos,
               beh.id + " has no sync point '" + bind.sync + "'; behaviour dropped");
          break;
        }
        const auto& ref = bind.ref;
        if (ref.isBlockStart()) {
          if (ref.offset_s < 0 && !shiftsToOrigin()) {
            drop(static_cast<int>(i), BmlWarning::IMPOSSIBLE_TO_SCHEDULE, markup::Severity::Warning, bind.pos,
                 beh.id + ":" + bind.sync + " lies before the block start; behaviour dropped");
            break;
          }
          continue;
        }
        if (!ref.block.empty() && ref.block != b_.id) {
          std::optional<double> t = ctx_.external ? ctx_.external(ref) : std::nullopt;
          if (!t) {
            drop(static_cast<int>(i), BmlWarning::PARSING_FAILURE, markup::Severity::Error, ref.pos,
                 beh.id + " refers to " + ref.block + ":" + ref.behavior + ":" + ref.syncKey() +
                     ", which no known block has; behaviour dropped");
            break;
          }
          if (*t + ref.offset_s < ctx_.block_start_s - 1e-9) {
            drop(static_cast<int>(i), BmlWarning::IMPOSSIBLE_TO_SCHEDULE, markup::Severity::Warning, ref.pos,
                 beh.id + " refers to a time before its block's start; behaviour dropped");
            break;
          }
          continue;
        }
        int target = findBehavior(ref.behavior);
        if (target < 0) {
          drop(static_cast<int>(i), BmlWarning::PARSING_FAILURE, markup::Severity::Error, ref.pos,
               beh.id + " refers to unknown behaviour '" + ref.behavior + "'; behaviour dropped");
          break;
        }
        if (state_[target].dropped) {
          drop(static_cast<int>(i), BmlWarning::IMPOSSIBLE_TO_SCHEDULE, markup::Severity::Warning, ref.pos,
               beh.id + " refers to " + ref.behavior + ", which was dropped; behaviour dropped");
          break;
        }
        if (keyIndex(target, ref.syncKey()) < 0) {
          drop(static_cast<int>(i), BmlWarning::PARSING_FAILURE, markup::Severity::Error, ref.pos,
               beh.id + " refers to " + ref.behavior + ":" + ref.syncKey() + ", which is not a sync point of " +
                   ref.behavior + "; behaviour dropped");
          break;
        }
      }
      if (state_[i].dropped) changed = any = true;
    }
  }
  return any;
}

// Node of a reference, or 0 (block start) with external_offset set for block-start and
// cross-block references. -1 when it cannot be resolved (dropped or unknown).
int BlockSolver::nodeOf(const markup::SyncRef& ref, bool& is_absolute, double& absolute_s) const {
  is_absolute = false;
  absolute_s = 0.0;
  if (ref.isBlockStart()) {
    is_absolute = true;
    return origin_;
  }
  if (!ref.block.empty() && ref.block != b_.id) {
    std::optional<double> t = ctx_.external ? ctx_.external(ref) : std::nullopt;
    if (!t) return -1;
    is_absolute = true;
    absolute_s = *t - ctx_.block_start_s;
    return 0;
  }
  int target = findBehavior(ref.behavior);
  if (target < 0 || state_[target].dropped) return -1;
  int k = keyIndex(target, ref.syncKey());
  if (k < 0) return -1;
  return state_[target].first_node + k;
}

void BlockSolver::buildHard(ConstraintGraph& g) {
  origin_ = 0;
  if (shiftsToOrigin()) {
    origin_ = g.addNode();
    g.addEdge(0, origin_, 0.0, ConstraintGraph::kNoOwner);
  }
  for (size_t i = 0; i < state_.size(); ++i) {
    BehaviorState& st = state_[i];
    if (st.dropped) continue;
    int b = static_cast<int>(i);
    st.first_node = g.nodeCount();
    for (size_t k = 0; k < st.keys.size(); ++k) {
      int node = g.addNode();
      g.addEdge(0, node, 0.0, owners_.internal(b));
    }
    for (size_t k = 0; k < st.segments.size(); ++k) {
      const Segment& s = st.segments[k];
      int from = st.first_node + static_cast<int>(k);
      g.addEdge(from, from + 1, s.min_s, owners_.internal(b));
      if (s.max_s < 1e8) g.addEdge(from + 1, from, -s.max_s, owners_.internal(b));
    }
  }
  for (size_t i = 0; i < state_.size(); ++i) {
    if (state_[i].dropped) continue;
    int b = static_cast<int>(i);
    for (const auto& bind : b_.behaviors[i].syncs) {
      int own = state_[i].first_node + keyIndex(b, bind.sync);
      bool absolute;
      double abs_s;
      int target = nodeOf(bind.ref, absolute, abs_s);
      if (target < 0) continue;  // cascade() has dropped such behaviours
      g.addEquality(own, target, bind.ref.offset_s + abs_s, owners_.binding(b));
    }
  }
  for (size_t c = 0; c < b_.constraints.size(); ++c) {
    if (constraint_dropped_[c]) continue;
    const auto& con = b_.constraints[c];
    struct Term {
      int node;
      double offset;
    };
    auto resolve = [&](const markup::SyncRef& r, Term& out_term) {
      bool absolute;
      double abs_s;
      int n = nodeOf(r, absolute, abs_s);
      if (n < 0) return false;
      out_term = {n, r.offset_s + abs_s};
      return true;
    };
    std::vector<Term> terms;
    for (const auto& t : con.terms) {
      Term term;
      if (resolve(t, term)) terms.push_back(term);
    }
    int owner = owners_.constraint(static_cast<int>(c));
    if (con.kind == markup::ConstraintKind::Synchronize) {
      Term anchor;
      size_t first = 0;
      if (con.has_ref) {
        if (!resolve(con.ref, anchor)) continue;
      } else {
        if (terms.empty()) continue;
        anchor = terms[0];
        first = 1;
      }
      for (size_t k = first; k < terms.size(); ++k)
        g.addEquality(terms[k].node, anchor.node, anchor.offset - terms[k].offset, owner);
    } else {
      Term ref;
      if (!con.has_ref || !resolve(con.ref, ref)) continue;
      for (const Term& t : terms) {
        if (con.kind == markup::ConstraintKind::Before)
          g.addEdge(t.node, ref.node, t.offset - ref.offset, owner);  // t + o <= ref + o_r
        else
          g.addEdge(ref.node, t.node, ref.offset - t.offset, owner);  // t + o >= ref + o_r
      }
    }
  }
}

void BlockSolver::addSoft(ConstraintGraph& g) {
  // Per tier: all segments of the tier at once (the usual case: they fit, one pass over the
  // graph); on a conflict per behaviour, then per segment for the behaviours that conflict. A
  // segment whose default does not fit stays flexible. The retries are bounded by a work budget
  // so that a huge conflicting document still finishes: past it, defaults that do not fit at
  // once are left flexible.
  auto addSegments = [&](size_t i, int tier) {
    const BehaviorState& st = state_[i];
    int count = 0;
    for (size_t k = 0; k < st.segments.size(); ++k) {
      if (st.segments[k].tier != tier) continue;
      int from = st.first_node + static_cast<int>(k);
      g.addEquality(from + 1, from, st.segments[k].default_s, owners_.internal(static_cast<int>(i)));
      ++count;
    }
    return count;
  };
  for (int tier = 0; tier < kTierCount; ++tier) {
    int mark = g.edgeCount();
    for (size_t i = 0; i < state_.size(); ++i)
      if (!state_[i].dropped) addSegments(i, tier);
    if (g.edgeCount() == mark || g.resolveIncremental(mark)) continue;
    g.removeEdgesFrom(mark);
    for (size_t i = 0; i < state_.size(); ++i) {
      const BehaviorState& st = state_[i];
      if (st.dropped || g.work() > kSoftWorkBudget) continue;
      int m = g.edgeCount();
      int count = addSegments(i, tier);
      if (count == 0 || g.resolveIncremental(m)) continue;
      g.removeEdgesFrom(m);
      if (count == 1) continue;
      for (size_t k = 0; k < st.segments.size() && g.work() <= kSoftWorkBudget; ++k) {
        if (st.segments[k].tier != tier) continue;
        int from = st.first_node + static_cast<int>(k);
        int m2 = g.edgeCount();
        g.addEquality(from + 1, from, st.segments[k].default_s, owners_.internal(static_cast<int>(i)));
        if (!g.resolveIncremental(m2)) g.removeEdgesFrom(m2);
      }
    }
  }
}

bool BlockSolver::dropForCycle(const std::vector<int>& owners) {
  const int n = owners_.n;
  int victim = -1;
  // 1. A non-required behaviour whose own timing attributes are on the cycle (latest first).
  for (int o : owners)
    if (o >= 0 && o < 2 * n && (o & 1) && !b_.behaviors[o / 2].required) victim = std::max(victim, o / 2);
  // 2. A non-required behaviour whose phases are on the cycle.
  if (victim < 0)
    for (int o : owners)
      if (o >= 0 && o < 2 * n && !b_.behaviors[o / 2].required) victim = std::max(victim, o / 2);
  if (victim >= 0) {
    drop(victim, BmlWarning::IMPOSSIBLE_TO_SCHEDULE, markup::Severity::Warning, b_.behaviors[victim].pos,
         b_.behaviors[victim].id + ": its timing contradicts other constraints of block " + b_.id +
             "; behaviour dropped");
    return true;
  }
  // 3. A non-required constraint.
  for (int o : owners) {
    if (o >= 2 * n && !b_.constraints[o - 2 * n].required) {
      constraint_dropped_[o - 2 * n] = true;
      diag_.report(markup::Severity::Warning, BmlWarning::IMPOSSIBLE_TO_SCHEDULE, {}, ctx_.file,
                   b_.constraints[o - 2 * n].pos, "constraint cannot be satisfied; constraint dropped", b_.id);
      return true;
    }
  }
  return false;
}

// Two temporary gazes of one character over the same span fight for the eyes: keep the first.
bool BlockSolver::channelConflicts(const std::vector<double>& t) {
  bool any = false;
  for (size_t i = 0; i < state_.size(); ++i) {
    const auto& bi = b_.behaviors[i];
    if (state_[i].dropped || bi.type != BehaviorType::Gaze) continue;
    double si = t[state_[i].first_node], ei = t[state_[i].first_node + state_[i].keys.size() - 1];
    for (size_t j = 0; j < i; ++j) {
      const auto& bj = b_.behaviors[j];
      if (state_[j].dropped || bj.type != BehaviorType::Gaze || bj.character != bi.character) continue;
      double sj = t[state_[j].first_node], ej = t[state_[j].first_node + state_[j].keys.size() - 1];
      if (std::min(ei, ej) - std::max(si, sj) > 1e-6) {
        drop(static_cast<int>(i), BmlWarning::IMPOSSIBLE_TO_SCHEDULE, markup::Severity::Warning, bi.pos,
             bi.id + " overlaps " + bj.id + " on the same channel; " + bi.id + " dropped");
        any = true;
        break;
      }
    }
  }
  return any;
}

bool BlockSolver::run(BlockPlan& out) {
  prepare();
  const size_t limit = b_.behaviors.size() + b_.constraints.size() + 2;
  for (size_t attempt = 0; attempt <= limit; ++attempt) {
    cascade();
    // One graph per thread, reused block after block so its buffers keep their capacity.
    thread_local ConstraintGraph g;
    g.reset();
    buildHard(g);
    if (!g.solve()) {
      if (dropForCycle(g.cycleOwners())) continue;
      diag_.report(markup::Severity::Warning, BmlWarning::IMPOSSIBLE_TO_SCHEDULE, {}, ctx_.file, b_.pos,
                   "block " + b_.id + ": its required behaviours and constraints cannot all be met; block dropped",
                   b_.id);
      return false;
    }
    addSoft(g);
    const std::vector<double>& t = g.times();
    if (channelConflicts(t)) continue;
    out.behaviors.clear();
    out.syncs.clear();
    double end = 0.0;
    for (size_t i = 0; i < state_.size(); ++i) {
      if (state_[i].dropped) continue;
      PlannedBehavior pb;
      pb.ir_index = static_cast<int>(i);
      pb.first_sync = static_cast<uint32_t>(out.syncs.size());
      pb.sync_count = static_cast<uint32_t>(state_[i].keys.size());
      for (size_t k = 0; k < state_[i].keys.size(); ++k) {
        double v = t[state_[i].first_node + k];
        out.syncs.push_back({state_[i].keys[k], v});
        end = std::max(end, v);
      }
      addDialectAliases(b_, b_.behaviors[i], out.syncs, pb.first_sync);
      pb.sync_count = static_cast<uint32_t>(out.syncs.size() - pb.first_sync);
      out.behaviors.push_back(pb);
    }
    out.planned_end_s = end;
    out.solver_work = g.work();
    return true;
  }
  diag_.report(markup::Severity::Warning, BmlWarning::IMPOSSIBLE_TO_SCHEDULE, {}, ctx_.file, b_.pos,
               "block " + b_.id + " could not be scheduled; block dropped", b_.id);
  return false;
}

}  // namespace

std::vector<std::string> syncKeys(const markup::Behavior& behavior, const SpeechTiming& speech) {
  markup::Block block;
  block.behaviors.push_back(behavior);
  auto shared = std::make_shared<const markup::Block>(std::move(block));
  markup::Diagnostics ignored;
  BlockContext ctx;
  ctx.speech = &speech;
  BlockPlan plan;
  if (!scheduleBlock(shared, ctx, plan, ignored) || plan.behaviors.empty()) return {};
  std::vector<std::string> keys;
  for (const auto& s : plan.syncs) keys.push_back(s.key);
  return keys;
}

bool scheduleBlock(std::shared_ptr<const markup::Block> block, const BlockContext& context, BlockPlan& out,
                   markup::Diagnostics& diagnostics) {
  out.block = block;
  BlockSolver solver(block, context, diagnostics);
  return solver.run(out);
}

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
