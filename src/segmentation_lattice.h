#pragma once
/// \file segmentation_lattice.h
/// \brief The MRF stages on a coarser lattice (FacadeSegmenter::Options::lattice_step): a frame's probability and
/// disparity reduced to blocks of step × step pixels, the planes carried between the two lattices, and the coarse
/// labels brought back to every pixel with their boundaries placed again on the pixels.
///
/// The coarse lattice keeps the disparity in the frame's own pixels of disparity (a block's disparity is the mean
/// of its valid pixels): every band and residual scale of the labeler keeps its meaning in pixels of disparity; the
/// smoothness follows the lattice's width (FacadeLabeler::Options::smoothness_reference_width_px). Private to the
/// library.

#include <vector>

#include <opencv2/core/mat.hpp>

#include "facade/facade_labeler.h"
#include "facade/plane.h"

namespace facade::detail {

/// The coarse lattice of a frame: block (bu, bv) holds the pixels step·bu .. step·bu + step - 1 of each axis.
struct Lattice
{
  int step = 1;
  int width = 0, height = 0;  ///< the frame's
  int coarseWidth() const { return (width + step - 1) / step; }
  int coarseHeight() const { return (height + step - 1) / step; }

  /// CV_32F P(building) of the frame → the mean over each block.
  cv::Mat coarseProbability(const cv::Mat& probability) const;
  /// CV_32F disparity (NaN invalid) → each block's mean over its valid pixels, NaN where fewer than half of the
  /// block's pixels are valid.
  cv::Mat coarseDisparity(const cv::Mat& disparity_px) const;
  /// A plane of the frame's pixel coordinates as one of the block coordinates (a block at its centre), and back.
  Plane toCoarse(const Plane& plane) const;
  Plane toFine(const Plane& plane) const;
  std::vector<Plane> toCoarse(const std::vector<Plane>& planes) const;

  /// \brief A CV_8UC1 map of the blocks (the coarse mid-level mask) at every pixel: each pixel its block's value.
  cv::Mat fine(const cv::Mat& coarse) const;
  /// \brief The pixels (CV_8UC1, 255) whose 3 × 3 blocks around their own do not all hold its block's value in
  /// \p coarse (CV_8UC1): where a boundary of the coarse labelling lies, to be placed again on the pixels.
  cv::Mat boundary(const cv::Mat& coarse) const;

  /// \brief The high-level labels of every pixel from the coarse labelling, its planes carried to the frame's
  /// pixels: a pixel outside \p building_mask takes no plane; one whose 3 × 3 blocks around its own all hold its
  /// block's label, its block's label; any other (a boundary) with a valid disparity its block's plane while it
  /// lies within \p refit_band_px of it, else the plane of those blocks nearest its disparity when one lies within
  /// \p boundary_band_px of it, else none when one of the blocks has none, else its block's; one without a disparity none with \p enclosed_holes_only (it lies in no hole one
  /// facade encloses), else its block's. A label left with fewer pixels than one block
  /// holds then gets none (a remnant: the coarse labelling has nothing smaller than a block). The labels' pixel counts and fits (within \p refit_band_px) are those of the
  /// pixels; the planes, energy, summary and labellings the coarse labelling's.
  FacadeLabels fineLabels(const FacadeLabels& coarse, const cv::Mat& disparity_px, const cv::Mat& building_mask,
                          double boundary_band_px, double refit_band_px, bool enclosed_holes_only) const;
};

}  // namespace facade::detail
