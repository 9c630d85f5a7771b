#pragma once
/// \file dataset_evaluation.h
/// \brief §5's experiments over a dataset folder: k-fold cross-validation of the BMA+D classifier (trained inside
/// each fold) or a given model, FacadeSegmenter under each preset, and PCL's plane pipelines on the same frames,
/// all scored with evaluation.h (docs/evaluation.md). facade_eval runs it and writes the report
/// (evaluation_report.h).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "facade/bma_classifier.h"
#include "facade/dataset.h"
#include "facade/evaluation.h"

namespace facade {

struct DatasetEvaluationOptions
{
  int folds = 6;                    ///< k of k-fold cross-validation (the paper's 6); unused with a given model
  BmaClassifier::Options training;  ///< the classifier trained inside each fold
  /// FacadeSegmenter presets, each scored: "paper", "default" or FacadeSegmenter::Options::fromSpec's
  /// "default{key=value;...}"
  std::vector<std::string> presets{"paper", "default"};
  bool baselines = true;  ///< also PclPlaneBaseline's two pipelines (needs a calibration and facade ids)
  /// Minimum coverage and segment share; the (u, v, -k·D) angles use k = 100, the `default` preset's depth_scale
  /// (with k = 1 a facade's disparity slope is so small that every (u, v, -D) normal is within a degree of (0, 0, 1)).
  FacadeEvaluationOptions facade = withDepthScale(100.0);
  double truth_inlier_px = 0.5;        ///< fitTruthPlanes' RANSAC threshold (§5.3's fitted truth planes)
  double probability_threshold = 0.5;  ///< P(building) >= this is the classifier's building call (Tables 1 and 3)
  /// Each training frame of the evaluated dataset draws this many times the samples an extra-training frame draws
  /// (BmaTrainingFrame::sample_weight): a few real stereo frames beside many synthetic ones.
  double frame_weight = 1.0;
  /// P(building) scored once per aggregate of this intensity level (BmaClassifier::predict's representative_level,
  /// FacadeSegmenter::Options::classify_level); 0: every pixel. One P per frame serves every preset.
  int classify_level = 0;
  /// Dataset folders whose frames every fold's classifier trains on besides the other folds' frames (real images
  /// without disparity, synthetic scenes): they are never tested on.
  std::vector<std::string> extra_training;
  unsigned seed = 1;  ///< the presets' candidate sampling and the truth-plane RANSAC
  int jobs = 1;       ///< folds trained and frames evaluated at once

  /// \brief Throws facade::InputError naming the first bad field.
  void validate() const;

  static FacadeEvaluationOptions withDepthScale(double depth_scale)
  {
    FacadeEvaluationOptions o;
    o.depth_scale = depth_scale;
    return o;
  }
};

/// \brief One method's scores on one frame.
struct MethodFrameScore
{
  std::optional<ConfusionMatrix> mask;     ///< the mid-level building mask against the labels (presets only)
  std::optional<FacadeEvaluation> fitted;  ///< against the RANSAC-fitted truth planes (frames with facade ids)
  std::optional<FacadeEvaluation> exact;   ///< against the exact planes (frames with NAME_truth.json)
  int planes = 0;                          ///< planes in the frame's label map
  double time_ms = 0.0;                    ///< segmentation (after classification) or the baseline, per frame
  /// Per class of NAME_classes.png: the mid-level mask's building calls and the facade labels (presets only)
  std::optional<ClassBreakdown> classes;
  /// The facade planes against NAME_disparity_truth.png on the true building pixels
  std::optional<TruthDisparityResiduals> truth_disparity;
};

/// \brief Everything measured on one frame.
struct FrameScore
{
  std::string name;
  int fold = -1;                                     ///< the fold it was tested in; -1 with a given model
  std::optional<ConfusionMatrix> classifier;         ///< P >= probability_threshold against the labels
  std::optional<RocCurve> roc;                       ///< P against the labels
  std::optional<ClassBreakdown> classifier_classes;  ///< P >= probability_threshold per class of NAME_classes.png
  double classify_ms = 0.0;
  std::vector<MethodFrameScore> methods;  ///< in DatasetEvaluation::methods' order
};

/// \brief One method's scores summed over the frames.
struct MethodTotals
{
  std::optional<ConfusionMatrix> mask;
  std::optional<FacadeEvaluation> fitted, exact;
  std::optional<ClassBreakdown> classes;
  std::optional<TruthDisparityResiduals> truth_disparity;
  long long planes = 0;
  double time_ms = 0.0;
};

/// \brief The whole evaluation: per frame, and summed.
struct DatasetEvaluation
{
  std::string dataset;  ///< the folder
  int folds = 0;        ///< 0: a given model
  std::string model;    ///< the model file, or "k-fold"
  DatasetEvaluationOptions options;
  std::vector<std::string> methods;  ///< presets, then "pcl-omps", "pcl-sac" when run
  bool metric = false;               ///< the dataset has a calibration: angles are metric
  std::vector<FrameScore> frames;    ///< in the dataset's order
  std::optional<ConfusionMatrix> classifier;
  std::optional<RocCurve> roc;
  std::optional<ClassBreakdown> classifier_classes;
  std::vector<MethodTotals> totals;        ///< per method
  std::vector<BmaTrainingStats> training;  ///< per fold (empty with models given)
  /// The classifier of each fold, fold k testing the frames foldOf() puts in it: crossValidate()'s trained ones (to
  /// be saved and given to evaluateWithFoldModels() again, e.g. to score other presets without training), or
  /// the ones given; empty otherwise.
  std::vector<BmaClassifier> fold_models;
  double wall_ms = 0.0;
  std::vector<std::string> notes;  ///< what could not be scored, and why

  /// \brief The position of \p method in methods; facade::InputError when it was not run.
  std::size_t methodIndex(const std::string& method) const;
};

/// \brief Called from the worker threads (serialised) after each fold's training and each frame.
using EvaluationProgress = std::function<void(const std::string& stage, int done, int total)>;

/// \brief k-fold cross-validation: frame i of n is tested in fold ⌊i·k/n⌋ by a classifier trained on the other
/// folds' frames and every frame of options.extra_training, then segmented and scored. Throws facade::InputError
/// when the dataset has fewer frames than folds, or a frame lacks its building labels (training needs them),
/// naming the folder or file.
DatasetEvaluation crossValidate(const Dataset& dataset, const DatasetEvaluationOptions& options,
                                const EvaluationProgress& progress = {});

/// \brief The same with one given classifier for every frame (\p model_name goes into the report); frames without
/// building labels are segmented but not pixel-scored.
DatasetEvaluation evaluateWithModel(const Dataset& dataset, const BmaClassifier& classifier,
                                    const std::string& model_name, const DatasetEvaluationOptions& options,
                                    const EvaluationProgress& progress = {});

/// \brief The cross-validation of crossValidate() with its folds' classifiers given instead of trained (e.g. saved
/// from an earlier crossValidate()'s DatasetEvaluation::fold_models): frame i of n is scored by
/// models[foldOf(i, n, models.size())], so the same dataset and models give crossValidate()'s figures again.
/// \p model_name goes into the report. Throws facade::InputError when there are no models, more models than
/// frames, or models that differ in whether they classify colour.
DatasetEvaluation evaluateWithFoldModels(const Dataset& dataset, const std::vector<BmaClassifier>& models,
                                         const std::string& model_name, const DatasetEvaluationOptions& options,
                                         const EvaluationProgress& progress = {});

/// \brief DatasetEvaluation::model of evaluateWithTruthProbability().
inline constexpr const char* kTruthProbabilityModel = "truth";

/// \brief The segmentation alone: P(building) of every frame is its truth labels (1 on NAME_building.png, else 0),
/// so that the presets' facades are measured without a classifier's errors. Throws facade::InputError naming the
/// first frame without NAME_building.png.
DatasetEvaluation evaluateWithTruthProbability(const Dataset& dataset, const DatasetEvaluationOptions& options,
                                               const EvaluationProgress& progress = {});

/// \brief The fold ⌊index·folds/frames⌋ of frame \p index: contiguous blocks of sizes differing by at most one.
int foldOf(std::size_t index, std::size_t frames, int folds);

}  // namespace facade
