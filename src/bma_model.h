#pragma once
// BmaClassifier's models as prediction and the model file see them (private to libfacade): the boosted trees
// flattened over the features they use, and BmaClassifier::Impl. bma_classifier.cpp trains and predicts,
// bma_model.cpp flattens, bma_model_file.cpp saves and loads.

#include <algorithm>
#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "bma_stacked_columns.h"
#include "facade/bma_classifier.h"
#include "facade/errors.h"
#include "real_adaboost.h"
#include "stopwatch.h"

namespace facade {
namespace detail {

// Version 2 holds stumps of the library's own trainer; version 1 (still read and written for Trainer::OpenCv)
// OpenCV's cv::ml::Boost models.
constexpr const char* kFormat = "facade-bma/2";
constexpr const char* kOpenCvFormat = "facade-bma/1";
// Frames are split into this many groups to give the stacked column scores of models that did not see the frame.
constexpr int kStackFolds = 2;
// Pixels scored per call to BmaFeatures::compute: the used features of this many pixels stay in cache.
constexpr int kBandPixels = 4096;

/// One trained model flattened for evaluation: its trees over the catalogue features it uses.
struct FlatModel
{
  struct Node
  {
    int feature = -1;  // index into used_ids; -1 = leaf
    float threshold = 0.0f;
    int left = -1;
    int right = -1;
    double value = 0.0;
  };
  /// A tree of depth ≤ 1 (the default weak learner), laid out for a branch-free walk.
  struct Stump
  {
    int feature = 0;  // index into used_ids, or -1 for a single leaf (left == right)
    float threshold = 0.0f;
    double left = 0.0;
    double right = 0.0;
  };
  std::vector<Node> nodes;
  std::vector<int> roots;
  std::vector<int> used_ids;  // catalogue ids, ascending
  std::vector<Stump> stumps;  // one per tree when every tree is a stump or a leaf, else empty
  /// The stump trainer's models as a sum of step functions, one per used feature: the stumps on feature k add
  /// Σ right + Σ_{thresholds ≥ x} (left − right), found by one binary search instead of one comparison per stump.
  /// Empty for OpenCV's models, which are summed stump by stump in tree order to match OpenCV to the bit.
  struct Steps
  {
    int feature = 0;
    std::vector<float> thresholds;  // ascending
    std::vector<double> suffix;     // suffix[i] = Σ_{j ≥ i} (left_j − right_j); suffix.back() = 0

    /// The stumps' sum at feature value \p v over Σ right: x <= t for every threshold from the first t >= x on,
    /// whose index is the count of thresholds below x, counted without branches when there are few (most
    /// features carry one to three stumps).
    double at(float v) const
    {
      const std::size_t n = thresholds.size();
      std::size_t below = 0;
      if (n <= 16) {
        for (std::size_t i = 0; i < n; ++i)
          below += thresholds[i] < v;
      } else {
        below =
            static_cast<std::size_t>(std::lower_bound(thresholds.begin(), thresholds.end(), v) - thresholds.begin());
      }
      return suffix[below];
    }
  };
  std::vector<Steps> steps;
  double steps_base = 0.0;  // Σ right over the stumps, and the constant stumps' values

  void buildSteps()
  {
    steps.clear();
    steps_base = 0.0;
    std::vector<std::vector<std::pair<float, double>>> by_feature(used_ids.size());
    for (const Stump& t : stumps) {
      if (t.feature < 0) {
        steps_base += t.left;
        continue;
      }
      steps_base += t.right;
      by_feature[static_cast<std::size_t>(t.feature)].emplace_back(t.threshold, t.left - t.right);
    }
    for (std::size_t k = 0; k < by_feature.size(); ++k) {
      auto& list = by_feature[k];
      if (list.empty())
        continue;
      std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      Steps st;
      st.feature = static_cast<int>(k);
      st.suffix.assign(list.size() + 1, 0.0);
      for (std::size_t i = list.size(); i-- > 0;)
        st.suffix[i] = st.suffix[i + 1] + list[i].second;
      for (const auto& [threshold, delta] : list)
        st.thresholds.push_back(threshold);
      steps.push_back(std::move(st));
    }
  }

  /// F of an OpenCV model (no steps; a stump model's steps are summed by BmaClassifier::Impl::scorePixels, per
  /// aggregate where it can) = Σ over trees of the leaf reached, the sum cv::ml::Boost::predict(..., PREDICT_SUM)
  /// returns: an ordered split sends x <= c to the left child (a NaN would go right; features are always finite
  /// here). Summed in double in tree order, as OpenCV does, so the two agree to the bit.
  double sum(const float* x) const
  {
    double f = 0.0;
    if (!stumps.empty()) {
      for (const Stump& t : stumps)
        f += t.feature < 0 || x[t.feature] <= t.threshold ? t.left : t.right;
      return f;
    }
    for (const int root : roots) {
      int n = root;
      while (nodes[n].feature >= 0)
        n = x[nodes[n].feature] <= nodes[n].threshold ? nodes[n].left : nodes[n].right;
      f += nodes[n].value;
    }
    return f;
  }
};

/// The trees of \p boost, whose sample columns are the catalogue ids \p columns.
FlatModel flatten(const cv::ml::Boost& boost, const std::vector<int>& columns);
/// The same for stumps of the library's own trainer.
FlatModel flatten(const std::vector<Stump>& stumps, const std::vector<int>& columns);

struct Model
{
  cv::Ptr<cv::ml::Boost> boost;       // Trainer::OpenCv
  std::vector<detail::Stump> stumps;  // Trainer::Stumps
  std::vector<int> columns;           // catalogue id of each sample column
  FlatModel flat;

  /// F of one sample row over the model's columns.
  double score(const cv::Mat& row) const
  {
    return boost ? boost->predict(row, cv::noArray(), cv::ml::DTrees::PREDICT_SUM)
                 : detail::stumpSum(stumps, row.ptr<float>());
  }
};

}  // namespace detail

struct BmaClassifier::Impl
{
  Options options;
  BmaFeatures features;
  // BmaD: [0] image only, [1] image + disparity, [2] image only stacked on [0]'s context (image_context_model);
  // the other variants: [0] only.
  detail::Model models[3];

  bool twoModels() const { return options.variant == Variant::BmaD; }
  bool imageContextModel() const { return twoModels() && options.image_context_model; }
  /// The index of the last model (the models are 0..lastModel()).
  int lastModel() const { return imageContextModel() ? 2 : twoModels() ? 1 : 0; }
  /// The model that scores pixels with (\p disparity_model) or without a disparity.
  const detail::Model& model(bool disparity_model) const
  {
    return models[disparity_model && twoModels() ? 1 : imageContextModel() ? 2 : 0];
  }

  /// The sample columns of model \p m.
  std::vector<int> columnsOf(int m) const
  {
    if (m == 2) {
      std::vector<int> columns = columnsOf(0);
      for (int k = 0; k < stackedCount(); ++k)
        columns.push_back(imageScoreId() + k);
      return columns;
    }
    std::vector<int> columns;
    for (std::size_t id = 0; id < features.specs().size(); ++id) {
      const FeatureSpec& spec = features.specs()[id];
      const bool wanted = options.variant == Variant::PointHaar
                              ? spec.source == FeatureSource::Pixel && !spec.uses_disparity
                              : m == 1 || !spec.uses_disparity;
      if (wanted)
        columns.push_back(static_cast<int>(id));
    }
    if (m == 1)
      for (int k = 0; k < stackedCount(); ++k)
        columns.push_back(imageScoreId() + k);
    return columns;
  }

  /// The id that stands for the first stacked column (the image score) among a model's columns: one past the
  /// catalogue's; the other stacked columns (detail::stackedColumnNames) follow it.
  int imageScoreId() const { return static_cast<int>(features.specs().size()); }
  /// The image + disparity model's stacked columns: 0 unstacked, 1 the score, more with its context.
  int stackedCount() const
  {
    return twoModels() && options.stack_image_score
               ? static_cast<int>(detail::stackedColumnNames(options.stack_context).size())
               : 0;
  }
  std::string nameOf(int id) const
  {
    return id >= imageScoreId() ? detail::stackedColumnNames(true)[static_cast<std::size_t>(id - imageScoreId())]
                                : features.specs()[static_cast<std::size_t>(id)].name;
  }

  /// Per-pixel feature values one model's scoring hands to the next: catalogue id → the frame's values (CV_32F).
  using PixelValues = std::map<int, cv::Mat>;

  /// F of \p model at \p pixels of \p frame into \p scores (indexed like the frame's pixels). A model that uses
  /// stacked columns (the last of its used ids) reads them from \p stacked, the maps of detail::stackedColumns.
  /// A stump model's step functions over per-aggregate features are summed once per aggregate they are asked at
  /// (one sum per hierarchy level), the others per pixel; OpenCV's models are summed tree by tree at each pixel.
  /// \p shared, for a stump model: a per-pixel feature listed there with no values is computed and its values kept
  /// at \p pixels; one listed with values is read from them (which must hold \p pixels) instead of computed.
  void scorePixels(BmaFrame& frame, const detail::Model& model, const std::vector<int>& pixels, cv::Mat& scores,
                   BmaTimings* timings, const std::vector<cv::Mat>* stacked = nullptr,
                   PixelValues* shared = nullptr) const;
};

}  // namespace facade
