// Bellman-Ford longest paths over difference constraints, relaxing in passes over the nodes in
// index order (Yen 1970); positive-cycle detection by pass count (more than |V| passes) and,
// earlier, by loops in the predecessor graph (Tarjan 1981).
#include "scheduler/constraint_graph.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace anima::scheduler {
namespace {
constexpr double kEps = 1e-9;
constexpr double kUnset = -std::numeric_limits<double>::infinity();
constexpr double kUnbounded = std::numeric_limits<double>::infinity();
}  // namespace

void ConstraintGraph::reset() {
  nodes_ = 0;
  work_ = 0;
  edges_.clear();
  nodes_v_.clear();
  latest_.clear();
  dist_.clear();
  pred_edge_.clear();
  raise_state_.clear();
  unbounded_.clear();
  cycle_owners_.clear();
  addNode();
}

int ConstraintGraph::addNodes(int count, int owner) {
  const int first = nodes_;
  nodes_v_.insert(nodes_v_.end(), static_cast<size_t>(count), Node{-1, -1, -1, -1, owner, -1, 0.0});
  nodes_ += count;
  latest_.insert(latest_.end(), static_cast<size_t>(count), std::numeric_limits<double>::infinity());
  const size_t words = static_cast<size_t>((nodes_ + 63) >> 6);
  if (pass_.size() < words) {
    pass_.resize(words, 0);
    next_pass_.resize(words, 0);
  }
  return first;
}

bool ConstraintGraph::predecessorsLoop(int node, int max_steps, uint64_t& work) const {
  const int* const pred = pred_edge_.data();
  const Edge* const edges = edges_.data();
  int v = node;
  for (int i = 0; i <= max_steps; ++i) {
    ++work;
    const int pe = pred[v];
    if (pe == kFromStart) {
      v = 0;
    } else {
      if (pe < 0) return false;
      v = edges[pe].from;
    }
    if (v == node) return true;
  }
  return false;
}

// The next pass's queue becomes the current one.
void ConstraintGraph::nextPass() {
  std::swap(pass_, next_pass_);
  pass_lo_ = next_lo_;
  pass_hi_ = next_hi_;
  next_lo_ = static_cast<int>(next_pass_.size());
  next_hi_ = -1;
}

void ConstraintGraph::clearQueues() {
  for (int w = pass_lo_; w <= pass_hi_; ++w) pass_[static_cast<size_t>(w)] = 0;
  for (int w = next_lo_; w <= next_hi_; ++w) next_pass_[static_cast<size_t>(w)] = 0;
  pass_lo_ = next_lo_ = static_cast<int>(pass_.size());
  pass_hi_ = next_hi_ = -1;
}

bool ConstraintGraph::solve() {
  const size_t n = static_cast<size_t>(nodes_);
  dist_.resize(n);
  pred_edge_.resize(n);
  raise_state_.resize(n);
  clearQueues();
  // The bounds t >= t[0] as if node 0 had been scanned first: each bounded node is at 0 and
  // waits in the first pass. That start is not counted as a raise: a point raised once more
  // by its own chain is not suspect. Most nodes are bounded: set all, then undo the others.
  std::fill(dist_.begin(), dist_.end(), 0.0);
  std::fill(pred_edge_.begin(), pred_edge_.end(), kFromStart);
  std::fill(raise_state_.begin(), raise_state_.end(), 1);
  const size_t words = (n + 63) >> 6;
  std::fill(pass_.begin(), pass_.begin() + static_cast<std::ptrdiff_t>(words), ~uint64_t{0});
  if ((n & 63) != 0) pass_[words - 1] = (uint64_t{1} << (n & 63)) - 1;
  for (int v : unbounded_) {
    dist_[static_cast<size_t>(v)] = kUnset;
    pred_edge_[static_cast<size_t>(v)] = -1;
    raise_state_[static_cast<size_t>(v)] = 0;
    pass_[static_cast<size_t>(v >> 6)] &= ~(uint64_t{1} << (v & 63));
  }
  dist_[0] = 0.0;
  raise_state_[0] = 1;
  pass_[0] |= 1;
  pass_lo_ = 0;
  pass_hi_ = static_cast<int>(words) - 1;
  watched_ = -1;
  bool ok = run(false, true);
  // Raised nodes were counted; reset them for the next run.
  std::fill(raise_state_.begin(), raise_state_.end(), 0);
  if (!ok) return false;
  computeLatest();
  // Nodes nothing reaches are unconstrained: place them at the block start. Only an unbounded
  // node can be unreached.
  for (int v : unbounded_)
    if (dist_[static_cast<size_t>(v)] == kUnset) dist_[static_cast<size_t>(v)] = 0.0;
  return true;
}

// Latest times: shortest paths to node 0 over the reversed hard edges (t[to] >= t[from] + w
// gives t[from] <= t[to] - w), in passes over the nodes in decreasing index order, the mirror of
// run(). The hard system is feasible here, so this settles; should it not within |V| passes, no
// node is bounded and the tests of mayFit() and run() simply never fire.
void ConstraintGraph::computeLatest() {
  std::fill(latest_.begin(), latest_.end(), kUnbounded);
  latest_[0] = 0.0;
  clearQueues();
  push(pass_, pass_lo_, pass_hi_, 0);
  for (int pass = 0; pass_lo_ <= pass_hi_; ++pass) {
    if (pass > nodes_) {
      clearQueues();
      std::fill(latest_.begin(), latest_.end(), kUnbounded);
      return;
    }
    for (int w = pass_hi_; w >= pass_lo_; --w) {
      uint64_t& word = pass_[static_cast<size_t>(w)];
      while (word != 0) {
        const int b = w * 64 + 63 - std::countl_zero(word);
        word &= ~(uint64_t{1} << (b & 63));
        const double lb = latest_[static_cast<size_t>(b)];
        for (int e = nodes_v_[static_cast<size_t>(b)].in_head; e >= 0; e = edges_[static_cast<size_t>(e)].next_in) {
          ++work_;
          const int a = edges_[static_cast<size_t>(e)].from;
          const double cand = lb - edges_[static_cast<size_t>(e)].weight;
          if (cand >= latest_[static_cast<size_t>(a)] - kEps) continue;
          latest_[static_cast<size_t>(a)] = cand;
          if (queued(a)) continue;
          if (a < b)
            push(pass_, pass_lo_, pass_hi_, a);
          else
            push(next_pass_, next_lo_, next_hi_, a);
        }
      }
    }
    nextPass();
  }
  pass_lo_ = static_cast<int>(pass_.size());
  pass_hi_ = -1;
}

int ConstraintGraph::find(int node, double& offset) {
  // The root and node's offset to it, summed up the path; then every node on the path is
  // hung directly below the root with its own offset to it (full compression), so the next
  // find from any of them is one step. A root, or a node right below one, has nothing to hang.
  Node* const nodes = nodes_v_.data();
  const int parent = nodes[node].group;
  if (parent < 0) {
    offset = 0.0;
    return node;
  }
  double sum = 0.0 + nodes[node].group_off;  // 0.0 + : as the sum of a longer path starts
  int root = parent;
  while (nodes[root].group >= 0) {
    sum += nodes[root].group_off;
    root = nodes[root].group;
  }
  offset = sum;
  if (root == parent) return root;
  for (int v = node; v != root;) {
    Node& n = nodes[v];
    const int next = n.group;
    const double own = n.group_off;
    n.group = root;
    n.group_off = sum;
    sum -= own;
    v = next;
  }
  return root;
}

void ConstraintGraph::unite(int a, int b, double offset_s) {
  double oa = 0.0, ob = 0.0;  // t[a] - t[root a], t[b] - t[root b]
  const int ra = find(a, oa), rb = find(b, ob);
  if (ra == rb) return;
  // t[ra] = t[a] - oa = t[b] + offset - oa = t[rb] + ob + offset - oa.
  nodes_v_[static_cast<size_t>(ra)].group = rb;
  nodes_v_[static_cast<size_t>(ra)].group_off = ob + offset_s - oa;
}

bool ConstraintGraph::mayFit(int soft_edge) {
  // Edge soft_edge is b->a with weight offset, for t[a] == t[b] + offset; the next edge is a->b.
  const Edge* const e = &edges_[static_cast<size_t>(soft_edge)];
  const int a = e[0].to, b = e[0].from;
  // The latest-time test first: it reads four numbers, where the groups' test walks to roots.
  const double* const dist = dist_.data();
  const double* const latest = latest_.data();
  if (dist[b] + e[0].weight > latest[a] + kEps || dist[a] + e[1].weight > latest[b] + kEps) return false;
  double oa = 0.0, ob = 0.0;
  return !(find(a, oa) == find(b, ob) && std::abs(oa - ob - e[0].weight) > kEps);
}

void ConstraintGraph::appendMayFit(int first, int end, std::vector<int>& out) {
  for (int e = first; e < end; e += 2)
    if (mayFit(e)) out.push_back(e);
}

void ConstraintGraph::link(std::span<const int> soft_equalities) {
  for (int first : soft_equalities)
    for (int e = first; e < first + 2; ++e) {
      Edge& edge = edges_[static_cast<size_t>(e)];
      Node& source = nodes_v_[static_cast<size_t>(edge.from)];
      edge.next = source.soft_head;
      source.soft_head = e;
    }
}

// Each edge was pushed onto its source's soft list, so pop in reverse.
void ConstraintGraph::unlink(std::span<const int> soft_equalities) {
  for (auto it = soft_equalities.rbegin(); it != soft_equalities.rend(); ++it)
    for (int e = *it + 1; e >= *it; --e) {
      Edge& edge = edges_[static_cast<size_t>(e)];
      nodes_v_[static_cast<size_t>(edge.from)].soft_head = edge.next;
      edge.next = -1;
    }
}

bool ConstraintGraph::solveWith(std::span<const int> soft_equalities) {
  link(soft_equalities);
  if (!solve()) {
    unlink(soft_equalities);
    return false;
  }
  for (int first : soft_equalities)
    unite(edges_[static_cast<size_t>(first)].to, edges_[static_cast<size_t>(first)].from,
          edges_[static_cast<size_t>(first)].weight);
  return true;
}

bool ConstraintGraph::enable(std::span<const int> soft_equalities, bool want_cycle) {
  dist_.resize(static_cast<size_t>(nodes_), 0.0);
  pred_edge_.resize(static_cast<size_t>(nodes_), -1);
  raise_state_.resize(static_cast<size_t>(nodes_));
  // Most added constraints already hold in the current solution: nothing to do. Each edge is
  // linked (as link() does) and tested in one go; a source already queued is a seed already.
  int seeds = 0, seed = -1;
  Edge* const edges = edges_.data();
  Node* const nodes = nodes_v_.data();
  const double* const dist = dist_.data();
  int* const state = raise_state_.data();
  for (int first : soft_equalities)
    for (int e = first; e < first + 2; ++e) {
      Edge& edge = edges[e];
      const int from = edge.from;
      edge.next = nodes[from].soft_head;
      nodes[from].soft_head = e;
      if (dist[from] + edge.weight > dist[edge.to] + kEps && state[from] == 0) {
        push(pass_, pass_lo_, pass_hi_, from);
        state[from] = 1;
        ++seeds;
        seed = from;
      }
    }
  bool ok = true;
  // A small graph is copied whole before the run, which costs less than logging each raise;
  // a large one logs the raises, so that an enable costs what it raises, not the graph's size.
  const bool copy = nodes_ <= kCopyNodes;
  if (seeds > 0) {
    // One equality with one side violated: every raise descends from that side's target, so a
    // raise of the violated edge's source closes a positive cycle at once.
    watched_ = soft_equalities.size() == 1 && seeds == 1 ? seed : -1;
    if (copy) {
      saved_dist_.assign(dist_.begin(), dist_.end());
      saved_pred_.assign(pred_edge_.begin(), pred_edge_.end());
      ok = run(false, want_cycle);
      std::fill(raise_state_.begin(), raise_state_.end(), 0);
    } else {
      undo_.clear();
      ok = run(true, want_cycle);
      // Every raised node is in the undo log: reset its count there, or over all nodes when
      // that is shorter.
      if (undo_.size() * 4 < static_cast<size_t>(nodes_))
        for (const Undo& u : undo_) raise_state_[static_cast<size_t>(u.node)] = 0;
      else
        std::fill(raise_state_.begin(), raise_state_.end(), 0);
    }
  }
  if (ok) {
    for (int first : soft_equalities) unite(edges_[static_cast<size_t>(first)].to, edges_[static_cast<size_t>(first)].from, edges_[static_cast<size_t>(first)].weight);
    return true;
  }
  clearQueues();
  if (copy) {
    std::copy(saved_dist_.begin(), saved_dist_.end(), dist_.begin());
    std::copy(saved_pred_.begin(), saved_pred_.end(), pred_edge_.begin());
  } else {
    for (auto it = undo_.rbegin(); it != undo_.rend(); ++it) {
      dist_[static_cast<size_t>(it->node)] = it->dist;
      pred_edge_[static_cast<size_t>(it->node)] = it->pred;
    }
  }
  unlink(soft_equalities);
  return false;
}

// Relaxation in passes over the nodes in index order (Yen 1970): nodes are created in document
// order and most edges point forward, so a chain of behaviours settles in one pass where a FIFO
// queue needs one pass per link. A node raised behind the current one waits for the next pass;
// more than |V| passes, or a loop in the predecessor graph (Tarjan 1981), is a positive cycle.
bool ConstraintGraph::run(bool record_undo, bool want_cycle) {
  if (record_undo) return want_cycle ? runIn<true, true>() : runIn<true, false>();
  return want_cycle ? runIn<false, true>() : runIn<false, false>();
}

// The loop works on local copies of the arrays, queue bounds and work count, written back
// before anything else reads them.
template <bool kRecordUndo, bool kWantCycle>
bool ConstraintGraph::runIn() {
  cycle_owners_.clear();
  const Edge* const edges = edges_.data();
  const Node* const nodes = nodes_v_.data();
  double* const dist = dist_.data();
  int* const pred = pred_edge_.data();
  int* const state = raise_state_.data();
  const double* const latest = latest_.data();
  const int n = nodes_, watched = watched_, words = static_cast<int>(pass_.size());
  const int short_walk = std::min(n, 64);
  uint64_t work = work_;
  int lo = pass_lo_, hi = pass_hi_, next_lo = next_lo_, next_hi = next_hi_;
  auto stop = [&](int node) {
    // The nodes still queued leave the queues.
    for (int w = lo; w <= hi; ++w)
      for (uint64_t b = pass_[static_cast<size_t>(w)]; b != 0; b &= b - 1) state[w * 64 + std::countr_zero(b)] &= ~1;
    for (int w = next_lo; w <= next_hi; ++w)
      for (uint64_t b = next_pass_[static_cast<size_t>(w)]; b != 0; b &= b - 1) state[w * 64 + std::countr_zero(b)] &= ~1;
    work_ = work;
    pass_lo_ = lo;
    pass_hi_ = hi;
    next_lo_ = next_lo;
    next_hi_ = next_hi;
    if (node >= 0) extractCycle(node);
    clearQueues();
    return false;
  };
  for (int pass = 0; lo <= hi; ++pass) {
    uint64_t* const cur = pass_.data();
    uint64_t* const next = next_pass_.data();
    if (pass > n) return stop(kWantCycle ? lo * 64 + std::countr_zero(cur[lo]) : -1);
    // hi grows while the pass runs: a raised node ahead of the cursor joins this pass.
    for (int w = lo; w <= hi; ++w) {
      uint64_t& word = cur[w];
      while (word != 0) {
        const int u = w * 64 + std::countr_zero(word);
        word &= word - 1;
        state[u] &= ~1;
        // Never kUnset: only a raised node, node 0 or a bounded node (at 0) is queued.
        const double du = dist[u];
        // Relaxes edge e out of u; false when the system is certainly infeasible.
        auto relax = [&](int e) {
          const int to = edges[e].to;
          const double cand = du + edges[e].weight;
          double& dt = dist[to];
          if (cand <= dt + kEps) return true;
          if constexpr (kRecordUndo) undo_.push_back({to, dt, pred[to]});
          dt = cand;
          pred[to] = e;
          const int st = state[to] + 2;
          state[to] = st;
          const int c = st >> 1;
          // Look for a loop at the 2nd, 4th, 8th... raise of a node: the 2nd look is short
          // (most conflicts are small cycles), later ones walk the whole graph. A long chain,
          // whose nodes are raised twice as the pass settles, then costs O(1) per raise, not
          // O(chain).
          const bool suspicious = c >= 2 && (c & (c - 1)) == 0;
          // The pin test needs no cycle: only when the caller does not want one named.
          const bool pinned = !kWantCycle && (cand > latest[to] + kEps || to == watched);
          if ((to == 0 && cand > kEps) || pinned ||
              (suspicious && predecessorsLoop(to, c == 2 ? short_walk : n, work)))
            return false;
          if ((st & 1) != 0) return true;  // queued
          state[to] = st | 1;
          const int tw = to >> 6;
          const uint64_t bit = uint64_t{1} << (to & 63);
          if (to > u) {
            cur[tw] |= bit;
            if (tw > hi) hi = tw;
          } else {
            next[tw] |= bit;
            if (tw < next_lo) next_lo = tw;
            if (tw > next_hi) next_hi = tw;
          }
          return true;
        };
        for (int e = nodes[u].head; e >= 0; e = edges[e].next) {
          ++work;
          if (!relax(e)) return stop(kWantCycle ? edges[e].to : -1);
        }
        for (int e = nodes[u].soft_head; e >= 0; e = edges[e].next) {
          ++work;
          if (!relax(e)) return stop(kWantCycle ? edges[e].to : -1);
        }
      }
    }
    std::swap(pass_, next_pass_);
    lo = next_lo;
    hi = next_hi;
    next_lo = words;
    next_hi = -1;
  }
  work_ = work;
  pass_lo_ = words;
  pass_hi_ = -1;
  next_lo_ = next_lo;
  next_hi_ = next_hi;
  return true;
}

void ConstraintGraph::extractCycle(int node) {
  // Walk back |V| predecessors to be sure to stand on the cycle, then collect it.
  int v = node;
  for (int i = 0; i < nodes_; ++i) {
    const int u = predecessor(v, nullptr);
    if (u < 0) break;
    v = u;
  }
  int start = v;
  cycle_owners_.clear();
  for (int i = 0; i <= nodes_; ++i) {
    int owner = kNoOwner;
    const int u = predecessor(v, &owner);
    if (u < 0) break;
    cycle_owners_.push_back(owner);
    v = u;
    if (v == start) break;
  }
  std::sort(cycle_owners_.begin(), cycle_owners_.end());
  cycle_owners_.erase(std::unique(cycle_owners_.begin(), cycle_owners_.end()), cycle_owners_.end());
}

}  // namespace anima::scheduler
