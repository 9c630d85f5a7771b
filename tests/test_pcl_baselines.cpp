#include "facade/pcl_baselines.h"

#include <cmath>
#include <limits>
#include <map>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "facade/evaluation.h"
#include "facade/synthetic_scene.h"

namespace facade {
namespace {

const SyntheticScene& scene()
{
  // The benchmark's frame (bench_candidates.cpp): two facades within 15 m, 20° or more apart, one beyond 8 m.
  static const SyntheticScene s = [] {
    SyntheticSceneGenerator::Options o;
    o.seed = 14;
    return SyntheticSceneGenerator(o).generate();
  }();
  return s;
}

/// Checks the label map against the planes and pixel counts, then scores it against the exact facades.
FacadeEvaluation checkAndScore(const BaselineSegmentation& r)
{
  const SyntheticScene& s = scene();
  EXPECT_EQ(r.labels.type(), CV_16UC1);
  EXPECT_EQ(r.labels.size(), s.disparity.size());
  EXPECT_EQ(r.planes.size(), r.metric.size());
  EXPECT_EQ(r.planes.size(), r.pixels.size());
  std::vector<long long> counted(r.planes.size(), 0);
  for (int v = 0; v < r.labels.rows; ++v)
    for (int u = 0; u < r.labels.cols; ++u) {
      const int label = r.labels.at<std::uint16_t>(v, u);
      if (label == 0)
        continue;
      EXPECT_LE(label, static_cast<int>(r.planes.size()));
      if (label > static_cast<int>(r.planes.size()))
        continue;
      ++counted[label - 1];
      const float d = s.disparity.at<float>(v, u);
      EXPECT_TRUE(std::isfinite(d) && d > 0.0f) << "a labelled pixel without disparity at " << u << "," << v;
    }
  EXPECT_EQ(counted, r.pixels);
  for (std::size_t k = 0; k < r.planes.size(); ++k) {
    // The disparity form is the metric plane PCL found.
    const MetricPlane back = r.planes[k].metric(s.calibration);
    EXPECT_NEAR(back.normal.dot(r.metric[k].normal), 1.0, 1e-9);
    EXPECT_NEAR(back.distance_m, r.metric[k].distance_m, 1e-6 * r.metric[k].distance_m);
    EXPECT_GT(r.metric[k].distance_m, 0.0);
  }
  std::map<int, Plane> truth;
  for (const SyntheticFacade& f : s.facades)
    truth[f.id] = f.disparity_plane;
  return evaluateFacades(r.labels, r.planes, s.facade_ids, truth, s.calibration);
}

/// The best segment's metric angle on each near, large facade (within 15 m, >= 2 % of the frame), by facade id;
/// each of them must be detected.
std::map<int, double> nearFacadeAngles(const FacadeEvaluation& e)
{
  std::map<int, double> angles;
  for (const FacadeComparison& f : e.facades) {
    const SyntheticFacade& truth = scene().facades[static_cast<std::size_t>(f.id - 1)];
    if (truth.distance_m > 15.0 || f.frame_share < 0.02)
      continue;
    EXPECT_TRUE(f.detected) << "facade " << f.id;
    if (f.best.angle_metric_deg)
      angles[f.id] = *f.best.angle_metric_deg;
  }
  EXPECT_EQ(angles.size(), 2u);
  return angles;
}

TEST(PclBaselines, OrganizedMultiPlaneLabelsTheFacades)
{
  const PclPlaneBaseline baseline(PclPlaneBaseline::Options::organized());
  const BaselineSegmentation r = baseline.segment(scene().disparity, scene().calibration);
  ASSERT_FALSE(r.planes.empty());
  // docs/benchmarks.md: its best regions on this frame's two facades are 17.1° and 10.2° off.
  const std::map<int, double> angles = nearFacadeAngles(checkAndScore(r));
  ASSERT_EQ(angles.count(1) + angles.count(2), 2u);
  EXPECT_NEAR(angles.at(1), 17.1, 1.0);
  EXPECT_NEAR(angles.at(2), 10.2, 1.0);
}

TEST(PclBaselines, IteratedSacLabelsTheFacadesWithDisjointInliers)
{
  const PclPlaneBaseline baseline(PclPlaneBaseline::Options::sacNormals());
  const BaselineSegmentation r = baseline.segment(scene().disparity, scene().calibration);
  ASSERT_FALSE(r.planes.empty());
  EXPECT_LE(static_cast<int>(r.planes.size()), baseline.options().sac_max_planes);
  // Each plane's inliers were removed before the next: every plane keeps all its pixels, at least the minimum.
  for (const long long n : r.pixels)
    EXPECT_GE(n, static_cast<long long>(std::ceil(0.01 * static_cast<double>(scene().disparity.total()))));
  // Facade 2, the nearer and larger, gets a plane within a few degrees; facade 1 labels that lean by tens of degrees.
  const std::map<int, double> angles = nearFacadeAngles(checkAndScore(r));
  ASSERT_EQ(angles.count(2), 1u);
  EXPECT_LT(angles.at(2), 6.0);
}

TEST(PclBaselines, DegenerateAndBadInput)
{
  const PclPlaneBaseline baseline;
  const cv::Mat invalid(40, 60, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const BaselineSegmentation empty = baseline.segment(invalid, scene().calibration);
  EXPECT_TRUE(empty.planes.empty());
  EXPECT_EQ(cv::countNonZero(empty.labels), 0);
  EXPECT_EQ(empty.labels.size(), invalid.size());
  EXPECT_THROW(baseline.segment(cv::Mat(40, 60, CV_8UC1, cv::Scalar(3)), scene().calibration), InputError);
  EXPECT_THROW(baseline.segment(cv::Mat(), scene().calibration), InputError);
  EXPECT_THROW(baseline.segment(scene().disparity, StereoCalibration{}), InputError);
  PclPlaneBaseline::Options bad = PclPlaneBaseline::Options::sacNormals();
  bad.sac_distance_threshold_m = 0.0;
  EXPECT_THROW(PclPlaneBaseline{bad}, InputError);
  bad = PclPlaneBaseline::Options::organized();
  bad.organized_angular_threshold_deg = 95.0;
  EXPECT_THROW(PclPlaneBaseline{bad}, InputError);
  EXPECT_EQ(toString(PclPlaneBaseline::Method::OrganizedMultiPlane), "pcl-omps");
  EXPECT_EQ(toString(PclPlaneBaseline::Method::SacNormalPlane), "pcl-sac");
}

}  // namespace
}  // namespace facade
