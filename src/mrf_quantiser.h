#pragma once
// GraphCutMrf's quantisation (private to libfacade): one scale per solve, a cost c entering the cuts as
// round(c·scale), and the problem's weights and label costs in those units.

#include <cstddef>
#include <vector>

#include "grid_max_flow.h"
#include "mrf_problem.h"

namespace facade::detail {

struct MrfQuantiser
{
  using Capacity = GridMaxFlow::Capacity;

  /// Picks the scale for \p problem, the largest power of two that keeps the sum of every term any cut can hold
  /// below 2^61 (so that no capacity, residual, excess or flow passes int64's 2^63, the rounding of every term on
  /// top): per site the spread of its data costs, per edge 2w (its arcs, or its arc and the terminal term folded
  /// from it), per label h·(sites + 1) (the auxiliary node's terminal arc and its arcs to the sites). A power of
  /// two keeps integer costs integral, so their cuts are exact. Then quantises the weights and label costs and
  /// sums each active site's quantised edge weights. InputError when a cost is not finite or the sum overflows.
  void choose(const MrfProblem& problem);

  /// round(cost·scale), halves away from zero as std::llround but without its library call and branches in the hot
  /// loop; exact below 2^63 since cost·scale - trunc(cost·scale) is.
  Capacity quantise(double cost) const
  {
    const double scaled = cost * scale;
    const Capacity truncated = static_cast<Capacity>(scaled);
    const double fraction = scaled - static_cast<double>(truncated);
    return truncated + static_cast<Capacity>(fraction >= 0.5) - static_cast<Capacity>(fraction <= -0.5);
  }

  /// The quantised w of the edge from site \p s towards \p d; the neighbour must exist.
  Capacity weight(const MrfProblem& problem, int s, Towards d) const
  {
    return problem.per_edge ? problem.edgeEntry(horizontal, vertical, s, d) : uniform_weight;
  }

  double scale = 1.0;
  Capacity uniform_weight = 0;
  std::vector<Capacity> horizontal, vertical, label_costs;
  bool label_costs_on = false;     // some label cost quantises above 0
  std::vector<Capacity> edge_sum;  // per active site, the sum of its edges' quantised weights
};

}  // namespace facade::detail
