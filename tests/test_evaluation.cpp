#include "facade/evaluation.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "facade/errors.h"

namespace facade {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A disparity plane whose (u, v, -D) normal (depth_scale 1) is tilted by \p deg about the v axis from (0, 0, 1).
Plane tiltedPlane(double deg)
{
  return Plane(std::tan(deg * kPi / 180.0), 0.0, 10.0);
}

TEST(Evaluation, ConfusionMatrixOfPerfectAllWrongAndCountedPredictions)
{
  cv::Mat truth(10, 10, CV_8UC1, cv::Scalar(0));
  truth.colRange(0, 4).setTo(255);  // 40 building pixels, 60 background
  ConfusionMatrix perfect;
  perfect.add(truth, truth);
  EXPECT_EQ(perfect.tp, 40);
  EXPECT_EQ(perfect.tn, 60);
  EXPECT_DOUBLE_EQ(perfect.fScore(), 1.0);
  EXPECT_DOUBLE_EQ(perfect.accuracy(), 1.0);
  EXPECT_DOUBLE_EQ(perfect.buildingRatePercent(), 100.0);
  EXPECT_DOUBLE_EQ(perfect.backgroundRatePercent(), 100.0);

  ConfusionMatrix wrong;
  wrong.add(truth == 0, truth);
  EXPECT_EQ(wrong.fn, 40);
  EXPECT_EQ(wrong.fp, 60);
  EXPECT_DOUBLE_EQ(wrong.fScore(), 0.0);
  EXPECT_DOUBLE_EQ(wrong.accuracy(), 0.0);

  // Building called over columns 2-5: tp 20, fn 20, fp 20, tn 40.
  cv::Mat predicted(10, 10, CV_8UC1, cv::Scalar(0));
  predicted.colRange(2, 6).setTo(1);
  ConfusionMatrix m;
  m.add(predicted, truth);
  EXPECT_EQ(m.tp, 20);
  EXPECT_EQ(m.fn, 20);
  EXPECT_EQ(m.fp, 20);
  EXPECT_EQ(m.tn, 40);
  EXPECT_DOUBLE_EQ(m.fScore(), 0.5);
  EXPECT_DOUBLE_EQ(m.precision(), 0.5);
  EXPECT_DOUBLE_EQ(m.buildingRatePercent(), 50.0);
  EXPECT_NEAR(m.backgroundRatePercent(), 200.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.accuracy(), 0.6);
  // Only the rows 0-4: half of everything.
  cv::Mat where(10, 10, CV_8UC1, cv::Scalar(0));
  where.rowRange(0, 5).setTo(255);
  ConfusionMatrix half;
  half.add(predicted, truth, where);
  EXPECT_EQ(half.total(), 50);
  half += half;
  EXPECT_EQ(half.tp, m.tp);
  EXPECT_TRUE(std::isnan(ConfusionMatrix{}.fScore()));
  EXPECT_THROW(m.add(predicted, cv::Mat(5, 5, CV_8UC1)), InputError);
}

TEST(Evaluation, RocOfPerfectRandomAndInvertedScores)
{
  cv::Mat truth(20, 20, CV_8UC1, cv::Scalar(0));
  truth.rowRange(0, 10).setTo(255);
  cv::Mat p;
  truth.convertTo(p, CV_32F, 1.0 / 255.0);
  RocCurve perfect;
  perfect.add(p, truth);
  EXPECT_DOUBLE_EQ(perfect.auc(), 1.0);
  RocCurve inverted;
  inverted.add(1.0f - p, truth);
  EXPECT_DOUBLE_EQ(inverted.auc(), 0.0);
  RocCurve flat;
  flat.add(cv::Mat(20, 20, CV_32FC1, cv::Scalar(0.5f)), truth);
  EXPECT_DOUBLE_EQ(flat.auc(), 0.5);  // one tied bin
  const auto points = perfect.points();
  EXPECT_EQ(points.front().true_positive_rate, 0.0);
  EXPECT_EQ(points.back().false_positive_rate, 1.0);
  EXPECT_EQ(points.back().true_positive_rate, 1.0);
  for (std::size_t i = 1; i < points.size(); ++i) {
    EXPECT_GE(points[i].false_positive_rate, points[i - 1].false_positive_rate);
    EXPECT_GE(points[i].true_positive_rate, points[i - 1].true_positive_rate);
  }
  cv::Mat bad = p.clone();
  bad.at<float>(3, 3) = 1.5f;
  EXPECT_THROW(flat.add(bad, truth), InputError);

  // Summing curves is adding their pixels: perfect + inverted on the same pixels is a coin toss.
  RocCurve sum = perfect;
  sum += inverted;
  EXPECT_DOUBLE_EQ(sum.auc(), 0.5);
  RocCurve direct;
  direct.add(p, truth);
  direct.add(1.0f - p, truth);
  EXPECT_DOUBLE_EQ(sum.auc(), direct.auc());
  RocCurve coarse(10);
  EXPECT_THROW(sum += coarse, InputError);
}

TEST(Evaluation, AFacadeSplitInTwoLabelsHasDifferentLargestAndBestSegments)
{
  // Truth facade 1: columns 0-9 of a 10×10 frame (100 px), plane tilted 0°. Labels: columns 0-6 → label 1, tilted
  // 25° (70 px); columns 7-9 → label 2, the exact plane (30 px).
  cv::Mat truth(10, 20, CV_16UC1, cv::Scalar(0));
  truth.colRange(0, 10).setTo(1);
  // Truth facade 2: columns 10-19, with 3 labelled pixels only (3 % < 5 %): not detected.
  truth.colRange(10, 20).setTo(2);
  cv::Mat labels(10, 20, CV_16UC1, cv::Scalar(0));
  labels.colRange(0, 7).setTo(1);
  labels.colRange(7, 10).setTo(2);
  labels(cv::Rect(12, 0, 1, 3)).setTo(3);
  const std::vector<Plane> planes = {tiltedPlane(25.0), tiltedPlane(0.0), tiltedPlane(45.0)};
  const std::map<int, Plane> truth_planes = {{1, tiltedPlane(0.0)}, {2, tiltedPlane(0.0)}};
  const FacadeEvaluation e = evaluateFacades(labels, planes, truth, truth_planes);
  ASSERT_EQ(e.facades.size(), 2u);
  const FacadeComparison& f = e.facades[0];
  EXPECT_EQ(f.id, 1);
  EXPECT_EQ(f.pixels, 100);
  EXPECT_DOUBLE_EQ(f.covered, 1.0);
  EXPECT_TRUE(f.detected);
  EXPECT_EQ(f.segments, 2);
  EXPECT_EQ(f.largest.label, 1);
  EXPECT_DOUBLE_EQ(f.largest.share, 0.7);
  EXPECT_NEAR(f.largest.angle_uvd_deg, 25.0, 1e-9);
  EXPECT_EQ(f.best.label, 2);
  EXPECT_DOUBLE_EQ(f.best.share, 0.3);
  EXPECT_NEAR(f.best.angle_uvd_deg, 0.0, 1e-6);
  EXPECT_FALSE(f.largest.angle_metric_deg.has_value());

  const FacadeComparison& g = e.facades[1];
  EXPECT_DOUBLE_EQ(g.covered, 0.03);
  EXPECT_FALSE(g.detected);
  EXPECT_DOUBLE_EQ(e.detectionRate(), 0.5);

  // Fig. 8: 70 px at 25°, 30 px at 0°, 3 px at 45°.
  EXPECT_EQ(e.angle_pixels, 103);
  EXPECT_EQ(e.angle_histogram[2], 70);
  EXPECT_EQ(e.angle_histogram[0], 30);
  EXPECT_EQ(e.angle_histogram[4], 3);
  EXPECT_NEAR(e.meanAngleDeg(), (70.0 * 25.0 + 3.0 * 45.0) / 103.0, 1e-6);
  EXPECT_EQ(e.uvd_angle_histogram, e.angle_histogram);  // uncalibrated: both are (u, v, -D)
  EXPECT_DOUBLE_EQ(e.meanAngleDeg(true), e.meanAngleDeg());
  // Table 4: largest (label 1 on facade 1, label 3 on facade 2) and best.
  const auto largest = e.table4(false);
  EXPECT_EQ(largest.facades, 2);
  EXPECT_NEAR(largest.mean_angle_deg, (70.0 * 25.0 + 3.0 * 45.0) / 73.0, 1e-6);
  EXPECT_NEAR(largest.mean_share_percent, (70.0 + 3.0) / 2.0, 1e-9);
  const auto best = e.table4(true);
  EXPECT_NEAR(best.mean_angle_deg, 3.0 * 45.0 / 33.0, 1e-6);
  EXPECT_NEAR(best.mean_share_percent, (30.0 + 3.0) / 2.0, 1e-9);

  // Accumulating two frames adds the facades and the pixels.
  FacadeEvaluation both = e;
  both += e;
  EXPECT_EQ(both.facades.size(), 4u);
  EXPECT_EQ(both.angle_pixels, 206);
  EXPECT_NEAR(both.meanAngleDeg(), e.meanAngleDeg(), 1e-12);
}

TEST(Evaluation, MetricAnglesWithACalibration)
{
  const StereoCalibration calib{412.6, 0.14, 255.9, 155.8};
  const MetricPlane facing{Eigen::Vector3d(0, 0, 1), 10.0};
  const MetricPlane yawed{Eigen::Vector3d(std::sin(30.0 * kPi / 180), 0, std::cos(30.0 * kPi / 180)), 10.0};
  cv::Mat truth(4, 4, CV_16UC1, cv::Scalar(1));
  cv::Mat labels(4, 4, CV_16UC1, cv::Scalar(1));
  const FacadeEvaluation e =
      evaluateFacades(labels, {Plane::fromMetric(yawed, calib)}, truth, {{1, Plane::fromMetric(facing, calib)}}, calib);
  ASSERT_EQ(e.facades.size(), 1u);
  ASSERT_TRUE(e.facades[0].largest.angle_metric_deg.has_value());
  EXPECT_NEAR(*e.facades[0].largest.angle_metric_deg, 30.0, 1e-6);
  EXPECT_TRUE(e.metric);
  EXPECT_NEAR(e.meanAngleDeg(), 30.0, 1e-6);
  FacadeEvaluation uvd =
      evaluateFacades(labels, {Plane::fromMetric(yawed, calib)}, truth, {{1, Plane::fromMetric(facing, calib)}});
  // The calibrated evaluation carries the (u, v, -D) angles too, equal to the uncalibrated one's.
  EXPECT_NEAR(e.meanAngleDeg(true), uvd.meanAngleDeg(), 1e-9);
  EXPECT_EQ(e.uvd_angle_histogram, uvd.angle_histogram);
  EXPECT_NEAR(e.table4(false, true).mean_angle_deg, uvd.table4(false).mean_angle_deg, 1e-9);
  EXPECT_GT(std::abs(e.meanAngleDeg() - e.meanAngleDeg(true)), 1.0);
  FacadeEvaluation mixed = e;
  EXPECT_THROW(mixed += uvd, InputError);
}

TEST(Evaluation, TruthPlanesAreFittedByRansacDespiteOutliers)
{
  // D = 20 + 0.05 u - 0.02 v on facade 1, with 20 % of its pixels off the plane by 3-8 px, and invalid pixels.
  cv::Mat disparity(60, 80, CV_32FC1);
  cv::Mat ids(60, 80, CV_16UC1, cv::Scalar(1));
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> offset(3.0f, 8.0f), coin(0.0f, 1.0f);
  for (int v = 0; v < 60; ++v)
    for (int u = 0; u < 80; ++u) {
      float d = 20.0f + 0.05f * u - 0.02f * v;
      if (coin(rng) < 0.2f)
        d += offset(rng);
      if (coin(rng) < 0.1f)
        d = std::numeric_limits<float>::quiet_NaN();
      disparity.at<float>(v, u) = d;
    }
  ids.colRange(70, 80).setTo(0);
  ids(cv::Rect(0, 0, 2, 1)).setTo(7);  // two pixels: no plane
  const std::map<int, Plane> planes = fitTruthPlanes(disparity, ids);
  ASSERT_EQ(planes.count(1), 1u);
  EXPECT_EQ(planes.count(7), 0u);
  EXPECT_NEAR(planes.at(1).a(), 0.05, 1e-4);
  EXPECT_NEAR(planes.at(1).b(), -0.02, 1e-4);
  EXPECT_NEAR(planes.at(1).c(), 20.0, 1e-3);
  EXPECT_EQ(fitTruthPlanes(disparity, ids).at(1).coefficients(), planes.at(1).coefficients());  // seeded
}

TEST(Evaluation, RejectsMismatchedInput)
{
  const cv::Mat ids(4, 4, CV_16UC1, cv::Scalar(1));
  const cv::Mat labels(4, 4, CV_16UC1, cv::Scalar(2));
  EXPECT_THROW(evaluateFacades(labels, {Plane()}, ids, {{1, Plane(0, 0, 5)}}), InputError);  // label 2, one plane
  EXPECT_THROW(evaluateFacades(labels, {Plane(), Plane()}, ids, {}), InputError);            // facade 1 without plane
  EXPECT_THROW(evaluateFacades(cv::Mat(4, 5, CV_16UC1), {}, ids, {}), InputError);
  EXPECT_THROW(evaluateFacades(cv::Mat(4, 4, CV_8UC1), {}, ids, {}), InputError);
  EXPECT_THROW(fitTruthPlanes(cv::Mat(4, 4, CV_8UC1), ids), InputError);
}

TEST(Evaluation, ClassBreakdownCountsEachClassCalledBuildingAndLabelled)
{
  // Rows 0-1 sky (23), rows 2-3 building (11); columns 0-2 called building, columns 0-1 given a facade label.
  cv::Mat classes(4, 5, CV_8UC1, cv::Scalar(23));
  classes.rowRange(2, 4).setTo(11);
  cv::Mat building(4, 5, CV_8UC1, cv::Scalar(0));
  building.colRange(0, 3).setTo(255);
  cv::Mat facades(4, 5, CV_16UC1, cv::Scalar(0));
  facades.colRange(0, 2).setTo(3);
  ClassBreakdown b;
  b.add(classes, building, facades);
  EXPECT_EQ(b.pixels[23], 10);
  EXPECT_EQ(b.called_building[23], 6);
  EXPECT_EQ(b.facade_labelled[23], 4);
  EXPECT_EQ(b.pixels[11], 10);
  EXPECT_EQ(b.facade_labelled[11], 4);
  EXPECT_EQ(b.facadeLabelledWithoutDisparityOf({11, 23}), 0);  // added without a disparity map
  // With the input disparity: of the labelled pixels, those without one (here column 0, and (1, 3) at 0 px).
  cv::Mat disparity(4, 5, CV_32FC1, cv::Scalar(12.0f));
  disparity.col(0).setTo(std::numeric_limits<float>::quiet_NaN());
  disparity.at<float>(3, 1) = 0.0f;
  ClassBreakdown holes;
  holes.add(classes, building, facades, disparity);
  EXPECT_EQ(holes.facade_labelled[23], 4);
  EXPECT_EQ(holes.facade_labelled_without_disparity[23], 2);
  EXPECT_EQ(holes.facade_labelled_without_disparity[11], 3);
  EXPECT_EQ(holes.facadeLabelledWithTruthOf({11, 23}), 0);  // added without a truth
  // With a truth disparity on the labelled pixels of row 1 (sky) and row 2 (building): against the input 12 px,
  // (0, 1) has no input, (1, 1) is 2 px off it, (0, 2) has no input, (1, 2) is 0.5 px off.
  cv::Mat truth(4, 5, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  truth.at<float>(1, 0) = 12.0f;
  truth.at<float>(1, 1) = 14.0f;
  truth.at<float>(2, 0) = 12.0f;
  truth.at<float>(2, 1) = 12.5f;
  truth.at<float>(2, 4) = 30.0f;  // not labelled: not counted
  ClassBreakdown truthful;
  truthful.add(classes, building, facades, disparity, truth);
  EXPECT_EQ(truthful.facade_labelled_with_truth[23], 2);
  EXPECT_EQ(truthful.facade_labelled_off_truth[0][23], 2);  // > 1 px: no input, 2 px
  EXPECT_EQ(truthful.facade_labelled_off_truth[1][23], 1);  // > 3 px: no input only
  EXPECT_EQ(truthful.facade_labelled_with_truth[11], 2);
  EXPECT_EQ(truthful.facadeLabelledOffTruthOf({11}, 0), 1);
  EXPECT_EQ(truthful.facadeLabelledOffTruthOf({11, 23}, 1), 2);
  truthful += truthful;
  EXPECT_EQ(truthful.facadeLabelledWithTruthOf({11, 23}), 8);
  EXPECT_EQ(truthful.facadeLabelledOffTruthOf({11, 23}, 0), 6);
  EXPECT_THROW(truthful.add(classes, building, facades, disparity, cv::Mat(4, 4, CV_32FC1)), InputError);
  holes += holes;
  EXPECT_EQ(holes.facadeLabelledWithoutDisparityOf({11, 23}), 10);
  EXPECT_THROW(holes.add(classes, building, facades, cv::Mat(4, 5, CV_8UC1)), InputError);
  EXPECT_THROW(holes.add(classes, building, facades, cv::Mat(3, 5, CV_32FC1)), InputError);
  ClassBreakdown c;
  c.add(classes, cv::Mat(), cv::Mat());  // counts only
  b += c;
  EXPECT_EQ(b.pixelsOf({11, 23}), 40);
  EXPECT_EQ(b.calledBuildingOf({11, 23}), 12);
  EXPECT_EQ(b.facadeLabelledOf({23}), 4);
  EXPECT_EQ(cityscapesName(11), "building");
  EXPECT_EQ(cityscapesName(23), "sky");
  EXPECT_EQ(cityscapesName(33), "bicycle");
  EXPECT_EQ(cityscapesName(40), "class 40");
  ASSERT_EQ(streetClutterGroups().size(), 4u);
  EXPECT_EQ(streetClutterGroups()[0].ids, std::vector<int>{23});
  EXPECT_THROW(b.add(cv::Mat(4, 5, CV_16UC1), building, facades), InputError);
  EXPECT_THROW(b.add(classes, cv::Mat(4, 6, CV_8UC1), facades), InputError);
  EXPECT_THROW(b.add(classes, building, cv::Mat(4, 5, CV_8UC1)), InputError);
}

TEST(Evaluation, TruthDisparityResidualsOnTheRegionOnly)
{
  // A truth plane D = 10 + 0.1u; label 1 is exact, label 2 is 2 px off; truth on columns 0-7 only.
  cv::Mat truth(2, 10, CV_32FC1);
  for (int v = 0; v < 2; ++v)
    for (int u = 0; u < 10; ++u)
      truth.at<float>(v, u) = u < 8 ? static_cast<float>(10.0 + 0.1 * u) : std::numeric_limits<float>::quiet_NaN();
  cv::Mat region(2, 10, CV_8UC1, cv::Scalar(255));
  region.at<std::uint8_t>(0, 0) = 0;  // not building: not scored
  cv::Mat labels(2, 10, CV_16UC1, cv::Scalar(0));
  labels.row(0).colRange(0, 4).setTo(1);
  labels.row(1).colRange(0, 2).setTo(2);
  const std::vector<Plane> planes{Plane(0.1, 0.0, 10.0), Plane(0.1, 0.0, 12.0)};
  TruthDisparityResiduals r;
  r.add(truth, region, labels, planes);
  EXPECT_EQ(r.pixels, 15);   // 16 truth pixels, one outside the region
  EXPECT_EQ(r.labelled, 5);  // (0, 1-3) with label 1, (1, 0-1) with label 2
  EXPECT_NEAR(r.labelledShare(), 5.0 / 15.0, 1e-12);
  EXPECT_NEAR(r.quantilePx(0.5), 0.01, 1e-9);  // 3 of 5 exact: the median is in the first bin
  EXPECT_NEAR(r.quantilePx(0.9), 2.01, 0.011);
  TruthDisparityResiduals twice = r;
  twice += r;
  EXPECT_EQ(twice.labelled, 10);
  EXPECT_NEAR(twice.quantilePx(0.9), r.quantilePx(0.9), 1e-12);
  EXPECT_TRUE(std::isnan(TruthDisparityResiduals().quantilePx(0.5)));
  EXPECT_THROW(r.add(truth, region, labels, {planes[0]}), InputError);  // label 2 without a plane
  EXPECT_THROW(r.add(truth, cv::Mat(2, 9, CV_8UC1), labels, planes), InputError);
  EXPECT_FALSE(r.hasBreakdown());

  // With the input disparity and the mask, the 10 unlabelled pixels by cause: no input disparity on row 0's
  // columns 4-5 (2), outside the mask on row 1's columns 2-4 (3), the other 5 in the mask.
  cv::Mat disparity = truth.clone();
  disparity.row(0).colRange(4, 6).setTo(std::numeric_limits<float>::quiet_NaN());
  cv::Mat mask(2, 10, CV_8UC1, cv::Scalar(255));
  mask.row(1).colRange(2, 5).setTo(0);
  mask.row(0).colRange(4, 6).setTo(0);  // no disparity counts first, whatever the mask
  TruthDisparityResiduals causes;
  causes.add(truth, region, labels, planes, disparity, mask);
  EXPECT_TRUE(causes.hasBreakdown());
  EXPECT_EQ(causes.labelled, 5);
  EXPECT_EQ(causes.unlabelled_without_disparity, 2);
  EXPECT_EQ(causes.unlabelled_outside_mask, 3);
  EXPECT_EQ(causes.unlabelled_in_mask, 5);
  EXPECT_EQ(causes.labelled + causes.unlabelled_without_disparity + causes.unlabelled_outside_mask +
                causes.unlabelled_in_mask,
            causes.pixels);
  TruthDisparityResiduals sum = causes;
  sum += causes;
  EXPECT_TRUE(sum.hasBreakdown());
  EXPECT_EQ(sum.unlabelled_outside_mask, 6);
  sum += r;  // a frame without the causes: the sum no longer has them all
  EXPECT_FALSE(sum.hasBreakdown());
  EXPECT_THROW(causes.add(truth, region, labels, planes, disparity, cv::Mat()), InputError);
}

TEST(Evaluation, SegmentsPerDetectedFacade)
{
  // Facade 1 (left half) carries labels 1 and 2; facade 2 (right half) label 3 alone.
  cv::Mat ids(10, 20, CV_16UC1, cv::Scalar(1));
  ids.colRange(10, 20).setTo(2);
  cv::Mat labels(10, 20, CV_16UC1, cv::Scalar(1));
  labels.colRange(5, 10).setTo(2);
  labels.colRange(10, 20).setTo(3);
  const Plane plane(0.0, 0.0, 10.0);
  const FacadeEvaluation e = evaluateFacades(labels, {plane, plane, plane}, ids, {{1, plane}, {2, plane}});
  EXPECT_DOUBLE_EQ(e.segmentsPerDetectedFacade(), 1.5);
  EXPECT_TRUE(std::isnan(FacadeEvaluation().segmentsPerDetectedFacade()));
}

}  // namespace
}  // namespace facade
