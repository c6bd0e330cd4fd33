// Bellman-Ford-Moore (queue-based) longest paths over difference constraints; positive-cycle
// detection by relaxation count (a node relaxed more than |V| times lies behind a cycle) and,
// earlier, by loops in the predecessor graph (Tarjan 1981).
#include "scheduler/constraint_graph.h"

#include <algorithm>
#include <functional>
#include <limits>

namespace anima::scheduler {
namespace {
constexpr double kEps = 1e-9;
constexpr double kUnset = -std::numeric_limits<double>::infinity();
}  // namespace

void ConstraintGraph::reset() {
  for (int i = 0; i < nodes_; ++i) out_[static_cast<size_t>(i)].clear();
  nodes_ = 0;
  work_ = 0;
  edges_.clear();
  to_start_.clear();
  dist_.clear();
  pred_edge_.clear();
  cycle_owners_.clear();
  addNode();
}

int ConstraintGraph::addNode() {
  if (static_cast<size_t>(nodes_) == out_.size()) out_.emplace_back();
  to_start_.push_back(kUnset);
  return nodes_++;
}

int ConstraintGraph::addEdge(int from, int to, double weight_s, int owner) {
  edges_.push_back({from, to, weight_s, owner});
  out_[static_cast<size_t>(from)].push_back(static_cast<int>(edges_.size()) - 1);
  if (to == 0 && from != 0) to_start_[static_cast<size_t>(from)] = std::max(to_start_[static_cast<size_t>(from)], weight_s);
  return static_cast<int>(edges_.size()) - 1;
}

void ConstraintGraph::addEquality(int a, int b, double offset_s, int owner) {
  addEdge(b, a, offset_s, owner);
  addEdge(a, b, -offset_s, owner);
}

void ConstraintGraph::removeEdgesFrom(int first_edge) {
  // Edges are removed newest first, so each is the last of its node's list.
  bool pins_changed = false;
  while (static_cast<int>(edges_.size()) > first_edge) {
    pins_changed = pins_changed || edges_.back().to == 0;
    out_[static_cast<size_t>(edges_.back().from)].pop_back();
    edges_.pop_back();
  }
  if (pins_changed) {
    std::fill(to_start_.begin(), to_start_.end(), kUnset);
    for (const Edge& e : edges_)
      if (e.to == 0 && e.from != 0) to_start_[e.from] = std::max(to_start_[e.from], e.weight);
  }
}

bool ConstraintGraph::predecessorsLoop(int node, int max_steps) {
  int v = node;
  for (int i = 0; i <= max_steps; ++i) {
    ++work_;
    int pe = pred_edge_[v];
    if (pe < 0) return false;
    v = edges_[pe].from;
    if (v == node) return true;
  }
  return false;
}

bool ConstraintGraph::solve() {
  watched_ = -1;
  dist_.assign(nodes_, kUnset);
  pred_edge_.assign(nodes_, -1);
  relax_count_.assign(nodes_, 0);
  in_queue_.assign(nodes_, 0);
  dist_[0] = 0.0;
  queue_.clear();
  queue_.push_back(0);
  in_queue_[0] = 1;
  bool ok = run(false, true);
  // Nodes nothing reaches are unconstrained: place them at the block start.
  if (ok)
    for (auto& d : dist_)
      if (d == kUnset) d = 0.0;
  return ok;
}

bool ConstraintGraph::resolveIncremental(int first_new_edge, bool want_cycle) {
  dist_.resize(nodes_, 0.0);
  pred_edge_.resize(nodes_, -1);
  // Most added constraints already hold in the current solution: nothing to do.
  queue_.clear();
  in_queue_.assign(nodes_, 0);
  for (size_t i = static_cast<size_t>(first_new_edge); i < edges_.size(); ++i) {
    const Edge& e = edges_[i];
    if (dist_[e.from] + e.weight > dist_[e.to] + kEps && !in_queue_[e.from]) {
      in_queue_[e.from] = 1;
      queue_.push_back(e.from);
    }
  }
  if (queue_.empty()) return true;
  // One equality (two opposite edges) with one side violated: every raise descends from that
  // side's target, so a raise of the violated edge's source closes a positive cycle at once.
  watched_ = -1;
  if (edges_.size() - static_cast<size_t>(first_new_edge) == 2 && queue_.size() == 1) watched_ = queue_[0];
  relax_count_.assign(nodes_, 0);
  undo_.clear();
  if (run(true, want_cycle)) return true;
  for (auto it = undo_.rbegin(); it != undo_.rend(); ++it) {
    dist_[it->node] = it->dist;
    pred_edge_[it->node] = it->pred;
  }
  return false;
}

// Relaxation in passes over the nodes in index order (Yen 1970): nodes are created in document
// order and most edges point forward, so a chain of behaviours settles in one pass where a FIFO
// queue needs one pass per link. A node raised behind the current one waits for the next pass;
// more than |V| passes, or a loop in the predecessor graph (Tarjan 1981), is a positive cycle.
bool ConstraintGraph::run(bool record_undo, bool want_cycle) {
  cycle_owners_.clear();
  std::vector<int>& heap = queue_;  // the current pass, a min-heap of node indices
  std::vector<int>& next = next_pass_;
  next.clear();
  std::make_heap(heap.begin(), heap.end(), std::greater<>());
  for (int pass = 0; !heap.empty(); ++pass) {
    if (pass > nodes_) {
      if (want_cycle) extractCycle(heap.front());
      return false;
    }
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), std::greater<>());
      int u = heap.back();
      heap.pop_back();
      in_queue_[u] = 0;
      if (dist_[u] == kUnset) continue;
      work_ += out_[static_cast<size_t>(u)].size();
      for (int ei : out_[static_cast<size_t>(u)]) {
        const Edge& e = edges_[ei];
        double cand = dist_[u] + e.weight;
        if (dist_[e.to] != kUnset && cand <= dist_[e.to] + kEps) continue;
        if (record_undo) undo_.push_back({e.to, dist_[e.to], pred_edge_[e.to]});
        dist_[e.to] = cand;
        pred_edge_[e.to] = ei;
        int count = ++relax_count_[e.to];
        // Look for a loop at the 2nd, 4th, 8th... raise of a node: the 2nd look is short (most
        // conflicts are small cycles), later ones walk the whole graph. A long chain, whose nodes
        // are raised twice as the pass settles, then costs O(1) per raise, not O(chain).
        const bool suspicious = count >= 2 && (count & (count - 1)) == 0;
        const int steps = count == 2 ? std::min(nodes_, 64) : nodes_;
        // The pin test needs no cycle: only when the caller does not want one named.
        bool pinned = !want_cycle && (cand + to_start_[e.to] > kEps || e.to == watched_);
        if ((e.to == 0 && cand > kEps) || pinned || (suspicious && predecessorsLoop(e.to, steps))) {
          if (want_cycle) extractCycle(e.to);
          return false;
        }
        if (in_queue_[e.to]) continue;
        in_queue_[e.to] = 1;
        if (e.to > u) {
          heap.push_back(e.to);
          std::push_heap(heap.begin(), heap.end(), std::greater<>());
        } else {
          next.push_back(e.to);
        }
      }
    }
    std::swap(heap, next);
    std::make_heap(heap.begin(), heap.end(), std::greater<>());
  }
  return true;
}

void ConstraintGraph::extractCycle(int node) {
  // Walk back |V| predecessors to be sure to stand on the cycle, then collect it.
  int v = node;
  for (int i = 0; i < nodes_ && pred_edge_[v] >= 0; ++i) v = edges_[pred_edge_[v]].from;
  int start = v;
  std::vector<int> owners;
  for (int i = 0; i <= nodes_; ++i) {
    int pe = pred_edge_[v];
    if (pe < 0) break;
    owners.push_back(edges_[pe].owner);
    v = edges_[pe].from;
    if (v == start) break;
  }
  std::sort(owners.begin(), owners.end());
  owners.erase(std::unique(owners.begin(), owners.end()), owners.end());
  cycle_owners_ = std::move(owners);
}

}  // namespace anima::scheduler
