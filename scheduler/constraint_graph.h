#pragma once
// A system of difference constraints t[to] >= t[from] + weight, solved for its least solution
// with t >= t[0] = 0 (longest paths from node 0, Bellman-Ford in index-ordered passes). A
// positive cycle means the system is infeasible; the solver then returns the cycle's edge
// owners so the caller can drop the fewest behaviours. Every call is bounded: O(nodes * edges).
//
// Equalities are two opposite edges. Node 0 is the block start; a node is bounded by it when
// made with addNode(owner) (the block scheduler's points) or reached from it by edges, and an
// unreached node is left at 0.
//
// Edges are either hard (always present) or soft: a soft edge is declared with the others but
// stays off until enable() switches it on, and is switched off again when it does not fit. The
// block scheduler declares every phase default as a soft equality. A graph can be reset() and
// reused: its buffers keep their capacity, so a realizer that schedules block after block does
// not allocate in the steady state.

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace anima::scheduler {

class ConstraintGraph {
 public:
  static constexpr int kNoOwner = -1;

  ConstraintGraph() { addNode(); }
  // Back to a single node (the block start) and no edges, keeping capacity.
  void reset();
  int addNode() { return add(false, kNoOwner); }
  // A node with t >= t[0] (a point no earlier than the block start), owned by owner: the same
  // as addNode() and addEdge(0, node, 0, owner), without scanning that edge in every solve.
  int addNode(int owner) { return add(true, owner); }
  // count such nodes at once (a behaviour's sync points); returns the first.
  int addNodes(int count, int owner);
  // Nodes first..first + count - 1 (made by addNodes()) owned by owner from now on.
  void setBoundOwner(int first, int count, int owner) {
    Node* const node = nodes_v_.data() + first;
    for (int i = 0; i < count; ++i) node[i].bound_owner = owner;
  }
  int nodeCount() const { return nodes_; }

  // t[to] >= t[from] + weight_s. Returns the edge index.
  int addEdge(int from, int to, double weight_s, int owner) { return add(from, to, weight_s, owner, false); }
  // t[a] == t[b] + offset_s: edges b->a and a->b. Returns the first of the two edge indices.
  int addEquality(int a, int b, double offset_s, int owner) {
    unite(a, b, offset_s);
    return addPair(a, b, offset_s, owner, false);
  }
  // The same, declared soft: off until enable(). Returns its id (the first edge index).
  int addSoftEquality(int a, int b, double offset_s, int owner) { return addPair(a, b, offset_s, owner, true); }
  // Room for count soft equalities at once, ids first, first + 2, ... (returned: first), each
  // to be declared by setSoftEquality() before the graph is used (the room is left unset): a
  // caller that declares them out of id order (the block scheduler, tier by tier in one pass)
  // gets the ids that addSoftEquality() calls in id order would have given.
  int addSoftEqualities(int count) {
    const int first = static_cast<int>(edges_.size());
    edges_.resize(edges_.size() + 2 * static_cast<size_t>(count));
    return first;
  }
  // Declares soft equality id (from addSoftEqualities()) as addSoftEquality(a, b, offset_s,
  // owner) would.
  void setSoftEquality(int id, int a, int b, double offset_s, int owner) {
    Edge* const e = &edges_[static_cast<size_t>(id)];
    e[0] = {b, a, owner, offset_s};
    e[1] = {a, b, owner, -offset_s};
  }
  int edgeCount() const { return static_cast<int>(edges_.size()); }

  // Least solution from scratch over the hard edges and the soft edges switched on. False on a
  // positive cycle; then cycleOwners() names it.
  bool solve();
  // solve() with the given soft equalities (each off until now) switched on first: when they
  // are expected to fit, one solve instead of a solve and an enable(). On success they stay on,
  // as if enable() had accepted them; on a positive cycle they are switched off again and false
  // is returned, the solution undefined: solve() without them.
  bool solveWith(std::span<const int> soft_equalities);
  // Switches the given soft equalities (addSoftEquality() ids, each off until now) on and
  // re-solves from the previous solution (valid because added constraints only raise the least
  // solution). On a positive cycle they are switched off again, the previous solution is
  // restored, and false is returned; cycleOwners() is filled only when want_cycle is set.
  // Accepted equalities join the rigid groups that mayFit() tests, unless groups is kSkip (for
  // the last equalities a caller tries: a later mayFit() would then only say true more often).
  enum class Groups { kRecord, kSkip };
  bool enable(std::span<const int> soft_equalities, bool want_cycle = false, Groups groups = Groups::kRecord);
  // False when switching the soft equality on is certain to fail: its two points are already
  // tied by equalities at another distance, or one of its two edges alone would raise a point
  // past the latest time the hard edges allow it (latest(), computed by solve()). True says
  // nothing: enable() decides. A cheap test, so that a tier of defaults is not tried as a whole
  // only to fail. Only after a successful solve().
  bool mayFit(int soft_equality);
  // Appends to out, in order, the soft equalities first, first + 2, ... before end that
  // mayFit(): a tier's run of ids tested in one call.
  void appendMayFit(int first, int end, std::vector<int>& out);
  // Per node, the latest time the hard edges allow (+infinity when nothing bounds it), as of
  // the last solve(); 0 for node 0, the block start, at any time.
  const std::vector<double>& latest() const { return latest_; }

  const std::vector<double>& times() const { return dist_; }
  // Edges scanned and predecessor steps walked since the last reset(): a deterministic measure
  // of work, for budgets and for tests that the solver stays linear on long chains.
  uint64_t work() const { return work_; }
  const std::vector<int>& cycleOwners() const { return cycle_owners_; }

 private:
  struct Undo {
    int node;
    double dist;
    int pred;
  };
  int add(bool bounded, int owner) {
    nodes_v_.push_back({-1, -1, -1, -1, owner, -1, 0.0});
    if (!bounded) unbounded_.push_back(nodes_);
    latest_.push_back(nodes_ == 0 ? 0.0 : std::numeric_limits<double>::infinity());
    if ((nodes_ & 63) == 0 && pass_.size() <= static_cast<size_t>(nodes_ >> 6)) {
      pass_.push_back(0);
      next_pass_.push_back(0);
    }
    return nodes_++;
  }
  [[gnu::always_inline]] int addPair(int a, int b, double offset_s, int owner, bool soft) {
    int first = add(b, a, offset_s, owner, soft);
    add(a, b, -offset_s, owner, soft);
    return first;
  }
  // A hard edge is linked at the tail of its source's list (so
  // rows keep insertion order and ties between equal candidates resolve as they would in the
  // order the markup gave them) and at the head of its target's incoming list; a soft edge is
  // linked into its source's soft list only while it is on, newest first, so switching off the
  // edges of a failed enable() is a pop. No adjacency is built and no edge that is off is ever
  // scanned.
  [[gnu::always_inline]] int add(int from, int to, double weight_s, int owner, bool soft) {
    const int e = static_cast<int>(edges_.size());
    edges_.push_back({from, to, owner, weight_s});
    if (!soft) {
      Node& source = nodes_v_[static_cast<size_t>(from)];
      (source.tail < 0 ? source.head : edges_[static_cast<size_t>(source.tail)].next) = e;
      source.tail = e;
      Node& target = nodes_v_[static_cast<size_t>(to)];
      edges_.back().next_in = target.in_head;
      target.in_head = e;
    }
    return e;
  }
  void computeLatest();
  void link(std::span<const int> soft_equalities);
  void unlink(std::span<const int> soft_equalities);
  // Rigid groups: points tied by equalities (hard ones and soft ones switched on), as a
  // union-find with each point's offset from its group's root.
  int find(int node, double& offset);  // the root; offset = t[node] - t[root]
  void unite(int a, int b, double offset_s);  // t[a] == t[b] + offset_s
  bool run(bool record_undo, bool want_cycle);
  // The node queues of run(): any number of words, or one word in registers.
  class WordQueue;
  class OneWordQueue;
  // run() compiled per mode and queue: the tests of the two flags leave the relaxation loop.
  template <bool kWantCycle, bool kRecordUndo = false, class Queue>
  bool runIn(Queue q);
  // Whether walking at most max_steps + 1 predecessors from node comes back to it; each step
  // counts as work.
  bool predecessorsLoop(int node, int max_steps, uint64_t& work) const;
  // Predecessor of node in the current solution and the owner of the edge from it; -1 when
  // there is none. kFromStart in pred_edge_ stands for the bound t >= t[0] of addNode(owner).
  static constexpr int kFromStart = -2;
  int predecessor(int node, int* owner) const {
    const int pe = pred_edge_[static_cast<size_t>(node)];
    if (pe == kFromStart) {
      if (owner) *owner = nodes_v_[static_cast<size_t>(node)].bound_owner;
      return 0;
    }
    if (pe < 0) return -1;
    if (owner) *owner = edges_[static_cast<size_t>(pe)].owner;
    return edges_[static_cast<size_t>(pe)].from;
  }
  void extractCycle(int node);
  // Node queues of the current and the next pass: bitsets over node indices, with the range of
  // words that may hold a bit.
  bool queued(int node) const {
    const uint64_t bit = uint64_t{1} << (node & 63);
    return ((pass_[static_cast<size_t>(node >> 6)] | next_pass_[static_cast<size_t>(node >> 6)]) & bit) != 0;
  }
  void push(std::vector<uint64_t>& set, int& lo, int& hi, int node) {
    const int w = node >> 6;
    set[static_cast<size_t>(w)] |= uint64_t{1} << (node & 63);
    if (w < lo) lo = w;
    if (w > hi) hi = w;
  }
  void clearQueues();
  void nextPass();

  int nodes_ = 0;
  uint64_t work_ = 0;
  struct Edge {
    // Left unset: the room addSoftEqualities() makes is filled by setSoftEquality(), and
    // zeroing it first cost as much as filling it.
    Edge() {}
    Edge(int from_node, int to_node, int owner_id, double weight_s)
        : from(from_node), to(to_node), owner(owner_id), next(-1), next_in(-1), weight(weight_s) {}
    int from, to, owner;
    int next;     // in the source's out list or soft list
    int next_in;  // in the target's incoming list (hard edges)
    double weight;
  };
  struct Node {
    int head, tail;  // out list (hard edges)
    int soft_head;   // soft edges that are on
    int in_head;     // incoming hard edges
    int bound_owner;   // owner of t >= t[0] (addNode(owner))
    int group;         // union-find parent (rigid groups); at a root, -1 - its rank
    double group_off;  // t[node] - t[group]
  };
  std::vector<Edge> edges_;
  std::vector<Node> nodes_v_;
  std::vector<double> dist_;
  // Per node, the latest time the hard edges allow: raising a node past it makes the system
  // infeasible at once, with no need to find the cycle. Node 0's is 0 from its creation on.
  std::vector<double> latest_;
  std::vector<int> pred_edge_;
  // Per node, for run(): twice the raises so far, plus 1 while the node is queued (the bit
  // tested before a push, so that a raise does not read the two queue words). All zero
  // between runs.
  std::vector<int> raise_state_;
  // The nodes made without the bound t >= t[0] (node 0 among them), in index order.
  std::vector<int> unbounded_;
  std::vector<uint64_t> pass_, next_pass_;
  int pass_lo_ = 0, pass_hi_ = -1, next_lo_ = 0, next_hi_ = -1;
  std::vector<Undo> undo_;
  // enable() on a graph of at most kCopyNodes nodes saves the solution whole instead of
  // logging raises in undo_: the copy costs under an instruction per node, while
  // logging costs a dozen per raise and slows every edge scanned; past this size an enable
  // that raises a few nodes would pay for the whole graph.
  static constexpr int kCopyNodes = 128;
  std::vector<double> saved_dist_;
  std::vector<int> saved_pred_;
  std::vector<int> cycle_owners_;
};

}  // namespace anima::scheduler
