#pragma once
// Pixel-wise scores of a P(building) map against the true mask for classifier_accuracy: the
// library's ConfusionMatrix (at P > 0.5) and RocCurve, plus a calibration table.

#include <algorithm>
#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

#include "facade/evaluation.h"

namespace facade::bench {

constexpr int kCalibrationBins = 10;

struct Scores
{
  ConfusionMatrix confusion;
  RocCurve roc{1000};
  std::array<double, kCalibrationBins> p_sum{}, count{}, positives{};  // per bin of P
  double predict_ms = 0;
  int frames = 0;

  /// \p p: CV_32FC1 in [0, 1]; \p building, \p where: CV_8UC1 (an empty \p where: every pixel).
  void add(const cv::Mat& p, const cv::Mat& building, const cv::Mat& where)
  {
    confusion.add(p > 0.5f, building, where);
    roc.add(p, building, where);
    for (int v = 0; v < p.rows; ++v)
      for (int u = 0; u < p.cols; ++u) {
        if (!where.empty() && !where.at<std::uint8_t>(v, u))
          continue;
        const float q = p.at<float>(v, u);
        const int c = std::min(kCalibrationBins - 1, static_cast<int>(q * kCalibrationBins));
        p_sum[c] += q;
        count[c] += 1;
        positives[c] += building.at<std::uint8_t>(v, u) != 0;
      }
  }
};

}  // namespace facade::bench
