/// \file bench_segmentation.cpp
/// \brief The two MRF stages of §4.3-4.4 and the whole FacadeSegmenter, per preset, on one synthetic frame at
/// 500×312 and at 2× and 4× the pixel count, single-threaded (the library's grid max-flow; bench_mrf also times
/// Boost.Graph's).
///
/// The frame is bench_candidates' (noisy mode, seed 14) with the P(building) of noisyBuildingProbability; the
/// high-level stage gets the frame's own candidate planes and mid-level mask, computed once outside the timing. The
/// stages run warm (one labeler for every call, as a robot keeps one, after one untimed call that sizes its buffers)
/// and, with Grid, cold (a new labeler per call). Results and command lines: docs/benchmarks.md.

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "facade/facade_labeler.h"
#include "facade/facade_segmenter.h"
#include "facade/synthetic_scene.h"

#include "bench_sizes.h"

namespace {

constexpr unsigned kSceneSeed = 14;  // bench_candidates' frame (the reason for the seed is there)
constexpr double kDisparityScale = 16.0;

using facade::bench::kSizes;

/// `default` on the 500x312 frame's candidate planes at every size (Frame::planes).
const std::string kFixedPlanes = "default-fixed-planes";

/// A frame and everything the MRF stages take as input, per preset.
struct Frame
{
  facade::SyntheticScene scene;
  cv::Mat probability;
  std::map<std::string, std::vector<facade::Plane>> planes;  // candidate planes per preset
  std::map<std::string, cv::Mat> building;                   // mid-level mask per preset
};

const Frame& frame(std::size_t size_index)
{
  static std::array<std::unique_ptr<Frame>, kSizes.size()> frames;
  if (!frames[size_index]) {
    auto f = std::make_unique<Frame>();
    facade::SyntheticSceneGenerator::Options options;
    options.seed = kSceneSeed;
    options.width = kSizes[size_index].width;
    options.height = kSizes[size_index].height;
    f->scene = facade::SyntheticSceneGenerator(options).generate();
    f->probability = facade::noisyBuildingProbability(f->scene.building);
    for (const std::string preset : {"paper", "default"}) {
      const auto o = facade::FacadeSegmenter::Options::preset(preset, kDisparityScale);
      for (const auto& c : facade::PlaneCandidateExtractor(o.candidates).extract(f->scene.disparity).planes)
        f->planes[preset].push_back(c.plane);
      f->building[preset] = facade::FacadeLabeler(o.labeler).labelBuilding(f->probability).mask;
    }
    // The 500x312 frame's default candidates at this size: the same scene, so a plane's slopes per pixel stay and
    // its disparities scale with the sides (f does). The labels are then the same at every size.
    const double scale = static_cast<double>(kSizes[size_index].width) / kSizes[0].width;
    for (const facade::Plane& p : size_index == 0 ? f->planes.at("default") : frame(0).planes.at("default"))
      f->planes[kFixedPlanes].emplace_back(p.a(), p.b(), p.c() * scale);
    f->building[kFixedPlanes] = f->building.at("default");
    frames[size_index] = std::move(f);
  }
  return *frames[size_index];
}

facade::FacadeLabeler::Options labelerOptions(const std::string& preset)
{
  return facade::FacadeSegmenter::Options::preset(preset == kFixedPlanes ? "default" : preset, kDisparityScale).labeler;
}

void bmMidLevel(benchmark::State& state, std::size_t size, std::string preset, bool cold)
{
  const Frame& f = frame(size);
  facade::FacadeLabeler warm_labeler(labelerOptions(preset));
  facade::BuildingLabels result;
  if (!cold)
    result = warm_labeler.labelBuilding(f.probability);  // untimed: the buffers a robot's labeler holds after a frame
  for (auto _ : state) {
    std::optional<facade::FacadeLabeler> fresh;
    facade::FacadeLabeler& labeler = cold ? fresh.emplace(labelerOptions(preset)) : warm_labeler;
    result = labeler.labelBuilding(f.probability);
    benchmark::DoNotOptimize(result.mask.data);
  }
  state.counters["energy"] = result.energy;
  state.counters["building_px"] = cv::countNonZero(result.mask);
}

/// \p cold: a new labeler per frame, which allocates its buffers anew (a first frame); otherwise one labeler for
/// every frame, as a robot runs it.
void bmHighLevel(benchmark::State& state, std::size_t size, std::string preset, bool cold)
{
  const Frame& f = frame(size);
  facade::FacadeLabeler warm_labeler(labelerOptions(preset));
  facade::FacadeLabels result;
  if (!cold)  // untimed, as in bmMidLevel
    result = warm_labeler.labelFacades(f.scene.disparity, f.building.at(preset), f.planes.at(preset));
  for (auto _ : state) {
    std::optional<facade::FacadeLabeler> fresh;
    facade::FacadeLabeler& labeler = cold ? fresh.emplace(labelerOptions(preset)) : warm_labeler;
    result = labeler.labelFacades(f.scene.disparity, f.building.at(preset), f.planes.at(preset));
    benchmark::DoNotOptimize(result.labels.data);
  }
  state.counters["energy"] = result.energy;
  state.counters["labels"] = static_cast<double>(f.planes.at(preset).size() + 1);
  state.counters["labellings"] = result.labellings;
  state.counters["cycles"] = result.summary.cycles;
}

void bmEndToEnd(benchmark::State& state, std::size_t size, std::string preset)
{
  const Frame& f = frame(size);
  facade::FacadeSegmenter segmenter(facade::FacadeSegmenter::Options::preset(preset, kDisparityScale));
  facade::FacadeSegmentation result =
      segmenter.segment(f.scene.disparity, f.probability, f.scene.calibration);  // untimed
  for (auto _ : state) {
    result = segmenter.segment(f.scene.disparity, f.probability, f.scene.calibration);
    benchmark::DoNotOptimize(result.facades.data);
  }
  for (const auto& [stage, ms] : result.timing_ms)
    state.counters[stage + "_ms"] = ms;
  state.counters["facades"] = static_cast<double>(result.planes.size());
}

void registerAll()
{
  for (std::size_t i = 0; i < kSizes.size(); ++i)
    for (const std::string preset : {"paper", "default"}) {
      const std::string suffix = "/" + preset + "/" + kSizes[i].name;
      benchmark::RegisterBenchmark(("BM_MidLevelGrid" + suffix).c_str(), [=](benchmark::State& s) {
        bmMidLevel(s, i, preset, false);
      })->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("BM_HighLevelGrid" + suffix).c_str(), [=](benchmark::State& s) {
        bmHighLevel(s, i, preset, false);
      })->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("BM_MidLevelCold" + suffix).c_str(), [=](benchmark::State& s) {
        bmMidLevel(s, i, preset, true);
      })->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("BM_HighLevelCold" + suffix).c_str(), [=](benchmark::State& s) {
        bmHighLevel(s, i, preset, true);
      })->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("BM_EndToEnd" + suffix).c_str(), [=](benchmark::State& s) {
        bmEndToEnd(s, i, preset);
      })->Unit(benchmark::kMillisecond);
    }
  // The high level's slope in pixels alone: the same planes at every size. (The frames' own candidates are as
  // many at every size since the minimum support is a share of the frame; these rows are the control.)
  for (std::size_t i = 0; i < kSizes.size(); ++i)
    benchmark::RegisterBenchmark(("BM_HighLevelGrid/" + kFixedPlanes + "/" + kSizes[i].name).c_str(),
                                 [=](benchmark::State& s) { bmHighLevel(s, i, kFixedPlanes, false); })
        ->Unit(benchmark::kMillisecond);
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
