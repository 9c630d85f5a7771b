/// \file bench_classifier.cpp
/// \brief BMA+D classification (§2-3) of one synthetic frame, single-threaded (cv::setNumThreads(1)): the two
/// hierarchies (coarsening, at each frame's own size), the features the shipped model's trees use, the tree walk, and
/// end to end, at 500×312 and at 2× and 4× the pixel count (predict() resizes frames to the working width first). The
/// end-to-end benchmark reports the process's peak resident memory. Results: docs/benchmarks.md.

#include <algorithm>
#include <array>
#include <fstream>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "facade/bma_classifier.h"
#include "facade/synthetic_scene.h"

#include "bench_sizes.h"

namespace {

constexpr unsigned kSceneSeed = 14;  // bench_candidates' frame
using facade::bench::kSizes;

const facade::BmaClassifier* model()
{
  static const std::unique_ptr<facade::BmaClassifier> classifier = [] {
    try {
      return std::make_unique<facade::BmaClassifier>(
          facade::BmaClassifier::load(std::string(FACADE_SOURCE_DIR) + "/data/bma_default.yml"));
    } catch (const std::exception&) {
      return std::unique_ptr<facade::BmaClassifier>();
    }
  }();
  return classifier.get();
}

const facade::SyntheticScene& scene(std::size_t size_index)
{
  static std::array<std::unique_ptr<facade::SyntheticScene>, kSizes.size()> scenes;
  if (!scenes[size_index]) {
    facade::SyntheticSceneGenerator::Options options;
    options.seed = kSceneSeed;
    options.width = kSizes[size_index].width;
    options.height = kSizes[size_index].height;
    scenes[size_index] = std::make_unique<facade::SyntheticScene>(facade::SyntheticSceneGenerator(options).generate());
  }
  return *scenes[size_index];
}

/// Peak resident memory of the process so far, MiB (VmHWM of /proc/self/status).
double peakMiB()
{
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0)
      return std::stod(line.substr(6)) / 1024.0;
  return 0.0;
}

bool ready(benchmark::State& state)
{
  cv::setNumThreads(1);
  if (!model()) {
    state.SkipWithError("data/bma_default.yml not found or unreadable");
    return false;
  }
  return true;
}

/// Both hierarchies of the frame at its own size (no resize to the working width): the coarsening's growth in pixels.
void BM_Coarsening(benchmark::State& state)
{
  if (!ready(state))
    return;
  const facade::SyntheticScene& s = scene(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    facade::BmaFrame frame = model()->features().prepare(s.left, s.disparity);
    benchmark::DoNotOptimize(frame.width());
  }
  state.SetLabel(kSizes[static_cast<std::size_t>(state.range(0))].name);
}

/// The used features (each once) whose names contain \p family (e.g. ".texture."; "" for all of them), all pixels of
/// a fresh frame, 8 rows at a time: what that family adds to a frame's classification (its filtered images and
/// tables included).
void usedFamily(benchmark::State& state, const std::string& family)
{
  if (!ready(state))
    return;
  const facade::SyntheticScene& s = scene(0);
  std::vector<int> used;
  for (const bool disparity_model : {true, false})
    for (const std::string& name : model()->usedFeatures(disparity_model))
      // idOf < 0: the stacked image_model.score, no catalogue feature.
      if (name.find(family) != std::string::npos && model()->features().idOf(name) >= 0)
        used.push_back(model()->features().idOf(name));
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  cv::Mat values;
  for (auto _ : state) {
    state.PauseTiming();
    facade::BmaFrame frame = model()->features().prepare(s.left, s.disparity);
    state.ResumeTiming();
    for (int row = 0; row < frame.height(); row += 8)
      model()->features().computeRows(frame, used, row, std::min(frame.height(), row + 8), values);
    benchmark::DoNotOptimize(values.data);
  }
  state.counters["features"] = static_cast<double>(used.size());
}

void BM_UsedFeatures(benchmark::State& state)
{
  usedFamily(state, "");
}

void BM_UsedTextureFeatures(benchmark::State& state)
{
  usedFamily(state, ".texture.");
}

void BM_UsedGaborFeatures(benchmark::State& state)
{
  usedFamily(state, ".gabor.");
}

void BM_Classify(benchmark::State& state)
{
  if (!ready(state))
    return;
  const facade::SyntheticScene& s = scene(static_cast<std::size_t>(state.range(0)));
  facade::BmaTimings t, sum;
  for (auto _ : state) {
    const cv::Mat p = model()->predict(s.left, s.disparity, std::nullopt, &t);
    benchmark::DoNotOptimize(p.data);
    sum.resize_ms += t.resize_ms;
    sum.coarsening_ms += t.coarsening_ms;
    sum.features_ms += t.features_ms;
    sum.prediction_ms += t.prediction_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["resize_ms"] = sum.resize_ms / n;
  state.counters["coarsening_ms"] = sum.coarsening_ms / n;
  state.counters["features_ms"] = sum.features_ms / n;
  state.counters["trees_ms"] = sum.prediction_ms / n;
  state.counters["peak_MiB"] = peakMiB();
  state.SetLabel(kSizes[static_cast<std::size_t>(state.range(0))].name);
}

BENCHMARK(BM_Coarsening)->DenseRange(0, static_cast<int>(kSizes.size()) - 1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_UsedFeatures)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_UsedTextureFeatures)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_UsedGaborFeatures)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Classify)->DenseRange(0, static_cast<int>(kSizes.size()) - 1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
