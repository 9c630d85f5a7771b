// GraphCutMrf's parts on their own (private headers): the energy's storage and E (MrfProblem), the quantiser, the
// Potts terms of one expansion, and the pruned expansion graph against every move by enumeration.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "../src/grid_max_flow.h"
#include "../src/mrf_expansion.h"
#include "../src/mrf_problem.h"
#include "../src/mrf_quantiser.h"
#include "facade/errors.h"

namespace {

using facade::detail::ExpansionGraph;
using facade::detail::GridMaxFlow;
using facade::detail::MrfProblem;
using facade::detail::MrfQuantiser;
using Capacity = GridMaxFlow::Capacity;

/// Integer costs (so that the cuts are exact), a third of the sites inactive when \p masked, per-edge weights
/// when \p per_edge, label costs when \p label_costs.
MrfProblem randomProblem(unsigned seed, int width, int height, int labels, bool masked, bool per_edge, bool label_costs)
{
  std::mt19937 rng(seed);
  const auto draw = [&](int top) { return static_cast<double>(std::uniform_int_distribution<int>(0, top)(rng)); };
  MrfProblem p;
  p.reset(width, height, labels);
  for (double& c : p.data)
    c = draw(20);
  if (masked)
    for (std::uint8_t& a : p.active)
      a = draw(2) > 0.0 ? 1 : 0;
  p.indexActive();
  if (per_edge) {
    p.per_edge = true;
    p.horizontal.resize(static_cast<std::size_t>(width - 1) * height);
    p.vertical.resize(static_cast<std::size_t>(width) * (height - 1));
    for (double& w : p.horizontal)
      w = draw(6);
    for (double& w : p.vertical)
      w = draw(6);
  } else {
    p.uniform_weight = draw(6);
  }
  if (label_costs)
    for (double& h : p.label_costs)
      h = draw(12);
  return p;
}

std::vector<int> randomLabelling(unsigned seed, const MrfProblem& p)
{
  std::mt19937 rng(seed);
  std::vector<int> l(static_cast<std::size_t>(p.sites), -1);
  for (const int s : p.active_sites)
    l[s] = std::uniform_int_distribution<int>(0, p.label_count - 1)(rng);
  return l;
}

TEST(MrfProblem, IndexesTheActiveSitesAndTheirActiveNeighbours)
{
  MrfProblem p;
  p.reset(3, 2, 2);
  // . x .
  // x x .   (x: inactive)
  p.active = {1, 0, 1, 0, 0, 1};
  p.indexActive();
  EXPECT_EQ(p.active_sites, (std::vector<int>{0, 2, 5}));
  using facade::detail::bit;
  EXPECT_EQ(p.neighbours[0], 0u);
  EXPECT_EQ(p.neighbours[2], bit(facade::detail::kToDown));
  EXPECT_EQ(p.neighbours[5], bit(facade::detail::kToUp));
  p.reset(3, 2, 2);
  EXPECT_EQ(p.neighbours[4], bit(facade::detail::kToRight) | bit(facade::detail::kToLeft) | bit(facade::detail::kToUp));
}

TEST(MrfProblem, TermsAddUpEveryActiveCostOnce)
{
  for (unsigned seed = 0; seed < 20; ++seed) {
    const MrfProblem p = randomProblem(seed, 5, 4, 3, seed % 2 == 0, seed % 3 == 0, true);
    const std::vector<int> l = randomLabelling(seed + 100, p);
    double data = 0.0, smoothness = 0.0, label = 0.0;
    std::vector<bool> used(3, false);
    for (int v = 0; v < p.height; ++v)
      for (int u = 0; u < p.width; ++u) {
        const int s = v * p.width + u;
        if (!p.isActive(s))
          continue;
        data += p.dataCost(s, l[s]);
        used[l[s]] = true;
        if (u + 1 < p.width && p.isActive(s + 1) && l[s + 1] != l[s])
          smoothness += p.per_edge ? p.horizontal[v * (p.width - 1) + u] : p.uniform_weight;
        if (v + 1 < p.height && p.isActive(s + p.width) && l[s + p.width] != l[s])
          smoothness += p.per_edge ? p.vertical[s] : p.uniform_weight;
      }
    for (int k = 0; k < 3; ++k)
      label += used[k] ? p.label_costs[k] : 0.0;
    const auto e = p.terms(l);
    EXPECT_EQ(e.data, data) << seed;
    EXPECT_EQ(e.smoothness, smoothness) << seed;
    EXPECT_EQ(e.label, label) << seed;
  }
}

TEST(MrfProblem, CostSpreadChecksCostsWrittenInPlace)
{
  MrfProblem p = randomProblem(3, 4, 3, 3, true, false, false);
  double spread = 0.0;
  for (const int s : p.active_sites) {
    const double a = p.dataCost(s, 0), b = p.dataCost(s, 1), c = p.dataCost(s, 2);
    spread += std::max({a, b, c}) - std::min({a, b, c});
  }
  EXPECT_EQ(p.costSpread(), spread);
  p.unchecked_costs = true;
  EXPECT_EQ(p.costSpread(), spread);
  // A NaN on an inactive site is not part of the energy; on an active one it is an error.
  int inactive = 0;
  while (p.isActive(inactive))
    ++inactive;
  p.dataCost(inactive, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(p.costSpread(), spread);
  p.dataCost(p.active_sites.front(), 2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(p.costSpread(), facade::InputError);
}

TEST(MrfQuantiser, RoundsHalvesAwayFromZero)
{
  MrfQuantiser q;
  q.scale = 1.0;
  EXPECT_EQ(q.quantise(2.5), 3);
  EXPECT_EQ(q.quantise(-2.5), -3);
  EXPECT_EQ(q.quantise(2.4999), 2);
  EXPECT_EQ(q.quantise(-2.4999), -2);
  EXPECT_EQ(q.quantise(0.0), 0);
  for (double c = -50.0; c <= 50.0; c += 0.37)
    EXPECT_EQ(q.quantise(c), std::llround(c)) << c;
}

TEST(MrfQuantiser, ThePowerOfTwoScaleKeepsIntegersExactAndTheSumBelow2To61)
{
  for (unsigned seed = 0; seed < 20; ++seed) {
    MrfProblem p = randomProblem(seed, 6, 5, 4, seed % 2 == 0, seed % 3 == 0, seed % 4 != 0);
    if (seed % 5 == 0)  // large costs: the scale goes below 1
      for (double& c : p.data)
        c *= 1e17;
    MrfQuantiser q;
    q.choose(p);
    int exponent = 0;
    EXPECT_EQ(std::frexp(q.scale, &exponent), 0.5) << "a power of two, seed " << seed;
    double bound = p.costSpread();
    for (const int s : p.active_sites)
      for (int d = 0; d < 2; ++d)
        if ((p.neighbours[s] & facade::detail::bit(static_cast<facade::detail::Towards>(d))) != 0)
          bound += 2.0 * p.weight(s, static_cast<facade::detail::Towards>(d));
    double labels = 0.0;
    for (const double h : p.label_costs)
      labels += h;
    bound += labels * (static_cast<double>(p.active_sites.size()) + 1.0);
    EXPECT_LT(bound * q.scale, std::ldexp(1.0, 61)) << seed;
    EXPECT_GE(bound * q.scale, std::ldexp(1.0, 59)) << "the largest such scale, seed " << seed;
    if (seed % 5 != 0) {
      for (const double c : p.data)
        EXPECT_EQ(static_cast<double>(q.quantise(c)), c * q.scale);
      EXPECT_EQ(static_cast<double>(q.uniform_weight), p.uniform_weight * q.scale);
    }
    for (const int s : p.active_sites) {
      Capacity sum = 0;
      p.forEachNeighbour(s, p.neighbours[s], [&](int, facade::detail::Towards d) { sum += q.weight(p, s, d); });
      EXPECT_EQ(q.edge_sum[s], sum);
    }
    // On when some label cost survives the quantisation (not when the data costs dwarf them: seed % 5 == 0).
    EXPECT_EQ(q.label_costs_on,
              std::any_of(p.label_costs.begin(), p.label_costs.end(), [&](double h) { return q.quantise(h) > 0; }));
    if (seed % 5 != 0) {
      EXPECT_EQ(q.label_costs_on,
                std::any_of(p.label_costs.begin(), p.label_costs.end(), [](double h) { return h > 0.0; }));
    }
  }
}

TEST(MrfQuantiser, TinyCostsKeepAFiniteScale)
{
  MrfProblem p;
  p.reset(2, 2, 2);
  for (double& c : p.data)
    c = 1e-300;
  p.data[0] = 0.0;
  MrfQuantiser q;
  q.choose(p);
  EXPECT_TRUE(std::isfinite(q.scale));
  EXPECT_EQ(q.scale, std::ldexp(1.0, 960));
  p.data[1] = std::numeric_limits<double>::max();
  p.data[2] = -std::numeric_limits<double>::max();
  EXPECT_THROW(q.choose(p), facade::InputError);
}

/// E(x_s, x_t) that pottsMove's terms give, up to a constant: terminal c on a node is c·x, arc s → t is cut when
/// x_s = 0 and x_t = 1, arc t → s when x_t = 0 and x_s = 1.
Capacity moveEnergy(const facade::detail::PottsMove& m, int xs, int xt)
{
  return m.owner * xs + m.neighbour * xt + m.forward * (1 - xs) * xt + m.backward * xs * (1 - xt);
}

TEST(PottsMove, ItsTermsAreTheEdgesEnergyAfterTheMove)
{
  for (int alpha = 0; alpha < 3; ++alpha)
    for (int ls = 0; ls < 3; ++ls)
      for (int lt = 0; lt < 3; ++lt)
        for (const Capacity w : {Capacity{0}, Capacity{1}, Capacity{7}}) {
          const facade::detail::PottsMove m = facade::detail::pottsMove(ls, lt, alpha, w);
          EXPECT_GE(m.forward, 0);
          EXPECT_GE(m.backward, 0);
          const auto truth = [&](int xs, int xt) { return (xs ? alpha : ls) != (xt ? alpha : lt) ? w : Capacity{0}; };
          const Capacity offset = truth(0, 0) - moveEnergy(m, 0, 0);
          for (int xs = 0; xs < 2; ++xs)
            for (int xt = 0; xt < 2; ++xt)
              EXPECT_EQ(moveEnergy(m, xs, xt) + offset, truth(xs, xt))
                  << "ls " << ls << " lt " << lt << " alpha " << alpha << " w " << w << " x " << xs << xt;
        }
}

/// The lowest E over every set of sites switching to α from \p from.
double bestMove(const MrfProblem& p, int alpha, const std::vector<int>& from)
{
  std::vector<int> movable;
  for (const int s : p.active_sites)
    if (from[s] != alpha)
      movable.push_back(s);
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> l = from;
  for (std::uint32_t subset = 0; subset < (1u << movable.size()); ++subset) {
    for (std::size_t i = 0; i < movable.size(); ++i)
      l[movable[i]] = (subset >> i) & 1u ? alpha : from[movable[i]];
    best = std::min(best, MrfProblem::sum(p.terms(l)));
  }
  return best;
}

TEST(ExpansionGraph, ThePrunedCutIsTheBestMoveByEnumeration)
{
  GridMaxFlow grid;
  ExpansionGraph expansion;
  int checked = 0, moved = 0;
  for (unsigned seed = 0; seed < 60; ++seed) {
    const int width = 3 + static_cast<int>(seed % 2), height = 3;
    const MrfProblem p = randomProblem(seed, width, height, 3, seed % 3 == 0, seed % 2 == 0, seed % 4 < 2);
    MrfQuantiser q;
    q.choose(p);
    expansion.prepare(p, grid);
    for (int alpha = 0; alpha < 3; ++alpha) {
      const std::vector<int> from = randomLabelling(seed * 7 + static_cast<unsigned>(alpha), p);
      expansion.expand(grid, p, q, alpha, from);
      std::vector<int> after = from;
      for (const int s : expansion.switched()) {
        EXPECT_NE(from[s], alpha);
        after[s] = alpha;
      }
      EXPECT_EQ(MrfProblem::sum(p.terms(after)), bestMove(p, alpha, from)) << "seed " << seed << " alpha " << alpha;
      ++checked;
      moved += expansion.switched().empty() ? 0 : 1;
    }
  }
  EXPECT_EQ(checked, 180);
  EXPECT_GT(moved, 60);  // most random labellings have a better move
}

}  // namespace
