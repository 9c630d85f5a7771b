#include "facade/overlay.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "facade/errors.h"

namespace facade {
namespace {

constexpr double kGoldenAngleDeg = 137.50776405003785;
constexpr double kSaturation = 0.9;
// Among the first labels the closest golden-angle hues are k and k + 8 (20° apart) and k and k + 13 (12°): cycling
// the value over three levels gives both pairs two different brightnesses (8 and 13 are not multiples of 3), which
// raises the smallest RGB distance among labels 1..20 from 39 to 55.
constexpr double kValueLevels[] = {1.0, 0.8, 0.6};
// Boundary pixels keep the hue at this fraction of the brightness: dark enough to read against the tint, still
// recognisably the label's colour.
constexpr double kBoundaryShade = 0.55;

void require(bool condition, const std::string& problem)
{
  if (!condition)
    throw InputError("renderLabelOverlay: " + problem);
}

std::string sizeText(const cv::Mat& m)
{
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

}  // namespace

cv::Scalar labelColour(int k)
{
  if (k < 1)
    throw InputError("labelColour: label " + std::to_string(k) + " has no colour (labels start at 1, 0 = none)");
  const double hue = std::fmod((k - 1) * kGoldenAngleDeg, 360.0) / 60.0;  // sector 0..6
  const int sector = static_cast<int>(hue) % 6;
  const double f = hue - std::floor(hue);
  const double v = 255.0 * kValueLevels[(k - 1) % 3];
  const double p = v * (1.0 - kSaturation);
  const double q = v * (1.0 - kSaturation * f);
  const double t = v * (1.0 - kSaturation * (1.0 - f));
  // HSV to RGB: per 60° sector, which channel sits at the value, which at the floor and which one ramps.
  const double rgb[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
  return cv::Scalar(rgb[sector][2], rgb[sector][1], rgb[sector][0]);
}

cv::Mat renderLabelOverlay(const cv::Mat& gray, const cv::Mat& labels, double alpha)
{
  require(!gray.empty(), "gray image is empty");
  require(!labels.empty(), "label map is empty");
  require(gray.type() == CV_8UC1, "gray image is " + cv::typeToString(gray.type()) + "; expected 8-bit gray (CV_8UC1)");
  require(labels.type() == CV_16UC1,
          "label map is " + cv::typeToString(labels.type()) + "; expected 16-bit labels (CV_16UC1)");
  require(gray.size() == labels.size(),
          "label map is " + sizeText(labels) + " but gray image is " + sizeText(gray) + "; expected one size");
  require(std::isfinite(alpha) && alpha >= 0.0 && alpha <= 1.0,
          "alpha " + std::to_string(alpha) + " must be in [0, 1]");

  double max_label = 0.0;
  cv::minMaxLoc(labels, nullptr, &max_label);
  std::vector<cv::Vec3d> tint(static_cast<std::size_t>(max_label) + 1);
  std::vector<cv::Vec3b> edge(tint.size());
  for (std::size_t k = 1; k < tint.size(); ++k) {
    const cv::Scalar c = labelColour(static_cast<int>(k));
    for (int ch = 0; ch < 3; ++ch) {
      tint[k][ch] = alpha * c[ch];
      edge[k][ch] = cv::saturate_cast<std::uint8_t>(kBoundaryShade * c[ch]);
    }
  }

  const int rows = gray.rows, cols = gray.cols;
  cv::Mat out(gray.size(), CV_8UC3);
  for (int v = 0; v < rows; ++v) {
    const std::uint8_t* g = gray.ptr<std::uint8_t>(v);
    const std::uint16_t* l = labels.ptr<std::uint16_t>(v);
    const std::uint16_t* above = v > 0 ? labels.ptr<std::uint16_t>(v - 1) : nullptr;
    const std::uint16_t* below = v + 1 < rows ? labels.ptr<std::uint16_t>(v + 1) : nullptr;
    cv::Vec3b* o = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < cols; ++u) {
      const std::uint16_t k = l[u];
      if (k == 0) {
        o[u] = cv::Vec3b(g[u], g[u], g[u]);
        continue;
      }
      const bool boundary = (u > 0 && l[u - 1] < k) || (u + 1 < cols && l[u + 1] < k) || (above && above[u] < k) ||
                            (below && below[u] < k);
      if (boundary) {
        o[u] = edge[k];
        continue;
      }
      const double base = (1.0 - alpha) * g[u];
      for (int ch = 0; ch < 3; ++ch)
        o[u][ch] = cv::saturate_cast<std::uint8_t>(base + tint[k][ch]);
    }
  }
  return out;
}

}  // namespace facade
