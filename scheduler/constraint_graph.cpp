// Bellman-Ford-Moore (queue-based) longest paths over difference constraints; positive-cycle
// detection by relaxation count (a node relaxed more than |V| times lies behind a cycle).
#include "scheduler/constraint_graph.h"

#include <algorithm>
#include <limits>

namespace anima::scheduler {
namespace {
constexpr double kEps = 1e-9;
constexpr double kUnset = -std::numeric_limits<double>::infinity();
}  // namespace

int ConstraintGraph::addNode() {
  out_.emplace_back();
  return nodes_++;
}

int ConstraintGraph::addEdge(int from, int to, double weight_s, int owner) {
  edges_.push_back({from, to, weight_s, owner});
  out_[static_cast<size_t>(from)].push_back(static_cast<int>(edges_.size()) - 1);
  return static_cast<int>(edges_.size()) - 1;
}

void ConstraintGraph::addEquality(int a, int b, double offset_s, int owner) {
  addEdge(b, a, offset_s, owner);
  addEdge(a, b, -offset_s, owner);
}

void ConstraintGraph::removeEdgesFrom(int first_edge) {
  // Edges are removed newest first, so each is the last of its node's list.
  while (static_cast<int>(edges_.size()) > first_edge) {
    out_[static_cast<size_t>(edges_.back().from)].pop_back();
    edges_.pop_back();
  }
}

// A loop in the predecessor graph means a positive cycle (Tarjan's early test): found long
// before the |V| relaxation bound on the small graphs blocks make.
bool ConstraintGraph::predecessorsLoop(int node) const {
  int v = node;
  for (int i = 0; i <= nodes_; ++i) {
    int pe = pred_edge_[v];
    if (pe < 0) return false;
    v = edges_[pe].from;
    if (v == node) return true;
  }
  return false;
}

bool ConstraintGraph::solve() {
  dist_.assign(nodes_, kUnset);
  pred_edge_.assign(nodes_, -1);
  relax_count_.assign(nodes_, 0);
  in_queue_.assign(nodes_, 0);
  dist_[0] = 0.0;
  std::vector<int> queue{0};
  in_queue_[0] = 1;
  bool ok = run(queue);
  // Nodes nothing reaches are unconstrained: place them at the block start.
  if (ok)
    for (auto& d : dist_)
      if (d == kUnset) d = 0.0;
  return ok;
}

bool ConstraintGraph::resolveIncremental(int first_new_edge) {
  std::vector<double> saved = dist_;
  std::vector<int> saved_pred = pred_edge_;
  dist_.resize(nodes_, 0.0);
  pred_edge_.resize(nodes_, -1);
  relax_count_.assign(nodes_, 0);
  in_queue_.assign(nodes_, 0);
  std::vector<int> queue;
  for (size_t i = static_cast<size_t>(first_new_edge); i < edges_.size(); ++i) {
    int f = edges_[i].from;
    if (!in_queue_[f]) {
      in_queue_[f] = 1;
      queue.push_back(f);
    }
  }
  if (run(queue)) return true;
  dist_ = std::move(saved);
  pred_edge_ = std::move(saved_pred);
  return false;
}

bool ConstraintGraph::run(std::vector<int>& queue) {
  cycle_owners_.clear();
  size_t head = 0;
  while (head < queue.size()) {
    int u = queue[head++];
    in_queue_[u] = 0;
    if (head > 4096 && head * 2 > queue.size()) {  // compact the FIFO
      queue.erase(queue.begin(), queue.begin() + static_cast<std::ptrdiff_t>(head));
      head = 0;
    }
    if (dist_[u] == kUnset) continue;
    for (int ei : out_[static_cast<size_t>(u)]) {
      const Edge& e = edges_[ei];
      double cand = dist_[u] + e.weight;
      if (dist_[e.to] == kUnset || cand > dist_[e.to] + kEps) {
        dist_[e.to] = cand;
        pred_edge_[e.to] = ei;
        int count = ++relax_count_[e.to];
        bool suspicious = count >= 4 && (count & (count - 1)) == 0;
        if (count > nodes_ || (e.to == 0 && cand > kEps) || (suspicious && predecessorsLoop(e.to))) {
          extractCycle(e.to);
          return false;
        }
        if (!in_queue_[e.to]) {
          in_queue_[e.to] = 1;
          queue.push_back(e.to);
        }
      }
    }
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
