/// \file bench_stereo.cpp
/// \brief Stereo matching (StereoMatcher::compute) timed apart from the rest of the chain, warm, single-threaded
/// (cv::setNumThreads(1)): the KITTI 2015 pair 000001_10 (1242×375, ../shared/data/kitti2015; skipped with a
/// message when absent), gray and colour (the colour pair is matched on its gray conversion, which is timed), and a
/// synthetic 500×312 SGBM-mode pair (facade_synth --mode sgbm's renderer, seed 14), each with the street matcher of
/// its calibration (Options::forCalibration: the range from f·B / 3 m, the left band matched, the texture gate)
/// and with StereoSGBM alone (Options::plainSgbm(), range from the width).
/// Counters: ms per frame, the disparities searched, and ns per pixel and disparity searched (ms / (W·H·range)).
/// Results: docs/benchmarks.md ("Stereo matching"), written by tests/bench/regenerate_benchmarks.py.

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "facade/calibration.h"
#include "facade/io.h"
#include "facade/stereo.h"
#include "facade/synthetic_scene.h"

namespace {

struct Pair
{
  cv::Mat left, right;
  facade::StereoCalibration calibration;
  std::string problem;  // why the pair is missing, or empty
};

std::string sharedData()
{
  const char* from_env = std::getenv("FACADE_SHARED_DATA_DIR");
  return from_env != nullptr ? from_env : std::string(FACADE_SOURCE_DIR) + "/../shared/data";
}

const Pair& kittiPair(bool color)
{
  static const auto load = [](bool colour) {
    Pair pair;
    pair.calibration = facade::StereoCalibration{721.5377, 0.5327, 609.5593, 172.854};  // KITTI camera 2 (data README)
    const std::string stem = sharedData() + "/kitti2015/000001_10_";
    const std::string kind = colour ? "rgb.png" : "gray.png";
    try {
      pair.left = colour ? facade::readColorImage(stem + "left_" + kind) : facade::readGrayImage(stem + "left_" + kind);
      pair.right =
          colour ? facade::readColorImage(stem + "right_" + kind) : facade::readGrayImage(stem + "right_" + kind);
    } catch (const std::exception& e) {
      pair.problem = std::string(e.what()) + " (set FACADE_SHARED_DATA_DIR to the folder holding kitti2015/)";
    }
    return pair;
  };
  static const Pair gray = load(false), colour = load(true);
  return color ? colour : gray;
}

const Pair& syntheticPair()
{
  static const Pair pair = [] {
    facade::SyntheticSceneGenerator::Options options;
    options.seed = 14;
    options.mode = facade::SyntheticSceneGenerator::Mode::Sgbm;
    const facade::SyntheticScene scene = facade::SyntheticSceneGenerator(options).generate();
    Pair p;
    p.left = scene.left;
    p.right = scene.right;
    p.calibration = scene.calibration;
    return p;
  }();
  return pair;
}

void run(benchmark::State& state, const Pair& pair, bool street)
{
  cv::setNumThreads(1);
  if (!pair.problem.empty()) {
    state.SkipWithError(pair.problem.c_str());
    return;
  }
  const facade::StereoMatcher::Options options = street
                                                     ? facade::StereoMatcher::Options::forCalibration(pair.calibration)
                                                     : facade::StereoMatcher::Options::plainSgbm();
  const facade::StereoMatcher matcher(options);
  const int range = options.searchedDisparities(pair.left.cols);
  double seconds = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    cv::Mat disparity = matcher.compute(pair.left, pair.right);
    benchmark::DoNotOptimize(disparity.data);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  const double per_frame = seconds / static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
  const double pixels = static_cast<double>(pair.left.cols) * pair.left.rows;
  state.counters["disparities"] = range;
  state.counters["ms"] = 1e3 * per_frame;
  state.counters["ns_per_px_disparity"] = 1e9 * per_frame / (pixels * range);
  state.SetLabel(std::to_string(pair.left.cols) + "x" + std::to_string(pair.left.rows));
}

void BM_KittiGrayStreet(benchmark::State& state)
{
  run(state, kittiPair(false), true);
}
void BM_KittiGrayPlain(benchmark::State& state)
{
  run(state, kittiPair(false), false);
}
void BM_KittiColourStreet(benchmark::State& state)
{
  run(state, kittiPair(true), true);
}
void BM_SyntheticStreet(benchmark::State& state)
{
  run(state, syntheticPair(), true);
}
void BM_SyntheticPlain(benchmark::State& state)
{
  run(state, syntheticPair(), false);
}

}  // namespace

BENCHMARK(BM_KittiGrayStreet)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_KittiGrayPlain)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_KittiColourStreet)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SyntheticStreet)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SyntheticPlain)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
