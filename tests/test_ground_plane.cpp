#include "facade/ground_plane.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "facade/synthetic_scene.h"

namespace facade {
namespace {

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

TEST(GroundPlane, HeightAndTiltFollowUp)
{
  GroundPlane ground;
  ground.camera_height_m = 1.5;
  EXPECT_DOUBLE_EQ(ground.heightOf({0.0, 1.5, 10.0}), 0.0);   // on the road (y down)
  EXPECT_DOUBLE_EQ(ground.heightOf({2.0, -3.5, 10.0}), 5.0);  // 3.5 m above the camera
  EXPECT_NEAR(ground.tiltFromVerticalDeg({1.0, 0.0, 0.0}), 0.0, 1e-12);    // a wall
  EXPECT_NEAR(ground.tiltFromVerticalDeg({0.0, 2.0, 0.0}), 90.0, 1e-12);   // the ground, any length
  EXPECT_NEAR(ground.tiltFromVerticalDeg({1.0, 1.0, 0.0}), 45.0, 1e-12);
  EXPECT_TRUE(std::isnan(ground.tiltFromVerticalDeg(Eigen::Vector3d::Zero())));
}

TEST(GroundPlaneEstimator, FindsTheRoadOfAClassicScene)
{
  for (const unsigned seed : {3u, 7u, 11u}) {
    SCOPED_TRACE(seed);
    SyntheticSceneGenerator::Options o;
    o.seed = seed;
    const SyntheticScene scene = SyntheticSceneGenerator(o).generate();
    const GroundPlane ground = GroundPlaneEstimator().estimate(scene.disparity, scene.calibration);
    ASSERT_TRUE(ground.fitted);
    EXPECT_NEAR(ground.camera_height_m, o.camera_height_m, 0.05);  // the scene's camera is 1.2 m up
    EXPECT_LT(angleDeg(ground.up, {0.0, -1.0, 0.0}), 1.0);
    EXPECT_GT(ground.inliers, 1000u);
  }
}

TEST(GroundPlaneEstimator, FollowsAPitchedAndRolledStreetCamera)
{
  for (const unsigned seed : {2u, 4u}) {
    SCOPED_TRACE(seed);
    SyntheticSceneGenerator::Options o = SyntheticSceneGenerator::Options::street();
    o.width = 621;  // half KITTI's width: quicker, the same camera
    o.height = 188;
    o.seed = seed;
    const SyntheticScene scene = SyntheticSceneGenerator(o).generate();
    const MetricPlane truth = scene.ground.metric(scene.calibration);
    const GroundPlane ground = GroundPlaneEstimator().estimate(scene.disparity, scene.calibration);
    ASSERT_TRUE(ground.fitted);
    EXPECT_LT(angleDeg(ground.up, -truth.normal), 1.0);
    // Kerbs and sidewalks stand 10-15 cm above the road, and the fit takes some of them: 7.5 cm low on seed 2.
    EXPECT_NEAR(ground.camera_height_m, truth.distance_m, 0.1);
    // Given the true up (an IMU), the fit keeps it and finds the height.
    const GroundPlane given = GroundPlaneEstimator().estimate(scene.disparity, scene.calibration, -2.0 * truth.normal);
    ASSERT_TRUE(given.fitted);
    EXPECT_LT(angleDeg(given.up, -truth.normal), 1e-9);
    EXPECT_NEAR(given.camera_height_m, truth.distance_m, 0.1);
  }
}

TEST(GroundPlaneEstimator, NoGroundGivesTheFallback)
{
  const StereoCalibration calibration{400.0, 0.12, 160.0, 120.0};
  const cv::Mat invalid(240, 320, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  GroundPlane ground = GroundPlaneEstimator().estimate(invalid, calibration);
  EXPECT_FALSE(ground.fitted);
  EXPECT_EQ(ground.camera_height_m, GroundPlaneEstimator::Options().fallback_camera_height_m);
  EXPECT_EQ(ground.up, Eigen::Vector3d(0.0, -1.0, 0.0));
  // A wall facing the camera fills the lower image: it is no ground, whatever its inliers.
  const cv::Mat wall(240, 320, CV_32FC1, cv::Scalar(6.0f));
  ground = GroundPlaneEstimator().estimate(wall, calibration, Eigen::Vector3d(0.0, 0.0, -1.0));
  EXPECT_FALSE(ground.fitted);
  EXPECT_EQ(ground.up, Eigen::Vector3d(0.0, 0.0, -1.0));  // the given up stays
}

TEST(GroundPlaneEstimator, BadInputThrows)
{
  const StereoCalibration calibration{400.0, 0.12, 160.0, 120.0};
  const cv::Mat d(240, 320, CV_32FC1, cv::Scalar(5.0f));
  EXPECT_THROW(GroundPlaneEstimator().estimate(d, calibration, Eigen::Vector3d::Zero()), InputError);
  EXPECT_THROW(GroundPlaneEstimator().estimate(d, calibration, Eigen::Vector3d(0.0, std::nan(""), 0.0)), InputError);
  EXPECT_THROW(GroundPlaneEstimator().estimate(cv::Mat(240, 320, CV_8UC1), calibration), InputError);
  EXPECT_THROW(GroundPlaneEstimator().estimate(d, StereoCalibration{}), InputError);
  GroundPlaneEstimator::Options bad;
  bad.max_tilt_deg = 95.0;
  EXPECT_THROW(GroundPlaneEstimator(bad).estimate(d, calibration), InputError);
}

}  // namespace
}  // namespace facade
