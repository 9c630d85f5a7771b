#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "../src/grid_max_flow.h"
#include "boost_max_flow.h"
#include "facade/errors.h"
#include "facade/graph_cut_mrf.h"

namespace {

using facade::GraphCutMrf;
/// The max-flow under the cuts: the library's grid solver, or Boost.Graph's as the reference.
enum class MaxFlow
{
  Grid,
  Boost
};

const char* name(MaxFlow backend)
{
  switch (backend) {
    case MaxFlow::Grid:
      return "grid";
    case MaxFlow::Boost:
      return "boost";
  }
  return "?";
}

/// Everything that defines an energy, kept apart from the solver so the tests can evaluate it on their own.
struct Problem
{
  int width = 0, height = 0, labels = 0;
  std::vector<double> data;  // site-major
  bool per_edge = false;
  double weight = 0.0;
  std::vector<double> horizontal, vertical;
  std::vector<double> label_costs;
  std::vector<std::uint8_t> mask;  // empty: all active

  int sites() const { return width * height; }
  bool active(int s) const { return mask.empty() || mask[s] != 0; }
};

struct Shape
{
  bool integer = true;
  bool per_edge = false;
  bool label_costs = false;
  bool mask = false;
};

/// Data costs in [0, 10) (integers: [0, 2^20) when \p integer, the largest the quantisation promises exact), weights
/// and label costs of the same order, a quarter of the sites inactive under \p shape.mask.
Problem randomProblem(unsigned seed, int width, int height, int labels, const Shape& shape)
{
  std::mt19937 rng(seed);
  Problem p;
  p.width = width, p.height = height, p.labels = labels;
  const double top = shape.integer ? 1 << 20 : 10.0;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto cost = [&](double scale) {
    const double c = unit(rng) * scale * top;
    return shape.integer ? std::floor(c) : c;
  };
  for (int i = 0; i < p.sites() * labels; ++i)
    p.data.push_back(cost(1.0));
  p.per_edge = shape.per_edge;
  p.weight = cost(0.3);
  if (shape.per_edge) {
    for (int i = 0; i < (width - 1) * height; ++i)
      p.horizontal.push_back(cost(0.5));
    for (int i = 0; i < width * (height - 1); ++i)
      p.vertical.push_back(cost(0.5));
  }
  p.label_costs.assign(labels, 0.0);
  if (shape.label_costs)
    for (double& h : p.label_costs)
      h = cost(0.6);
  if (shape.mask) {
    p.mask.assign(p.sites(), 1);
    for (auto& m : p.mask)
      m = unit(rng) < 0.25 ? 0 : 1;
  }
  return p;
}

/// Sets \p p on \p mrf (of p's shape).
void load(GraphCutMrf& mrf, const Problem& p, MaxFlow backend)
{
  mrf.setDataCosts(p.data);
  if (p.per_edge)
    mrf.setEdgeWeights(p.horizontal, p.vertical);
  else
    mrf.setSmoothness(p.weight);
  for (int l = 0; l < p.labels; ++l)
    mrf.setLabelCost(l, p.label_costs[l]);
  mrf.setActiveMask(p.mask);
  facade::detail::GraphCutMrfAccess::setSolver(
      mrf, backend == MaxFlow::Boost ? std::make_shared<facade::test::BoostMaxFlow>() : nullptr);
}

GraphCutMrf makeMrf(const Problem& p, MaxFlow backend = MaxFlow::Grid)
{
  GraphCutMrf mrf(p.width, p.height, p.labels);
  load(mrf, p, backend);
  return mrf;
}

GraphCutMrf::EnergyTerms referenceTerms(const Problem& p, const std::vector<int>& labels)
{
  GraphCutMrf::EnergyTerms e;
  std::vector<bool> used(p.labels, false);
  for (int s = 0; s < p.sites(); ++s)
    if (p.active(s)) {
      e.data += p.data[s * p.labels + labels[s]];
      used[labels[s]] = true;
    }
  for (int v = 0; v < p.height; ++v)
    for (int u = 0; u < p.width; ++u) {
      const int s = v * p.width + u;
      if (u + 1 < p.width && p.active(s) && p.active(s + 1) && labels[s] != labels[s + 1])
        e.smoothness += p.per_edge ? p.horizontal[v * (p.width - 1) + u] : p.weight;
      if (v + 1 < p.height && p.active(s) && p.active(s + p.width) && labels[s] != labels[s + p.width])
        e.smoothness += p.per_edge ? p.vertical[s] : p.weight;
    }
  for (int l = 0; l < p.labels; ++l)
    if (used[l])
      e.label += p.label_costs[l];
  return e;
}

double referenceEnergy(const Problem& p, const std::vector<int>& labels)
{
  const GraphCutMrf::EnergyTerms e = referenceTerms(p, labels);
  return e.data + e.smoothness + e.label;
}

std::vector<int> activeSites(const Problem& p)
{
  std::vector<int> sites;
  for (int s = 0; s < p.sites(); ++s)
    if (p.active(s))
      sites.push_back(s);
  return sites;
}

/// The least energy over every labelling of the active sites.
double bruteForceMinimum(const Problem& p)
{
  const std::vector<int> sites = activeSites(p);
  std::vector<int> labels(p.sites(), -1);
  for (const int s : sites)
    labels[s] = 0;
  double best = std::numeric_limits<double>::infinity();
  while (true) {
    best = std::min(best, referenceEnergy(p, labels));
    std::size_t i = 0;
    for (; i < sites.size() && labels[sites[i]] == p.labels - 1; ++i)
      labels[sites[i]] = 0;
    if (i == sites.size())
      return best;
    ++labels[sites[i]];
  }
}

/// The least energy over all expansion moves of \p alpha from \p labels.
double bestExpansion(const Problem& p, const std::vector<int>& labels, int alpha)
{
  std::vector<int> movable;
  for (const int s : activeSites(p))
    if (labels[s] != alpha)
      movable.push_back(s);
  double best = std::numeric_limits<double>::infinity();
  for (std::uint32_t move = 0; move < (1u << movable.size()); ++move) {
    std::vector<int> moved = labels;
    for (std::size_t i = 0; i < movable.size(); ++i)
      if (move >> i & 1u)
        moved[movable[i]] = alpha;
    best = std::min(best, referenceEnergy(p, moved));
  }
  return best;
}

void expectEnergyEqual(double expected, double actual, bool exact)
{
  if (exact)
    EXPECT_EQ(expected, actual);
  else
    EXPECT_NEAR(expected, actual, 1e-9 * std::max(1.0, std::abs(expected)));
}

std::vector<Shape> allShapes()
{
  std::vector<Shape> shapes;
  for (int bits = 0; bits < 16; ++bits)
    shapes.push_back({(bits & 1) != 0, (bits & 2) != 0, (bits & 4) != 0, (bits & 8) != 0});
  return shapes;
}

TEST(GraphCutMrf, BinaryCutIsTheBruteForceOptimum)
{
  unsigned seed = 0;
  for (const Shape& shape : allShapes())
    for (int repeat = 0; repeat < 3; ++repeat) {
      const Problem p = randomProblem(++seed, 3, 4, 2, shape);
      const double optimum = bruteForceMinimum(p);
      for (const MaxFlow backend : {MaxFlow::Grid, MaxFlow::Boost}) {
        GraphCutMrf mrf = makeMrf(p, backend);
        const GraphCutMrf::Summary summary = mrf.solve();
        SCOPED_TRACE(::testing::Message() << "seed " << seed << " " << name(backend));
        expectEnergyEqual(optimum, summary.energy, shape.integer);
        EXPECT_EQ(summary.energy, referenceEnergy(p, mrf.labels()));
        EXPECT_EQ(summary.cycles, 1);
        EXPECT_TRUE(summary.converged);
        ASSERT_EQ(summary.energies.size(), 1u);
        EXPECT_EQ(summary.energies[0], summary.energy);
        EXPECT_LE(summary.energy, summary.initial_energy);
      }
    }
}

TEST(GraphCutMrf, BinaryOptimumHoldsForTinyAndHugeCosts)
{
  // Scaling every cost by a power of two scales the optimum exactly; the quantisation scale must follow.
  const Problem base = randomProblem(7, 3, 4, 2, {true, true, true, false});
  GraphCutMrf reference = makeMrf(base);
  const double base_energy = reference.solve().energy;
  EXPECT_EQ(base_energy, bruteForceMinimum(base));
  for (const int exponent : {-900, -300, 300, 900}) {
    Problem p = base;
    const auto scale = [exponent](std::vector<double>& costs) {
      for (double& c : costs)
        c = std::ldexp(c, exponent);
    };
    scale(p.data), scale(p.horizontal), scale(p.vertical), scale(p.label_costs);
    GraphCutMrf mrf = makeMrf(p);
    EXPECT_EQ(mrf.solve().energy, std::ldexp(base_energy, exponent)) << "costs scaled by 2^" << exponent;
    EXPECT_EQ(mrf.labels(), reference.labels());
  }
}

TEST(GraphCutMrf, ExpansionNeverRaisesTheEnergyAndEndsWhereNoExpansionLowersIt)
{
  unsigned seed = 100;
  for (const int labels : {3, 4})
    for (const Shape& shape : allShapes()) {
      if (shape.per_edge && !shape.mask && labels == 4)
        continue;  // fewer cases: every feature is still covered at both label counts
      const Problem p = randomProblem(++seed, labels == 3 ? 3 : 4, 3, labels, shape);
      for (const MaxFlow backend : {MaxFlow::Grid, MaxFlow::Boost}) {
        GraphCutMrf mrf = makeMrf(p, backend);
        const GraphCutMrf::Summary summary = mrf.solve();
        SCOPED_TRACE(::testing::Message() << "seed " << seed << ", " << labels << " labels, " << name(backend));
        ASSERT_FALSE(summary.energies.empty());
        EXPECT_LE(summary.energies.front(), summary.initial_energy);
        for (std::size_t i = 1; i < summary.energies.size(); ++i)
          EXPECT_LE(summary.energies[i], summary.energies[i - 1]);
        EXPECT_EQ(summary.energies.back(), summary.energy);
        EXPECT_TRUE(summary.converged);
        EXPECT_EQ(summary.energy, mrf.energy());
        EXPECT_EQ(summary.energy, referenceEnergy(p, mrf.labels()));
        for (int alpha = 0; alpha < labels; ++alpha)
          expectEnergyEqual(summary.energy, std::min(summary.energy, bestExpansion(p, mrf.labels(), alpha)),
                            shape.integer);
      }
    }
}

TEST(GraphCutMrf, MovesAreExactWhenMostSitesCannotSwitch)
{
  // Weights a tenth of the usual: most sites' data costs rise by more than their edges and label could save, so
  // buildExpansion() leaves them out. The binary cut must still be the least optimal labelling (the fewest sites on
  // label 1 among the optima, as a cut's least sink side), and the first expansion from a random labelling the best
  // move there is.
  unsigned seed = 400;
  for (const Shape& shape : allShapes()) {
    if (!shape.integer)
      continue;  // ties must be exact for "the least optimal labelling" to be one
    for (const int labels : {2, 3}) {
      Problem p = randomProblem(++seed, 4, 3, labels, shape);
      p.weight = std::floor(p.weight / 10);
      for (auto* weights : {&p.horizontal, &p.vertical})
        for (double& w : *weights)
          w = std::floor(w / 10);
      for (double& h : p.label_costs)
        h = std::floor(h / 10);
      std::vector<int> start(p.sites(), -1);
      std::mt19937 rng(seed);
      for (const int s : activeSites(p))
        start[s] = std::uniform_int_distribution<int>(0, labels - 1)(rng);
      for (const MaxFlow backend : {MaxFlow::Grid, MaxFlow::Boost}) {
        SCOPED_TRACE(::testing::Message() << "seed " << seed << ", " << labels << " labels, " << name(backend));
        GraphCutMrf mrf = makeMrf(p, backend);
        if (labels == 2) {
          const GraphCutMrf::Summary summary = mrf.solve();
          const double optimum = bruteForceMinimum(p);
          EXPECT_EQ(summary.energy, optimum);
          if (summary.moves == 1) {
            const std::vector<int> sites = activeSites(p);
            std::vector<int> least(p.sites(), -1), labelling(p.sites(), -1);
            for (const int s : sites)
              least[s] = 1;
            for (std::uint32_t move = 0; move < (1u << sites.size()); ++move) {
              for (std::size_t i = 0; i < sites.size(); ++i)
                labelling[sites[i]] = static_cast<int>(move >> i & 1u);
              if (referenceEnergy(p, labelling) == optimum)
                for (const int s : sites)
                  least[s] = std::min(least[s], labelling[s]);
            }
            EXPECT_EQ(mrf.labels(), least);
          }
        } else {
          mrf.setInitialLabels(start);
          const GraphCutMrf::Summary summary = mrf.solve(1);
          ASSERT_FALSE(summary.energies.empty());
          EXPECT_EQ(summary.energies[0], std::min(summary.initial_energy, bestExpansion(p, start, 0)));
        }
      }
    }
  }
}

TEST(GraphCutMrf, ResetSolvesAsANewMrfDoes)
{
  // One MRF through problems of other shapes, label counts, masks and weights (as a labeler's, frame after frame):
  // each solve must give what a new MRF gives, whatever the last one left in the buffers.
  GraphCutMrf reused(1, 1, 2);
  unsigned seed = 700;
  for (const Shape& shape : allShapes())
    for (const auto& [width, height, labels] : {std::tuple{4, 3, 3}, {3, 4, 2}, {4, 3, 4}, {2, 5, 3}})
      for (const MaxFlow backend : {MaxFlow::Grid, MaxFlow::Boost}) {
        const Problem p = randomProblem(++seed, width, height, labels, shape);
        SCOPED_TRACE(::testing::Message() << "seed " << seed << ", " << name(backend));
        GraphCutMrf fresh = makeMrf(p, backend);
        reused.reset(width, height, labels);
        load(reused, p, backend);
        const GraphCutMrf::Summary expected = fresh.solve(), got = reused.solve();
        EXPECT_EQ(got.energy, expected.energy);
        EXPECT_EQ(got.energies, expected.energies);
        EXPECT_EQ(reused.labels(), fresh.labels());
      }
  reused.reset(3, 2, 2);
  EXPECT_EQ(reused.siteCount(), 6);
  EXPECT_EQ(reused.energy(), 0.0);  // costs back to 0
  EXPECT_THROW(reused.reset(0, 2, 2), facade::InputError);
  EXPECT_THROW(reused.reset(2, 2, 1), facade::InputError);
}

TEST(GraphCutMrf, ExpansionStartsFromTheInitialLabels)
{
  const Problem p = randomProblem(3, 4, 3, 3, {true, false, true, false});
  GraphCutMrf mrf = makeMrf(p);
  std::vector<int> start(p.sites());
  for (int s = 0; s < p.sites(); ++s)
    start[s] = s % 3;
  mrf.setInitialLabels(start);
  EXPECT_EQ(mrf.labels(), start);
  const GraphCutMrf::Summary summary = mrf.solve(1);
  EXPECT_EQ(summary.initial_energy, referenceEnergy(p, start));
  EXPECT_EQ(summary.cycles, 1);
  EXPECT_LE(summary.energies.size(), 3u);
  EXPECT_LT(summary.energy, summary.initial_energy);

  // From a converged result nothing moves.
  const GraphCutMrf::Summary converged = mrf.solve();
  ASSERT_TRUE(converged.converged);
  mrf.setInitialLabels(mrf.labels());
  const GraphCutMrf::Summary again = mrf.solve();
  EXPECT_EQ(again.moves, 0);
  EXPECT_EQ(again.energy, converged.energy);
  EXPECT_EQ(again.energies, std::vector<double>(3, converged.energy));
}

TEST(GraphCutMrf, LabelsBeforeSolveAreWhereSolveStarts)
{
  // Sites 0 and 2 apart (site 1 inactive), so no edges: each takes its cheapest label unless label 2's cost says
  // otherwise.
  GraphCutMrf mrf(3, 1, 3);
  mrf.setActiveMask({1, 0, 1});
  EXPECT_EQ(mrf.labels(), (std::vector<int>{0, -1, 0}));  // all costs 0: ties go to the lowest label
  mrf.setDataCost(0, 0, 2.0);
  mrf.setDataCost(0, 1, 1.0);
  mrf.setDataCost(2, 0, 1.0);
  mrf.setDataCost(2, 2, -1.0);
  EXPECT_EQ(mrf.labels(), (std::vector<int>{2, -1, 2}));
  EXPECT_EQ(mrf.energy(), -1.0);

  mrf.setLabelCost(2, 3.0);
  const GraphCutMrf::Summary summary = mrf.solve();
  EXPECT_EQ(summary.initial_energy, -1.0 + 3.0);
  EXPECT_EQ(mrf.labels(), (std::vector<int>{1, -1, 1}));  // dropping label 2 saves 3 for 1 + 1 of data
  EXPECT_EQ(summary.energy, 1.0);

  // A new data cost keeps the solution; a new mask starts again from the cheapest labels.
  mrf.setDataCost(0, 1, 10.0);
  EXPECT_EQ(mrf.labels(), (std::vector<int>{1, -1, 1}));
  mrf.setActiveMask({});
  EXPECT_EQ(mrf.labels(), (std::vector<int>{2, 0, 2}));
}

TEST(GraphCutMrf, DataCostsWrittenInPlaceEqualTheSetOnes)
{
  const Problem p = randomProblem(78, 5, 4, 3, Shape{false, true, false, true});
  GraphCutMrf set = makeMrf(p);
  GraphCutMrf in_place = makeMrf(p);
  in_place.reset(p.width, p.height, p.labels);
  load(in_place, p, MaxFlow::Grid);
  for (int l = 0; l < p.labels; ++l) {
    const GraphCutMrf::LabelCosts costs = in_place.dataCosts(l);
    ASSERT_EQ(costs.size(), static_cast<std::size_t>(p.sites()));
    ASSERT_EQ(costs.width(), p.width);
    ASSERT_EQ(costs.height(), p.height);
    ASSERT_EQ(costs.row(p.height - 1), &costs[static_cast<std::size_t>(p.width) * (p.height - 1)]);
    for (int s = 0; s < p.sites(); ++s)
      costs[s] = -1.0;  // overwritten below: what solve() reads is the last write
    for (int s = 0; s < p.sites(); ++s)
      costs[s] = p.data[s * p.labels + l];
  }
  const auto a = set.solve(), b = in_place.solve();
  EXPECT_EQ(a.energy, b.energy);
  EXPECT_EQ(set.labels(), in_place.labels());

  // A non-finite cost written in place is caught by solve(), on an active site only.
  int active_site = 0;
  while (!p.active(active_site))
    ++active_site;
  in_place.dataCosts(1)[active_site] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(in_place.solve(), facade::InputError);
  in_place.dataCosts(1)[active_site] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(in_place.solve(), facade::InputError);
  EXPECT_THROW(in_place.dataCosts(p.labels), facade::InputError);
  EXPECT_THROW(in_place.dataCosts(-1), facade::InputError);
}

TEST(GraphCutMrf, DataCostsByLabelEqualTheSiteMajorOnes)
{
  const Problem p = randomProblem(77, 5, 4, 3, Shape{false, false, false, false});
  GraphCutMrf whole = makeMrf(p);
  GraphCutMrf by_label = makeMrf(p);
  for (int l = 0; l < p.labels; ++l) {
    std::vector<double> row(static_cast<std::size_t>(p.sites()));
    for (int s = 0; s < p.sites(); ++s)
      row[s] = p.data[s * p.labels + l];
    by_label.setDataCosts(l, row);
  }
  by_label.setDataCosts(0, std::vector<double>(static_cast<std::size_t>(p.sites()), 0.0));  // then label 0 again
  std::vector<double> zero_first = p.data;
  for (int s = 0; s < p.sites(); ++s)
    zero_first[s * p.labels] = 0.0;
  whole.setDataCosts(zero_first);
  const auto a = whole.solve(), b = by_label.solve();
  EXPECT_EQ(a.energy, b.energy);
  EXPECT_EQ(whole.labels(), by_label.labels());
}

TEST(GraphCutMrf, EnergyTermsMatchAHandComputation)
{
  // 3×3, D_s(l) = s + 10·l, horizontal weights 1..6, vertical 10..15, label costs 1, 2, 4; the labelling
  //   0 0 1
  //   0 2 1
  //   2 2 1
  Problem p;
  p.width = 3, p.height = 3, p.labels = 3, p.per_edge = true;
  for (int s = 0; s < 9; ++s)
    for (int l = 0; l < 3; ++l)
      p.data.push_back(s + 10.0 * l);
  p.horizontal = {1, 2, 3, 4, 5, 6};
  p.vertical = {10, 11, 12, 13, 14, 15};
  p.label_costs = {1, 2, 4};
  const std::vector<int> labels = {0, 0, 1, 0, 2, 1, 2, 2, 1};
  GraphCutMrf mrf = makeMrf(p);

  // data 36 + 10·9; cut edges: horizontal 2, 3, 4, 6, vertical 11, 13; all three labels used.
  GraphCutMrf::EnergyTerms e = mrf.energyTerms(labels);
  EXPECT_EQ(e.data, 126.0);
  EXPECT_EQ(e.smoothness, 39.0);
  EXPECT_EQ(e.label, 7.0);
  EXPECT_EQ(mrf.energy(labels), e.data + e.smoothness + e.label);

  // Without the centre: its data 4 + 20 and its cut edges 3, 4 and 11 go; label 2 is still used below.
  std::vector<std::uint8_t> mask(9, 1);
  mask[4] = 0;
  mrf.setActiveMask(mask);
  std::vector<int> masked = labels;
  masked[4] = -1;
  e = mrf.energyTerms(masked);
  EXPECT_EQ(e.data, 102.0);
  EXPECT_EQ(e.smoothness, 21.0);
  EXPECT_EQ(e.label, 7.0);
  EXPECT_EQ(mrf.energy(masked), 130.0);
}

TEST(GraphCutMrf, LabelCostsDropARedundantLabel)
{
  // No smoothness: each site takes its cheapest label, except that label 2 saves one unit at the centre only.
  Problem p;
  p.width = 3, p.height = 3, p.labels = 3;
  for (int s = 0; s < 9; ++s) {
    const bool top_row = s < 3;
    p.data.insert(p.data.end(), {top_row ? 10.0 : 1.0, top_row ? 0.0 : 10.0, s == 4 ? 0.0 : 10.0});
  }
  p.label_costs = {0, 0, 0};
  const std::vector<int> expected = {1, 1, 1, 0, 0, 0, 0, 0, 0};

  GraphCutMrf free_labels = makeMrf(p);
  free_labels.solve();
  EXPECT_EQ(free_labels.labels()[4], 2);

  p.label_costs = {3, 3, 3};
  GraphCutMrf costly = makeMrf(p);
  const GraphCutMrf::Summary summary = costly.solve();
  EXPECT_EQ(costly.labels(), expected);
  EXPECT_EQ(summary.energy, 6 * 1.0 + 3 + 3);
  EXPECT_EQ(summary.energy, bruteForceMinimum(p));
}

TEST(GraphCutMrf, BackendsFindTheSameCuts)
{
  const auto compare = [](const Problem& p) {
    GraphCutMrf boost = makeMrf(p, MaxFlow::Boost);
    const GraphCutMrf::Summary reference = boost.solve();
    for (const MaxFlow backend : {MaxFlow::Grid}) {
      SCOPED_TRACE(name(backend));
      GraphCutMrf mrf = makeMrf(p, backend);
      const GraphCutMrf::Summary summary = mrf.solve();
      EXPECT_EQ(summary.energy, reference.energy);
      EXPECT_EQ(summary.energies, reference.energies);
      // The sink side of a min cut is unique when it holds exactly the nodes that still reach the sink.
      EXPECT_EQ(mrf.labels(), boost.labels());
    }
  };
  unsigned seed = 200;
  for (const int labels : {2, 3, 5})
    for (const Shape& shape : allShapes()) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed + 1 << ", " << labels << " labels");
      compare(randomProblem(++seed, 4, 3, labels, shape));
    }
  for (const int labels : {2, 5}) {
    SCOPED_TRACE(::testing::Message() << "40×30, " << labels << " labels");
    compare(randomProblem(++seed, 40, 30, labels, {false, true, true, true}));
    compare(randomProblem(++seed, 40, 30, labels, {true, false, false, false}));
  }
}

TEST(GraphCutMrf, InactiveSitesStayUnlabelledAndCostNothing)
{
  for (const int labels : {2, 4}) {
    Problem p = randomProblem(300 + labels, 6, 5, labels, {false, true, true, true});
    GraphCutMrf mrf = makeMrf(p);
    const GraphCutMrf::Summary summary = mrf.solve();
    for (int s = 0; s < p.sites(); ++s)
      EXPECT_EQ(mrf.labels()[s] == -1, !p.active(s)) << "site " << s;

    // Whatever the costs at and around the inactive sites, nothing changes.
    for (int s = 0; s < p.sites(); ++s)
      if (!p.active(s)) {
        for (int l = 0; l < labels; ++l)
          p.data[s * labels + l] = l == 0 ? -1e6 : 1e6;
        const int u = s % p.width, v = s / p.width;
        if (u > 0)
          p.horizontal[v * (p.width - 1) + u - 1] = 1e6;
        if (u + 1 < p.width)
          p.horizontal[v * (p.width - 1) + u] = 1e6;
        if (v > 0)
          p.vertical[s - p.width] = 1e6;
        if (v + 1 < p.height)
          p.vertical[s] = 1e6;
      }
    GraphCutMrf changed = makeMrf(p);
    EXPECT_EQ(changed.solve().energy, summary.energy);
    EXPECT_EQ(changed.labels(), mrf.labels());
  }
}

TEST(GraphCutMrf, BadInputThrows)
{
  using facade::InputError;
  EXPECT_THROW(GraphCutMrf(0, 3, 2), InputError);
  EXPECT_THROW(GraphCutMrf(3, 0, 2), InputError);
  EXPECT_THROW(GraphCutMrf(3, 3, 1), InputError);

  GraphCutMrf mrf(3, 2, 3);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(mrf.setDataCost(-1, 0, 1.0), InputError);
  EXPECT_THROW(mrf.setDataCost(6, 0, 1.0), InputError);
  EXPECT_THROW(mrf.setDataCost(0, 3, 1.0), InputError);
  EXPECT_THROW(mrf.setDataCost(0, -1, 1.0), InputError);
  EXPECT_THROW(mrf.setDataCost(0, 0, nan), InputError);
  EXPECT_THROW(mrf.setDataCost(0, 0, -inf), InputError);
  EXPECT_THROW(mrf.setDataCosts(std::vector<double>(17, 0.0)), InputError);
  EXPECT_THROW(mrf.setDataCosts(0, std::vector<double>(17, 0.0)), InputError);
  EXPECT_THROW(mrf.setDataCosts(-1, std::vector<double>(static_cast<std::size_t>(mrf.siteCount()), 0.0)), InputError);
  std::vector<double> costs(18, 0.0);
  costs[5] = inf;
  EXPECT_THROW(mrf.setDataCosts(costs), InputError);

  EXPECT_THROW(mrf.setSmoothness(-1.0), InputError);
  EXPECT_THROW(mrf.setSmoothness(nan), InputError);
  EXPECT_THROW(mrf.setEdgeWeights(std::vector<double>(4, 1.0), std::vector<double>(2, 1.0)), InputError);
  EXPECT_THROW(mrf.setEdgeWeights(std::vector<double>(3, 1.0), std::vector<double>(4, 1.0)), InputError);
  EXPECT_THROW(mrf.setEdgeWeights({1.0, -1.0, 1.0, 1.0}, {1.0, 1.0, 1.0}), InputError);
  EXPECT_THROW(mrf.setEdgeWeights({1.0, 1.0, 1.0, 1.0}, {1.0, inf, 1.0}), InputError);
  EXPECT_NO_THROW(mrf.setEdgeWeights({1.0, 1.0, 1.0, 1.0}, {1.0, 1.0, 1.0}));

  EXPECT_THROW(mrf.setLabelCost(3, 1.0), InputError);
  EXPECT_THROW(mrf.setLabelCost(-1, 1.0), InputError);
  EXPECT_THROW(mrf.setLabelCost(0, -0.5), InputError);
  EXPECT_THROW(mrf.setLabelCost(0, nan), InputError);

  EXPECT_THROW(mrf.setActiveMask(std::vector<std::uint8_t>(5, 1)), InputError);
  EXPECT_THROW(mrf.setInitialLabels(std::vector<int>(5, 0)), InputError);
  EXPECT_THROW(mrf.setInitialLabels({0, 1, 2, 3, 0, 0}), InputError);
  EXPECT_THROW(mrf.setInitialLabels({0, 1, 2, -2, 0, 0}), InputError);
  EXPECT_THROW(mrf.setInitialLabels({0, 1, 2, -1, 0, 0}), InputError);  // -1 on an active site
  mrf.setActiveMask({1, 1, 1, 0, 1, 1});
  EXPECT_NO_THROW(mrf.setInitialLabels({0, 1, 2, -1, 0, 0}));
  EXPECT_THROW(mrf.setActiveMask({}), InputError);  // would activate the site labelled -1

  EXPECT_THROW(mrf.solve(0), InputError);
  EXPECT_THROW(mrf.energy(std::vector<int>(5, 0)), InputError);
  EXPECT_THROW(mrf.energy({0, 1, 2, 0, 0, 0}), InputError);   // a label on the inactive site
  EXPECT_THROW(mrf.energy({0, 1, 2, -1, 0, 3}), InputError);  // out of range
  EXPECT_THROW(mrf.energyTerms({-1, 1, 2, -1, 0, 0}), InputError);
  EXPECT_NO_THROW(mrf.energy({0, 1, 2, -1, 0, 0}));
}

/// A random graph on a \p width × \p height grid (a share of the sites inactive when \p masked) plus \p extra
/// nodes joined to random nodes, with what it takes to price any cut by hand.
struct RandomGraph
{
  using Capacity = facade::detail::GridMaxFlow::Capacity;
  struct Arc
  {
    int from, to;
    Capacity capacity;
  };
  int width = 0, height = 0, extra = 0;
  std::vector<std::uint8_t> active;
  std::vector<Capacity> terminal;
  std::vector<Arc> grid_arcs, extra_arcs;  // grid arcs in pairs s → t (right or down), t → s

  int nodes() const { return width * height + extra; }

  /// The cost of the cut whose sink side holds the nodes with sink_side[i].
  Capacity cutCost(const std::vector<bool>& sink_side) const
  {
    Capacity cost = 0;
    for (int i = 0; i < nodes(); ++i)
      if (sink_side[i] != (terminal[i] < 0))
        cost += std::abs(terminal[i]);
    for (const auto* arcs : {&grid_arcs, &extra_arcs})
      for (const Arc& a : *arcs)
        if (!sink_side[a.from] && sink_side[a.to])
          cost += a.capacity;
    return cost;
  }
};

RandomGraph randomGraph(std::mt19937& rng, int width, int height, int extra, bool masked)
{
  std::uniform_int_distribution<int> capacity(0, 9), coin(0, 2), node(0, width * height + extra - 1);
  RandomGraph g;
  g.width = width, g.height = height, g.extra = extra;
  const int sites = width * height;
  g.active.assign(sites, 1);
  if (masked)
    for (auto& a : g.active)
      a = coin(rng) == 0 ? 0 : 1;
  for (int i = 0; i < g.nodes(); ++i)
    g.terminal.push_back(i < sites && !g.active[i] ? 0 : capacity(rng) - capacity(rng));
  for (int s = 0; s < sites; ++s)
    for (const int t : {s + 1, s + width}) {
      if ((t == s + 1 && s % width == width - 1) || t >= sites || !g.active[s] || !g.active[t])
        continue;
      const RandomGraph::Capacity forward = coin(rng) != 0 ? capacity(rng) : 0,
                                  backward = coin(rng) != 0 ? capacity(rng) : 0;
      g.grid_arcs.push_back({s, t, forward});
      g.grid_arcs.push_back({t, s, backward});
    }
  for (int x = sites; x < g.nodes(); ++x)
    for (int k = 0; k < 3; ++k) {
      const int other = node(rng);
      if (other == x || (other < sites && !g.active[other]))
        continue;
      const RandomGraph::Capacity forward = capacity(rng), backward = capacity(rng);
      g.extra_arcs.push_back({x, other, forward});
      g.extra_arcs.push_back({other, x, backward});
    }
  return g;
}

/// Loads \p g into \p flow (set up for its shape) and cuts it: the flow value and the sink side.
template <class Flow>
std::pair<RandomGraph::Capacity, std::vector<bool>> cut(Flow& flow, const RandomGraph& g)
{
  flow.clear();
  const int sites = g.width * g.height;
  for (int i = 0; i < g.nodes(); ++i) {
    if (i >= sites) {
      flow.addTerminal(i, g.terminal[i]);
      continue;
    }
    if (!g.active[i])
      continue;
    const int u = i % g.width, v = i / g.width;
    const unsigned arcs = (u + 1 < g.width && g.active[i + 1] ? 1u : 0u) |
                          (v + 1 < g.height && g.active[i + g.width] ? 2u : 0u) | (u > 0 && g.active[i - 1] ? 4u : 0u) |
                          (v > 0 && g.active[i - g.width] ? 8u : 0u);
    flow.addSite(i, g.terminal[i], arcs);
  }
  for (std::size_t k = 0; k < g.grid_arcs.size(); k += 2) {
    const RandomGraph::Arc& a = g.grid_arcs[k];
    flow.setGridEdge(a.from, a.to == a.from + 1 ? Flow::kRight : Flow::kDown, a.capacity, g.grid_arcs[k + 1].capacity);
  }
  for (std::size_t k = 0; k < g.extra_arcs.size(); k += 2)
    flow.addEdge(g.extra_arcs[k].from, g.extra_arcs[k].to, g.extra_arcs[k].capacity, g.extra_arcs[k + 1].capacity);
  const RandomGraph::Capacity value = flow.maxFlow();
  std::vector<bool> sink_side(g.nodes());
  for (int i = 0; i < g.nodes(); ++i)
    sink_side[i] = (i >= sites || g.active[i]) && flow.isSinkSide(i);
  return {value, sink_side};
}

/// The intersection of the sink sides of all minimum cuts (cost \p best): the least one, which holds exactly the
/// nodes that still reach the sink after any maximum flow.
std::vector<bool> leastMinimalSinkSide(const RandomGraph& g, RandomGraph::Capacity best)
{
  std::vector<bool> least(g.nodes(), true), side(g.nodes());
  for (unsigned mask = 0; mask < (1u << g.nodes()); ++mask) {
    for (int i = 0; i < g.nodes(); ++i)
      side[i] = (mask >> i & 1u) != 0;
    if (g.cutCost(side) == best)
      for (int i = 0; i < g.nodes(); ++i)
        least[i] = least[i] && side[i];
  }
  return least;
}

TEST(GraphCutMrf, GridMaxFlowsCutAreMinimalOnRandomGraphs)
{
  // A 3×3 grid and three extra nodes joined at random, dense enough for the search trees to meet, saturate and
  // re-adopt in every way; the cut reported must cost the least of all 2^12, and its sink side must be the least
  // of the minimum cuts (what the expansions rely on for identical labellings). One solver for every trial, as the
  // expansions reuse it.
  constexpr int kSide = 3, kExtra = 3;
  std::mt19937 rng(11);
  facade::detail::GridMaxFlow bk;
  bk.setGrid(kSide, kSide, kExtra, 3 * kExtra);
  for (int trial = 0; trial < 120; ++trial) {
    const RandomGraph g = randomGraph(rng, kSide, kSide, kExtra, false);
    std::vector<bool> side(g.nodes());
    RandomGraph::Capacity best = std::numeric_limits<RandomGraph::Capacity>::max();
    for (unsigned mask = 0; mask < (1u << g.nodes()); ++mask) {
      for (int i = 0; i < g.nodes(); ++i)
        side[i] = (mask >> i & 1u) != 0;
      best = std::min(best, g.cutCost(side));
    }
    const std::vector<bool> least = leastMinimalSinkSide(g, best);
    const auto [bk_flow, bk_side] = cut(bk, g);
    EXPECT_EQ(bk_flow, best) << "trial " << trial;
    EXPECT_EQ(bk_side, least) << "trial " << trial;
  }
}

}  // namespace
