#include "mrf_expansion.h"

#include <algorithm>

namespace facade::detail {

static_assert(static_cast<int>(kToRight) == static_cast<int>(GridMaxFlow::kRight) &&
                  static_cast<int>(kToDown) == static_cast<int>(GridMaxFlow::kDown),
              "GraphCutMrf's directions are GridMaxFlow's");

PottsMove pottsMove(int ls, int lt, int alpha, GridMaxFlow::Capacity w)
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

template <class Flow>
void ExpansionGraph::prepare(const MrfProblem& problem, Flow& flow)
{
  const std::size_t sites = static_cast<std::size_t>(problem.sites);
  free_site_.assign(sites, 0);
  move_cost_.resize(sites);
  most_saved_.resize(sites);
  // One edge from each site to the auxiliary node of its label and one from α's.
  const bool label_costs =
      std::any_of(problem.label_costs.begin(), problem.label_costs.end(), [](double h) { return h > 0.0; });
  flow.setGrid(problem.width, problem.height, problem.label_count, label_costs ? 2 * sites : 0);
}

template <class Flow>
void ExpansionGraph::expand(Flow& flow, const MrfProblem& problem, const MrfQuantiser& quantised, int alpha,
                            const std::vector<int>& from)
{
  if (problem.per_edge)
    build<Flow, false>(flow, problem, quantised, alpha, from);
  else
    build<Flow, true>(flow, problem, quantised, alpha, from);
  switched_.clear();
  if (free_sites_.empty())
    return;
  flow.maxFlow();
  for (const int s : free_sites_)
    if (flow.isSinkSide(s))
      switched_.push_back(s);
}

/// A site cannot switch whose data cost would rise by more than all it could save: its edges' weights (each saves
/// at most w) and its label's cost (staying can make it used, at most h_l). Whatever the others do, turning such a
/// site back lowers the (quantised) energy strictly, so every minimum cut keeps it: fixing it at x_s = 0 leaves
/// the same minimum cuts on the other sites. It is left out like a site of α. A fixed site saves its neighbours
/// less (an edge to it saves nothing, or costs w when both share a label), so fixing runs on through the sites it
/// bounds anew until none is left to fix; each step keeps every minimum cut of the problem before it. This shrinks
/// most expansions to the sites near α's optimum and the borders between labels.
///
/// most_saved_[s] bounds what switching s can save, given the sites fixed so far: h_l, plus w for each edge to a
/// site that may switch or is α's (both at α after the move), less w for each to a fixed site of s's label (the
/// move cuts it) and nothing for a fixed site of another label (cut before and after).
template <bool kUniform>
void ExpansionGraph::freeSites(const MrfProblem& problem, const MrfQuantiser& quantised, int alpha,
                               const std::vector<int>& from)
{
  const auto weightQ = [&](int s, Towards d) {
    return kUniform ? quantised.uniform_weight : quantised.weight(problem, s, d);
  };
  free_sites_.clear();
  for (const int s : problem.active_sites) {
    const int label = from[s];
    free_site_[s] = 0;
    if (label == alpha)
      continue;
    move_cost_[s] = quantised.quantise(problem.dataCost(s, alpha) - problem.dataCost(s, label));
    if (move_cost_[s] <= quantised.edge_sum[s] + quantised.label_costs[label]) {
      free_site_[s] = 1;
      free_sites_.push_back(s);
    }
  }
  // The bound of each site left, now that its fixed neighbours are known; those it fixes are fixed together.
  kept_sites_.clear();
  for (const int s : free_sites_) {
    const int label = from[s];
    Capacity bound = quantised.label_costs[label];
    problem.forEachNeighbour(s, problem.neighbours[s], [&](int t, Towards d) {
      if (free_site_[t] || from[t] == alpha)
        bound += weightQ(s, d);
      else if (from[t] == label)
        bound -= weightQ(s, d);
    });
    most_saved_[s] = bound;
    if (move_cost_[s] > bound)
      kept_sites_.push_back(s);
  }
  for (const int k : kept_sites_)
    free_site_[k] = 0;
  // Then each site fixed lowers the bounds of its neighbours still free, which may fix them in turn.
  for (std::size_t i = 0; i < kept_sites_.size(); ++i) {
    const int k = kept_sites_[i];
    problem.forEachNeighbour(k, problem.neighbours[k], [&](int t, Towards d) {
      if (!free_site_[t])
        return;
      const Capacity w = weightQ(k, d);
      most_saved_[t] -= from[t] == from[k] ? 2 * w : w;
      if (move_cost_[t] > most_saved_[t]) {
        free_site_[t] = 0;
        kept_sites_.push_back(t);
      }
    });
  }
  free_sites_.erase(std::remove_if(free_sites_.begin(), free_sites_.end(), [this](int s) { return !free_site_[s]; }),
                    free_sites_.end());
}

/// x_s = 1 (the sink side) when site s switches to α. Sites labelled α cannot change: they are left out of the
/// graph, their edges folded into their neighbours' terminal arcs, and so are the sites freeSites() fixes. Node
/// N + l is the auxiliary node of label l's cost (Delong et al. 2012).
/// \p kUniform: every edge weighs the uniform weight (the weight's loads and branch out of the loops).
template <class Flow, bool kUniform>
void ExpansionGraph::build(Flow& flow, const MrfProblem& problem, const MrfQuantiser& quantised, int alpha,
                           const std::vector<int>& from)
{
  const auto weightQ = [&](int s, Towards d) {
    return kUniform ? quantised.uniform_weight : quantised.weight(problem, s, d);
  };
  const int sites = problem.sites, width = problem.width;
  const std::vector<Capacity>& label_costs = quantised.label_costs;
  label_use_.assign(static_cast<std::size_t>(problem.label_count), 0);
  if (quantised.label_costs_on)
    for (const int s : problem.active_sites)
      ++label_use_[from[s]];
  // h_α·[some site switches to α] = min_z h_α·z + Σ_s h_α·(1 - z)·x_s: paid unless no site switches. Only while
  // α is unused; once used, its cost is a constant.
  const Capacity alpha_cost = label_use_[alpha] == 0 ? label_costs[alpha] : 0;
  const int alpha_node = sites + alpha;

  flow.clear();
  freeSites<kUniform>(problem, quantised, alpha, from);
  // h_l·y·(1 - x_s) for a fixed site s of a label l ≠ α (x_s = 0): the auxiliary node's arc from the source.
  if (quantised.label_costs_on)
    for (const int s : problem.active_sites)
      if (from[s] != alpha && !free_site_[s] && label_costs[from[s]] > 0)
        flow.addTerminal(sites + from[s], label_costs[from[s]]);

  for (const int s : free_sites_) {
    const int label = from[s];
    Capacity terminal = move_cost_[s];
    // h_l·[some site of l stays l] = min_y h_l·(1 - y) + Σ_{s∈P_l} h_l·y·(1 - x_s).
    if (label_costs[label] > 0)
      flow.addEdge(s, sites + label, label_costs[label], 0);
    if (alpha_cost > 0)
      flow.addEdge(alpha_node, s, alpha_cost, 0);
    // Each edge's arcs are set by its left or top end. An edge with a fixed end (of α, or kept at x = 0) is a term
    // on the other end alone: E(0, x_t) or E(x_s, 0).
    const unsigned around = problem.neighbours[s];
    unsigned arcs = 0;
    if ((around & bit(kToLeft)) != 0) {
      const PottsMove move = pottsMove(from[s - 1], label, alpha, weightQ(s, kToLeft));
      terminal += move.neighbour;
      if (free_site_[s - 1])
        arcs |= bit(kToLeft);
      else
        terminal += move.forward;
    }
    if ((around & bit(kToUp)) != 0) {
      const PottsMove move = pottsMove(from[s - width], label, alpha, weightQ(s, kToUp));
      terminal += move.neighbour;
      if (free_site_[s - width])
        arcs |= bit(kToUp);
      else
        terminal += move.forward;
    }
    if ((around & bit(kToRight)) != 0) {
      const PottsMove move = pottsMove(label, from[s + 1], alpha, weightQ(s, kToRight));
      terminal += move.owner;
      if (free_site_[s + 1]) {
        arcs |= bit(kToRight);
        flow.setGridEdge(s, Flow::kRight, move.forward, move.backward);
      } else {
        terminal += move.backward;
      }
    }
    if ((around & bit(kToDown)) != 0) {
      const PottsMove move = pottsMove(label, from[s + width], alpha, weightQ(s, kToDown));
      terminal += move.owner;
      if (free_site_[s + width]) {
        arcs |= bit(kToDown);
        flow.setGridEdge(s, Flow::kDown, move.forward, move.backward);
      } else {
        terminal += move.backward;
      }
    }
    flow.addSite(s, terminal, arcs);
  }
  for (int label = 0; label < problem.label_count; ++label)
    if (label != alpha && label_use_[label] > 0 && label_costs[label] > 0)
      flow.addTerminal(sites + label, -label_costs[label]);
  if (alpha_cost > 0)
    flow.addTerminal(alpha_node, alpha_cost);
}

template void ExpansionGraph::prepare(const MrfProblem&, GridMaxFlow&);
template void ExpansionGraph::prepare(const MrfProblem&, MaxFlowSolver&);
template void ExpansionGraph::expand(GridMaxFlow&, const MrfProblem&, const MrfQuantiser&, int,
                                     const std::vector<int>&);
template void ExpansionGraph::expand(MaxFlowSolver&, const MrfProblem&, const MrfQuantiser&, int,
                                     const std::vector<int>&);

}  // namespace facade::detail
