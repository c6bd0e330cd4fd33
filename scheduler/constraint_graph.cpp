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
      latest_[0] = 0.0;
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
  // t[ra] = t[a] - oa = t[b] + offset - oa = t[rb] + ob + offset - oa. The root of lower rank
  // goes below the other (union by rank), so that chains of unions stay shallow: a behaviour's
  // phases joined to a speech's group would otherwise hang the speech below each in turn.
  const double ra_off = ob + offset_s - oa;
  Node& na = nodes_v_[static_cast<size_t>(ra)];
  Node& nb = nodes_v_[static_cast<size_t>(rb)];
  if (na.group < nb.group) {  // ra's rank is the higher
    nb.group = ra;
    nb.group_off = -ra_off;
    return;
  }
  if (na.group == nb.group) --nb.group;  // rb's rank grows
  na.group = rb;
  na.group_off = ra_off;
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

bool ConstraintGraph::enable(std::span<const int> soft_equalities, bool want_cycle, Groups groups) {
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
    // raise of the violated edge's source closes a positive cycle at once. When no cycle is
    // wanted, the pin test of run() says so: the source's latest time is -infinity for the run.
    const bool watch = !want_cycle && soft_equalities.size() == 1 && seeds == 1;
    const double seed_latest = latest_[static_cast<size_t>(seed)];
    if (watch) latest_[static_cast<size_t>(seed)] = -kUnbounded;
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
    if (watch) latest_[static_cast<size_t>(seed)] = seed_latest;
  }
  if (ok) {
    if (groups == Groups::kRecord)
      for (int first : soft_equalities)
        unite(edges_[static_cast<size_t>(first)].to, edges_[static_cast<size_t>(first)].from,
              edges_[static_cast<size_t>(first)].weight);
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

// The queues of run() over any number of words: bitsets in pass_ and next_pass_ with the range
// of words that may hold a bit, and the queued bit of raise_state_ kept, so that a raise does
// not read the two queue words.
class ConstraintGraph::WordQueue {
 public:
  explicit WordQueue(ConstraintGraph& g)
      : state_(g.raise_state_.data()), cur_(g.pass_.data()), next_(g.next_pass_.data()),
        words_(static_cast<int>(g.pass_.size())), lo_(g.pass_lo_), hi_(g.pass_hi_), next_lo_(g.next_lo_),
        next_hi_(g.next_hi_), w_(lo_) {}
  bool passEmpty() const { return lo_ > hi_; }
  int firstQueued() const { return lo_ * 64 + std::countr_zero(cur_[lo_]); }
  // The next node of this pass in index order, taken off the queue; -1 at the pass's end.
  int pop() {
    for (; w_ <= hi_; ++w_) {
      uint64_t& word = cur_[w_];
      if (word == 0) continue;
      const int u = w_ * 64 + std::countr_zero(word);
      word &= word - 1;
      state_[u] &= ~1;
      return u;
    }
    return -1;
  }
  // st: the node's raise state as just stored.
  bool queued(int, int st) const { return (st & 1) != 0; }
  // Queues node to, raised from u (this pass when ahead of u, else the next).
  void push(int to, int u, int st) {
    state_[to] = st | 1;
    const int tw = to >> 6;
    const uint64_t bit = uint64_t{1} << (to & 63);
    if (to > u) {
      cur_[tw] |= bit;
      if (tw > hi_) hi_ = tw;
    } else {
      next_[tw] |= bit;
      if (tw < next_lo_) next_lo_ = tw;
      if (tw > next_hi_) next_hi_ = tw;
    }
  }
  void nextPass() {
    std::swap(cur_, next_);
    swapped_ = !swapped_;
    lo_ = w_ = next_lo_;
    hi_ = next_hi_;
    next_lo_ = words_;
    next_hi_ = -1;
  }
  // After a conflict: the nodes still queued leave the queues.
  void leave(ConstraintGraph& g) {
    for (int w = lo_; w <= hi_; ++w)
      for (uint64_t b = cur_[w]; b != 0; b &= b - 1) state_[w * 64 + std::countr_zero(b)] &= ~1;
    for (int w = next_lo_; w <= next_hi_; ++w)
      for (uint64_t b = next_[w]; b != 0; b &= b - 1) state_[w * 64 + std::countr_zero(b)] &= ~1;
    store(g);
    g.clearQueues();
  }
  // After the last pass: both queues are empty.
  void finish(ConstraintGraph& g) {
    lo_ = words_;
    hi_ = -1;
    store(g);
  }

 private:
  void store(ConstraintGraph& g) const {
    if (swapped_) std::swap(g.pass_, g.next_pass_);  // pass_ is the current pass's queue
    g.pass_lo_ = lo_;
    g.pass_hi_ = hi_;
    g.next_lo_ = next_lo_;
    g.next_hi_ = next_hi_;
  }
  int* const state_;
  uint64_t *cur_, *next_;  // the current pass's queue and the next one's
  bool swapped_ = false;   // cur_ is next_pass_'s
  const int words_;
  int lo_, hi_, next_lo_, next_hi_;
  int w_;  // the word the pass has reached
};

// The queues of a graph of at most 64 nodes (word 0 of pass_ and next_pass_) in two registers.
// The queued bit of raise_state_ is not kept (the queue words say it): the callers clear
// raise_state_ after every run of such a graph (solve() always, enable() whenever the graph is
// copied whole).
class ConstraintGraph::OneWordQueue {
 public:
  explicit OneWordQueue(const ConstraintGraph& g) : cur_(g.pass_[0]), next_(g.next_pass_[0]) {}
  bool passEmpty() const { return cur_ == 0; }
  int firstQueued() const { return std::countr_zero(cur_); }
  int pop() {
    if (cur_ == 0) return -1;
    const int u = std::countr_zero(cur_);
    cur_ &= cur_ - 1;
    return u;
  }
  bool queued(int v, int) const { return (((cur_ | next_) >> v) & 1) != 0; }
  void push(int to, int u, int) { (to > u ? cur_ : next_) |= uint64_t{1} << to; }
  void nextPass() {
    cur_ = next_;
    next_ = 0;
  }
  void leave(ConstraintGraph& g) const { finish(g); }
  void finish(ConstraintGraph& g) const {
    g.pass_[0] = g.next_pass_[0] = 0;
    g.pass_lo_ = g.next_lo_ = static_cast<int>(g.pass_.size());
    g.pass_hi_ = g.next_hi_ = -1;
  }

 private:
  uint64_t cur_, next_;
};

// Relaxation in passes over the nodes in index order (Yen 1970): nodes are created in document
// order and most edges point forward, so a chain of behaviours settles in one pass where a FIFO
// queue needs one pass per link. A node raised behind the current one waits for the next pass;
// more than |V| passes, or a loop in the predecessor graph (Tarjan 1981), is a positive cycle.
bool ConstraintGraph::run(bool record_undo, bool want_cycle) {
  // A graph of one queue word (the typical block) keeps its two queues in registers.
  if (nodes_ <= 64 && !record_undo)
    return want_cycle ? runIn<true>(OneWordQueue(*this)) : runIn<false>(OneWordQueue(*this));
  if (record_undo) return want_cycle ? runIn<true, true>(WordQueue(*this)) : runIn<false, true>(WordQueue(*this));
  return want_cycle ? runIn<true>(WordQueue(*this)) : runIn<false>(WordQueue(*this));
}

// The loop works on local copies of the arrays and work count, written back before anything
// else reads them.
template <bool kWantCycle, bool kRecordUndo, class Queue>
bool ConstraintGraph::runIn(Queue q) {
  cycle_owners_.clear();
  const Edge* const edges = edges_.data();
  const Node* const nodes = nodes_v_.data();
  double* const dist = dist_.data();
  int* const pred = pred_edge_.data();
  int* const state = raise_state_.data();
  const double* const latest = latest_.data();
  const int n = nodes_;
  const int short_walk = std::min(n, 64);
  uint64_t work = work_;
  auto stop = [&](int node) {
    work_ = work;
    q.leave(*this);
    if (node >= 0) extractCycle(node);
    return false;
  };
  for (int pass = 0; !q.passEmpty(); ++pass) {
    if (pass > n) return stop(kWantCycle ? q.firstQueued() : -1);
    // A raised node ahead of the cursor joins this pass.
    for (int u; (u = q.pop()) >= 0;) {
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
        // Node 0 cannot rise (latest[0] is 0). The pin test needs no cycle: only when the caller
        // does not want one named.
        const bool infeasible = kWantCycle ? to == 0 && cand > kEps : cand > latest[to] + kEps;
        if (infeasible || (suspicious && predecessorsLoop(to, c == 2 ? short_walk : n, work)))
          return false;
        if (!q.queued(to, st)) q.push(to, u, st);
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
    q.nextPass();
  }
  work_ = work;
  q.finish(*this);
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
