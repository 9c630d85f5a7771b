#pragma once
// Real AdaBoost with decision stumps, trained on histograms of pre-binned features (private to libfacade).
//
// OpenCV's cv::ml::Boost re-sorts every feature at every node of every round: 100 stumps over 30 000 samples of
// 600 features take it 10-15 minutes here, which made training on real and synthetic frames together a matter of
// hours. Binning each feature once into at most `bins` quantile bins makes a round one pass over the samples per
// feature (docs/bma.md has the comparison).

#include <vector>

#include <opencv2/core/mat.hpp>

namespace facade::detail {

/// One weak learner: F += x[column] <= threshold ? left : right; column -1 is a constant (left = right).
struct Stump
{
  int column = -1;
  float threshold = 0.0f;
  double left = 0.0;
  double right = 0.0;
};

struct RealAdaBoostOptions
{
  int rounds = 100;  ///< stumps
  int bins = 64;     ///< candidate thresholds per feature: at most bins - 1, at quantiles of its training values
};

/// Real AdaBoost (Schapire and Singer 1999; Friedman, Hastie and Tibshirani 2000): each round picks the stump that
/// minimises Z = 2 Σ_leaves sqrt(W+ W-) over the current weights, with leaf values f = ½ ln((W+ + ε) / (W- + ε)),
/// ε = 1 / (2N) (weights summing to 1), then reweights w ← w exp(-y f(x)). F = Σ f, and P(y = 1) = 1 / (1 + e^(-2F)).
/// \p samples: CV_32FC1, one row per sample; \p responses: CV_32SC1 column of 0 / 1. Deterministic: ties go to the
/// lower column, then the lower threshold.
std::vector<Stump> trainRealAdaBoost(const cv::Mat& samples, const cv::Mat& responses,
                                     const RealAdaBoostOptions& options = {});

/// F of \p row (the sample's columns) under \p stumps, summed in double in order.
double stumpSum(const std::vector<Stump>& stumps, const float* row);

}  // namespace facade::detail
