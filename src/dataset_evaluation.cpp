#include "facade/dataset_evaluation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <iterator>
#include <mutex>
#include <thread>

#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "facade/facade_segmenter.h"
#include "facade/ground_plane.h"
#include "facade/pcl_baselines.h"
#include "facade/uvd_cloud.h"
#include "stopwatch.h"

namespace facade {

namespace {

using detail::Clock;
using detail::msSince;

/// Runs fn(i, worker) for i = 0 .. count - 1 on up to \p jobs threads (worker: 0 .. jobs - 1, the thread's); the first
/// exception is rethrown once all have stopped.
template <typename Fn>
void parallelFor(int count, int jobs, Fn&& fn)
{
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto worker = [&](int w) {
    for (int i = next++; i < count; i = next++) {
      try {
        fn(i, w);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure)
          failure = std::current_exception();
        next = count;  // stop handing out work
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::min(jobs, count); ++t)
    threads.emplace_back(worker, t);
  worker(0);
  for (std::thread& t : threads)
    t.join();
  if (failure)
    std::rethrow_exception(failure);
}

/// Serialises the progress calls of the worker threads.
class ProgressSink
{
public:
  explicit ProgressSink(const EvaluationProgress& progress) : progress_(progress) {}
  void step(const std::string& stage, int total)
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    const int done = ++done_[stage];
    if (progress_)
      progress_(stage, done, total);
  }

private:
  const EvaluationProgress& progress_;
  std::mutex mutex_;
  std::map<std::string, int> done_;
};

/// The truth ids with the facades that have no plane (too few valid pixels to fit one) set to 0.
cv::Mat idsWithPlanes(const cv::Mat& ids, const std::map<int, Plane>& planes)
{
  cv::Mat kept = ids.clone();
  for (auto it = kept.begin<std::uint16_t>(); it != kept.end<std::uint16_t>(); ++it)
    if (*it && !planes.count(*it))
      *it = 0;
  return kept;
}

/// What every frame is scored against, computed once per frame.
struct FrameTruth
{
  cv::Mat fitted_ids, exact_ids;
  std::map<int, Plane> fitted, exact;
};

void scorePlanes(const cv::Mat& labels, const std::vector<Plane>& planes, const FrameTruth& truth,
                 const std::optional<StereoCalibration>& calibration, const FacadeEvaluationOptions& options,
                 MethodFrameScore& score)
{
  score.planes = static_cast<int>(planes.size());
  if (!truth.fitted_ids.empty())
    score.fitted = evaluateFacades(labels, planes, truth.fitted_ids, truth.fitted, calibration, options);
  if (!truth.exact_ids.empty())
    score.exact = evaluateFacades(labels, planes, truth.exact_ids, truth.exact, calibration, options);
}

/// The per-thread tools: FacadeSegmenter keeps buffers between frames, so each thread has its own.
struct Workers
{
  std::vector<FacadeSegmenter> segmenters;
  std::vector<PclPlaneBaseline> baselines;
};

Workers makeWorkers(const DatasetEvaluationOptions& options, double disparity_scale, bool baselines)
{
  Workers w;
  for (const std::string& preset : options.presets) {
    FacadeSegmenter::Options o = FacadeSegmenter::Options::fromSpec(preset, disparity_scale);
    o.candidates.seed = options.seed;  // the presets' candidate sampling seed is the evaluation's
    w.segmenters.emplace_back(o);
  }
  if (baselines) {
    w.baselines.emplace_back(PclPlaneBaseline::Options::organized());
    w.baselines.emplace_back(PclPlaneBaseline::Options::sacNormals());
  }
  return w;
}

/// The camera and ground of a calibrated frame (for the classifier's geometric features).
std::optional<SceneGeometry> geometryOf(const DatasetFrame& frame, const std::optional<StereoCalibration>& calibration)
{
  if (!calibration || countValidDisparities(frame.disparity_px) == 0)
    return std::nullopt;
  return estimateSceneGeometry(frame.disparity_px, *calibration);
}

BmaTrainingFrame trainingFrame(const DatasetFrame& frame, const std::optional<StereoCalibration>& calibration)
{
  return BmaTrainingFrame{frame.image, frame.disparity_px, frame.building, frame.name, geometryOf(frame, calibration)};
}

FrameScore scoreFrame(const DatasetFrame& frame, const BmaClassifier* classifier, Workers& workers,
                      const std::optional<StereoCalibration>& calibration, const DatasetEvaluationOptions& options)
{
  FrameScore score;
  score.name = frame.name;
  Clock::time_point start = Clock::now();
  cv::Mat probability;
  if (classifier) {
    probability = classifier->predict(frame.image, frame.disparity_px, geometryOf(frame, calibration), nullptr,
                                      options.classify_level);
  } else {
    frame.building.convertTo(probability, CV_32F, 1.0 / 255.0);  // the truth, as P(building)
  }
  score.classify_ms = msSince(start);
  const cv::Mat called = probability >= options.probability_threshold;
  if (!frame.building.empty()) {
    score.classifier.emplace();
    score.classifier->add(called, frame.building);
    score.roc.emplace();
    score.roc->add(probability, frame.building);
  }
  if (!frame.classes.empty()) {
    score.classifier_classes.emplace();
    score.classifier_classes->add(frame.classes, called, cv::Mat());
  }
  FrameTruth truth;
  if (!frame.facades.empty()) {
    truth.fitted = fitTruthPlanes(frame.disparity_px, frame.facades, options.truth_inlier_px, options.seed);
    truth.fitted_ids = idsWithPlanes(frame.facades, truth.fitted);
    if (!frame.exact_planes.empty()) {
      truth.exact = frame.exact_planes;
      truth.exact_ids = frame.facades;
    }
  }
  for (FacadeSegmenter& segmenter : workers.segmenters) {
    MethodFrameScore method;
    start = Clock::now();
    const FacadeSegmentation result = segmenter.segment(frame.disparity_px, probability, calibration);
    method.time_ms = msSince(start);
    if (!frame.building.empty()) {
      method.mask.emplace();
      method.mask->add(result.building, frame.building);
    }
    std::vector<Plane> planes;
    for (const SegmentedFacade& f : result.planes)
      planes.push_back(f.plane);
    scorePlanes(result.facades, planes, truth, calibration, options.facade, method);
    if (!frame.classes.empty()) {
      method.classes.emplace();
      method.classes->add(frame.classes, result.building, result.facades, frame.disparity_px, frame.disparity_truth_px);
    }
    if (!frame.disparity_truth_px.empty() && !frame.building.empty()) {
      method.truth_disparity.emplace();
      method.truth_disparity->add(frame.disparity_truth_px, frame.building, result.facades, planes, frame.disparity_px,
                                  result.building);
    }
    score.methods.push_back(std::move(method));
  }
  for (const PclPlaneBaseline& baseline : workers.baselines) {
    MethodFrameScore method;
    start = Clock::now();
    const BaselineSegmentation result = baseline.segment(frame.disparity_px, *calibration);
    method.time_ms = msSince(start);
    scorePlanes(result.labels, result.planes, truth, calibration, options.facade, method);
    score.methods.push_back(std::move(method));
  }
  return score;
}

template <typename T>
void accumulate(std::optional<T>& total, const std::optional<T>& part)
{
  if (!part)
    return;
  if (!total)
    total = *part;
  else
    *total += *part;
}

std::vector<DatasetFrame> readAll(const Dataset& dataset, bool color, int jobs, ProgressSink& sink,
                                  const std::string& stage = "reading")
{
  std::vector<DatasetFrame> frames(dataset.frames.size());
  const int n = static_cast<int>(frames.size());
  parallelFor(n, jobs, [&](int i, int) {
    frames[i] = dataset.readFrame(static_cast<std::size_t>(i), color);
    sink.step(stage, n);
  });
  return frames;
}

/// Segments and scores every frame with the classifier of its fold, then sums.
DatasetEvaluation run(const Dataset& dataset, const std::vector<DatasetFrame>& frames,
                      const std::vector<const BmaClassifier*>& classifier_of, const std::vector<int>& fold_of,
                      const DatasetEvaluationOptions& options, ProgressSink& sink, DatasetEvaluation evaluation)
{
  evaluation.dataset = dataset.folder;
  evaluation.options = options;
  evaluation.metric = dataset.calibration.has_value();
  evaluation.methods = options.presets;
  // The baselines make planes only, so they are run where there are facades to score them against.
  const bool any_facades =
      std::any_of(frames.begin(), frames.end(), [](const DatasetFrame& f) { return !f.facades.empty(); });
  const bool baselines = options.baselines && dataset.calibration && any_facades;
  if (options.baselines && !dataset.calibration)
    evaluation.notes.push_back("PCL baselines not run: the dataset has no calibration (they work on the metric cloud)");
  else if (options.baselines && !any_facades)
    evaluation.notes.push_back("PCL baselines not run: no frame has facade ids to score their planes against");
  if (baselines) {
    evaluation.methods.push_back(toString(PclPlaneBaseline::Method::OrganizedMultiPlane));
    evaluation.methods.push_back(toString(PclPlaneBaseline::Method::SacNormalPlane));
  }
  const int n = static_cast<int>(frames.size());
  const int jobs = std::max(1, std::min(options.jobs, n));
  std::vector<Workers> workers;
  for (int j = 0; j < jobs; ++j)
    workers.push_back(makeWorkers(options, dataset.encoding.disparity_scale, baselines));
  evaluation.frames.resize(frames.size());
  parallelFor(n, jobs, [&](int i, int worker) {
    try {
      evaluation.frames[i] = scoreFrame(frames[i], classifier_of[i], workers[worker], dataset.calibration, options);
    } catch (const InputError& e) {
      throw InputError("frame '" + frames[i].name + "' of " + dataset.folder + ": " + e.what());
    }
    evaluation.frames[i].fold = fold_of[i];
    sink.step("frames", n);
  });

  long long labelled = 0, with_ids = 0, with_exact = 0;
  evaluation.totals.assign(evaluation.methods.size(), MethodTotals{});
  for (const FrameScore& f : evaluation.frames) {
    accumulate(evaluation.classifier, f.classifier);
    accumulate(evaluation.roc, f.roc);
    accumulate(evaluation.classifier_classes, f.classifier_classes);
    labelled += f.classifier.has_value();
    for (std::size_t m = 0; m < f.methods.size(); ++m) {
      MethodTotals& t = evaluation.totals[m];
      accumulate(t.mask, f.methods[m].mask);
      accumulate(t.fitted, f.methods[m].fitted);
      accumulate(t.exact, f.methods[m].exact);
      accumulate(t.classes, f.methods[m].classes);
      accumulate(t.truth_disparity, f.methods[m].truth_disparity);
      t.planes += f.methods[m].planes;
      t.time_ms += f.methods[m].time_ms;
    }
    if (!f.methods.empty()) {
      with_ids += f.methods.front().fitted.has_value();
      with_exact += f.methods.front().exact.has_value();
    }
  }
  if (labelled < n)
    evaluation.notes.push_back(std::to_string(n - labelled) + " of " + std::to_string(n) +
                               " frames have no NAME_building.png: not pixel-scored");
  if (with_ids < n && !evaluation.methods.empty())
    evaluation.notes.push_back(std::to_string(n - with_ids) + " of " + std::to_string(n) +
                               " frames have no NAME_facades.png: facades not scored there");
  if (!evaluation.totals.empty() && evaluation.totals.front().fitted && evaluation.totals.front().exact) {
    const auto unfitted = static_cast<long long>(evaluation.totals.front().exact->facades.size()) -
                          static_cast<long long>(evaluation.totals.front().fitted->facades.size());
    if (unfitted > 0)
      evaluation.notes.push_back(std::to_string(unfitted) +
                                 " truth facades have fewer than 3 valid disparities: no fitted plane, so they are "
                                 "scored against their exact planes only");
  }
  if (with_exact > 0 && with_exact < with_ids)
    evaluation.notes.push_back(std::to_string(with_ids - with_exact) + " frames with facade ids have no exact planes");
  return evaluation;
}

}  // namespace

void DatasetEvaluationOptions::validate() const
{
  if (folds < 2)
    throw InputError("DatasetEvaluationOptions: folds must be at least 2");
  if (!(frame_weight > 0.0) || !std::isfinite(frame_weight))
    throw InputError("DatasetEvaluationOptions: frame_weight must be finite and positive");
  if (!(classify_level >= 0 && classify_level <= 16))
    throw InputError("DatasetEvaluationOptions: classify_level must be in [0, 16]");
  training.validate();
  for (const std::string& preset : presets)
    FacadeSegmenter::Options::fromSpec(preset, 16.0);  // throws naming what is wrong
  if (!(facade.min_coverage > 0.0 && facade.min_coverage <= 1.0))
    throw InputError("DatasetEvaluationOptions: facade.min_coverage must be in (0, 1]");
  if (!(facade.min_segment_share >= 0.0 && facade.min_segment_share <= 1.0))
    throw InputError("DatasetEvaluationOptions: facade.min_segment_share must be in [0, 1]");
  if (!(facade.depth_scale > 0.0))
    throw InputError("DatasetEvaluationOptions: facade.depth_scale must be positive");
  if (!(truth_inlier_px > 0.0))
    throw InputError("DatasetEvaluationOptions: truth_inlier_px must be positive");
  if (!(probability_threshold > 0.0 && probability_threshold < 1.0))
    throw InputError("DatasetEvaluationOptions: probability_threshold must be in (0, 1)");
  if (jobs < 1)
    throw InputError("DatasetEvaluationOptions: jobs must be at least 1");
}

std::size_t DatasetEvaluation::methodIndex(const std::string& method) const
{
  const auto found = std::find(methods.begin(), methods.end(), method);
  if (found == methods.end())
    throw InputError("DatasetEvaluation: method '" + method + "' was not run");
  return static_cast<std::size_t>(found - methods.begin());
}

int foldOf(std::size_t index, std::size_t frames, int folds)
{
  return static_cast<int>(index * static_cast<std::size_t>(folds) / frames);
}

DatasetEvaluation crossValidate(const Dataset& dataset, const DatasetEvaluationOptions& options,
                                const EvaluationProgress& progress)
{
  options.validate();
  const Clock::time_point start = Clock::now();
  const std::size_t n = dataset.frames.size();
  if (n < static_cast<std::size_t>(options.folds))
    throw InputError(dataset.folder + ": " + std::to_string(n) + " frames cannot make " +
                     std::to_string(options.folds) + " folds (each fold needs a frame to test on)");
  dataset.requireBuildingLabels();
  std::vector<Dataset> extra;
  for (const std::string& folder : options.extra_training) {
    extra.push_back(Dataset::load(folder));
    extra.back().requireBuildingLabels();
  }
  ProgressSink sink(progress);
  const bool color = options.training.features.color;
  const std::vector<DatasetFrame> frames = readAll(dataset, color, options.jobs, sink);
  std::vector<DatasetFrame> extra_frames;
  std::vector<std::optional<StereoCalibration>> extra_calibration;
  for (const Dataset& d : extra) {
    std::vector<DatasetFrame> read = readAll(d, color, options.jobs, sink, "reading " + d.folder);
    std::move(read.begin(), read.end(), std::back_inserter(extra_frames));
    extra_calibration.resize(extra_frames.size(), d.calibration);
  }

  std::vector<int> fold_of(n);
  for (std::size_t i = 0; i < n; ++i)
    fold_of[i] = foldOf(i, n, options.folds);
  std::vector<std::optional<BmaClassifier>> classifiers(options.folds);
  DatasetEvaluation evaluation;
  evaluation.folds = options.folds;
  evaluation.model = "k-fold";
  evaluation.training.resize(options.folds);
  parallelFor(options.folds, options.jobs, [&](int fold, int) {
    std::vector<BmaTrainingFrame> training;
    for (std::size_t i = 0; i < n; ++i)
      if (fold_of[i] != fold) {
        training.push_back(trainingFrame(frames[i], dataset.calibration));
        training.back().sample_weight = options.frame_weight;
      }
    for (std::size_t e = 0; e < extra_frames.size(); ++e)
      training.push_back(trainingFrame(extra_frames[e], extra_calibration[e]));
    try {
      classifiers[fold] = BmaClassifier::train(training, options.training, &evaluation.training[fold]);
    } catch (const InputError& e) {
      throw InputError(dataset.folder + ": training fold " + std::to_string(fold + 1) + ": " + e.what());
    }
    sink.step("training", options.folds);
  });
  std::vector<const BmaClassifier*> classifier_of(n);
  for (std::size_t i = 0; i < n; ++i)
    classifier_of[i] = &*classifiers[fold_of[i]];
  evaluation = run(dataset, frames, classifier_of, fold_of, options, sink, std::move(evaluation));
  for (std::optional<BmaClassifier>& classifier : classifiers)
    evaluation.fold_models.push_back(std::move(*classifier));
  evaluation.wall_ms = msSince(start);
  return evaluation;
}

DatasetEvaluation evaluateWithFoldModels(const Dataset& dataset, const std::vector<BmaClassifier>& models,
                                         const std::string& model_name, const DatasetEvaluationOptions& options,
                                         const EvaluationProgress& progress)
{
  options.validate();
  const Clock::time_point start = Clock::now();
  const std::size_t n = dataset.frames.size();
  if (models.empty())
    throw InputError(model_name + ": no fold models");
  if (n < models.size())
    throw InputError(dataset.folder + ": " + std::to_string(n) + " frames cannot make the " +
                     std::to_string(models.size()) + " folds of " + model_name);
  const bool color = models.front().options().features.color;
  for (const BmaClassifier& m : models)
    if (m.options().features.color != color)
      throw InputError(model_name + ": the fold models differ in whether they classify colour images");
  const int folds = static_cast<int>(models.size());
  ProgressSink sink(progress);
  const std::vector<DatasetFrame> frames = readAll(dataset, color, options.jobs, sink);
  std::vector<int> fold_of(n);
  std::vector<const BmaClassifier*> classifier_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    fold_of[i] = foldOf(i, n, folds);
    classifier_of[i] = &models[static_cast<std::size_t>(fold_of[i])];
  }
  DatasetEvaluation evaluation;
  evaluation.folds = folds;
  evaluation.model = model_name;
  evaluation = run(dataset, frames, classifier_of, fold_of, options, sink, std::move(evaluation));
  evaluation.fold_models = models;
  evaluation.wall_ms = msSince(start);
  return evaluation;
}

namespace {

/// Every frame scored with one classifier (nullptr: P(building) is the frame's truth labels).
DatasetEvaluation evaluateAll(const Dataset& dataset, const BmaClassifier* classifier, const std::string& model_name,
                              const DatasetEvaluationOptions& options, const EvaluationProgress& progress)
{
  const Clock::time_point start = Clock::now();
  ProgressSink sink(progress);
  const bool color = classifier && classifier->options().features.color;
  const std::vector<DatasetFrame> frames = readAll(dataset, color, options.jobs, sink);
  const std::vector<const BmaClassifier*> classifier_of(frames.size(), classifier);
  const std::vector<int> fold_of(frames.size(), -1);
  DatasetEvaluation evaluation;
  evaluation.model = model_name;
  evaluation = run(dataset, frames, classifier_of, fold_of, options, sink, std::move(evaluation));
  evaluation.wall_ms = msSince(start);
  return evaluation;
}

}  // namespace

DatasetEvaluation evaluateWithModel(const Dataset& dataset, const BmaClassifier& classifier,
                                    const std::string& model_name, const DatasetEvaluationOptions& options,
                                    const EvaluationProgress& progress)
{
  options.validate();
  return evaluateAll(dataset, &classifier, model_name, options, progress);
}

DatasetEvaluation evaluateWithTruthProbability(const Dataset& dataset, const DatasetEvaluationOptions& options,
                                               const EvaluationProgress& progress)
{
  options.validate();
  dataset.requireBuildingLabels();
  return evaluateAll(dataset, nullptr, kTruthProbabilityModel, options, progress);
}

}  // namespace facade
