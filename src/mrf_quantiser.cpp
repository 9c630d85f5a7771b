#include "mrf_quantiser.h"

#include <algorithm>
#include <cmath>

namespace facade::detail {

namespace {

// The quantised terms of one solve add up to less than 2^kCapacityBits, so no capacity, residual, node excess or
// flow can pass int64's 2^63 even with the rounding of every term on top.
constexpr int kCapacityBits = 61;
// Caps the scale of costs that are all tiny (a sum near 1e-300 would ask for 2^1000 and more).
constexpr int kMaxScaleExponent = 960;

}  // namespace

void MrfQuantiser::choose(const MrfProblem& problem)
{
  double total = problem.costSpread();
  for (const int s : problem.active_sites) {
    if ((problem.neighbours[s] & bit(kToRight)) != 0)
      total += 2.0 * problem.weight(s, kToRight);
    if ((problem.neighbours[s] & bit(kToDown)) != 0)
      total += 2.0 * problem.weight(s, kToDown);
  }
  double label_total = 0.0;
  for (const double h : problem.label_costs)
    label_total += h;
  total += label_total * (static_cast<double>(problem.active_sites.size()) + 1.0);
  if (!std::isfinite(total))
    failMrf("solve", "the costs are too large to quantise (their sum overflows a double)");
  scale = total > 0.0 ? std::ldexp(1.0, std::min(kCapacityBits - 1 - std::ilogb(total), kMaxScaleExponent)) : 1.0;

  uniform_weight = quantise(problem.uniform_weight);
  const auto quantiseAll = [this](const std::vector<double>& costs, std::vector<Capacity>& out) {
    out.resize(costs.size());
    std::transform(costs.begin(), costs.end(), out.begin(), [this](double c) { return quantise(c); });
  };
  quantiseAll(problem.horizontal, horizontal);
  quantiseAll(problem.vertical, vertical);
  quantiseAll(problem.label_costs, label_costs);
  label_costs_on = std::any_of(label_costs.begin(), label_costs.end(), [](Capacity h) { return h > 0; });

  edge_sum.resize(static_cast<std::size_t>(problem.sites));
  for (const int s : problem.active_sites) {
    Capacity sum = 0;
    problem.forEachNeighbour(s, problem.neighbours[s], [&](int, Towards d) { sum += weight(problem, s, d); });
    edge_sum[s] = sum;
  }
}

}  // namespace facade::detail
