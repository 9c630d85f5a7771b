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
  const int width = image_f.cols, height = image_f.rows;
  for (const AggregateHierarchy* hierarchy : {&intensity, &disparity})
    for (const int level : kContextLevels) {
      if (hierarchy->levelCount() == 0) {
        maps.push_back(image_f.clone());
        continue;
      }
      if (hierarchy->width != width || hierarchy->height != height)
        throw InputError("stackedColumns: the hierarchy is not of the scores' size");
      maps.push_back(hierarchy->meanOverAggregates(image_f, level));
    }

  // Each square is the pixel's (x, y) offset by a fixed box [x + dx0, x + dx1) × [y + dy0, y + dy1), clipped to the
  // frame: its columns are clipped once per column and its rows once per row, and the mean read from the integral
  // image's two rows.
  cv::Mat integral;  // CV_64F, (height + 1) x (width + 1)
  cv::integral(image_f, integral, CV_64F);
  std::vector<int> x0(static_cast<std::size_t>(width)), x1(static_cast<std::size_t>(width));
  for (int direction = 0; direction < 4; ++direction)
    for (const int side : kBoxSides) {
      const int half = side / 2;
      int dx0 = -half, dx1 = side - half, dy0 = -half, dy1 = side - half;
      switch (direction) {
        case 0:  // above
          dy0 = -side;
          dy1 = 0;
          break;
        case 1:  // below
          dy0 = 1;
          dy1 = 1 + side;
          break;
        case 2:  // left
          dx0 = -side;
          dx1 = 0;
          break;
        default:  // right
          dx0 = 1;
          dx1 = 1 + side;
          break;
      }
      for (int x = 0; x < width; ++x) {
        x0[static_cast<std::size_t>(x)] = std::clamp(x + dx0, 0, width);
        x1[static_cast<std::size_t>(x)] = std::clamp(x + dx1, 0, width);
      }
      cv::Mat map(image_f.size(), CV_32FC1);
      for (int y = 0; y < height; ++y) {
        float* out = map.ptr<float>(y);
        const int y0 = std::clamp(y + dy0, 0, height), y1 = std::clamp(y + dy1, 0, height);
        if (y0 >= y1) {
          std::fill(out, out + width, 0.0f);  // the square lies outside the frame
          continue;
        }
        const double* top = integral.ptr<double>(y0);
        const double* bottom = integral.ptr<double>(y1);
        for (int x = 0; x < width; ++x) {
          const int a = x0[static_cast<std::size_t>(x)], b = x1[static_cast<std::size_t>(x)];
          out[x] = a >= b ? 0.0f
                          : static_cast<float>((bottom[b] - top[b] - bottom[a] + top[a]) /
                                               (static_cast<double>(b - a) * (y1 - y0)));
        }
      }
      maps.push_back(map);
    }
  return maps;
}

}  // namespace detail
}  // namespace facade
