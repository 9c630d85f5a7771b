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
///
/// Layout::Street (Options::street()) is a second scene model: a camera on a car in a street, KITTI-like (1242×375,
/// f = 721.5 px, B = 0.54 m, 1.65 m above the road, slight random pitch and roll), rows of buildings along both sides
/// seen at grazing angles (gaps, set-backs, corners, cross streets, sometimes a building closing the street), some
/// streets with few or no buildings; street trees with ragged crowns of leaf clumps with holes, hedges, bushes, grass;
/// parked and driving cars and vans, poles, street lamps, traffic lights and signs, people and cyclists; road with
/// lane marks and tram tracks, kerbs, paved sidewalks; sun and sky light with cast shadows, a sky with sun glare and
/// clouds, randomised materials, exposure, vignetting, blur and sensor noise. It renders colour (the gray images are
/// its cv::cvtColor BGR2GRAY). Its facades are planar rectangles with exact planes like the classic ones; balconies
/// stand out of some of them and are building in `classes` but not in `building` or `facade_ids`.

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
  cv::Mat clutter;          ///< CV_8UC1, 255 where a tree, car or person is the nearest surface (for the street
                            ///< layout: vegetation, vehicles, people, poles and signs)
  cv::Mat classes;          ///< CV_8UC1 Cityscapes label id of the nearest surface (7 road, 8 sidewalk, 11 building,
                            ///< 17 pole, 19 traffic light, 20 traffic sign, 21 vegetation, 22 terrain, 23 sky,
                            ///< 24 person, 25 rider, 26 car, 27 truck / van, 33 bicycle); `building` is a subset of 11
  cv::Mat left_color;       ///< CV_8UC3 BGR left image when Options::color, else empty; `left` is its BGR2GRAY
  cv::Mat right_color;      ///< CV_8UC3 BGR right image when Options::color, else empty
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

  enum class Layout
  {
    Classic,  ///< the paper-like scenes: 1-4 facades facing the camera, clutter in front (the frozen reference)
    Street    ///< a street seen from a car, KITTI-like (see the file comment); start from Options::street()
  };

  struct Options
  {
    int width = 500;               ///< 16..16384
    int height = 312;              ///< 16..16384
    double focal_px = 412.6;       ///< for 500 px width (reference_width_px); scaled by width / 500
    double baseline_m = 0.14;      ///< not scaled
    double cx_px = 255.9;          ///< for 500×312; scaled by width / 500
    double cy_px = 155.8;          ///< for 500×312; scaled by height / 312 (= width / 500 for the same aspect)
    double camera_height_m = 1.2;  ///< height of the camera above the ground plane
    /// Visible facades per scene, 0..16 (a facade clutter hides entirely is dropped). Layout::Classic only, as are
    /// min_distance_m, max_distance_m, max_tilt_deg and max_clutter: the street layout draws its own facade rows
    /// and clutter along the street.
    int min_facades = 1;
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

    // Added with the street layout. Their defaults leave the classic scenes bit for bit as they were.
    Layout layout = Layout::Classic;
    double reference_width_px = 500.0;   ///< the frame width focal_px and cx_px are given for (they scale by
                                         ///< width / reference_width_px)
    double reference_height_px = 312.0;  ///< the frame height cy_px is given for (scales by height / this)
    bool color = false;  ///< also fill left_color / right_color (8-bit BGR). Layout::Street renders colour always and
                         ///< left / right are its BGR2GRAY; the classic layout is gray, and its colour images are
                         ///< the gray ones in three equal channels
    double sky_disparity_fraction = 0.0;  ///< Mode::Noisy: about this share of the sky pixels gets a wrong, noisy
                                          ///< disparity, in blobs, as matchers return on textureless sky (0..1;
                                          ///< 0 = sky always invalid)
    double max_camera_pitch_deg = 0.0;    ///< Layout::Street: random pitch within ±this, 0..10
    double max_camera_roll_deg = 0.0;     ///< Layout::Street: random roll within ±this, 0..10
    double camera_height_jitter_m = 0.0;  ///< Layout::Street: height uniform in camera_height_m ± this

    /// \brief The street layout with a KITTI-like camera (1242×375, f = 721.5 px, cx = 609.6, cy = 172.9,
    /// B = 0.54 m, 1.65 ± 0.15 m above the road, pitch and roll within ±1.5°), noise for its range (σ 0.1 px at
    /// 5 m to 0.3 px at 60 m, invalid beyond 80 m) and wrong disparity on 40 % of the sky in Mode::Noisy. Width,
    /// height and the rest may be changed after: f and cx scale with width / 1242, cy with height / 375.
    static Options street();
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
