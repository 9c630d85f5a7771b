#pragma once
/// \file grid_max_flow.h
/// \brief Private to libfacade: the Boykov-Kolmogorov max-flow (Boykov, Kolmogorov, PAMI 2004) on a 4-connected
/// grid plus a few extra nodes, in flat arrays reused from one cut to the next.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace facade {
namespace detail {

/// \brief Max-flow / min-cut by the Boykov-Kolmogorov algorithm: a search tree grows from the source (S) and one
/// from the sink (T) along non-saturated arcs; where they touch, the path is augmented; the nodes cut off from their
/// tree by saturated arcs (orphans) look for a new parent in the same tree or fall free (adoption).
///
/// Nodes 0 .. W·H-1 are the grid's sites, s = v·W + u; nodes from W·H on are extra nodes. The grid's arcs are
/// implicit: arc 4·s + d leaves site s in direction d (right, down, left, up), so its head and its reverse arc follow
/// from the index and only the residual capacity is stored. Extra arcs (to and from the extra nodes) are explicit,
/// in pairs 2k, 2k + 1 after the grid's, linked per node. Terminal arcs are one signed residual per node: > 0 from
/// the source, < 0 to the sink. The buffers are sized by setGrid() and reused by every cut that follows.
///
/// A cut's graph holds only the sites addSite() names (and the extra nodes): setting it up, the flow's start and
/// reading the cut cost time in those sites alone, so an expansion that can move only a part of the grid pays for
/// that part.
class GridMaxFlow
{
public:
  using Capacity = std::int64_t;

  enum Direction
  {
    kRight = 0,
    kDown = 1
  };

  /// \brief The graph's shape: a \p width × \p height grid, \p extra_nodes more nodes and room for
  /// \p max_extra_edges addEdge() calls per cut.
  void setGrid(int width, int height, int extra_nodes, std::size_t max_extra_edges)
  {
    const std::size_t node_count = static_cast<std::size_t>(width * height + extra_nodes);
    if (width * height == sites_ && node_count == nodes_.size() && delta_[kDown] == width) {
      // The same shape: only the last cut's nodes hold what a new cut reads before it sets it (their extra-arc
      // lists); rewriting every node and arc would cost more than most cuts.
      clear();
    } else {
      sites_ = width * height;
      nodes_.assign(node_count, Node{});
    }
    delta_[kRight] = 1;
    delta_[kDown] = width;
    delta_[kLeft] = -1;
    delta_[kUp] = -width;
    grid_arc_end_ = extra_end_ = 4 * sites_;
    // Grid arcs are set by setGridEdge() before a cut reads them, extra arcs by addEdge().
    residual_.resize(static_cast<std::size_t>(grid_arc_end_) + 2 * max_extra_edges);
    extra_head_.resize(2 * max_extra_edges);
    extra_next_.resize(2 * max_extra_edges);
    cut_sites_.clear();
    cut_sites_.reserve(static_cast<std::size_t>(sites_));
    dense_sites_ = 0;
    orphans_.clear();
    orphans_.reserve(nodes_.size());
  }

  /// \brief Starts a new cut: no sites, no extra arcs, the extra nodes' terminal arcs 0. The sites of a cut are
  /// those addSite() names; the others are not part of its graph, whatever an earlier cut left in them.
  void clear()
  {
    if (extra_end_ != grid_arc_end_) {
      for (const int s : cut_sites_)
        nodes_[s].first_extra = kNone;
      for (std::size_t i = static_cast<std::size_t>(sites_); i < nodes_.size(); ++i)
        nodes_[i].first_extra = kNone;
    }
    for (std::size_t i = static_cast<std::size_t>(sites_); i < nodes_.size(); ++i)
      nodes_[i].terminal = 0;
    cut_sites_.clear();
    dense_sites_ = 0;
    extra_end_ = grid_arc_end_;
  }

  /// \brief Makes \p site a node of this cut with the terminal arc setTerminal() describes and the grid arcs of the
  /// directions in \p arcs (bit d: direction d, whose neighbour must be a site of this cut too). The capacities of
  /// those arcs come from setGridEdge(), called once per pair by either end.
  void addSite(int site, Capacity terminal, unsigned arcs)
  {
    Node& n = nodes_[site];
    n.terminal = terminal;
    n.grid_arcs = static_cast<std::uint8_t>(arcs);
    cut_sites_.push_back(site);
    dense_sites_ += terminal != 0 ? 1 : 0;
  }

  /// \brief The arc source → node with \p capacity if > 0, node → sink with -capacity if < 0, for an extra node. A
  /// node's source and sink arcs cancel to their difference, which shifts the flow by a constant and leaves the
  /// cut alone.
  void setTerminal(int node, Capacity capacity) { nodes_[node].terminal = capacity; }
  /// \brief Adds \p capacity to the terminal arcs of an extra node as setTerminal() sets them.
  void addTerminal(int node, Capacity capacity) { nodes_[node].terminal += capacity; }

  /// \brief The grid arcs between \p site and its neighbour in \p direction: \p capacity away from the site,
  /// \p reverse_capacity towards it. Only between two sites of this cut.
  void setGridEdge(int site, Direction direction, Capacity capacity, Capacity reverse_capacity)
  {
    const int arc = 4 * site + direction;
    residual_[arc] = capacity;
    residual_[sister(arc, site + delta_[direction])] = reverse_capacity;
  }

  /// \brief The arcs from → to with \p capacity and to → from with \p reverse_capacity (both >= 0), one of the nodes
  /// an extra one, the other an extra node or a site of this cut.
  void addEdge(int from, int to, Capacity capacity, Capacity reverse_capacity)
  {
    const int forward = extra_end_;
    extra_end_ += 2;
    link(forward, from, to, capacity);
    link(forward + 1, to, from, reverse_capacity);
  }

  /// \brief Runs the flow to its maximum; returns it (less the constants addTerminal() cancelled).
  Capacity maxFlow()
  {
    // Rows, then columns, then single arcs. The lines pay where most sites hold terminal capacity, so that flow
    // crosses many sites on its way (the binary cuts: half the trees' time, docs/benchmarks.md); where few do (an
    // expansion under a weak smoothness, most of whose sites neither gain nor lose), the single arcs take nearly all
    // of it and sweeping the lines costs more than it saves. A second round of rows and columns measured slower.
    Capacity flow = 0;
    if (4 * dense_sites_ >= 3 * cut_sites_.size()) {
      flow += pushRunPaths(kRight, kLeft);
      flow += pushRunPaths(kDown, kUp);
    }
    flow += pushShortPaths();
    initTrees();
    int current = kNone;  // a node that touched the other tree stays current until its arcs are exhausted
    while (true) {
      if (current == kNone || nodes_[current].tree == kFree)
        current = popActive();
      if (current == kNone)
        break;
      const int bridge = grow(current);
      if (bridge == kNone) {
        current = kNone;
        continue;
      }
      ++time_;
      flow += augment(bridge);
      adopt();
    }
    return flow;
  }

  /// \brief After maxFlow(): whether \p node (a site of this cut or an extra node) is on the sink side of the cut.
  /// Only the nodes that can still reach the sink are; that set is the same whichever maximum flow the algorithm
  /// found.
  bool isSinkSide(int node) const { return nodes_[node].tree == kSink; }

private:
  enum
  {
    kLeft = 2,
    kUp = 3
  };
  static constexpr int kNone = -1;      // no arc / node; for a parent: a free node or an orphan
  static constexpr int kTerminal = -2;  // parent of a node joined to its tree's terminal directly
  static constexpr int kInfinite = std::numeric_limits<int>::max();
  static constexpr std::uint8_t kFree = 0, kSource = 1, kSink = 2;

  struct Node
  {
    Capacity terminal = 0;    // residual: > 0 source → node, < 0 node → sink
    int parent = kNone;       // the arc node → parent, kTerminal, or kNone
    int next_active = kNone;  // the queue link; kNone = not queued, the node itself = the last one
    int timestamp = 0;        // time_ when distance was last known right
    int distance = 0;         // arcs to the terminal, a heuristic for choosing short paths
    int first_extra = kNone;  // first extra out-arc
    std::uint8_t tree = kFree;
    std::uint8_t grid_arcs = 0;  // bit d: the grid arc in direction d exists
  };

  void link(int arc, int from, int to, Capacity capacity)
  {
    const std::size_t k = static_cast<std::size_t>(arc - grid_arc_end_);
    extra_head_[k] = to;
    extra_next_[k] = nodes_[from].first_extra;
    residual_[arc] = capacity;
    nodes_[from].first_extra = arc;
  }

  int head(int arc) const
  {
    return arc < grid_arc_end_ ? (arc >> 2) + delta_[arc & 3] : extra_head_[arc - grid_arc_end_];
  }
  /// The reverse of \p arc, whose head is \p arc_head.
  int sister(int arc, int arc_head) const { return arc < grid_arc_end_ ? 4 * arc_head + ((arc & 3) ^ 2) : arc ^ 1; }

  /// Calls visit(arc, head) for each out-arc of \p node until it returns true; returns whether it did.
  template <class Visit>
  bool forEachArc(int node, Visit&& visit) const
  {
    const Node& n = nodes_[node];
    for (unsigned bits = n.grid_arcs; bits != 0; bits &= bits - 1) {
      const int d = __builtin_ctz(bits);
      if (visit(4 * node + d, node + delta_[d]))
        return true;
    }
    for (int a = n.first_extra; a != kNone; a = extra_next_[a - grid_arc_end_])
      if (visit(a, extra_head_[a - grid_arc_end_]))
        return true;
    return false;
  }

  /// Residual capacity of the arc \p arc (head \p arc_head) or its reverse, whichever points the way \p tree
  /// grows: away from the source in S, towards the sink in T.
  Capacity growResidual(std::uint8_t tree, int arc, int arc_head) const
  {
    return tree == kSource ? residual_[arc] : residual_[sister(arc, arc_head)];
  }

  /// Sends flow along the grid's straight lines before the trees grow: in every run of sites joined by arcs in
  /// \p forward's direction, from the sites with source capacity to those with sink capacity, that way and then back
  /// (pushAlong()). Like pushShortPaths() it spares the trees the many augmentations of short paths and the orphans
  /// each leaves; any flow sent is part of a maximum flow's worth.
  Capacity pushRunPaths(int forward, int backward)
  {
    Capacity flow = 0;
    for (const int first : cut_sites_) {
      if ((nodes_[first].grid_arcs & (1u << backward)) != 0)
        continue;  // not the first site of its run
      int length = 1;
      for (int s = first; (nodes_[s].grid_arcs & (1u << forward)) != 0; s += delta_[forward])
        ++length;
      if (length > 1) {
        flow += pushAlong(first, length, forward);
        flow += pushAlong(first + (length - 1) * delta_[forward], length, backward);
      }
    }
    return flow;
  }

  /// The flow from the source through the sites first, first + δ, ... (\p length of them, δ the step of
  /// \p direction, joined by arcs that way) to the sink, one sweep: each site's source capacity joins a supply that
  /// travels on, the sites' sink capacity takes from the nearest supply first, and where an arc holds less than the
  /// supply passing it the farthest part stays behind. Every unit of supply is sent at most once, to a sink it
  /// reaches within every arc's capacity (the flow through an arc is what crosses it from the supply that passed
  /// it), so the sweep is linear in the run.
  Capacity pushAlong(int first, int length, int direction)
  {
    const int step = delta_[direction];
    supply_.clear();
    std::size_t oldest = 0;  // supply_[oldest, end): unsent supply, farthest first
    Capacity total = 0;      // of the unsent supply
    crossing_.assign(static_cast<std::size_t>(length), 0);
    Capacity flow = 0;
    for (int k = 0; k < length; ++k) {
      const int site = first + k * step;
      if (k > 0) {
        const Capacity room = residual_[4 * (site - step) + direction];
        while (total > room) {
          Supply& far = supply_[oldest];
          const Capacity drop = std::min(far.amount, total - room);
          far.amount -= drop;
          total -= drop;
          if (far.amount == 0)
            ++oldest;
        }
      }
      Node& n = nodes_[site];
      while (n.terminal < 0 && total > 0) {
        Supply& near = supply_.back();
        const Capacity sent = std::min(near.amount, -n.terminal);
        near.amount -= sent;
        total -= sent;
        n.terminal += sent;
        nodes_[first + near.position * step].terminal -= sent;
        crossing_[static_cast<std::size_t>(near.position)] += sent;  // from near.position's arc on
        crossing_[static_cast<std::size_t>(k)] -= sent;              // up to site k
        flow += sent;
        if (near.amount == 0)
          supply_.pop_back();
      }
      if (n.terminal > 0) {
        supply_.push_back({k, n.terminal});
        total += n.terminal;
      }
    }
    Capacity through = 0;
    for (int k = 0; k + 1 < length; ++k) {
      through += crossing_[static_cast<std::size_t>(k)];
      if (through == 0)
        continue;
      const int site = first + k * step;
      const int arc = 4 * site + direction;
      residual_[arc] -= through;
      residual_[sister(arc, site + step)] += through;
    }
    return flow;
  }

  /// Saturates the paths source → s → t → sink along single grid arcs before the trees grow. On a noisy grid most of
  /// the flow takes such a path; pushing it here, in one sweep, spares the trees their many one-arc augmentations
  /// and the orphans each leaves. Any flow pushed is part of a maximum flow's worth: the algorithm then finds the rest.
  Capacity pushShortPaths()
  {
    Capacity flow = 0;
    for (const int s : cut_sites_) {
      Node& n = nodes_[s];
      for (unsigned bits = n.grid_arcs; bits != 0 && n.terminal > 0; bits &= bits - 1) {
        const int d = __builtin_ctz(bits);
        const int t = s + delta_[d];
        Node& m = nodes_[t];
        const int arc = 4 * s + d;
        if (m.terminal >= 0 || residual_[arc] == 0)
          continue;
        const Capacity delta = std::min({n.terminal, -m.terminal, residual_[arc]});
        n.terminal -= delta;
        m.terminal += delta;
        residual_[arc] -= delta;
        residual_[sister(arc, t)] += delta;
        flow += delta;
      }
    }
    return flow;
  }

  void initTrees()
  {
    active_head_ = active_tail_ = kNone;
    time_ = 0;
    for (const int s : cut_sites_)
      initNode(s);
    for (int i = sites_; i < static_cast<int>(nodes_.size()); ++i)
      initNode(i);
  }

  void initNode(int node)
  {
    Node& n = nodes_[node];
    n.next_active = kNone;
    n.timestamp = 0;
    n.distance = 1;
    if (n.terminal == 0) {
      n.tree = kFree;
      n.parent = kNone;
      return;
    }
    n.tree = n.terminal > 0 ? kSource : kSink;
    n.parent = kTerminal;
    pushActive(node);
  }

  void pushActive(int node)
  {
    Node& n = nodes_[node];
    if (n.next_active != kNone)
      return;
    n.next_active = node;
    if (active_tail_ == kNone)
      active_head_ = node;
    else
      nodes_[active_tail_].next_active = node;
    active_tail_ = node;
  }

  /// The next active node still in a tree, or kNone.
  int popActive()
  {
    while (active_head_ != kNone) {
      const int node = active_head_;
      Node& n = nodes_[node];
      active_head_ = n.next_active == node ? kNone : n.next_active;
      if (active_head_ == kNone)
        active_tail_ = kNone;
      n.next_active = kNone;
      if (n.tree != kFree)
        return node;
    }
    return kNone;
  }

  /// Grows the tree of \p node through its arcs; returns the arc S → T where the trees touch, or kNone.
  int grow(int node) { return nodes_[node].tree == kSource ? growTree<kSource>(node) : growTree<kSink>(node); }

  template <std::uint8_t kTree>
  int growTree(int node)
  {
    const Node& n = nodes_[node];
    int bridge = kNone;
    forEachArc(node, [&](int a, int other) {
      if (growResidual(kTree, a, other) == 0)
        return false;
      Node& m = nodes_[other];
      if (m.tree == kFree) {
        m.tree = kTree;
        m.parent = sister(a, other);
        m.timestamp = n.timestamp;
        m.distance = n.distance + 1;
        pushActive(other);
      } else if (m.tree != kTree) {
        bridge = kTree == kSource ? a : sister(a, other);
        return true;
      } else if (m.timestamp <= n.timestamp && m.distance > n.distance) {
        // A shorter path to the terminal through node. Along every tree path (timestamp, -distance) strictly
        // decreases towards the terminal, so node cannot be below other and no cycle forms.
        m.parent = sister(a, other);
        m.timestamp = n.timestamp;
        m.distance = n.distance + 1;
      }
      return false;
    });
    return bridge;
  }

  /// Pushes the bottleneck along source → ... → tail(bridge) → head(bridge) → ... → sink; the nodes whose arc to
  /// their parent saturates become orphans.
  Capacity augment(int bridge)
  {
    const int t_node = head(bridge);
    const int bridge_back = sister(bridge, t_node);
    const int s_node = head(bridge_back);
    Capacity delta = residual_[bridge];
    for (int x = s_node;;) {
      const int up = nodes_[x].parent;  // x → parent; the flow runs parent → x
      if (up == kTerminal) {
        delta = std::min(delta, nodes_[x].terminal);
        break;
      }
      const int parent = head(up);
      delta = std::min(delta, residual_[sister(up, parent)]);
      x = parent;
    }
    for (int x = t_node;;) {
      const int up = nodes_[x].parent;  // x → parent, the way the flow runs
      if (up == kTerminal) {
        delta = std::min(delta, -nodes_[x].terminal);
        break;
      }
      delta = std::min(delta, residual_[up]);
      x = head(up);
    }

    residual_[bridge] -= delta;
    residual_[bridge_back] += delta;
    for (int x = s_node;;) {
      const int up = nodes_[x].parent;
      if (up == kTerminal) {
        nodes_[x].terminal -= delta;
        if (nodes_[x].terminal == 0)
          makeOrphan(x);
        break;
      }
      const int parent = head(up);
      const int down = sister(up, parent);
      residual_[down] -= delta;
      residual_[up] += delta;
      if (residual_[down] == 0)
        makeOrphan(x);
      x = parent;
    }
    for (int x = t_node;;) {
      const int up = nodes_[x].parent;
      if (up == kTerminal) {
        nodes_[x].terminal += delta;
        if (nodes_[x].terminal == 0)
          makeOrphan(x);
        break;
      }
      const int parent = head(up);
      residual_[up] -= delta;
      residual_[sister(up, parent)] += delta;
      if (residual_[up] == 0)
        makeOrphan(x);
      x = parent;
    }
    return delta;
  }

  void makeOrphan(int node)
  {
    nodes_[node].parent = kNone;
    orphans_.push_back(node);
  }

  /// Arcs from \p node to its tree's terminal through valid parents, or kInfinite when the path ends at an orphan.
  /// Stamps the nodes of a path found with time_ and their distance, so later walks stop there.
  int distanceToTerminal(int node)
  {
    int distance = 0;
    for (int x = node;;) {
      Node& n = nodes_[x];
      if (n.timestamp == time_) {
        distance += n.distance;
        break;
      }
      if (n.parent == kNone)
        return kInfinite;
      ++distance;
      if (n.parent == kTerminal) {
        n.timestamp = time_;
        n.distance = 1;
        break;
      }
      x = head(n.parent);
    }
    int d = distance;
    for (int x = node; nodes_[x].timestamp != time_; x = head(nodes_[x].parent)) {
      nodes_[x].timestamp = time_;
      nodes_[x].distance = d--;
    }
    return distance;
  }

  /// Every orphan takes the closest neighbour in its tree that still reaches the terminal as its parent, or falls
  /// free: then its children become orphans and its neighbours in the tree that could grow into it become active.
  void adopt()
  {
    for (std::size_t i = 0; i < orphans_.size(); ++i) {
      const int orphan = orphans_[i];
      const std::uint8_t tree = nodes_[orphan].tree;
      int best_arc = kNone, best_distance = kInfinite;
      forEachArc(orphan, [&](int a, int other) {
        // The candidate parent must reach the orphan: other → orphan in S, orphan → other in T.
        if (nodes_[other].tree != tree || nodes_[other].parent == kNone ||
            (tree == kSource ? residual_[sister(a, other)] : residual_[a]) == 0)
          return false;
        const int distance = distanceToTerminal(other);
        if (distance < best_distance) {
          best_distance = distance;
          best_arc = a;
        }
        return false;
      });
      Node& o = nodes_[orphan];
      if (best_arc != kNone) {
        o.parent = best_arc;
        o.timestamp = time_;
        o.distance = best_distance + 1;
        continue;
      }
      forEachArc(orphan, [&](int a, int other) {
        Node& m = nodes_[other];
        if (m.tree != tree)
          return false;
        if ((tree == kSource ? residual_[sister(a, other)] : residual_[a]) > 0)
          pushActive(other);
        if (m.parent >= 0 && head(m.parent) == orphan)
          makeOrphan(other);
        return false;
      });
      o.tree = kFree;
    }
    orphans_.clear();
  }

  int sites_ = 0;
  int delta_[4] = {0, 0, 0, 0};  // node index steps of the four directions
  int grid_arc_end_ = 0;         // the first extra arc
  int extra_end_ = 0;            // one past the last extra arc
  std::vector<Node> nodes_;
  std::vector<Capacity> residual_;            // grid arcs 4·s + d, then extra arcs
  std::vector<int> extra_head_, extra_next_;  // extra arc k = grid_arc_end_ + k
  std::vector<int> cut_sites_;                // the sites of this cut, in addSite() order
  std::size_t dense_sites_ = 0;               // those with a terminal arc
  struct Supply
  {
    int position;     // in the run pushAlong() sweeps
    Capacity amount;  // not yet sent
  };
  std::vector<Supply> supply_;      // pushAlong()'s scratch
  std::vector<Capacity> crossing_;  // pushAlong()'s scratch: flow changes per arc, summed along the run
  std::vector<int> orphans_;        // FIFO: read from the front, appended to during adoption
  int active_head_ = kNone, active_tail_ = kNone;
  int time_ = 0;
};

}  // namespace detail
}  // namespace facade
