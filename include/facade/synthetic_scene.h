#pragma once
/// \file synthetic_scene.h
/// \brief Seeded synthetic urban stereo frames with exact ground truth: the backbone of the tests.
///
/// A scene is a pinhole camera like the paper's (500×312, f ≈ 412.6 px, B = 0.14 m), a ground plane, 1-4 planar
/// building facades of varied yaw, slight tilt, distance and size, non-planar clutter (trees, cars, people) in front
/// of them, and sky. Rendering gives textured left and right images, the building mask, the facade id of each pixel
/// and the disparity map, either with a model of an onboard stereo camera's noise and dropouts (`Mode::Noisy`) or
/// computed by StereoSGBM from the rendered pair (`Mode::Sgbm`).
///
/// Camera frame: x right, y down, z forward, metres; the ground is the plane y = +camera_height_m. Both views are
/// ray cast (the right camera sits at x = +baseline_m), so occlusions and textures are consistent between them: a
/// point of disparity D at column u of the left image appears at u - D in the right image. Every surface carries
/// its own procedural texture in its own surface coordinates, band-limited to the pixel footprint.
///
/// Scene model: buildings of one facade or two faces sharing a vertical edge (an outside or an inside corner);
/// facades 6-30 m wide and 6-25 m tall (mostly low-rise), yaw within ±60° (±70° at corners), tilt within
/// ±max_tilt_deg, standing on the ground; the first building is within 14 m in 90 % of the seeds. Up to
/// max_clutter trees (ellipsoid crowns with leaf relief and a trunk), cars (rounded boxes) and people (capsules) stand
/// on the ground between the camera and the facades; they are never building. Some facades and the ground carry
/// textureless patches (blank wall, glare on glass, a wet patch of road).
///
/// Mode::Noisy disparity: D = fB/Z + N(0, σ(Z)), σ linear in depth from noise_px to noise_px_far, quantised to
/// quantisation_px; invalid (NaN) on the sky, and with `dropouts` also on the textureless patches, on pixels the right
/// camera cannot see (occlusion, from its own z-buffer), beyond max_range_m and in the left band of
/// invalid_left_border_px columns.

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "facade/calibration.h"
#include "facade/plane.h"

namespace facade {

/// \brief One facade of a synthetic scene with its exact plane.
struct SyntheticFacade
{
  int id = 0;               ///< 1-based, the value in SyntheticScene::facade_ids
  MetricPlane metric;       ///< exact metric plane, n = (sin yaw cos tilt, sin tilt, cos yaw cos tilt)
  Plane disparity_plane;    ///< the same plane in disparity space (exact, noise-free): Plane::fromMetric(metric)
  double distance_m = 0.0;  ///< distance from the camera to the plane (= metric.distance_m)
  double yaw_deg = 0.0;     ///< rotation about the vertical axis (0 = facing the camera; > 0: the facade's right
                            ///< end is nearer the camera)
  double tilt_deg = 0.0;    ///< rotation about the facade's horizontal base line (> 0: the top leans away)
  int pixels = 0;           ///< pixels of the frame where this facade is the nearest surface (always > 0)
};

/// \brief A rendered frame and its ground truth.
struct SyntheticScene
{
  StereoCalibration calibration;
  cv::Mat left;             ///< CV_8UC1 left image
  cv::Mat right;            ///< CV_8UC1 right image, rectified with the left
  cv::Mat disparity;        ///< CV_32F disparity in pixels, NaN where invalid (as the stereo camera reports)
  cv::Mat disparity_exact;  ///< CV_32F noise-free disparity fB/Z of the nearest surface, NaN for sky
  cv::Mat building;         ///< CV_8UC1, 255 where a facade is the nearest surface, 0 elsewhere (clutter too)
  cv::Mat facade_ids;       ///< CV_16UC1, 0 = no facade, k = SyntheticFacade::id k
  cv::Mat clutter;          ///< CV_8UC1, 255 where a tree, car or person is the nearest surface
  std::vector<SyntheticFacade> facades;  ///< the visible facades, ids 1..size() in order
  Plane ground;                          ///< the ground plane y = camera_height_m in disparity space
};

/// \brief Renders seeded synthetic scenes; the same Options and seed give the same scene, bit for bit.
///
/// \code
/// facade::SyntheticSceneGenerator::Options opt;
/// opt.seed = 7;
/// facade::SyntheticScene scene = facade::SyntheticSceneGenerator(opt).generate();
/// \endcode
class SyntheticSceneGenerator
{
public:
  enum class Mode
  {
    Noisy,  ///< exact disparity + quantisation + distance-dependent noise + onboard-camera dropouts
    Sgbm    ///< disparity computed by StereoMatcher (StereoSGBM) from the rendered pair
  };

  struct Options
  {
    int width = 500;               ///< 16..16384
    int height = 312;              ///< 16..16384
    double focal_px = 412.6;       ///< for 500 px width; scaled by width / 500
    double baseline_m = 0.14;      ///< not scaled
    double cx_px = 255.9;          ///< for 500×312; scaled by width / 500
    double cy_px = 155.8;          ///< for 500×312; scaled by height / 312 (= width / 500 for the same aspect)
    double camera_height_m = 1.2;  ///< height of the camera above the ground plane
    int min_facades = 1;           ///< visible facades per scene, 0..16 (a facade clutter hides entirely is dropped)
    int max_facades = 4;
    double min_distance_m = 4.0;  ///< range of a facade's anchor (base centre or shared corner edge) from the camera
                                  ///< along its view ray; a facade's distance_m (of its plane) is at most this
                                  ///< range and at least min_distance_m / 2 (side walls seen at a steep yaw)
    double max_distance_m = 30.0;
    double max_tilt_deg = 4.0;  ///< "slight tilt" about the facade's horizontal base line, 0..30
    int max_clutter = 6;        ///< trees, cars, people in front of the facades
    Mode mode = Mode::Noisy;
    double quantisation_px = 1.0 / 16.0;  ///< disparity step of the simulated camera
    double noise_px = 0.08;               ///< disparity noise σ at near range
    double noise_px_far = 0.25;           ///< disparity noise σ at depth max_distance_m (linear in depth from
                                          ///< noise_px at min_distance_m, constant outside that interval)
    double max_range_m = 40.0;            ///< beyond this depth the simulated camera reports invalid
    bool dropouts = true;                 ///< textureless regions, occlusion, out-of-range, left band → invalid
    int invalid_left_border_px = -1;      ///< left band with no match, as a matcher's num_disparities;
                                          ///< -1 = StereoMatcher's default for the width, 0 = none
    unsigned seed = 1;
  };

  SyntheticSceneGenerator() = default;
  explicit SyntheticSceneGenerator(const Options& options) : options_(options) {}

  const Options& options() const { return options_; }
  void setOptions(const Options& options) { options_ = options; }

  /// \brief Renders the scene of options().seed. The layout (geometry, textures) depends only on the seed and the
  /// scene options, not on the frame size or the disparity model. Throws facade::InputError on invalid options.
  SyntheticScene generate() const;

private:
  Options options_;
};

/// \brief How noisyBuildingProbability() corrupts a true building mask.
struct ProbabilityNoise
{
  double contrast = 0.2;         ///< p = 0.5 ± contrast before noise: + on building, - elsewhere
  double smooth_sigma = 0.15;    ///< standard deviation of a smooth noise field (errors a region-level model makes)
  double smooth_scale_px = 8.0;  ///< its correlation length (Gaussian blur σ) in pixels at 500 px width
  double pixel_sigma = 0.25;     ///< standard deviation of independent per-pixel noise
  unsigned seed = 1;
};

/// \brief A stand-in for a classifier's P(building) with known errors, so that the MRF's tests and benchmarks do not
/// depend on the classifier: p = clamp(0.5 ± contrast + smooth + pixel noise, 0, 1) from the true mask (CV_8UC1,
/// non-zero = building). Returns CV_32FC1. Deterministic for a seed; the correlation length scales with the width.
cv::Mat noisyBuildingProbability(const cv::Mat& building, const ProbabilityNoise& noise = {});

}  // namespace facade
