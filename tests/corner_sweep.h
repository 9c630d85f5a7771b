#pragma once
// The normal-weight experiment: two facades meeting at a vertical corner, at a given distance and dihedral angle;
// one RANSAC on 2000 sampled points with PCL's plain SampleConsensusModelPlane and with the Eq. 17 model. Shared by
// test_normal_weight_sweep (asserts the regime where the weight helps) and bench/normal_weight_sweep (writes the
// whole sweep to docs/).

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "facade/calibration.h"

namespace facade::test {

struct CornerCase
{
  double distance_m = 10.0;    ///< distance of the corner from the camera
  double dihedral_deg = 20.0;  ///< angle between the two facade normals
  double depth_scale = 1.0;    ///< k of the (u, v, -k·D) cloud the normals are estimated on
  unsigned seed = 1;
};

struct CornerOutcome
{
  bool plain_merged = false;     ///< PCL's SampleConsensusModelPlane's first consensus set mixes the facades
  bool weighted_merged = false;  ///< the same for SampleConsensusModelNormalWeightedPlane (Eq. 17)
};

/// The paper's camera (500×312, f = 412.6 px, B = 0.14 m).
StereoCalibration cornerCalibration();

/// Disparity of the corner scene (noise σ from 0.08 px near to 0.25 px at 30 m, 1/16 px steps) and the facade of
/// each pixel (1 = left, 2 = right) in \p facade_of_pixel.
cv::Mat renderCorner(const CornerCase& c, cv::Mat* facade_of_pixel);

/// Runs both models on one case. A first consensus set "merges" the facades when it holds more than `merged_share`
/// of the samples of each (a plane of one facade holds all of that one and only a band of the other along the
/// crease). Inlier threshold: 2.5·σ of the case's disparity noise.
CornerOutcome runCorner(const CornerCase& c, double merged_share = 0.5);

struct SweepCell
{
  double distance_m, dihedral_deg, depth_scale;
  int runs = 0, plain_merged = 0, weighted_merged = 0;
};

/// Every combination of the lists, `seeds` runs each.
std::vector<SweepCell> sweepCorners(const std::vector<double>& distances_m, const std::vector<double>& dihedrals_deg,
                                    const std::vector<double>& depth_scales, int seeds);

}  // namespace facade::test
