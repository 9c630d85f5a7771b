#include <cmath>
#include <random>

#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "facade/errors.h"
#include "facade/plane.h"

namespace {

const facade::StereoCalibration kCalib{412.6, 0.14, 255.9, 155.8};

// Projects a metric point to (u, v, D) with the calibration, by hand.
Eigen::Vector3d project(const Eigen::Vector3d& x, const facade::StereoCalibration& c)
{
  return {c.focal_px * x.x() / x.z() + c.cx_px, c.focal_px * x.y() / x.z() + c.cy_px, c.focalBaseline() / x.z()};
}

TEST(Plane, FrontoParallelFacadeByHand)
{
  // A wall 10 m ahead: D = fB / 10 everywhere.
  const auto plane = facade::Plane::fromMetric({Eigen::Vector3d::UnitZ(), 10.0}, kCalib);
  EXPECT_NEAR(plane.a(), 0.0, 1e-12);
  EXPECT_NEAR(plane.b(), 0.0, 1e-12);
  EXPECT_NEAR(plane.c(), 412.6 * 0.14 / 10.0, 1e-12);
}

TEST(Plane, SideWallAndGroundByHand)
{
  // X = 3 m (a wall to the right): D = fB/Z and u - cx = fX/Z give D = B (u - cx) / 3.
  const auto wall = facade::Plane::fromMetric({Eigen::Vector3d::UnitX(), 3.0}, kCalib);
  EXPECT_NEAR(wall.a(), 0.14 / 3.0, 1e-12);
  EXPECT_NEAR(wall.b(), 0.0, 1e-12);
  EXPECT_NEAR(wall.c(), -0.14 * 255.9 / 3.0, 1e-12);
  // Y = 1.2 m (ground, y down): D = B (v - cy) / 1.2.
  const auto ground = facade::Plane::fromMetric({Eigen::Vector3d::UnitY(), 1.2}, kCalib);
  EXPECT_NEAR(ground.b(), 0.14 / 1.2, 1e-12);
  EXPECT_NEAR(ground.disparityAt(100, 155.8), 0.0, 1e-12);
}

TEST(Plane, MetricPlanePlacedIn3dMatchesProjectedPoints)
{
  // A facade yawed 35° and tilted 3°, 12 m away: points on it must project onto the disparity plane.
  const double yaw = 35.0 * M_PI / 180.0, tilt = 3.0 * M_PI / 180.0;
  const Eigen::Vector3d n(std::sin(yaw) * std::cos(tilt), -std::sin(tilt), std::cos(yaw) * std::cos(tilt));
  const facade::MetricPlane metric{n.normalized(), 12.0};
  const auto plane = facade::Plane::fromMetric(metric, kCalib);
  const Eigen::Vector3d e1 = metric.normal.unitOrthogonal();
  const Eigen::Vector3d e2 = metric.normal.cross(e1);
  for (double s : {-4.0, 0.0, 3.0})
    for (double t : {-2.0, 1.0, 5.0}) {
      const Eigen::Vector3d x = metric.normal * metric.distance_m + s * e1 + t * e2;
      const Eigen::Vector3d uvd = project(x, kCalib);
      EXPECT_NEAR(plane.disparityAt(uvd.x(), uvd.y()), uvd.z(), 1e-9);
    }
  const auto back = plane.metric(kCalib);
  EXPECT_NEAR(back.distance_m, 12.0, 1e-9);
  EXPECT_LT(facade::dihedralAngleDeg(back.normal, metric.normal), 1e-6);
  EXPECT_GT(back.normal.dot(metric.normal), 0.0);  // same orientation, away from the camera
}

TEST(Plane, MetricRoundTripRandomPlanes)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), dist(1.0, 60.0);
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d n(unit(rng), unit(rng), std::abs(unit(rng)) + 0.2);
    const facade::MetricPlane metric{n.normalized(), dist(rng)};
    const auto back = facade::Plane::fromMetric(metric, kCalib).metric(kCalib);
    EXPECT_NEAR(back.distance_m, metric.distance_m, 1e-9 * metric.distance_m);
    EXPECT_NEAR((back.normal - metric.normal).norm(), 0.0, 1e-9);
  }
}

TEST(Plane, UvdRoundTripWithDepthScale)
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> slope(-0.2, 0.2), offset(-50.0, 80.0);
  for (double depth_scale : {1.0, 0.25, 3.7, 40.0})
    for (int i = 0; i < 50; ++i) {
      const facade::Plane plane(slope(rng), slope(rng), offset(rng));
      const Eigen::Vector4d uvd = plane.uvdCoefficients(depth_scale);
      EXPECT_NEAR(uvd.head<3>().norm(), 1.0, 1e-12);
      EXPECT_GT(uvd[2], 0.0);
      // The uvd plane holds the lifted points (u, v, -k·D) of the disparity plane.
      for (double u : {0.0, 250.0, 499.0})
        for (double v : {0.0, 311.0}) {
          const Eigen::Vector3d p(u, v, -depth_scale * plane.disparityAt(u, v));
          EXPECT_NEAR(uvd.head<3>().dot(p) + uvd[3], 0.0, 1e-9 * std::max(1.0, std::abs(uvd[3])));
        }
      // Any non-zero multiple of the coefficients is the same plane.
      const auto back = facade::Plane::fromUvdCoefficients(-2.5 * uvd, depth_scale);
      EXPECT_NEAR((back.coefficients() - plane.coefficients()).norm(), 0.0, 1e-9);
      const auto model = plane.toModelCoefficients(depth_scale);
      ASSERT_EQ(model.values.size(), 4u);
      for (int j = 0; j < 4; ++j)
        EXPECT_NEAR(model.values[j], uvd[j], 1e-6 * std::max(1.0, std::abs(uvd[j])));
    }
}

TEST(Plane, DegenerateFormsThrow)
{
  EXPECT_THROW(facade::Plane::fromUvdCoefficients({1, 0, 0, 5}, 1.0), facade::InputError);
  EXPECT_THROW(facade::Plane(0, 0, 0).metric(kCalib), facade::InputError);
  EXPECT_THROW(facade::Plane::fromMetric({Eigen::Vector3d::UnitZ(), 0.0}, kCalib), facade::InputError);
  EXPECT_THROW(facade::Plane(0, 0, 1).uvdCoefficients(0.0), facade::InputError);
  EXPECT_THROW(facade::Plane(0, 0, 1).metric({0.0, 0.14, 1, 1}), facade::InputError);
}

TEST(Plane, DihedralAngle)
{
  EXPECT_NEAR(facade::dihedralAngleDeg({1, 0, 0}, {0, 1, 0}), 90.0, 1e-12);
  EXPECT_NEAR(facade::dihedralAngleDeg({1, 0, 0}, {-3, 0, 0}), 0.0, 1e-12);
  EXPECT_NEAR(facade::dihedralAngleDeg({1, 0, 0}, {1, 1, 0}), 45.0, 1e-9);
  EXPECT_TRUE(std::isnan(facade::dihedralAngleDeg({0, 0, 0}, {1, 0, 0})));
}

TEST(Plane, MahalanobisDistance)
{
  const facade::Plane a(0.0, 0.0, 1.0), b(0.0, 0.0, 1.3);
  const Eigen::Matrix3d covariance = Eigen::Vector3d(1.0, 1.0, 0.01).asDiagonal();
  EXPECT_NEAR(facade::mahalanobisSquared(a, covariance, b), 9.0, 1e-9);
  EXPECT_TRUE(std::isinf(facade::mahalanobisSquared(a, Eigen::Matrix3d::Zero(), b)));
}

TEST(Calibration, ParsesFourNumbers)
{
  const auto c = facade::StereoCalibration::parse("721.5377,0.5327,609.5593,172.854");
  EXPECT_DOUBLE_EQ(c.focal_px, 721.5377);
  EXPECT_DOUBLE_EQ(c.baseline_m, 0.5327);
  EXPECT_DOUBLE_EQ(c.cx_px, 609.5593);
  EXPECT_DOUBLE_EQ(c.cy_px, 172.854);
}

TEST(Calibration, MalformedCalibThrows)
{
  for (const char* bad :
       {"", "1,2,3", "1,2,3,4,5", "a,b,c,d", "412,0,1,1", "-412,0.1,1,1", "1,,3,4", "1,2,3,4,", "1,2,3,4x",
        "nan,0.1,1,1", "412;0.14;255;155", "0x10,0.14,255.9,155.8", "412.6,0x1p-3,255.9,155.8", "inf,0.14,255.9,155.8",
        "1e308,0.14,255.9,155.8", "412.6,1e5,255.9,155.8", "412.6,0.14,1e9,155.8"}) {
    EXPECT_THROW(facade::StereoCalibration::parse(bad), facade::InputError) << "'" << bad << "'";
  }
}

TEST(Calibration, ValidateNamesImplausibleValues)
{
  try {
    facade::StereoCalibration{1e308, 0.14, 255.9, 155.8}.validate("--calib");
    FAIL() << "accepted f = 1e308";
  } catch (const facade::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--calib"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("f=1e+308"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW((facade::StereoCalibration{7e5, 500.0, -1000.0, 9e5}.validate()));  // odd, but a camera
}

TEST(Calibration, ScaledFrameKeepsPixelCentres)
{
  const auto c = kCalib.scaled(2.0);
  EXPECT_DOUBLE_EQ(c.focal_px, 2 * 412.6);
  EXPECT_DOUBLE_EQ(c.baseline_m, 0.14);
  EXPECT_DOUBLE_EQ(c.cx_px, (255.9 + 0.5) * 2 - 0.5);
}

}  // namespace
