#pragma once
// The stacked columns of a BMA+D image + disparity model (private to libfacade): the image-only model's score F at
// each pixel and, with BmaClassifier::Options::stack_context, that score around the pixel (auto-context, Tu and
// Bai 2010): what the image model thinks of the region a pixel belongs to and of what lies above, below and beside
// it.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "facade/aggregation.h"

namespace facade {
namespace detail {

/// The names of the stacked columns, in column order: "image_model.score", then with \p context the context
/// columns ("image_model.context.level2", ..., "image_model.context.disp_level2", ...,
/// "image_model.context.above8", ...).
const std::vector<std::string>& stackedColumnNames(bool context);

/// The stacked columns' values on every pixel, one CV_32FC1 map per column of stackedColumnNames(\p context), from
/// the image-only model's F on every pixel (\p image_f, CV_32FC1) and the frame's intensity and disparity
/// hierarchies (of the same size). Without \p context the only map is \p image_f itself (not copied).
///
/// The context columns: the mean F over the pixel's aggregate of levels 2, 4 and 6 of the intensity hierarchy, then
/// of the disparity hierarchy (a region of one depth: a wall across its windows; the top level where a hierarchy
/// has fewer), and the mean F over the square of side s px adjacent to the pixel above, below, left and right of it
/// (s = 8, 24, 64 working pixels; centred on its row or column, clipped to the frame; 0, which is P = 0.5, where
/// the square lies outside the frame).
std::vector<cv::Mat> stackedColumns(const cv::Mat& image_f, const AggregateHierarchy& intensity,
                                    const AggregateHierarchy& disparity, bool context);

}  // namespace detail
}  // namespace facade
