/// \file bench_mrf.cpp
/// \brief GraphCutMrf::solve() with each max-flow backend (Grid: this project's Boykov-Kolmogorov on flat arrays;
/// Boost: boost::boykov_kolmogorov_max_flow, the tests' reference, tests/boost_max_flow.h)
/// on energies like the app's two MRF stages, at 500×312 and at 2× and 4× the pixel count, single-threaded:
///  - Binary: an Ising-like facade / not-facade cut, D_s(0) = p_s, D_s(1) = 1 - p_s for a smooth random
///    probability field with noise, uniform Potts weight kBinaryWeight; one min cut.
///  - BinaryPaper: the same with the weight 2γ_m = kPaperBinaryWeight of the paper's Eq. 18 (γ_m = 10), at the
///    smallest size only: long augmenting paths, the hard case for Boykov-Kolmogorov.
///  - Planes: kPlaneLabels labels, one per candidate plane, on a disparity map of kRegions piecewise-planar regions
///    with noise and outliers; D_s(l) = min(|d_s - plane_l(u, v)|, kTruncationPx), Potts weight kPlaneWeight;
///    alpha-expansion.
/// Counters: the final energy (all backends must agree), expansion cycles, moves kept.
/// Results and the command line: docs/benchmarks.md.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>

#include "../boost_max_flow.h"
#include "facade/graph_cut_mrf.h"

#include "bench_sizes.h"

namespace {

using facade::GraphCutMrf;

using facade::bench::FrameSize;
using facade::bench::kSizes;

constexpr unsigned kSeed = 1;
// Binary stage: the probability field varies over cells of kFieldCellFraction of the width, noise σ = kFieldNoise.
constexpr double kFieldCellFraction = 0.08;
constexpr double kFieldNoise = 0.15;
constexpr double kBinaryWeight = 2.0;
constexpr double kPaperBinaryWeight = 20.0;
// Plane stage: kRegions Voronoi regions, each on one of the first kRegions of kPlaneLabels random planes (the rest
// are candidates no region lies on); disparity noise σ = kNoisePx, a share kOutlierShare of uniform outliers.
constexpr int kPlaneLabels = 11;
constexpr int kRegions = 7;
constexpr double kNoisePx = 0.5;
constexpr double kOutlierShare = 0.1;
constexpr double kMaxDisparityPx = 64.0;
constexpr double kTruncationPx = 3.0;
constexpr double kPlaneWeight = 1.0;

/// D_s(0) = p_s, D_s(1) = 1 - p_s: p bilinear between random values on a coarse lattice, plus noise, in [0, 1].
std::vector<double> binaryCosts(int width, int height)
{
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, kFieldNoise);
  const double cell = kFieldCellFraction * width;
  const int columns = static_cast<int>(std::ceil(width / cell)) + 2,
            rows = static_cast<int>(std::ceil(height / cell)) + 2;
  std::vector<double> lattice(static_cast<std::size_t>(columns) * rows);
  for (double& value : lattice)
    value = unit(rng);
  std::vector<double> costs(static_cast<std::size_t>(width) * height * 2);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const double x = u / cell, y = v / cell;
      const int i = static_cast<int>(x), j = static_cast<int>(y);
      const double fx = x - i, fy = y - j;
      const auto at = [&](int di, int dj) { return lattice[static_cast<std::size_t>(j + dj) * columns + i + di]; };
      const double smooth =
          (1 - fy) * ((1 - fx) * at(0, 0) + fx * at(1, 0)) + fy * ((1 - fx) * at(0, 1) + fx * at(1, 1));
      const double p = std::clamp(smooth + noise(rng), 0.0, 1.0);
      const std::size_t s = static_cast<std::size_t>(v) * width + u;
      costs[2 * s] = p;
      costs[2 * s + 1] = 1.0 - p;
    }
  return costs;
}

/// Truncated disparity residuals to kPlaneLabels planes of a piecewise-planar disparity map. The planes are given in
/// coordinates relative to the frame, so every size shows the same scene.
std::vector<double> planeCosts(int width, int height)
{
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, kNoisePx);
  struct Plane
  {
    double a, b, c;  // d = a·x + b·y + c, x = u / W, y = v / H
  };
  std::vector<Plane> planes(kPlaneLabels);
  for (Plane& plane : planes)
    plane = {30.0 * (unit(rng) - 0.5), 30.0 * unit(rng), 8.0 + 40.0 * unit(rng)};
  std::vector<std::array<double, 2>> seeds(kRegions);
  for (auto& seed : seeds)
    seed = {unit(rng), unit(rng)};
  const auto disparity = [](const Plane& plane, double x, double y) { return plane.a * x + plane.b * y + plane.c; };

  std::vector<double> costs(static_cast<std::size_t>(width) * height * kPlaneLabels);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const double x = static_cast<double>(u) / width, y = static_cast<double>(v) / height;
      int region = 0;
      double nearest = 1e9;
      for (int r = 0; r < kRegions; ++r) {
        const double d2 = std::pow(x - seeds[r][0], 2) + std::pow(y - seeds[r][1], 2);
        if (d2 < nearest)
          nearest = d2, region = r;
      }
      const double d =
          unit(rng) < kOutlierShare ? kMaxDisparityPx * unit(rng) : disparity(planes[region], x, y) + noise(rng);
      double* site = &costs[(static_cast<std::size_t>(v) * width + u) * kPlaneLabels];
      for (int l = 0; l < kPlaneLabels; ++l)
        site[l] = std::min(std::abs(d - disparity(planes[l], x, y)), kTruncationPx);
    }
  return costs;
}

enum class Energy
{
  Binary,
  BinaryPaper,
  Planes
};

/// One MRF per energy and size, its costs set once; solve() restarts from the cheapest labels every time.
GraphCutMrf& mrf(Energy energy, std::size_t size_index)
{
  static std::array<std::array<std::unique_ptr<GraphCutMrf>, kSizes.size()>, 3> mrfs;
  auto& slot = mrfs[static_cast<std::size_t>(energy)][size_index];
  if (slot)
    return *slot;
  const FrameSize& size = kSizes[size_index];
  if (energy != Energy::Planes) {
    slot = std::make_unique<GraphCutMrf>(size.width, size.height, 2);
    slot->setDataCosts(binaryCosts(size.width, size.height));
    slot->setSmoothness(energy == Energy::Binary ? kBinaryWeight : kPaperBinaryWeight);
  } else {
    slot = std::make_unique<GraphCutMrf>(size.width, size.height, kPlaneLabels);
    slot->setDataCosts(planeCosts(size.width, size.height));
    slot->setSmoothness(kPlaneWeight);
  }
  return *slot;
}

/// The max-flow under the cuts: the library's grid solver, or Boost.Graph's (the reference, tests/boost_max_flow.h).
enum class MaxFlow
{
  Grid,
  Boost
};

void bmSolve(benchmark::State& state, Energy energy, MaxFlow backend, std::size_t size_index)
{
  GraphCutMrf& m = mrf(energy, size_index);
  facade::detail::GraphCutMrfAccess::setSolver(
      m, backend == MaxFlow::Boost ? std::make_shared<facade::test::BoostMaxFlow>() : nullptr);
  GraphCutMrf::Summary summary;
  for (auto _ : state) {
    summary = m.solve();
    benchmark::DoNotOptimize(summary.energy);
  }
  state.counters["energy"] = summary.energy;
  state.counters["initial_energy"] = summary.initial_energy;
  state.counters["cycles"] = summary.cycles;
  state.counters["moves"] = summary.moves;
  state.counters["expansions"] = static_cast<double>(summary.energies.size());
}

void registerAll()
{
  const std::array<std::pair<Energy, const char*>, 3> energies{
      {{Energy::Binary, "Binary"}, {Energy::BinaryPaper, "BinaryPaper"}, {Energy::Planes, "Planes"}}};
  const std::array<std::pair<MaxFlow, const char*>, 2> backends{{{MaxFlow::Grid, "Grid"}, {MaxFlow::Boost, "Boost"}}};
  for (const auto& [energy, energy_name] : energies)
    for (std::size_t i = 0; i < (energy == Energy::BinaryPaper ? 1 : kSizes.size()); ++i)
      for (const auto& [backend, backend_name] : backends) {
        const std::string name = std::string("BM_Mrf") + energy_name + "/" + backend_name + "/" + kSizes[i].name;
        benchmark::RegisterBenchmark(name.c_str(), [energy = energy, backend = backend, i](benchmark::State& state) {
          bmSolve(state, energy, backend, i);
        })->Unit(benchmark::kMillisecond);
      }
}

}  // namespace

int main(int argc, char** argv)
{
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
    return 1;
  registerAll();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
