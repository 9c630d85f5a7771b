#pragma once
/// \file overlay.h
/// \brief Facade or candidate labels tinted over a gray image (overlay.png, docs figures).

#include <opencv2/core/mat.hpp>

namespace facade {

/// \brief The fixed colour of label \p k (k >= 1) as BGR in 0..255, the same everywhere in the project.
///
/// Hues step by the golden angle (137.508°) from red at k = 1, saturation 0.9: consecutive ids are far apart on the
/// colour wheel and the hues stay spread for any number of labels (labels 1..12 are at least 20° of hue apart).
/// The value cycles 1, 0.8, 0.6 with k, so that the closest hues (k and k + 8, k + 13) also differ in brightness.
/// Throws facade::InputError when k < 1 (label 0 means "none" and has no colour).
cv::Scalar labelColour(int k);

/// \brief Colours a CV_16UC1 label map (0 = none, k = label k) over a gray image.
///
/// A pixel with label k >= 1 becomes `(1 - alpha)·gray + alpha·labelColour(k)`; a label pixel that has a 4-neighbour
/// with a smaller label (0 included) is a boundary pixel and is drawn opaque in a darker shade of its colour, so each
/// boundary is exactly 1 px wide, always on the side of the larger label, and never covers a label-0 pixel.
/// Label-0 pixels keep their gray value in all three channels.
///
/// \param[in] gray    CV_8UC1 image
/// \param[in] labels  CV_16UC1 label map of the same size
/// \param[in] alpha   weight of the label colour, in [0, 1]
/// \return CV_8UC3 BGR image of the same size
///
/// Throws facade::InputError on an empty input, a size mismatch, a wrong type or alpha outside [0, 1].
///
/// \code
/// cv::Mat left = facade::readGrayImage("left.png");
/// cv::Mat labels = facade::supportLabels(candidates);      // CV_16UC1, k = candidate id
/// facade::writePng("overlay.png", facade::renderLabelOverlay(left, labels));
/// \endcode
cv::Mat renderLabelOverlay(const cv::Mat& gray, const cv::Mat& labels, double alpha = 0.45);

}  // namespace facade
