// The stereo → lifting → normals → candidates chain on the three real KITTI 2015 frames in
// ../shared/data/kitti2015, checked against their ground-truth (LiDAR) disparity. Skips when the data are absent.
//
// Bounds are set from the figures measured with the defaults (docs/kitti.md, `kitti_report`), with margin; each
// comment gives the measured values for frames 000000_10 / 000001_10 / 000002_10.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "disparity_error.h"
#include "facade/dataset.h"
#include "facade/ground_plane.h"
#include "facade/io.h"
#include "facade/plane_candidates.h"
#include "facade/stereo.h"
#include "facade/uvd_cloud.h"
#include "facade/valid_point_sampler.h"
#include "facade/window_normal_estimation.h"
#include "test_support.h"

namespace facade {
namespace {

using test::disparityError;
using test::DisparityError;
using test::quantile;

const StereoCalibration kKittiCalibration{721.5377, 0.5327, 609.5593, 172.854};
const DisparityEncoding kGtEncoding{256.0, 0};
const cv::Size kKittiSize(1242, 375);
constexpr double kCameraHeightM = 1.65;  // KITTI's camera 2 above the road (Geiger et al., IJRR 2013)
const char* const kFrames[] = {"000000_10", "000001_10", "000002_10"};
// Road in front of the car in all three frames (the cyclist of 000002_10 is right of it).
const cv::Rect kRoadStrip(300, 320, 480, 55);

double elevationDeg(const Eigen::Vector3d& metric_normal)
{
  return std::asin(std::min(1.0, std::abs(metric_normal.y()))) * 180.0 / M_PI;
}

/// One frame's inputs and the chain's outputs, computed once for all tests of the binary.
struct Frame
{
  std::string name;
  cv::Mat left, right, gt_px, building, sgbm_px;
  PlaneCandidates found;
};

const Frame& loadFrame(const std::filesystem::path& dir, const std::string& name)
{
  static std::map<std::string, std::unique_ptr<Frame>> cache;
  auto& slot = cache[name];
  if (!slot) {
    // Filled completely before it is cached: a throw leaves no half-made frame for the next test.
    auto frame = std::make_unique<Frame>();
    const std::string base = (dir / name).string();
    frame->name = name;
    frame->left = readGrayImage(base + "_left_gray.png");
    frame->right = readGrayImage(base + "_right_gray.png");
    frame->gt_px = readDisparity(base + "_disp_gt_u16.png", kGtEncoding);
    frame->building = readMask(base + "_building_mask.png");
    frame->sgbm_px =
        StereoMatcher(StereoMatcher::Options::forCalibration(kKittiCalibration)).compute(frame->left, frame->right);
    frame->found = PlaneCandidateExtractor(PlaneCandidateExtractor::Options::defaults(16.0))
                       .extract(frame->sgbm_px, kKittiCalibration);
    slot = std::move(frame);
  }
  return *slot;
}

/// |plane − GT| on a candidate's support pixels that have ground truth (all, and the building-mask ones).
struct GtResiduals
{
  std::vector<double> all, building;
  std::size_t support_on_building = 0;
};

GtResiduals gtResiduals(const Frame& frame, const PlaneCandidate& candidate)
{
  GtResiduals r;
  const int width = frame.gt_px.cols;
  for (const auto i : candidate.support.indices) {
    const int u = i % width, v = i / width;
    const bool on_building = frame.building.at<std::uint8_t>(v, u) != 0;
    r.support_on_building += on_building;
    const float g = frame.gt_px.at<float>(v, u);
    if (!std::isfinite(g))
      continue;
    const double residual = std::abs(candidate.plane.disparityAt(u, v) - g);
    r.all.push_back(residual);
    if (on_building)
      r.building.push_back(residual);
  }
  return r;
}

TEST(Kitti, SgbmDisparityAgreesWithGroundTruth)
{
  FACADE_REQUIRE_SHARED_DATA("kitti2015", dir);
  for (const char* name : kFrames) {
    SCOPED_TRACE(name);
    const Frame& frame = loadFrame(dir, name);
    ASSERT_EQ(frame.left.size(), kKittiSize);
    ASSERT_EQ(frame.gt_px.size(), kKittiSize);
    const DisparityError e = disparityError(frame.sgbm_px, frame.gt_px);
    EXPECT_GT(e.gt_pixels, 50000);  // 88975 / 107175 / 100480
    EXPECT_GT(e.coverage(), 0.70);  // 0.909 / 0.932 / 0.813
    EXPECT_LT(e.median_px, 1.0);    // 0.49 / 0.57 / 0.77 px
    EXPECT_LT(e.p90_px, 3.0);       // 1.65 / 1.56 / 2.35 px
    EXPECT_LT(e.bad_share, 0.12);   // 0.051 / 0.029 / 0.067
    EXPECT_GT(e.density, 0.65);     // 0.767 / 0.820 / 0.798
  }
}

// The bounds above must reject a bad matcher, not only pass a good one: a 1-px block without smoothness terms
// (median 1.77 px, 44 % above 3 px on 000000_10; a swapped pair gives ~20 px) fails them.
TEST(Kitti, DisparityBoundsRejectADegradedMatcher)
{
  FACADE_REQUIRE_SHARED_DATA("kitti2015", dir);
  const Frame& frame = loadFrame(dir, "000000_10");
  StereoMatcher::Options degraded;
  degraded.block_size = 1;
  degraded.p1 = 1;
  degraded.p2 = 2;
  degraded.uniqueness_ratio = 0;
  degraded.speckle_window_size = 0;
  degraded.disp12_max_diff = -1;
  const DisparityError e = disparityError(StereoMatcher(degraded).compute(frame.left, frame.right), frame.gt_px);
  EXPECT_GT(e.median_px, 1.0);
  EXPECT_GT(e.bad_share, 0.12);
}

// The left band SGBM does not search (144 columns at KITTI's f·B / 3 m) is matched where the match lies inside the
// right image, about as well as the right border (both edges of KITTI's frames read ~1.4 px less than the LiDAR;
// the middle 0.5 px); and the saturated sky, which SGBM fills from the tree tops and roofs, is dropped.
TEST(Kitti, StreetStereoMatchesTheLeftBandAndDropsTheSky)
{
  FACADE_REQUIRE_SHARED_DATA("kitti2015", dir);
  long long sky = 0, sky_valid = 0, plain_sky_valid = 0;
  for (const char* name : kFrames) {
    SCOPED_TRACE(name);
    const Frame& frame = loadFrame(dir, name);
    cv::Mat band_gt = frame.gt_px.clone();
    band_gt.colRange(160, band_gt.cols).setTo(std::numeric_limits<float>::quiet_NaN());
    const DisparityError band = disparityError(frame.sgbm_px, band_gt);
    EXPECT_GT(band.gt_pixels, 5000);   // 7255 / 13060 / 7457
    EXPECT_GT(band.coverage(), 0.70);  // 0.915 / 0.912 / 0.785 (none without band matching)
    EXPECT_LT(band.median_px, 2.0);    // 1.21 / 1.26 / 1.33 px
    const cv::Mat classes = readLabelMap((dir / name).string() + "_semantic_approx.png");
    const cv::Mat plain = StereoMatcher(StereoMatcher::Options::plainSgbm()).compute(frame.left, frame.right);
    for (int v = 0; v < classes.rows; ++v)
      for (int u = 0; u < classes.cols; ++u)
        if (classes.at<std::uint16_t>(v, u) == 23) {  // Cityscapes sky
          ++sky;
          sky_valid += std::isfinite(frame.sgbm_px.at<float>(v, u));
          plain_sky_valid += std::isfinite(plain.at<float>(v, u));
        }
  }
  // Valid on the sky: 9.6 / 13.0 / 44.7 % against 42.8 / 54.6 / 49.9 % for SGBM alone.
  ASSERT_GT(sky, 20000);
  EXPECT_LT(sky_valid, 0.6 * plain_sky_valid);
}

TEST(Kitti, GroundPlaneIsTheRoadUnderTheCamera)
{
  FACADE_REQUIRE_SHARED_DATA("kitti2015", dir);
  for (const char* name : kFrames) {
    SCOPED_TRACE(name);
    const Frame& frame = loadFrame(dir, name);
    const GroundPlane ground = GroundPlaneEstimator().estimate(frame.sgbm_px, kKittiCalibration);
    ASSERT_TRUE(ground.fitted);
    EXPECT_NEAR(ground.camera_height_m, kCameraHeightM, 0.15);
    EXPECT_LT(std::acos(std::min(1.0, -ground.up.y())) * 180.0 / M_PI, 4.0);  // KITTI's camera is level
  }
}

TEST(Kitti, LiftedCloudIsOrganisedWithNanHoles)
{
  FACADE_REQUIRE_SHARED_DATA("kitti2015", dir);
  for (const char* name : kFrames) {
    SCOPED_TRACE(name);
    const Frame& frame = loadFrame(dir, name);
    const auto cloud = uvdCloudFromDisparity(frame.sgbm_px);
    ASSERT_EQ(cloud.width, 1242u);
    ASSERT_EQ(cloud.height, 375u);
    EXPECT_TRUE(cloud.isOrganized());
    EXPECT_FALSE(cloud.is_dense);
    int holes = 0, mismatches = 0;
    for (int v = 0; v < kKittiSize.height; ++v)
      for (int u = 0; u < kKittiSize.width; ++u) {
        const pcl::PointXYZ& p = cloud.at(u, v);
        const float d = frame.sgbm_px.at<float>(v, u);
        if (!std::isfinite(d)) {
          ++holes;
          mismatches += std::isfinite(p.x) || std::isfinite(p.y) || std::isfinite(p.z);
        } else {
          mismatches += p.x != u || p.y != v || p.z != -d;
        }
      }
    EXPECT_EQ(mismatches, 0);
    // The matcher leaves 18-24 % of a KITTI frame without disparity (the left band matched, the sky dropped).
    EXPECT_GT(holes, kKittiSize.area() / 10);
    EXPECT_LT(holes, kKittiSize.area() / 2);
    EXPECT_EQ(holes, kKittiSize.area() - countValidDisparities(frame.sgbm_px));
  }
}

TEST(Kitti, WindowNormalsAtSampledPointsAreFiniteAndFollowTheRoad)
{
  FACADE_REQUIRE_SHARED_DATA("kitti2015", dir);
  // The lifting's default depth_scale and the one the extractor's defaults use.
  std::vector<double> depth_scales{1.0};
  if (const double k = PlaneCandidateExtractor::Options::defaults(16.0).depth_scale; k != 1.0)
    depth_scales.push_back(k);
  for (const double depth_scale : depth_scales) {
    SCOPED_TRACE("depth_scale " + std::to_string(depth_scale));
    // The road in front of the car: D = (B / h)(v - cy) for a level road h below the camera, so its
    // (u, v, -k·D) normal is (0, k·B/h, 1) normalised (n_z >= 0, WindowNormalEstimation's orientation).
    const Eigen::Vector3d road_normal =
        Eigen::Vector3d(0.0, depth_scale * kKittiCalibration.baseline_m / kCameraHeightM, 1.0).normalized();
    for (const char* name : kFrames) {
      SCOPED_TRACE(name);
      const Frame& frame = loadFrame(dir, name);
      const auto cloud =
          std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(uvdCloudFromDisparity(frame.sgbm_px, depth_scale));
      ValidPointSampler<pcl::PointXYZ> sampler;
      sampler.setInputCloud(cloud);
      sampler.setSample(2000);
      pcl::Indices samples;
      sampler.filter(samples);
      ASSERT_EQ(samples.size(), 2000u);

      WindowNormalEstimation<pcl::PointXYZ, pcl::Normal> estimator;
      estimator.setInputCloud(cloud);
      estimator.setIndices(std::make_shared<pcl::Indices>(samples));
      estimator.setWindowSize(5);
      pcl::PointCloud<pcl::Normal> normals;
      estimator.compute(normals);
      ASSERT_EQ(normals.size(), samples.size());

      int finite = 0;
      std::vector<double> road_angles_deg;
      for (std::size_t i = 0; i < normals.size(); ++i) {
        const Eigen::Vector3d n(normals[i].normal_x, normals[i].normal_y, normals[i].normal_z);
        if (!n.allFinite())
          continue;
        ++finite;
        EXPECT_NEAR(n.norm(), 1.0, 1e-4);
        EXPECT_GE(n.z(), 0.0);
        const int u = samples[i] % kKittiSize.width, v = samples[i] / kKittiSize.width;
        if (kRoadStrip.contains({u, v}))
          road_angles_deg.push_back(std::acos(std::min(1.0, std::abs(n.dot(road_normal)))) * 180.0 / M_PI);
      }
      EXPECT_GT(finite, 0.8 * samples.size());  // 2000 of 2000 in each frame, at both depth scales
      ASSERT_GE(road_angles_deg.size(), 50u);   // 143 / 157 / 116 samples in the strip
      // k = 1: 6.0 / 5.1 / 8.6°, 92 / 97 / 78 % within 15°; k = 100: 8.8 / 6.5 / 8.7°, 69 / 81 / 66 %.
      EXPECT_LT(quantile(road_angles_deg, 0.5), 15.0);
      const auto within =
          std::count_if(road_angles_deg.begin(), road_angles_deg.end(), [](double a) { return a < 15.0; });
      EXPECT_GT(within, 0.5 * road_angles_deg.size());
    }
  }
}

TEST(Kitti, CandidatesAreFiniteDisjointAndMetric)
{
  FACADE_REQUIRE_SHARED_DATA("kitti2015", dir);
  for (const char* name : kFrames) {
    SCOPED_TRACE(name);
    ASSERT_NO_THROW(loadFrame(dir, name));  // SGBM and the extractor accept a real frame
    const Frame& frame = loadFrame(dir, name);
    const PlaneCandidates& found = frame.found;
    ASSERT_GE(found.planes.size(), 2u);  // 17 / 20 / 18 (max_planes 20)
    EXPECT_EQ(found.frame_size, kKittiSize);
    std::size_t support_total = 0;
    for (std::size_t k = 0; k < found.planes.size(); ++k) {
      const PlaneCandidate& c = found.planes[k];
      SCOPED_TRACE("candidate " + std::to_string(c.id));
      EXPECT_EQ(c.id, static_cast<int>(k) + 1);  // ids 1..n: the label map and the overlay colours rely on it
      EXPECT_TRUE(c.plane.coefficients().allFinite());
      ASSERT_NO_THROW(c.plane.metric(kKittiCalibration));
      const facade::MetricPlane metric = c.plane.metric(kKittiCalibration);
      EXPECT_TRUE(metric.normal.allFinite());
      EXPECT_NEAR(metric.normal.norm(), 1.0, 1e-9);
      EXPECT_GT(metric.distance_m, 0.0);
      EXPECT_LT(metric.distance_m, 200.0);
      EXPECT_TRUE(std::isfinite(c.residual_rms_px));
      EXPECT_LT(c.residual_rms_px, found.threshold_px);  // 0.15-0.28 px against a 0.5 px threshold
      support_total += c.support.indices.size();
    }
    EXPECT_EQ(static_cast<std::size_t>(cv::countNonZero(supportLabels(found))), support_total);
  }
}

TEST(Kitti, RoadCandidatesAreTheGroundPlane)
{
  FACADE_REQUIRE_SHARED_DATA("kitti2015", dir);
  for (const char* name : kFrames) {
    SCOPED_TRACE(name);
    const Frame& frame = loadFrame(dir, name);
    const auto& planes = frame.found.planes;
    std::vector<int> in_strip(planes.size(), 0);
    int supported = 0;
    for (std::size_t k = 0; k < planes.size(); ++k)
      for (const auto i : planes[k].support.indices)
        if (kRoadStrip.contains({i % kKittiSize.width, i / kKittiSize.width})) {
          ++in_strip[k];
          ++supported;
        }
    const auto dominant = std::max_element(in_strip.begin(), in_strip.end()) - in_strip.begin();
    EXPECT_GT(in_strip[dominant], kRoadStrip.area() / 10);                    // 48 / 38 / 20 % of the strip
    EXPECT_LT(quantile(gtResiduals(frame, planes[dominant]).all, 0.5), 1.0);  // 0.29 / 0.40 / 0.53 px
    // Whatever takes a good share of the road is the road: level, one camera height below, near the LiDAR.
    // (The road is usually split between 2-3 such near-identical candidates: docs/kitti.md.)
    for (std::size_t k = 0; k < planes.size(); ++k) {
      if (in_strip[k] < 0.1 * supported)
        continue;
      const PlaneCandidate& c = planes[k];
      SCOPED_TRACE("candidate " + std::to_string(c.id));
      const facade::MetricPlane metric = c.plane.metric(kKittiCalibration);
      EXPECT_GT(elevationDeg(metric.normal), 85.0);              // 87.4-89.6°
      EXPECT_GT(metric.normal.y(), 0.0);                         // below the camera (y points down)
      EXPECT_NEAR(metric.distance_m, kCameraHeightM, 0.25);      // 1.54-1.65 m
      EXPECT_LT(quantile(gtResiduals(frame, c).all, 0.5), 1.5);  // worst 0.53 px
    }
  }
}

// What each frame's building ground truth can show. 000001_10's nearest facade lies in SGBM's 160 unmatched left
// columns and the rest is behind trees: only 704 building GT pixels have an SGBM value, and its best building
// candidate holds 23 of them on a plane tilted 16° by the tree crowns in front, so there only "no phantom plane" is
// checked. The other two frames show real facades.
struct FacadeExpectation
{
  const char* frame;
  std::size_t min_building_gt;  // GT pixels on the building mask in the best candidate's support; 0: not checked
};
const FacadeExpectation kFacadeExpectations[] = {{"000000_10", 500}, {"000001_10", 0}, {"000002_10", 1000}};

TEST(Kitti, CandidatesFitTheGroundTruth)
{
  FACADE_REQUIRE_SHARED_DATA("kitti2015", dir);
  for (const auto& expected : kFacadeExpectations) {
    SCOPED_TRACE(expected.frame);
    const Frame& frame = loadFrame(dir, expected.frame);
    const PlaneCandidate* facade = nullptr;  // the best-supported candidate on building pixels: most building GT
    GtResiduals facade_r;
    for (const auto& c : frame.found.planes) {
      SCOPED_TRACE("candidate " + std::to_string(c.id));
      GtResiduals r = gtResiduals(frame, c);
      // No phantom plane: every candidate the LiDAR sees well lies near it (worst 1.40 / 0.87 / 0.96 px).
      if (r.all.size() >= 200) {
        EXPECT_LT(quantile(r.all, 0.5), 2.5);
      }
      if (!facade || r.building.size() > facade_r.building.size()) {
        facade = &c;
        facade_r = std::move(r);
      }
    }
    ASSERT_NE(facade, nullptr);
    if (expected.min_building_gt == 0)
      continue;
    ASSERT_GE(facade_r.building.size(), expected.min_building_gt);  // 911 / – / 2948 GT pixels
    const double plane_median = quantile(facade_r.building, 0.5);
    EXPECT_LT(plane_median, 1.5);  // 0.37 / – / 0.65 px
    // The plane is as good as the stereo it was fitted to: SGBM's own error on the same pixels is 0.47 / – / 0.57 px.
    std::vector<double> sgbm_errors;
    for (const auto i : facade->support.indices) {
      const int u = i % kKittiSize.width, v = i / kKittiSize.width;
      const float g = frame.gt_px.at<float>(v, u);
      if (std::isfinite(g) && frame.building.at<std::uint8_t>(v, u) != 0)
        sgbm_errors.push_back(std::abs(frame.sgbm_px.at<float>(v, u) - g));
    }
    EXPECT_LT(plane_median, quantile(sgbm_errors, 0.5) + 0.5);
    EXPECT_LT(elevationDeg(facade->plane.metric(kKittiCalibration).normal), 15.0);  // 2.9 / – / 2.6°
    EXPECT_GT(static_cast<double>(facade_r.support_on_building) / facade->support.indices.size(),
              0.5);  // 90 / – / 100 % of its support on the building mask
  }
}

TEST(Kitti, ConvertedToADatasetFolderTheFramesLoadBack)
{
  FACADE_REQUIRE_SHARED_DATA("kitti2015", dir);
  EXPECT_EQ(kittiCalibration().focal_px, kKittiCalibration.focal_px);
  const test::TempDir out;
  const std::vector<std::string> names = convertKitti(dir.string(), out.file("kitti"));
  ASSERT_EQ(names, (std::vector<std::string>{"000000_10", "000001_10", "000002_10"}));
  const Dataset dataset = Dataset::load(out.file("kitti"));
  ASSERT_EQ(dataset.frames.size(), 3u);
  ASSERT_TRUE(dataset.calibration.has_value());
  EXPECT_EQ(dataset.calibration->baseline_m, kKittiCalibration.baseline_m);
  dataset.requireBuildingLabels();
  for (std::size_t i = 0; i < 3; ++i) {
    const DatasetFrame frame = dataset.readFrame(i, /*color=*/true);
    const std::string base = (dir / kFrames[i]).string();
    EXPECT_EQ(frame.image.size(), kKittiSize);
    EXPECT_EQ(frame.image.type(), CV_8UC3);  // the colour image, as the camera gives it
    EXPECT_EQ(cv::norm(frame.image, readColorImage(base + "_left_rgb.png"), cv::NORM_INF), 0.0);
    EXPECT_TRUE(frame.facades.empty());  // KITTI has no facade ids
    EXPECT_EQ(cv::countNonZero(frame.building != readMask(base + "_building_mask.png")), 0);
    EXPECT_EQ(cv::countNonZero(frame.classes != readClassMap(base + "_semantic_approx.png")), 0);
    const cv::Mat gt = readDisparity(base + "_disp_gt_u16.png", kGtEncoding);
    EXPECT_EQ(cv::countNonZero((frame.disparity_truth_px == gt) != (gt == gt)), 0);  // equal where valid, NaN alike
    // The disparity is the street matcher's on the colour pair, computed when the frame is read.
    const cv::Mat sgbm = StereoMatcher(StereoMatcher::Options::forCalibration(kKittiCalibration))
                             .compute(readColorImage(base + "_left_rgb.png"), readColorImage(base + "_right_rgb.png"));
    EXPECT_EQ(cv::countNonZero((frame.disparity_px == sgbm) != (sgbm == sgbm)), 0);
  }
}

}  // namespace
}  // namespace facade
