#pragma once
// One alpha-expansion of GraphCutMrf's energy as a max-flow problem, with the sites that cannot move left out
// (private to libfacade). Built on GridMaxFlow in the library, on a test's MaxFlowSolver in the tests.

#include <cstdint>
#include <vector>

#include "grid_max_flow.h"
#include "max_flow_solver.h"
#include "mrf_problem.h"
#include "mrf_quantiser.h"

namespace facade::detail {

class ExpansionGraph
{
public:
  using Capacity = GridMaxFlow::Capacity;

  /// Sizes the scratch buffers for \p problem's cuts and \p flow's graph (after MrfQuantiser::choose()).
  template <class Flow>
  void prepare(const MrfProblem& problem, Flow& flow);

  /// Cuts the expansion of \p alpha from the labelling \p from; switched() lists the sites that move to α.
  template <class Flow>
  void expand(Flow& flow, const MrfProblem& problem, const MrfQuantiser& quantised, int alpha,
              const std::vector<int>& from);

  /// The sites the last expand() moves to α, in row order.
  const std::vector<int>& switched() const { return switched_; }

private:
  /// The binary energy of expanding \p alpha from \p from (Kolmogorov, Zabih 2004) in \p flow.
  template <class Flow, bool kUniform>
  void build(Flow& flow, const MrfProblem& problem, const MrfQuantiser& quantised, int alpha,
             const std::vector<int>& from);
  /// Which sites may switch to α: free_sites_ and free_site_; the others are fixed at x_s = 0.
  template <bool kUniform>
  void freeSites(const MrfProblem& problem, const MrfQuantiser& quantised, int alpha, const std::vector<int>& from);

  std::vector<int> label_use_;  // active sites per label in the labelling being expanded
  // The sites that may switch to α (the cut's nodes), as a list in row order and as a flag per site, with their
  // quantised D_s(α) - D_s(l_s) and the most switching them can save.
  std::vector<int> free_sites_, kept_sites_;
  std::vector<std::uint8_t> free_site_;
  std::vector<Capacity> move_cost_, most_saved_;
  std::vector<int> switched_;
};

/// w·[l_s ≠ l_t] after the move, for the edge from s (the owner) to t: terminal terms of s and t, capacities of
/// the arcs s → t and t → s.
struct PottsMove
{
  GridMaxFlow::Capacity owner = 0, neighbour = 0, forward = 0, backward = 0;
};

/// E00 = w·[l_s ≠ l_t], E01 = w·[l_s ≠ α], E10 = w·[l_t ≠ α], E11 = 0 (x = 1: switch to α).
PottsMove pottsMove(int ls, int lt, int alpha, GridMaxFlow::Capacity w);

extern template void ExpansionGraph::prepare(const MrfProblem&, GridMaxFlow&);
extern template void ExpansionGraph::prepare(const MrfProblem&, MaxFlowSolver&);
extern template void ExpansionGraph::expand(GridMaxFlow&, const MrfProblem&, const MrfQuantiser&, int,
                                            const std::vector<int>&);
extern template void ExpansionGraph::expand(MaxFlowSolver&, const MrfProblem&, const MrfQuantiser&, int,
                                            const std::vector<int>&);

}  // namespace facade::detail
