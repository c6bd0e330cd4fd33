#pragma once
// A system of difference constraints t[to] >= t[from] + weight, solved for its least solution
// with t >= t[0] = 0 (longest paths from node 0, Bellman-Ford with a FIFO queue). A positive
// cycle means the system is infeasible; the solver then returns the cycle's edge owners so the
// caller can drop the fewest behaviours. Every call is bounded: O(nodes * edges).
//
// Equalities are two opposite edges. Node 0 is the block start; every node must be reachable
// from it (the block scheduler adds t >= block start for each point), or it is left at 0.
// A graph can be reset() and reused: its buffers keep their capacity, so a realizer that
// schedules block after block does not allocate in the steady state.

#include <cstdint>
#include <vector>

namespace anima::scheduler {

class ConstraintGraph {
 public:
  static constexpr int kNoOwner = -1;

  ConstraintGraph() { addNode(); }
  // Back to a single node (the block start) and no edges, keeping capacity.
  void reset();
  int addNode();
  int nodeCount() const { return nodes_; }

  // t[to] >= t[from] + weight_s. Returns the edge index.
  int addEdge(int from, int to, double weight_s, int owner);
  // t[a] == t[b] + offset_s.
  void addEquality(int a, int b, double offset_s, int owner);
  void removeEdgesFrom(int first_edge);  // drops edges added at or after first_edge
  int edgeCount() const { return static_cast<int>(edges_.size()); }

  // Least solution from scratch. False on a positive cycle; then cycleOwners() names it.
  bool solve();
  // Re-solves after edges were added since the last successful solve, starting from the
  // previous solution (valid because added constraints only raise the least solution).
  // On failure the previous solution is restored and the caller should remove the edges;
  // cycleOwners() is filled only when want_cycle is set.
  bool resolveIncremental(int first_new_edge, bool want_cycle = false);

  const std::vector<double>& times() const { return dist_; }
  // Edges scanned and predecessor steps walked since the last reset(): a deterministic measure
  // of work, for budgets and for tests that the solver stays linear on long chains.
  uint64_t work() const { return work_; }
  const std::vector<int>& cycleOwners() const { return cycle_owners_; }

 private:
  struct Edge {
    int from, to;
    double weight;
    int owner;
  };
  struct Undo {
    int node;
    double dist;
    int pred;
  };
  bool run(bool record_undo, bool want_cycle);
  bool predecessorsLoop(int node, int max_steps);
  void extractCycle(int node);

  int nodes_ = 0;
  uint64_t work_ = 0;
  int watched_ = -1;  // see resolveIncremental
  std::vector<Edge> edges_;
  // Per node, the largest weight of an edge back to node 0 (a point pinned to the block
  // start): raising the node past -weight makes the system infeasible at once.
  std::vector<double> to_start_;
  std::vector<std::vector<int>> out_;  // outgoing edge indices per node, in insertion order
  std::vector<double> dist_;
  std::vector<int> pred_edge_, relax_count_, queue_, next_pass_;
  std::vector<uint8_t> in_queue_;
  std::vector<Undo> undo_;
  std::vector<int> cycle_owners_;
};

}  // namespace anima::scheduler
