#include "bma_stacked_columns.h"

#include <algorithm>
#include <cstddef>

#include <opencv2/imgproc.hpp>

#include "facade/errors.h"

namespace facade {
namespace detail {

namespace {

constexpr int kContextLevels[] = {2, 4, 6};
constexpr int kBoxSides[] = {8, 24, 64};
constexpr const char* kDirections[] = {"above", "below", "left", "right"};

}  // namespace

const std::vector<std::string>& stackedColumnNames(bool context)
{
  static const std::vector<std::string> plain{"image_model.score"};
  static const std::vector<std::string> with_context = [] {
    std::vector<std::string> names = plain;
    for (const int level : kContextLevels)
      names.push_back("image_model.context.level" + std::to_string(level));
    for (const int level : kContextLevels)
      names.push_back("image_model.context.disp_level" + std::to_string(level));
    for (const char* direction : kDirections)
      for (const int side : kBoxSides)
        names.push_back(std::string("image_model.context.") + direction + std::to_string(side));
    return names;
  }();
  return context ? with_context : plain;
}

std::vector<cv::Mat> stackedColumns(const cv::Mat& image_f, const AggregateHierarchy& intensity,
                                    const AggregateHierarchy& disparity, bool context)
{
  if (image_f.type() != CV_32FC1)
    throw InputError("stackedColumns: the image-only scores must be CV_32FC1");
  std::vector<cv::Mat> maps{image_f};
  if (!context)
    return maps;
  const int width = image_f.cols, height = image_f.rows, n = width * height;
  const float* f = image_f.ptr<float>();

  for (const AggregateHierarchy* hierarchy : {&intensity, &disparity})
    for (const int wanted : kContextLevels) {
      cv::Mat map(image_f.size(), CV_32FC1, cv::Scalar(0));
      if (hierarchy->levelCount() > 0) {
        if (hierarchy->width != width || hierarchy->height != height)
          throw InputError("stackedColumns: the hierarchy is not of the scores' size");
        const AggregateLevel& level =
            hierarchy->levels[static_cast<std::size_t>(std::min(wanted, hierarchy->levelCount()) - 1)];
        std::vector<double> sum(static_cast<std::size_t>(level.size()), 0.0);
        const int* node = level.node_of_pixel.ptr<int>();
        for (int p = 0; p < n; ++p)
          sum[static_cast<std::size_t>(node[p])] += f[p];
        float* out = map.ptr<float>();
        for (int p = 0; p < n; ++p)
          out[p] = static_cast<float>(sum[static_cast<std::size_t>(node[p])] / level.mass[node[p]]);
      } else {
        image_f.copyTo(map);
      }
      maps.push_back(map);
    }

  cv::Mat integral;  // CV_64F, (height + 1) x (width + 1)
  cv::integral(image_f, integral, CV_64F);
  const auto boxMean = [&](int x0, int y0, int x1, int y1) {  // [x0, x1) x [y0, y1), clipped; 0 when empty
    x0 = std::max(x0, 0);
    y0 = std::max(y0, 0);
    x1 = std::min(x1, width);
    y1 = std::min(y1, height);
    if (x0 >= x1 || y0 >= y1)
      return 0.0f;
    const double s = integral.at<double>(y1, x1) - integral.at<double>(y0, x1) - integral.at<double>(y1, x0) +
                     integral.at<double>(y0, x0);
    return static_cast<float>(s / (static_cast<double>(x1 - x0) * (y1 - y0)));
  };
  for (int direction = 0; direction < 4; ++direction)
    for (const int side : kBoxSides) {
      cv::Mat map(image_f.size(), CV_32FC1);
      const int half = side / 2;
      for (int y = 0; y < height; ++y) {
        float* out = map.ptr<float>(y);
        for (int x = 0; x < width; ++x) {
          switch (direction) {
            case 0:  // above
              out[x] = boxMean(x - half, y - side, x - half + side, y);
              break;
            case 1:  // below
              out[x] = boxMean(x - half, y + 1, x - half + side, y + 1 + side);
              break;
            case 2:  // left
              out[x] = boxMean(x - side, y - half, x, y - half + side);
              break;
            default:  // right
              out[x] = boxMean(x + 1, y - half, x + 1 + side, y - half + side);
              break;
          }
        }
      }
      maps.push_back(map);
    }
  return maps;
}

}  // namespace detail
}  // namespace facade
