/// \file bench_pipeline.cpp
/// \brief The whole chain in process, warm, single-threaded (cv::setNumThreads(1)): P(building) from a shipped model
/// and FacadeSegmenter::segment under `default` with the calibration, the disparity given (stereo matching is timed
/// apart, docs/stereo.md). Two 500×312 frames: the classic synthetic frame of the other benchmarks (seed 14) with the
/// gray model data/bma_default.yml, and a street scene (facade_synth --layout street, seed 5001, rendered at
/// 500×312) with the colour model data/bma_default_color.yml and with the gray model on its gray conversion.
/// The classic frame also under `paper`, both frames with P scored once per level-2 aggregate (classify_level 2)
/// and with the MRF stages on 2 × 2 blocks (lattice_step 2),
/// and PCL's two plane pipelines of pcl_baselines.h on its metric cloud in the
/// same run (the metric lift timed with them: they take the disparity as the segmenter does).
/// Counters: each stage's mean ms (ground, classify, candidates, mid_level, high_level, facades; the PCL rows'
/// normals and segmentation). Results: docs/benchmarks.md ("End to end"), tables by tests/bench/summarise.py.

#include <map>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "facade/bma_classifier.h"
#include "facade/facade_segmenter.h"
#include "facade/pcl_baselines.h"
#include "facade/synthetic_scene.h"

namespace {

const facade::BmaClassifier* model(const std::string& file)
{
  static std::map<std::string, std::unique_ptr<facade::BmaClassifier>> models;
  auto it = models.find(file);
  if (it == models.end()) {
    std::unique_ptr<facade::BmaClassifier> loaded;
    try {
      loaded = std::make_unique<facade::BmaClassifier>(
          facade::BmaClassifier::load(std::string(FACADE_SOURCE_DIR) + "/data/" + file));
    } catch (const std::exception&) {
    }
    it = models.emplace(file, std::move(loaded)).first;
  }
  return it->second.get();
}

const facade::SyntheticScene& classicScene()
{
  static const facade::SyntheticScene scene = [] {
    facade::SyntheticSceneGenerator::Options options;
    options.seed = 14;
    return facade::SyntheticSceneGenerator(options).generate();
  }();
  return scene;
}

const facade::SyntheticScene& streetScene()
{
  static const facade::SyntheticScene scene = [] {
    facade::SyntheticSceneGenerator::Options options = facade::SyntheticSceneGenerator::Options::street();
    options.seed = 5001;
    options.color = true;
    options.width = 500;
    options.height = 312;
    return facade::SyntheticSceneGenerator(options).generate();
  }();
  return scene;
}

void run(benchmark::State& state, const facade::SyntheticScene& scene, const cv::Mat& image, const std::string& file,
         const std::string& spec = "default")
{
  cv::setNumThreads(1);
  const facade::BmaClassifier* classifier = model(file);
  if (!classifier) {
    state.SkipWithError(("data/" + file + " not found or unreadable").c_str());
    return;
  }
  facade::FacadeSegmenter segmenter(facade::FacadeSegmenter::Options::fromSpec(spec, 16.0));
  std::map<std::string, double> sum;
  std::size_t facades = 0;
  for (auto _ : state) {
    const facade::FacadeSegmentation result = segmenter.segment(image, scene.disparity, *classifier, scene.calibration);
    for (const auto& [stage, ms] : result.timing_ms)
      sum[stage] += ms;
    facades = result.planes.size();
    benchmark::DoNotOptimize(result.facades.data);
  }
  const double n = static_cast<double>(state.iterations());
  for (const auto& [stage, ms] : sum)
    state.counters[stage + "_ms"] = ms / n;
  state.counters["facades"] = static_cast<double>(facades);
}

void BM_ClassicGray(benchmark::State& state)
{
  run(state, classicScene(), classicScene().left, "bma_default.yml");
}

void BM_StreetColour(benchmark::State& state)
{
  run(state, streetScene(), streetScene().left_color, "bma_default_color.yml");
}

void BM_StreetGray(benchmark::State& state)
{
  run(state, streetScene(), streetScene().left, "bma_default.yml");
}

void BM_ClassicGrayPaper(benchmark::State& state)
{
  run(state, classicScene(), classicScene().left, "bma_default.yml", "paper");
}

void BM_ClassicGrayClassifyLevel2(benchmark::State& state)
{
  run(state, classicScene(), classicScene().left, "bma_default.yml", "default{classify_level=2}");
}

void BM_ClassicGrayLattice2(benchmark::State& state)
{
  run(state, classicScene(), classicScene().left, "bma_default.yml", "default{lattice_step=2}");
}

void BM_StreetColourClassifyLevel2(benchmark::State& state)
{
  run(state, streetScene(), streetScene().left_color, "bma_default_color.yml", "default{classify_level=2}");
}

void BM_StreetColourLattice2(benchmark::State& state)
{
  run(state, streetScene(), streetScene().left_color, "bma_default_color.yml", "default{lattice_step=2}");
}

void runBaseline(benchmark::State& state, const facade::PclPlaneBaseline::Options& options)
{
  const facade::SyntheticScene& scene = classicScene();
  const facade::PclPlaneBaseline baseline(options);
  double normals = 0.0, segmentation = 0.0;
  std::size_t planes = 0;
  for (auto _ : state) {
    const facade::BaselineSegmentation result = baseline.segment(scene.disparity, scene.calibration);
    normals += result.normals_ms;
    segmentation += result.segmentation_ms;
    planes = result.planes.size();
    benchmark::DoNotOptimize(result.labels.data);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["normals_ms"] = normals / n;
  state.counters["segmentation_ms"] = segmentation / n;
  state.counters["planes"] = static_cast<double>(planes);
}

void BM_PclOrganised(benchmark::State& state)
{
  runBaseline(state, facade::PclPlaneBaseline::Options::organized());
}

void BM_PclSacNormals(benchmark::State& state)
{
  runBaseline(state, facade::PclPlaneBaseline::Options::sacNormals());
}

BENCHMARK(BM_ClassicGray)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_ClassicGrayPaper)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_ClassicGrayClassifyLevel2)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_ClassicGrayLattice2)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_PclOrganised)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_PclSacNormals)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_StreetColour)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_StreetGray)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_StreetColourClassifyLevel2)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_StreetColourLattice2)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
