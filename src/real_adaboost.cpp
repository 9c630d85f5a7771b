#include "real_adaboost.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "facade/errors.h"

namespace facade::detail {

namespace {

/// A feature's candidate thresholds: midpoints between consecutive distinct values at its quantiles.
std::vector<float> thresholdsOf(std::vector<float> values, int bins)
{
  std::sort(values.begin(), values.end());
  std::vector<float> thresholds;
  const std::size_t n = values.size();
  for (int k = 1; k < bins; ++k) {
    // The cut after the lowest k / bins of the values, between the last of them and the next larger value.
    const std::size_t below = static_cast<std::size_t>(k) * n / static_cast<std::size_t>(bins);
    if (below == 0)
      continue;
    const std::size_t at = std::min(n, below) - 1;
    const auto next = std::upper_bound(values.begin() + static_cast<std::ptrdiff_t>(at), values.end(), values[at]);
    if (next == values.end())
      break;
    const float cut = values[at] + 0.5f * (*next - values[at]);
    // Rounding can put the midpoint of two adjacent floats on the larger one: keep x <= cut for the smaller only.
    const float threshold = cut < *next ? cut : values[at];
    if (thresholds.empty() || threshold > thresholds.back())
      thresholds.push_back(threshold);
  }
  return thresholds;
}

}  // namespace

std::vector<Stump> trainRealAdaBoost(const cv::Mat& samples, const cv::Mat& responses,
                                     const RealAdaBoostOptions& options)
{
  if (samples.empty() || samples.type() != CV_32FC1)
    throw InputError("trainRealAdaBoost: samples must be a non-empty CV_32FC1 matrix");
  if (responses.type() != CV_32SC1 || responses.rows != samples.rows || responses.cols != 1)
    throw InputError("trainRealAdaBoost: responses must be a CV_32SC1 column, one per sample");
  if (options.rounds < 1 || options.bins < 2 || options.bins > 256)
    throw InputError("trainRealAdaBoost: rounds must be >= 1 and bins 2-256");
  const int n = samples.rows, features = samples.cols;
  std::vector<std::int8_t> y(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int r = responses.at<int>(i);
    if (r != 0 && r != 1)
      throw InputError("trainRealAdaBoost: response " + std::to_string(r) + " is neither 0 nor 1");
    y[static_cast<std::size_t>(i)] = r == 1 ? 1 : -1;
  }

  // Each feature binned once: bin b holds the values in (t[b - 1], t[b]], so x <= t[k] is bins 0..k.
  std::vector<std::vector<float>> thresholds(static_cast<std::size_t>(features));
  std::vector<std::uint8_t> bin(static_cast<std::size_t>(n) * features);  // feature-major
  std::vector<float> column(static_cast<std::size_t>(n));
  for (int f = 0; f < features; ++f) {
    for (int i = 0; i < n; ++i)
      column[static_cast<std::size_t>(i)] = samples.at<float>(i, f);
    thresholds[static_cast<std::size_t>(f)] = thresholdsOf(column, options.bins);
    const std::vector<float>& t = thresholds[static_cast<std::size_t>(f)];
    std::uint8_t* b = bin.data() + static_cast<std::size_t>(f) * n;
    for (int i = 0; i < n; ++i)
      b[i] = static_cast<std::uint8_t>(std::lower_bound(t.begin(), t.end(), column[static_cast<std::size_t>(i)]) -
                                       t.begin());
  }

  std::vector<double> w(static_cast<std::size_t>(n), 1.0 / n);
  const double epsilon = 0.5 / n;
  const auto leafValue = [&](double positive, double negative) {
    return 0.5 * std::log((positive + epsilon) / (negative + epsilon));
  };
  std::vector<Stump> stumps;
  std::vector<double> positive(256), negative(256);
  for (int round = 0; round < options.rounds; ++round) {
    double total_positive = 0.0, total_negative = 0.0;
    for (int i = 0; i < n; ++i)
      (y[static_cast<std::size_t>(i)] > 0 ? total_positive : total_negative) += w[static_cast<std::size_t>(i)];
    Stump best;
    best.left = best.right = leafValue(total_positive, total_negative);
    double best_z = 2.0 * std::sqrt(total_positive * total_negative);
    for (int f = 0; f < features; ++f) {
      const std::vector<float>& t = thresholds[static_cast<std::size_t>(f)];
      if (t.empty())
        continue;
      const std::size_t bins = t.size() + 1;
      std::fill(positive.begin(), positive.begin() + static_cast<std::ptrdiff_t>(bins), 0.0);
      std::fill(negative.begin(), negative.begin() + static_cast<std::ptrdiff_t>(bins), 0.0);
      const std::uint8_t* b = bin.data() + static_cast<std::size_t>(f) * n;
      for (int i = 0; i < n; ++i)
        (y[static_cast<std::size_t>(i)] > 0 ? positive : negative)[b[i]] += w[static_cast<std::size_t>(i)];
      double left_positive = 0.0, left_negative = 0.0;
      for (std::size_t k = 0; k + 1 < bins; ++k) {
        left_positive += positive[k];
        left_negative += negative[k];
        const double right_positive = total_positive - left_positive;
        const double right_negative = total_negative - left_negative;
        const double z = 2.0 * (std::sqrt(std::max(0.0, left_positive * left_negative)) +
                                std::sqrt(std::max(0.0, right_positive * right_negative)));
        if (z < best_z - 1e-15) {
          best_z = z;
          best.column = f;
          best.threshold = t[k];
          best.left = leafValue(left_positive, left_negative);
          best.right = leafValue(std::max(0.0, right_positive), std::max(0.0, right_negative));
        }
      }
    }
    stumps.push_back(best);
    // w ← w exp(-y f(x)), normalised.
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double f = best.column < 0 || samples.at<float>(i, best.column) <= best.threshold ? best.left : best.right;
      w[static_cast<std::size_t>(i)] *= std::exp(-y[static_cast<std::size_t>(i)] * f);
      sum += w[static_cast<std::size_t>(i)];
    }
    for (double& wi : w)
      wi /= sum;
  }
  return stumps;
}

double stumpSum(const std::vector<Stump>& stumps, const float* row)
{
  double f = 0.0;
  for (const Stump& s : stumps)
    f += s.column < 0 || row[s.column] <= s.threshold ? s.left : s.right;
  return f;
}

}  // namespace facade::detail
