#include "facade/graph_cut_mrf.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "facade/errors.h"
#include "grid_max_flow.h"
#include "max_flow_solver.h"

namespace facade {

namespace {

using Capacity = detail::GridMaxFlow::Capacity;

// The quantised terms of one solve add up to less than 2^kCapacityBits, so no capacity, residual, node excess or
// flow can pass int64's 2^63 even with the rounding of every term on top.
constexpr int kCapacityBits = 61;
// Caps the scale of costs that are all tiny (a sum near 1e-300 would ask for 2^1000 and more).
constexpr int kMaxScaleExponent = 960;

/// The four neighbours of a site, numbered as GridMaxFlow numbers its grid arcs.
enum Towards : int
{
  kToRight = 0,
  kToDown = 1,
  kToLeft = 2,
  kToUp = 3
};
static_assert(static_cast<int>(kToRight) == static_cast<int>(detail::GridMaxFlow::kRight) &&
                  static_cast<int>(kToDown) == static_cast<int>(detail::GridMaxFlow::kDown),
              "GraphCutMrf's directions are GridMaxFlow's");

constexpr unsigned bit(Towards d)
{
  return 1u << d;
}

[[noreturn]] void fail(const std::string& where, const std::string& what)
{
  throw InputError("GraphCutMrf::" + where + ": " + what);
}

std::string range(int end)
{
  return "[0, " + std::to_string(end) + ")";
}

void checkCost(const char* where, double cost, bool non_negative)
{
  if (!std::isfinite(cost))
    fail(where, "cost " + std::to_string(cost) + " is not finite");
  if (non_negative && cost < 0.0)
    fail(where, "cost " + std::to_string(cost) + " is negative");
}

/// checkCost() on each of \p costs, the loop free of the message's strings.
void checkCosts(const char* where, const std::vector<double>& costs, bool non_negative)
{
  for (const double c : costs)
    if (!std::isfinite(c) || (non_negative && c < 0.0))
      checkCost(where, c, non_negative);
}

}  // namespace

struct GraphCutMrf::Impl
{
  Impl(int width_, int height_, int labels_) { reset(width_, height_, labels_); }

  /// The energy of a new GraphCutMrf (all costs 0, every site active, no initial labels) in the buffers this one
  /// already holds; the max-flow choice stays.
  void reset(int width_, int height_, int labels_)
  {
    width = width_;
    height = height_;
    label_count = labels_;
    sites = width_ * height_;
    active.assign(static_cast<std::size_t>(sites), 1);
    data.assign(static_cast<std::size_t>(sites) * labels_, 0.0);
    uniform_weight = 0.0;
    per_edge = false;
    horizontal.clear();
    vertical.clear();
    label_costs.assign(static_cast<std::size_t>(labels_), 0.0);
    initial.clear();
    labels.clear();
    solved = false;
    start_stale = true;
    indexActive();
  }

  int width = 0, height = 0, label_count = 0, sites = 0;
  std::vector<std::uint8_t> active;       // 1: the site takes part
  std::vector<std::uint8_t> next_active;  // setActiveMask()'s scratch
  // D_s(l) at l·N + s: label-major, so that an expansion reads D(α) and D(l_s) in near-sequential runs rather than
  // two scattered entries of every site's L.
  std::vector<double> data;
  double uniform_weight = 0.0;
  bool per_edge = false;
  std::vector<double> horizontal, vertical;  // when per_edge
  std::vector<double> label_costs;
  std::vector<int> initial;                       // empty: start from the cheapest data costs
  std::shared_ptr<detail::MaxFlowSolver> solver;  // a test's max-flow instead of grid (max_flow_solver.h)

  // The current labelling: solve()'s result until the mask or the initial labels change; before that, the labelling
  // solve() would start from, recomputed on demand after the data costs change.
  mutable std::vector<int> labels;
  bool solved = false;
  mutable bool start_stale = true;

  // One solve's quantisation: a cost c enters the cut as round(c·scale).
  double scale = 1.0;
  Capacity uniform_weight_q = 0;
  std::vector<Capacity> horizontal_q, vertical_q, label_costs_q;
  bool label_costs_on = false;           // some label cost quantises above 0
  std::vector<int> label_use;            // active sites per label in the labelling being expanded
  std::vector<std::uint8_t> label_seen;  // terms()' scratch during a solve
  std::vector<int> active_sites;         // the active sites in row order, kept by indexActive()
  std::vector<std::uint8_t> neighbours;  // per active site, bit(d): its neighbour towards d is active
  std::vector<Capacity> edge_sum_q;      // per active site, the sum of its edges' quantised weights (per solve)
  // buildExpansion()'s scratch: the sites that may switch to α (the cut's nodes), as a list in row order and as a
  // flag per site, with their quantised D_s(α) - D_s(l_s).
  std::vector<int> free_sites, kept_sites;
  std::vector<std::uint8_t> free_site;
  std::vector<Capacity> move_cost, most_saved;
  std::vector<int> switched;           // expand()'s result: the sites its cut moves to α
  std::vector<int> working, proposal;  // solve()'s labelling and solveBinary()'s cut, kept for their memory
  detail::GridMaxFlow grid;

  bool isActive(int site) const { return active[site] != 0; }

  void checkLabel(const char* where, int label) const
  {
    if (label < 0 || label >= label_count)
      fail(where, "label " + std::to_string(label) + " is out of range " + range(label_count));
  }

  /// Lists the active sites and their active neighbours: every pass over the grid after this reads only these.
  void indexActive()
  {
    active_sites.clear();
    neighbours.assign(static_cast<std::size_t>(sites), 0);
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) {
        const int s = v * width + u;
        if (!isActive(s))
          continue;
        active_sites.push_back(s);
        neighbours[s] = static_cast<std::uint8_t>((u + 1 < width && isActive(s + 1) ? bit(kToRight) : 0u) |
                                                  (v + 1 < height && isActive(s + width) ? bit(kToDown) : 0u) |
                                                  (u > 0 && isActive(s - 1) ? bit(kToLeft) : 0u) |
                                                  (v > 0 && isActive(s - width) ? bit(kToUp) : 0u));
      }
  }
  double& dataCost(int site, int label) { return data[static_cast<std::size_t>(label) * sites + site]; }
  double dataCost(int site, int label) const { return data[static_cast<std::size_t>(label) * sites + site]; }

  /// round(cost·scale), halves away from zero as std::llround but without its library call and branches in the hot
  /// loop; exact below 2^63 since cost·scale - trunc(cost·scale) is.
  Capacity quantise(double cost) const
  {
    const double scaled = cost * scale;
    const Capacity truncated = static_cast<Capacity>(scaled);
    const double fraction = scaled - static_cast<double>(truncated);
    return truncated + static_cast<Capacity>(fraction >= 0.5) - static_cast<Capacity>(fraction <= -0.5);
  }
  bool anyLabelCost() const
  {
    return std::any_of(label_costs.begin(), label_costs.end(), [](double h) { return h > 0.0; });
  }
  /// One edge from each site to the auxiliary node of its label and one from α's.
  std::size_t maxAuxEdges() const { return anyLabelCost() ? 2 * static_cast<std::size_t>(sites) : 0; }

  /// The lowest label among the cheapest.
  int cheapestLabel(int site) const
  {
    int best = 0;
    for (int l = 1; l < label_count; ++l)
      if (dataCost(site, l) < dataCost(site, best))
        best = l;
    return best;
  }

  void startingLabels(std::vector<int>& start) const
  {
    start.assign(static_cast<std::size_t>(sites), -1);
    for (const int s : active_sites)
      start[s] = initial.empty() ? cheapestLabel(s) : initial[s];
  }

  const std::vector<int>& current() const
  {
    if (!solved && start_stale) {
      startingLabels(labels);
      start_stale = false;
    }
    return labels;
  }

  /// Initial labels in 0..L-1 on every site of \p mask (the values elsewhere are not used).
  void checkInitial(const std::string& where, const std::vector<int>& start,
                    const std::vector<std::uint8_t>& mask) const
  {
    for (int s = 0; s < sites; ++s) {
      if (start[s] < -1 || start[s] >= label_count)
        fail(where, "initial label " + std::to_string(start[s]) + " of site " + std::to_string(s) +
                        " is out of range " + range(label_count) + " (or -1 on an inactive site)");
      if (mask[s] != 0 && start[s] < 0)
        fail(where, "site " + std::to_string(s) + " is active but its initial label is -1");
    }
  }

  /// -1 exactly on the inactive sites, 0..L-1 on the others.
  void checkLabelling(const std::string& where, const std::vector<int>& l) const
  {
    if (static_cast<int>(l.size()) != sites)
      fail(where,
           "the labelling has " + std::to_string(l.size()) + " entries, expected W·H = " + std::to_string(sites));
    for (int s = 0; s < sites; ++s) {
      if (!isActive(s) && l[s] != -1)
        fail(where, "site " + std::to_string(s) + " is inactive but labelled " + std::to_string(l[s]));
      if (isActive(s) && (l[s] < 0 || l[s] >= label_count))
        fail(where, "label " + std::to_string(l[s]) + " of site " + std::to_string(s) + " is out of range " +
                        range(label_count));
    }
  }

  /// Calls visit(t, d) for each neighbour t of site \p s towards d among \p around's bits; d is a constant at each
  /// call, so weightQ() and the like fold to one load.
  template <class Visit>
  void forEachNeighbour(int s, unsigned around, Visit&& visit) const
  {
    if ((around & bit(kToRight)) != 0)
      visit(s + 1, kToRight);
    if ((around & bit(kToDown)) != 0)
      visit(s + width, kToDown);
    if ((around & bit(kToLeft)) != 0)
      visit(s - 1, kToLeft);
    if ((around & bit(kToUp)) != 0)
      visit(s - width, kToUp);
  }

  /// w of the edge from site \p s towards \p d, and its quantised value; the neighbour must exist.
  double weight(int s, Towards d) const { return per_edge ? edgeEntry(horizontal, vertical, s, d) : uniform_weight; }
  Capacity weightQ(int s, Towards d) const
  {
    return per_edge ? edgeEntry(horizontal_q, vertical_q, s, d) : uniform_weight_q;
  }
  /// Edge (u, v)-(u+1, v) is horizontal[v·(W-1) + u] = horizontal[s - v], (u, v)-(u, v+1) is vertical[s].
  template <class T>
  T edgeEntry(const std::vector<T>& h, const std::vector<T>& vert, int s, Towards d) const
  {
    switch (d) {
      case kToRight:
        return h[s - s / width];
      case kToDown:
        return vert[s];
      case kToLeft:
        return h[s - 1 - s / width];
      case kToUp:
        break;
    }
    return vert[s - width];
  }

  /// \p used: a scratch buffer.
  EnergyTerms terms(const std::vector<int>& l, std::vector<std::uint8_t>& used) const
  {
    EnergyTerms e;
    used.assign(static_cast<std::size_t>(label_count), 0);
    for (const int s : active_sites) {
      e.data += dataCost(s, l[s]);
      used[l[s]] = 1;
      const unsigned around = neighbours[s];
      if ((around & bit(kToRight)) != 0 && l[s + 1] != l[s])
        e.smoothness += weight(s, kToRight);
      if ((around & bit(kToDown)) != 0 && l[s + width] != l[s])
        e.smoothness += weight(s, kToDown);
    }
    for (int label = 0; label < label_count; ++label)
      if (used[label])
        e.label += label_costs[label];
    return e;
  }

  EnergyTerms terms(const std::vector<int>& l) const
  {
    std::vector<std::uint8_t> used;
    return terms(l, used);
  }

  static double sum(const EnergyTerms& e) { return e.data + e.smoothness + e.label; }

  /// During a solve: no allocation.
  double energyOfMove(const std::vector<int>& l) { return sum(terms(l, label_seen)); }

  /// Picks this solve's scale, the largest power of two that keeps the sum of every term any cut can hold below
  /// 2^kCapacityBits: per site the spread of its data costs, per edge 2w (its arcs, or its arc and the terminal
  /// term folded from it), per label h·(sites + 1) (the auxiliary node's terminal arc and its arcs to the sites).
  /// A power of two keeps integer costs integral, so their cuts are exact.
  void chooseScale()
  {
    double total = 0.0;
    double probe = 0.0;  // Σ (c - c): 0 unless some cost is not finite (dataCosts() writes are checked here)
    for (const int s : active_sites) {
      double lowest = dataCost(s, 0), highest = lowest;
      probe += lowest - lowest;
      for (int l = 1; l < label_count; ++l) {
        const double c = dataCost(s, l);
        probe += c - c;
        lowest = std::min(lowest, c);
        highest = std::max(highest, c);
      }
      total += highest - lowest;
      if ((neighbours[s] & bit(kToRight)) != 0)
        total += 2.0 * weight(s, kToRight);
      if ((neighbours[s] & bit(kToDown)) != 0)
        total += 2.0 * weight(s, kToDown);
    }
    double label_total = 0.0;
    for (const double h : label_costs)
      label_total += h;
    total += label_total * (static_cast<double>(active_sites.size()) + 1.0);
    if (probe != 0.0)
      for (const int s : active_sites)
        for (int l = 0; l < label_count; ++l)
          if (!std::isfinite(dataCost(s, l)))
            fail("solve", "data cost " + std::to_string(dataCost(s, l)) + " of label " + std::to_string(l) +
                              " at site " + std::to_string(s) + " is not finite");
    if (!std::isfinite(total))
      fail("solve", "the costs are too large to quantise (their sum overflows a double)");
    scale = total > 0.0 ? std::ldexp(1.0, std::min(kCapacityBits - 1 - std::ilogb(total), kMaxScaleExponent)) : 1.0;

    uniform_weight_q = quantise(uniform_weight);
    const auto quantiseAll = [this](const std::vector<double>& costs, std::vector<Capacity>& out) {
      out.resize(costs.size());
      std::transform(costs.begin(), costs.end(), out.begin(), [this](double c) { return quantise(c); });
    };
    quantiseAll(horizontal, horizontal_q);
    quantiseAll(vertical, vertical_q);
    quantiseAll(label_costs, label_costs_q);
    label_costs_on = std::any_of(label_costs_q.begin(), label_costs_q.end(), [](Capacity h) { return h > 0; });
  }

  /// The binary energy of expanding \p alpha from \p from (Kolmogorov, Zabih 2004), x_s = 1 (the sink side) when
  /// site s switches to α. Sites labelled α cannot change: they are left out of the graph, their edges folded
  /// into their neighbours' terminal arcs. Node N + l is the auxiliary node of label l's cost (Delong et al.
  /// 2012).
  ///
  /// Nor can a site switch whose data cost would rise by more than all it could save: its edges' weights (each
  /// saves at most w) and its label's cost (staying can make it used, at most h_l). Whatever the others do, turning
  /// such a site back lowers the (quantised) energy strictly, so every minimum cut keeps it: fixing it at x_s = 0
  /// leaves the same minimum cuts on the other sites. It is left out like a site of α. A fixed site saves its
  /// neighbours less (an edge to it saves nothing, or costs w when both share a label), so fixing runs on through
  /// the sites it bounds anew until none is left to fix; each step keeps every minimum cut of the problem before it.
  /// This shrinks most expansions to the sites near α's optimum and the borders between labels.
  template <class Flow>
  void buildExpansion(Flow& flow, int alpha, const std::vector<int>& from)
  {
    if (per_edge)
      buildExpansion<Flow, false>(flow, alpha, from);
    else
      buildExpansion<Flow, true>(flow, alpha, from);
  }

  /// \p kUniform: every edge weighs uniform_weight_q (the weight's loads and branch out of the loops).
  template <class Flow, bool kUniform>
  void buildExpansion(Flow& flow, int alpha, const std::vector<int>& from)
  {
    const auto weightQ = [this](int s, Towards d) { return kUniform ? uniform_weight_q : this->weightQ(s, d); };
    label_use.assign(static_cast<std::size_t>(label_count), 0);
    if (label_costs_on)
      for (const int s : active_sites)
        ++label_use[from[s]];
    // h_α·[some site switches to α] = min_z h_α·z + Σ_s h_α·(1 - z)·x_s: paid unless no site switches. Only while
    // α is unused; once used, its cost is a constant.
    const Capacity alpha_cost = label_use[alpha] == 0 ? label_costs_q[alpha] : 0;
    const int alpha_node = sites + alpha;

    // Which sites may switch: the others are fixed at x_s = 0 and left out of the graph. most_saved[s] bounds
    // what switching s can save, given the sites fixed so far: h_l, plus w for each edge to a site that may switch
    // or is α's (both at α after the move), less w for each to a fixed site of s's label (the move cuts it) and
    // nothing for a fixed site of another label (cut before and after). Fixing a site lowers its neighbours'
    // bounds, which may fix them in turn.
    flow.clear();
    free_sites.clear();
    for (const int s : active_sites) {
      const int label = from[s];
      free_site[s] = 0;
      if (label == alpha)
        continue;
      move_cost[s] = quantise(dataCost(s, alpha) - dataCost(s, label));
      if (move_cost[s] <= edge_sum_q[s] + label_costs_q[label]) {
        free_site[s] = 1;
        free_sites.push_back(s);
      }
    }
    // The bound of each site left, now that its fixed neighbours are known; those it fixes are fixed together.
    kept_sites.clear();
    for (const int s : free_sites) {
      const int label = from[s];
      const unsigned around = neighbours[s];
      Capacity bound = label_costs_q[label];
      forEachNeighbour(s, around, [&](int t, Towards d) {
        if (free_site[t] || from[t] == alpha)
          bound += weightQ(s, d);
        else if (from[t] == label)
          bound -= weightQ(s, d);
      });
      most_saved[s] = bound;
      if (move_cost[s] > bound)
        kept_sites.push_back(s);
    }
    for (const int k : kept_sites)
      free_site[k] = 0;
    // Then each site fixed lowers the bounds of its neighbours still free, which may fix them in turn.
    for (std::size_t i = 0; i < kept_sites.size(); ++i) {
      const int k = kept_sites[i];
      forEachNeighbour(k, neighbours[k], [&](int t, Towards d) {
        if (!free_site[t])
          return;
        const Capacity w = weightQ(k, d);
        most_saved[t] -= from[t] == from[k] ? 2 * w : w;
        if (move_cost[t] > most_saved[t]) {
          free_site[t] = 0;
          kept_sites.push_back(t);
        }
      });
    }
    free_sites.erase(std::remove_if(free_sites.begin(), free_sites.end(), [this](int s) { return !free_site[s]; }),
                     free_sites.end());
    // h_l·y·(1 - x_s) for a fixed site s of a label l ≠ α (x_s = 0): the auxiliary node's arc from the source.
    if (label_costs_on)
      for (const int s : active_sites)
        if (from[s] != alpha && !free_site[s] && label_costs_q[from[s]] > 0)
          flow.addTerminal(sites + from[s], label_costs_q[from[s]]);

    for (const int s : free_sites) {
      const int label = from[s];
      Capacity terminal = move_cost[s];
      // h_l·[some site of l stays l] = min_y h_l·(1 - y) + Σ_{s∈P_l} h_l·y·(1 - x_s).
      if (label_costs_q[label] > 0)
        flow.addEdge(s, sites + label, label_costs_q[label], 0);
      if (alpha_cost > 0)
        flow.addEdge(alpha_node, s, alpha_cost, 0);
      // Each edge's arcs are set by its left or top end. An edge with a fixed end (of α, or kept at x = 0) is a term
      // on the other end alone: E(0, x_t) or E(x_s, 0).
      const unsigned around = neighbours[s];
      unsigned arcs = 0;
      if ((around & bit(kToLeft)) != 0) {
        const PottsMove move = pottsMove(from[s - 1], label, alpha, weightQ(s, kToLeft));
        terminal += move.neighbour;
        if (free_site[s - 1])
          arcs |= bit(kToLeft);
        else
          terminal += move.forward;
      }
      if ((around & bit(kToUp)) != 0) {
        const PottsMove move = pottsMove(from[s - width], label, alpha, weightQ(s, kToUp));
        terminal += move.neighbour;
        if (free_site[s - width])
          arcs |= bit(kToUp);
        else
          terminal += move.forward;
      }
      if ((around & bit(kToRight)) != 0) {
        const PottsMove move = pottsMove(label, from[s + 1], alpha, weightQ(s, kToRight));
        terminal += move.owner;
        if (free_site[s + 1]) {
          arcs |= bit(kToRight);
          flow.setGridEdge(s, Flow::kRight, move.forward, move.backward);
        } else {
          terminal += move.backward;
        }
      }
      if ((around & bit(kToDown)) != 0) {
        const PottsMove move = pottsMove(label, from[s + width], alpha, weightQ(s, kToDown));
        terminal += move.owner;
        if (free_site[s + width]) {
          arcs |= bit(kToDown);
          flow.setGridEdge(s, Flow::kDown, move.forward, move.backward);
        } else {
          terminal += move.backward;
        }
      }
      flow.addSite(s, terminal, arcs);
    }
    for (int label = 0; label < label_count; ++label)
      if (label != alpha && label_use[label] > 0 && label_costs_q[label] > 0)
        flow.addTerminal(sites + label, -label_costs_q[label]);
    if (alpha_cost > 0)
      flow.addTerminal(alpha_node, alpha_cost);
  }

  /// w·[l_s ≠ l_t] after the move, for the edge from s (the owner) to t: terminal terms of s and t, capacities of
  /// the arcs s → t and t → s.
  struct PottsMove
  {
    Capacity owner = 0, neighbour = 0, forward = 0, backward = 0;
  };

  /// E00 = w·[l_s ≠ l_t], E01 = w·[l_s ≠ α], E10 = w·[l_t ≠ α], E11 = 0 (x = 1: switch to α).
  static PottsMove pottsMove(int ls, int lt, int alpha, Capacity w)
  {
    PottsMove move;
    if (ls == alpha && lt == alpha)
      return move;
    if (lt == alpha) {  // w·(1 - x_s)
      move.owner = -w;
    } else if (ls == alpha) {  // w·(1 - x_t)
      move.neighbour = -w;
    } else if (ls == lt) {  // w·[x_s ≠ x_t]
      move.forward = move.backward = w;
    } else {  // w·(1 - x_s·x_t) = w·(1 - x_s) + w·x_s·(1 - x_t)
      move.owner = -w;
      move.backward = w;
    }
    return move;
  }

  /// Cuts the expansion of \p alpha from \p from: switched lists the sites that move to α.
  template <class Flow>
  void expand(Flow& flow, int alpha, const std::vector<int>& from)
  {
    buildExpansion(flow, alpha, from);
    switched.clear();
    if (free_sites.empty())
      return;
    flow.maxFlow();
    for (const int s : free_sites)
      if (flow.isSinkSide(s))
        switched.push_back(s);
  }

  void expand(int alpha, const std::vector<int>& from)
  {
    if (solver)
      expand(*solver, alpha, from);
    else
      expand(grid, alpha, from);
  }

  /// Sizes the chosen backend's graph and the scratch buffers for this solve's cuts (after chooseScale()).
  void prepareCuts()
  {
    edge_sum_q.resize(static_cast<std::size_t>(sites));
    for (const int s : active_sites) {
      Capacity sum = 0;
      forEachNeighbour(s, neighbours[s], [&](int, Towards d) { sum += weightQ(s, d); });
      edge_sum_q[s] = sum;
    }
    free_site.assign(static_cast<std::size_t>(sites), 0);
    move_cost.resize(static_cast<std::size_t>(sites));
    most_saved.resize(static_cast<std::size_t>(sites));
    if (solver)
      solver->setGrid(width, height, label_count, maxAuxEdges());
    else
      grid.setGrid(width, height, label_count, maxAuxEdges());
  }

  /// Two labels: the expansion of label 1 from all 0 reaches every labelling, so its cut is the global optimum.
  void solveBinary(std::vector<int>& best, Summary& summary)
  {
    std::vector<int>& cut = proposal;
    cut.assign(static_cast<std::size_t>(sites), -1);
    for (const int s : active_sites)
      cut[s] = 0;
    expand(1, cut);
    for (const int s : switched)
      cut[s] = 1;
    const double energy = energyOfMove(cut);
    if (energy < summary.energy) {
      best.swap(cut);
      summary.energy = energy;
      summary.moves = 1;
    }
    summary.cycles = 1;
    summary.converged = true;
    summary.energies.push_back(summary.energy);
  }

  /// Alpha-expansion in label order. An expansion tried on the current labelling (or the one that made it) would
  /// only find it again, so it is skipped; once every label is, no move lowers the energy.
  void solveByExpansion(std::vector<int>& current_labels, int max_cycles, Summary& summary)
  {
    std::vector<int> before;  // the labels of the switched sites before the move
    std::vector<std::uint8_t> tried(static_cast<std::size_t>(label_count), 0);
    int tried_count = 0;
    for (int cycle = 1; cycle <= max_cycles && !summary.converged; ++cycle) {
      summary.cycles = cycle;
      for (int alpha = 0; alpha < label_count && !summary.converged; ++alpha) {
        if (tried[alpha])
          continue;
        expand(alpha, current_labels);
        if (!switched.empty()) {
          before.resize(switched.size());
          for (std::size_t i = 0; i < switched.size(); ++i) {
            before[i] = current_labels[switched[i]];
            current_labels[switched[i]] = alpha;
          }
          const double energy = energyOfMove(current_labels);
          if (energy < summary.energy) {
            summary.energy = energy;
            ++summary.moves;
            std::fill(tried.begin(), tried.end(), 0);
            tried_count = 0;
          } else {
            for (std::size_t i = 0; i < switched.size(); ++i)
              current_labels[switched[i]] = before[i];
          }
        }
        tried[alpha] = 1;
        ++tried_count;
        summary.energies.push_back(summary.energy);
        summary.converged = tried_count == label_count;
      }
    }
  }
};

namespace {

void checkShape(int width, int height, int labels)
{
  if (width < 1 || height < 1)
    fail("GraphCutMrf",
         "the grid is " + std::to_string(width) + "×" + std::to_string(height) + ", both sides must be >= 1");
  if (labels < 2)
    fail("GraphCutMrf", std::to_string(labels) + " labels, at least 2 needed");
}

}  // namespace

GraphCutMrf::GraphCutMrf(int width, int height, int labels)
{
  checkShape(width, height, labels);
  impl_ = std::make_unique<Impl>(width, height, labels);
}

void GraphCutMrf::reset(int width, int height, int labels)
{
  checkShape(width, height, labels);
  impl_->reset(width, height, labels);
}

GraphCutMrf::~GraphCutMrf() = default;
GraphCutMrf::GraphCutMrf(GraphCutMrf&&) noexcept = default;
GraphCutMrf& GraphCutMrf::operator=(GraphCutMrf&&) noexcept = default;

int GraphCutMrf::width() const
{
  return impl_->width;
}

int GraphCutMrf::height() const
{
  return impl_->height;
}

int GraphCutMrf::labelCount() const
{
  return impl_->label_count;
}

int GraphCutMrf::siteCount() const
{
  return impl_->sites;
}

void GraphCutMrf::setActiveMask(const std::vector<std::uint8_t>& mask)
{
  Impl& m = *impl_;
  if (!mask.empty() && static_cast<int>(mask.size()) != m.sites)
    fail("setActiveMask",
         "the mask has " + std::to_string(mask.size()) + " entries, expected W·H = " + std::to_string(m.sites));
  std::vector<std::uint8_t>& active = m.next_active;  // checked before it replaces the mask; both keep their memory
  active.assign(static_cast<std::size_t>(m.sites), 1);
  if (!mask.empty())
    std::transform(mask.begin(), mask.end(), active.begin(), [](std::uint8_t a) { return a != 0 ? 1 : 0; });
  if (!m.initial.empty())
    m.checkInitial("setActiveMask", m.initial, active);
  m.active.swap(active);
  m.indexActive();
  m.solved = false;
  m.start_stale = true;
}

void GraphCutMrf::setDataCost(int site, int label, double cost)
{
  Impl& m = *impl_;
  if (site < 0 || site >= m.sites)
    fail("setDataCost", "site " + std::to_string(site) + " is out of range " + range(m.sites));
  m.checkLabel("setDataCost", label);
  checkCost("setDataCost", cost, false);
  m.dataCost(site, label) = cost;
  m.start_stale = true;
}

void GraphCutMrf::setDataCosts(int label, const std::vector<double>& costs)
{
  Impl& m = *impl_;
  m.checkLabel("setDataCosts", label);
  if (costs.size() != static_cast<std::size_t>(m.sites))
    fail("setDataCosts", "got " + std::to_string(costs.size()) + " costs for label " + std::to_string(label) +
                             ", expected W·H = " + std::to_string(m.sites));
  checkCosts("setDataCosts", costs, false);
  std::copy(costs.begin(), costs.end(), m.data.begin() + static_cast<std::ptrdiff_t>(label) * m.sites);
  m.start_stale = true;
}

double* GraphCutMrf::dataCosts(int label)
{
  Impl& m = *impl_;
  m.checkLabel("dataCosts", label);
  m.start_stale = true;
  return m.data.data() + static_cast<std::ptrdiff_t>(label) * m.sites;
}

void GraphCutMrf::setDataCosts(const std::vector<double>& costs)
{
  Impl& m = *impl_;
  if (costs.size() != m.data.size())
    fail("setDataCosts",
         "got " + std::to_string(costs.size()) + " costs, expected W·H·L = " + std::to_string(m.data.size()));
  checkCosts("setDataCosts", costs, false);
  for (int s = 0; s < m.sites; ++s)
    for (int l = 0; l < m.label_count; ++l)
      m.dataCost(s, l) = costs[static_cast<std::size_t>(s) * m.label_count + l];
  m.start_stale = true;
}

void GraphCutMrf::setSmoothness(double weight)
{
  checkCost("setSmoothness", weight, true);
  Impl& m = *impl_;
  m.uniform_weight = weight;
  m.per_edge = false;
  m.horizontal.clear();
  m.vertical.clear();
}

void GraphCutMrf::setEdgeWeights(const std::vector<double>& horizontal, const std::vector<double>& vertical)
{
  Impl& m = *impl_;
  const std::size_t horizontal_size = static_cast<std::size_t>(m.width - 1) * m.height;
  const std::size_t vertical_size = static_cast<std::size_t>(m.width) * (m.height - 1);
  if (horizontal.size() != horizontal_size || vertical.size() != vertical_size)
    fail("setEdgeWeights", "got " + std::to_string(horizontal.size()) + " horizontal and " +
                               std::to_string(vertical.size()) + " vertical weights, expected (W-1)·H = " +
                               std::to_string(horizontal_size) + " and W·(H-1) = " + std::to_string(vertical_size));
  checkCosts("setEdgeWeights", horizontal, true);
  checkCosts("setEdgeWeights", vertical, true);
  m.per_edge = true;
  m.horizontal = horizontal;
  m.vertical = vertical;
}

void GraphCutMrf::setLabelCost(int label, double cost)
{
  Impl& m = *impl_;
  m.checkLabel("setLabelCost", label);
  checkCost("setLabelCost", cost, true);
  m.label_costs[label] = cost;
}

void GraphCutMrf::setInitialLabels(const std::vector<int>& labels)
{
  Impl& m = *impl_;
  if (static_cast<int>(labels.size()) != m.sites)
    fail("setInitialLabels",
         "got " + std::to_string(labels.size()) + " labels, expected W·H = " + std::to_string(m.sites));
  m.checkInitial("setInitialLabels", labels, m.active);
  m.initial = labels;
  m.solved = false;
  m.start_stale = true;
}

GraphCutMrf::Summary GraphCutMrf::solve(int max_cycles)
{
  if (max_cycles < 1)
    fail("solve", "max_cycles is " + std::to_string(max_cycles) + ", must be >= 1");
  Impl& m = *impl_;
  m.chooseScale();
  m.prepareCuts();
  std::vector<int>& labelling = m.working;
  m.startingLabels(labelling);
  Summary summary;
  summary.initial_energy = summary.energy = m.energyOfMove(labelling);
  if (m.label_count == 2)
    m.solveBinary(labelling, summary);
  else
    m.solveByExpansion(labelling, max_cycles, summary);
  m.labels.swap(labelling);
  m.solved = true;
  return summary;
}

void detail::GraphCutMrfAccess::setSolver(GraphCutMrf& mrf, std::shared_ptr<MaxFlowSolver> solver)
{
  mrf.impl_->solver = std::move(solver);
}

const std::vector<int>& GraphCutMrf::labels() const
{
  return impl_->current();
}

double GraphCutMrf::energy() const
{
  return Impl::sum(impl_->terms(impl_->current()));
}

double GraphCutMrf::energy(const std::vector<int>& labels) const
{
  impl_->checkLabelling("energy", labels);
  return Impl::sum(impl_->terms(labels));
}

GraphCutMrf::EnergyTerms GraphCutMrf::energyTerms(const std::vector<int>& labels) const
{
  impl_->checkLabelling("energyTerms", labels);
  return impl_->terms(labels);
}

}  // namespace facade
