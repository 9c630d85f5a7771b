#pragma once
// Pixel-wise scores of a P(building) map against the true mask: the confusion counts at P > 0.5, the F-score, the
// ROC area and a calibration table — shared by classifier_accuracy and kitti_classifier.

#include <algorithm>
#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

namespace facade::bench {

constexpr int kRocBins = 1000;
constexpr int kCalibrationBins = 10;

struct Scores
{
  double tp = 0, fp = 0, tn = 0, fn = 0;
  std::array<double, kRocBins> building_hist{}, background_hist{};
  std::array<double, kCalibrationBins> p_sum{}, count{}, positives{};
  double predict_ms = 0;
  int frames = 0;

  void add(const cv::Mat& p, const cv::Mat& building, const cv::Mat& where)
  {
    for (int v = 0; v < p.rows; ++v)
      for (int u = 0; u < p.cols; ++u) {
        if (!where.empty() && !where.at<std::uint8_t>(v, u))
          continue;
        const float q = p.at<float>(v, u);
        const bool truth = building.at<std::uint8_t>(v, u) != 0;
        const bool said = q > 0.5f;
        (truth ? (said ? tp : fn) : (said ? fp : tn)) += 1;
        const int bin = std::min(kRocBins - 1, static_cast<int>(q * kRocBins));
        (truth ? building_hist : background_hist)[bin] += 1;
        const int c = std::min(kCalibrationBins - 1, static_cast<int>(q * kCalibrationBins));
        p_sum[c] += q;
        count[c] += 1;
        positives[c] += truth;
      }
  }
  double fscore() const { return 2 * tp / (2 * tp + fp + fn); }
  double accuracy() const { return (tp + tn) / (tp + tn + fp + fn); }
  // Area under the ROC curve from the score histograms (ties within a bin count one half).
  double auc() const
  {
    double below = 0, area = 0;
    const double nb = tp + fn, ng = tn + fp;
    for (int b = 0; b < kRocBins; ++b) {
      area += building_hist[b] * (below + 0.5 * background_hist[b]);
      below += background_hist[b];
    }
    return area / (nb * ng);
  }
};

}  // namespace facade::bench
