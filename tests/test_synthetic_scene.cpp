// Synthetic scenes are the ground truth of most other tests: these check that the truth is exact and that the
// simulated camera behaves as documented (noise, dropouts, occlusion, the stereo pair itself).

#include "facade/synthetic_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <functional>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "facade/plane.h"
#include "facade/stereo.h"

namespace {

using facade::SyntheticFacade;
using facade::SyntheticScene;
using Generator = facade::SyntheticSceneGenerator;

constexpr double kPi = 3.14159265358979323846;
constexpr unsigned kSurveySeeds = 30;    // seeds 1..30: the population the claims about the scene mix are about
constexpr unsigned kPropertySeeds = 10;  // seeds 1..10: enough for the properties every scene must have
constexpr double kExactTolerancePx = 1e-4;
constexpr int kDefaultBorderPx = 64;  // StereoMatcher's default num_disparities at 500 px

SyntheticScene generate(unsigned seed, const std::function<void(Generator::Options&)>& tweak = {})
{
  Generator::Options options;
  options.seed = seed;
  if (tweak)
    tweak(options);
  return Generator(options).generate();
}

/// Seeds 1..count with default options, each generated once per test process (ctest runs each TEST alone).
std::vector<std::reference_wrapper<const SyntheticScene>> survey(unsigned count)
{
  static std::deque<SyntheticScene> scenes;  // a deque keeps references valid as it grows
  while (scenes.size() < count)
    scenes.push_back(generate(static_cast<unsigned>(scenes.size()) + 1));
  return {scenes.begin(), scenes.begin() + count};
}

bool valid(float d)
{
  return std::isfinite(d) && d > 0.0f;
}

/// Byte-wise equality (so that NaN equals NaN), with size and type.
bool identical(const cv::Mat& a, const cv::Mat& b)
{
  if (a.size() != b.size() || a.type() != b.type())
    return false;
  const std::size_t row_bytes = a.cols * a.elemSize();
  for (int v = 0; v < a.rows; ++v)
    if (std::memcmp(a.ptr(v), b.ptr(v), row_bytes) != 0)
      return false;
  return true;
}

bool sameFacades(const std::vector<SyntheticFacade>& a, const std::vector<SyntheticFacade>& b)
{
  if (a.size() != b.size())
    return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].id != b[i].id || a[i].pixels != b[i].pixels || a[i].metric.normal != b[i].metric.normal ||
        a[i].metric.distance_m != b[i].metric.distance_m ||
        a[i].disparity_plane.coefficients() != b[i].disparity_plane.coefficients() || a[i].yaw_deg != b[i].yaw_deg ||
        a[i].tilt_deg != b[i].tilt_deg)
      return false;
  return true;
}

double sigmaPx(const Generator::Options& o, double depth_m)
{
  const double t = std::clamp((depth_m - o.min_distance_m) / (o.max_distance_m - o.min_distance_m), 0.0, 1.0);
  return o.noise_px + (o.noise_px_far - o.noise_px) * t;
}

/// Occlusion judged from the exact left disparity alone: a left pixel whose right-image position x = u - D lies
/// well inside the right-image footprint of a continuous run of nearer left pixels (5 pixels, disparity steps
/// < 0.5 px, all >= D + 1 px) cannot be seen by the right camera.
cv::Mat occludedFromLeft(const cv::Mat& exact)
{
  cv::Mat occluded(exact.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < exact.rows; ++v) {
    const float* d = exact.ptr<float>(v);
    float row_max = 0.0f;
    for (int u = 0; u < exact.cols; ++u)
      row_max = valid(d[u]) ? std::max(row_max, d[u]) : row_max;
    for (int u = 0; u < exact.cols; ++u) {
      if (!valid(d[u]))
        continue;
      const double x = u - d[u];
      // An occluder at column k lands at k - D(k) <= x + 1 in the right image, so k <= x + 1 + max D.
      const int search_end = std::min(exact.cols - 3, static_cast<int>(std::ceil(x + 1.0 + row_max)) + 2);
      for (int k = u + 3; k <= search_end && !occluded.at<std::uint8_t>(v, u); ++k) {
        if (!(d[k] >= d[u] + 1.0f))
          continue;
        bool run = true;
        for (int j = k - 2; j <= k + 2 && run; ++j)
          run = valid(d[j]) && d[j] >= d[u] + 1.0f && (j == k - 2 || std::abs(d[j] - d[j - 1]) < 0.5f);
        if (run && (k - 2) - d[k - 2] <= x - 1.0 && (k + 2) - d[k + 2] >= x + 1.0)
          occluded.at<std::uint8_t>(v, u) = 1;
      }
    }
  }
  return occluded;
}

/// Bilinear sample of an 8-bit image along a row.
double sampleRow(const cv::Mat& image, int v, double x)
{
  const int x0 = static_cast<int>(std::floor(x));
  const double t = x - x0;
  return (1.0 - t) * image.at<std::uint8_t>(v, x0) + t * image.at<std::uint8_t>(v, x0 + 1);
}

bool sameFacadeAround(const cv::Mat& ids, int u, int v, int radius)
{
  const std::uint16_t id = ids.at<std::uint16_t>(v, u);
  for (int dv = -radius; dv <= radius; ++dv)
    for (int du = -radius; du <= radius; ++du) {
      const int uu = u + du, vv = v + dv;
      if (uu < 0 || vv < 0 || uu >= ids.cols || vv >= ids.rows || ids.at<std::uint16_t>(vv, uu) != id)
        return false;
    }
  return true;
}

/// RMS residual of the least-squares plane D = a u + b v + c over the (2r+1)² window at (u, v).
double windowPlaneResidual(const cv::Mat& d, int u, int v, int r)
{
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (int dv = -r; dv <= r; ++dv)
    for (int du = -r; du <= r; ++du) {
      const Eigen::Vector3d x(du, dv, 1.0);
      normal += x * x.transpose();
      rhs += x * d.at<float>(v + dv, u + du);
    }
  const Eigen::Vector3d p = normal.ldlt().solve(rhs);
  double sum = 0.0;
  for (int dv = -r; dv <= r; ++dv)
    for (int du = -r; du <= r; ++du) {
      const double e = d.at<float>(v + dv, u + du) - p.dot(Eigen::Vector3d(du, dv, 1.0));
      sum += e * e;
    }
  return std::sqrt(sum / ((2 * r + 1) * (2 * r + 1)));
}

/// FNV-1a 64 of a Mat's pixel bytes, row by row (independent of the row stride).
std::uint64_t fnv1a(const void* data, std::size_t bytes, std::uint64_t hash = 1469598103934665603ull)
{
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) {
    hash ^= p[i];
    hash *= 1099511628211ull;
  }
  return hash;
}

std::uint64_t matHash(const cv::Mat& m)
{
  std::uint64_t hash = 1469598103934665603ull;
  for (int v = 0; v < m.rows; ++v)
    hash = fnv1a(m.ptr(v), m.cols * m.elemSize(), hash);
  return hash;
}

}  // namespace

TEST(SyntheticScene, SameSeedGivesBitIdenticalOutput)
{
  for (const Generator::Mode mode : {Generator::Mode::Noisy, Generator::Mode::Sgbm}) {
    const auto tweak = [mode](Generator::Options& o) { o.mode = mode; };
    const SyntheticScene a = generate(11, tweak), b = generate(11, tweak);
    EXPECT_TRUE(identical(a.left, b.left));
    EXPECT_TRUE(identical(a.right, b.right));
    EXPECT_TRUE(identical(a.disparity, b.disparity));
    EXPECT_TRUE(identical(a.disparity_exact, b.disparity_exact));
    EXPECT_TRUE(identical(a.building, b.building));
    EXPECT_TRUE(identical(a.facade_ids, b.facade_ids));
    EXPECT_TRUE(sameFacades(a.facades, b.facades));
    EXPECT_EQ(a.ground.coefficients(), b.ground.coefficients());
  }
}

TEST(SyntheticScene, ClassicScenesAreAFrozenReference)
{
  // Hashes of scenes rendered before the street layout, colour and class maps were added (commit eb9f8ec): with
  // the options that existed then, every seed must keep rendering bit for bit the same, so that the results measured
  // on these scenes stay comparable. Mode::Sgbm is pinned only through its images (identical to Noisy's, see
  // SgbmModeMatchesTheRenderedPair): its disparity is StereoMatcher's, which may change on its own.
  struct Reference
  {
    unsigned seed;
    std::function<void(Generator::Options&)> tweak;
    std::uint64_t left, right, disparity, disparity_exact, building, facade_ids, planes;
  };
  const std::vector<Reference> references = {
      {1u, {}, 0x9769b5ffa3cfb411ull, 0x4835e7c98d0c7b3bull, 0x937eec1a498cbc8eull, 0x9cd352468f1eb7bfull,
       0x32bdc07f599b7c02ull, 0xdf711864edd0c95aull, 0x903639e8a67cb0d3ull},
      {7u, {}, 0xb580403bc2305ff3ull, 0xb04c53490666f011ull, 0x1174aad525093855ull, 0xbe4273126008a74eull,
       0xcb56997b06eca15bull, 0x1d1cea1a03b85d03ull, 0x73e778e750b6971dull},
      {23u, {}, 0x3b8118f1b8e541c3ull, 0xcd139d951fa35e62ull, 0x9e2f1dd81abb45d8ull, 0xbf61c0da9929243bull,
       0x1cd0d4dac0289e23ull, 0xc83f9a7b1643cc1bull, 0x43a75af382bd9174ull},
      {5u,
       [](Generator::Options& o) {
         o.width = 250;
         o.height = 156;
       },
       0x0e63cc6a66220ac8ull, 0xced3e7dfbba343c9ull, 0x17c926d8e88f50d0ull, 0xa3daefde6dbfeb53ull,
       0x3049ac1c3d442c53ull, 0xc581bdc1577e10d3ull, 0xf2588fcbc6d8ebd3ull},
      {4u,
       [](Generator::Options& o) {
         o.max_clutter = 0;
         o.dropouts = false;
         o.min_facades = 2;
       },
       0xbcb010618a57b46dull, 0xb7346612c7be0fe5ull, 0x809b5c7c2227241aull, 0xab8cab06a76a2882ull,
       0xefb7d36d674602fbull, 0x245470a24c83afebull, 0x1d98c155331b956cull},
  };
  for (const Reference& r : references) {
    const SyntheticScene s = generate(r.seed, r.tweak);
    std::uint64_t planes = 1469598103934665603ull;
    for (const SyntheticFacade& f : s.facades) {
      const Eigen::Vector3d k = f.disparity_plane.coefficients();
      planes = fnv1a(k.data(), sizeof(double) * 3, planes);
      planes = fnv1a(&f.pixels, sizeof(int), planes);
    }
    EXPECT_EQ(matHash(s.left), r.left) << "seed " << r.seed;
    EXPECT_EQ(matHash(s.right), r.right) << "seed " << r.seed;
    EXPECT_EQ(matHash(s.disparity), r.disparity) << "seed " << r.seed;
    EXPECT_EQ(matHash(s.disparity_exact), r.disparity_exact) << "seed " << r.seed;
    EXPECT_EQ(matHash(s.building), r.building) << "seed " << r.seed;
    EXPECT_EQ(matHash(s.facade_ids), r.facade_ids) << "seed " << r.seed;
    EXPECT_EQ(planes, r.planes) << "seed " << r.seed;
  }
}

TEST(SyntheticScene, DifferentSeedsGiveDifferentScenes)
{
  const SyntheticScene& a = survey(2)[0];
  const SyntheticScene& b = survey(2)[1];
  EXPECT_FALSE(identical(a.left, b.left));
  EXPECT_FALSE(identical(a.right, b.right));
  EXPECT_FALSE(identical(a.disparity, b.disparity));
  EXPECT_FALSE(identical(a.disparity_exact, b.disparity_exact));
  EXPECT_FALSE(sameFacades(a.facades, b.facades));
}

TEST(SyntheticScene, MatsHaveTheDocumentedSizesAndTypes)
{
  const Generator::Options defaults;
  for (const SyntheticScene& s : survey(kPropertySeeds)) {
    for (const cv::Mat* m : {&s.left, &s.right, &s.disparity, &s.disparity_exact, &s.building, &s.facade_ids})
      EXPECT_EQ(m->size(), cv::Size(defaults.width, defaults.height));
    EXPECT_EQ(s.left.type(), CV_8UC1);
    EXPECT_EQ(s.right.type(), CV_8UC1);
    EXPECT_EQ(s.disparity.type(), CV_32FC1);
    EXPECT_EQ(s.disparity_exact.type(), CV_32FC1);
    EXPECT_EQ(s.building.type(), CV_8UC1);
    EXPECT_EQ(s.facade_ids.type(), CV_16UC1);
    EXPECT_EQ(s.calibration.focal_px, defaults.focal_px);
    EXPECT_EQ(s.calibration.baseline_m, defaults.baseline_m);
    EXPECT_EQ(s.calibration.cx_px, defaults.cx_px);
    EXPECT_EQ(s.calibration.cy_px, defaults.cy_px);
    const facade::Plane ground =
        facade::Plane::fromMetric({Eigen::Vector3d::UnitY(), defaults.camera_height_m}, s.calibration);
    EXPECT_LT((s.ground.coefficients() - ground.coefficients()).norm(), 1e-12);
    EXPECT_GE(static_cast<int>(s.facades.size()), defaults.min_facades);
    EXPECT_LE(static_cast<int>(s.facades.size()), defaults.max_facades);
  }
}

TEST(SyntheticScene, FacadeIdsMatchTheBuildingMaskAndThePixelCounts)
{
  for (const SyntheticScene& s : survey(kPropertySeeds)) {
    std::vector<int> counted(s.facades.size() + 1, 0);
    for (int v = 0; v < s.facade_ids.rows; ++v)
      for (int u = 0; u < s.facade_ids.cols; ++u) {
        const std::uint16_t id = s.facade_ids.at<std::uint16_t>(v, u);
        const std::uint8_t mask = s.building.at<std::uint8_t>(v, u);
        ASSERT_TRUE(mask == 0 || mask == 255);
        ASSERT_EQ(mask == 255, id > 0) << "at (" << u << ", " << v << ")";
        ASSERT_LE(id, s.facades.size());
        ++counted[id];
      }
    for (std::size_t i = 0; i < s.facades.size(); ++i) {
      EXPECT_EQ(s.facades[i].id, static_cast<int>(i) + 1);
      EXPECT_EQ(s.facades[i].pixels, counted[i + 1]);
      EXPECT_GT(s.facades[i].pixels, 0);
    }
  }
}

TEST(SyntheticScene, ExactDisparityOnFacadesIsTheFacadePlane)
{
  const Generator::Options defaults;
  for (const SyntheticScene& s : survey(kPropertySeeds)) {
    for (const SyntheticFacade& f : s.facades) {
      EXPECT_NEAR(f.metric.normal.norm(), 1.0, 1e-12);
      EXPECT_GT(f.metric.distance_m, 0.0);
      EXPECT_EQ(f.distance_m, f.metric.distance_m);
      EXPECT_LE(std::abs(f.yaw_deg), 70.0);
      EXPECT_LE(std::abs(f.tilt_deg), defaults.max_tilt_deg);
      const double yaw = f.yaw_deg * kPi / 180.0, tilt = f.tilt_deg * kPi / 180.0;
      const Eigen::Vector3d expected(std::sin(yaw) * std::cos(tilt), std::sin(tilt), std::cos(yaw) * std::cos(tilt));
      EXPECT_LT((f.metric.normal - expected).norm(), 1e-12);
      const facade::Plane plane = facade::Plane::fromMetric(f.metric, s.calibration);
      EXPECT_LT((plane.coefficients() - f.disparity_plane.coefficients()).norm(), 1e-12);
    }
    int checked = 0;
    for (int v = 0; v < s.facade_ids.rows; ++v)
      for (int u = 0; u < s.facade_ids.cols; ++u) {
        const std::uint16_t id = s.facade_ids.at<std::uint16_t>(v, u);
        if (id == 0)
          continue;
        const double d = s.disparity_exact.at<float>(v, u);
        ASSERT_NEAR(d, s.facades[id - 1].disparity_plane.disparityAt(u, v), kExactTolerancePx)
            << "facade " << id << " at (" << u << ", " << v << ")";
        ++checked;
      }
    EXPECT_GT(checked, 0);
  }
}

TEST(SyntheticScene, FacadesStandOnTheGround)
{
  // Below a facade's lowest visible pixel the ground continues without a disparity jump: the base touches it.
  // (Away from the facade's side edges, which a tilt slants, so that the ground beside the facade shows below it.)
  constexpr int kEdgeMarginPx = 2;
  int contacts = 0;
  for (const SyntheticScene& s : survey(kPropertySeeds))
    for (int v = 0; v + 1 < s.facade_ids.rows; ++v)
      for (int u = kEdgeMarginPx; u + kEdgeMarginPx < s.facade_ids.cols; ++u) {
        const std::uint16_t id = s.facade_ids.at<std::uint16_t>(v, u);
        const double below = s.disparity_exact.at<float>(v + 1, u);
        bool interior = id > 0;
        for (int du = -kEdgeMarginPx; du <= kEdgeMarginPx && interior; ++du)
          interior = s.facade_ids.at<std::uint16_t>(v, u + du) == id;
        if (!interior || s.facade_ids.at<std::uint16_t>(v + 1, u) != 0 ||
            !(std::abs(below - s.ground.disparityAt(u, v + 1)) <= kExactTolerancePx))
          continue;
        EXPECT_NEAR(s.disparity_exact.at<float>(v, u), below, 0.3)
            << "facade " << id << " at (" << u << ", " << v << ")";
        ++contacts;
      }
  EXPECT_GT(contacts, 1000);
}

TEST(SyntheticScene, NoisyDisparityIsCloseToExactWhereValid)
{
  const Generator::Options o;
  double sum = 0.0, sum_sq = 0.0, expected_var = 0.0;
  long count = 0;
  for (const SyntheticScene& s : survey(kPropertySeeds))
    for (int v = 0; v < s.disparity.rows; ++v)
      for (int u = 0; u < s.disparity.cols; ++u) {
        const float d = s.disparity.at<float>(v, u);
        if (!valid(d))
          continue;
        const double exact = s.disparity_exact.at<float>(v, u);
        ASSERT_TRUE(valid(static_cast<float>(exact)));
        const double sigma = sigmaPx(o, s.calibration.focalBaseline() / exact);
        const double error = d - exact;
        ASSERT_LT(std::abs(error), 5.0 * sigma + 0.5 * o.quantisation_px) << "at (" << u << ", " << v << ")";
        const double steps = d / o.quantisation_px;
        ASSERT_NEAR(steps, std::round(steps), 1e-3) << "not quantised to " << o.quantisation_px << " px";
        sum += error;
        sum_sq += error * error;
        expected_var += sigma * sigma + o.quantisation_px * o.quantisation_px / 12.0;
        ++count;
      }
  ASSERT_GT(count, 0);
  const double rms = std::sqrt(sum_sq / count), expected_rms = std::sqrt(expected_var / count);
  EXPECT_LT(std::abs(sum / count), 0.01) << "noise is biased";
  EXPECT_NEAR(rms, expected_rms, 0.1 * expected_rms);
}

TEST(SyntheticScene, DropoutFractionIsPlausible)
{
  // An onboard camera loses the sky, a left band, the far range, occlusions and some textureless patches, but
  // keeps most of the near surfaces.
  const Generator::Options o;
  long surface_pixels = 0, surface_dropouts = 0, patch_dropouts = 0;
  for (const SyntheticScene& s : survey(kPropertySeeds)) {
    const cv::Mat occluded = occludedFromLeft(s.disparity_exact);
    int invalid = 0;
    for (int v = 0; v < s.disparity.rows; ++v)
      for (int u = 0; u < s.disparity.cols; ++u) {
        const bool is_valid = valid(s.disparity.at<float>(v, u));
        invalid += is_valid ? 0 : 1;
        if (u < kDefaultBorderPx) {
          EXPECT_FALSE(is_valid) << "left band at (" << u << ", " << v << ")";
        }
        const float exact = s.disparity_exact.at<float>(v, u);
        if (u < kDefaultBorderPx || !valid(exact) || s.calibration.focalBaseline() / exact > o.max_range_m)
          continue;
        ++surface_pixels;
        if (!is_valid) {
          ++surface_dropouts;
          patch_dropouts += occluded.at<std::uint8_t>(v, u) ? 0 : 1;
        }
      }
    const double invalid_fraction = invalid / static_cast<double>(s.disparity.total());
    EXPECT_GT(invalid_fraction, 0.12);
    EXPECT_LT(invalid_fraction, 0.8);
  }
  const double surface_dropout_fraction = surface_dropouts / static_cast<double>(surface_pixels);
  EXPECT_GT(surface_dropout_fraction, 0.005);
  EXPECT_LT(surface_dropout_fraction, 0.2);
  EXPECT_GT(patch_dropouts, 1000) << "no textureless patches were dropped";
}

TEST(SyntheticScene, OccludedPixelsAreInvalid)
{
  long occluded_pixels = 0;
  for (const SyntheticScene& s : survey(kPropertySeeds)) {
    const cv::Mat occluded = occludedFromLeft(s.disparity_exact);
    for (int v = 0; v < s.disparity.rows; ++v)
      for (int u = 0; u < s.disparity.cols; ++u)
        if (occluded.at<std::uint8_t>(v, u)) {
          ++occluded_pixels;
          ASSERT_FALSE(valid(s.disparity.at<float>(v, u))) << "occluded pixel (" << u << ", " << v << ") is valid";
        }
  }
  EXPECT_GT(occluded_pixels, 500) << "the survey should contain occlusions";
}

TEST(SyntheticScene, SkyIsInvalidAndAboveTheHorizon)
{
  int scenes_with_sky = 0;
  for (const SyntheticScene& s : survey(kSurveySeeds)) {
    int sky = 0;
    for (int v = 0; v < s.disparity.rows; ++v)
      for (int u = 0; u < s.disparity.cols; ++u) {
        if (!std::isnan(s.disparity_exact.at<float>(v, u))) {
          ASSERT_GT(s.disparity_exact.at<float>(v, u), 0.0f);
          continue;
        }
        ++sky;
        ASSERT_TRUE(std::isnan(s.disparity.at<float>(v, u)));
        ASSERT_EQ(s.facade_ids.at<std::uint16_t>(v, u), 0);
        ASSERT_LT(v, s.calibration.cy_px) << "sky below the horizon";
      }
    scenes_with_sky += sky > 0 ? 1 : 0;
  }
  // Near facades fill the top of the frame (the camera looks level, ±21° vertically), as in the paper's data.
  EXPECT_GE(scenes_with_sky, static_cast<int>(kSurveySeeds) / 3);
}

TEST(SyntheticScene, SomeScenesHaveTwoFacadesMeetingAtACorner)
{
  // Two facades meet at a corner when their ids touch along many rows with continuous disparity (an occlusion
  // boundary jumps) and their planes differ in angle.
  int corner_scenes = 0;
  for (const SyntheticScene& s : survey(kSurveySeeds)) {
    const int n = static_cast<int>(s.facades.size());
    std::vector<int> creases(static_cast<std::size_t>((n + 1) * (n + 1)), 0);
    for (int v = 0; v < s.facade_ids.rows; ++v)
      for (int u = 0; u + 1 < s.facade_ids.cols; ++u) {
        const int a = s.facade_ids.at<std::uint16_t>(v, u), b = s.facade_ids.at<std::uint16_t>(v, u + 1);
        if (a > 0 && b > 0 && a != b &&
            std::abs(s.disparity_exact.at<float>(v, u) - s.disparity_exact.at<float>(v, u + 1)) < 0.1f)
          ++creases[static_cast<std::size_t>(a * (n + 1) + b)];
      }
    bool corner = false;
    for (int a = 1; a <= n; ++a)
      for (int b = 1; b <= n; ++b) {
        const double angle_deg =
            facade::dihedralAngleDeg(s.facades[a - 1].metric.normal, s.facades[b - 1].metric.normal);
        corner = corner || (creases[static_cast<std::size_t>(a * (n + 1) + b)] >= 20 && angle_deg > 20.0);
      }
    corner_scenes += corner ? 1 : 0;
  }
  EXPECT_GE(corner_scenes, 3);
}

TEST(SyntheticScene, MostScenesHaveALargeFacadeWithin15m)
{
  const Generator::Options o;
  const int min_pixels = static_cast<int>(0.02 * o.width * o.height);
  int near_large = 0, with_far = 0;
  for (const SyntheticScene& s : survey(kSurveySeeds)) {
    bool near = false, far = false;
    for (const SyntheticFacade& f : s.facades) {
      near = near || (f.distance_m <= 15.0 && f.pixels >= min_pixels);
      far = far || f.distance_m > 15.0;
    }
    near_large += near ? 1 : 0;
    with_far += far ? 1 : 0;
  }
  EXPECT_GE(near_large, static_cast<int>(std::ceil(0.8 * kSurveySeeds)));
  EXPECT_GE(with_far, 3) << "some scenes should show facades beyond 15 m";
}

TEST(SyntheticScene, ClutterIsNeitherBuildingNorPlanar)
{
  // Without clutter, whatever is neither sky nor facade is ground.
  const SyntheticScene bare = generate(4, [](Generator::Options& o) { o.max_clutter = 0; });
  for (int v = 0; v < bare.disparity_exact.rows; ++v)
    for (int u = 0; u < bare.disparity_exact.cols; ++u) {
      const float d = bare.disparity_exact.at<float>(v, u);
      if (valid(d) && bare.facade_ids.at<std::uint16_t>(v, u) == 0) {
        ASSERT_NEAR(d, bare.ground.disparityAt(u, v), kExactTolerancePx) << "at (" << u << ", " << v << ")";
      }
    }

  // With clutter, the clutter pixels (neither sky, facade nor ground) are curved in disparity: a 7×7 plane fit
  // leaves residuals where a facade leaves none.
  constexpr int kRadius = 3;
  int scenes_with_clutter = 0;
  std::vector<double> clutter_residuals;
  double facade_residual_max = 0.0;
  for (const SyntheticScene& s : survey(kSurveySeeds)) {
    const auto is_clutter = [&s](int u, int v) {
      const float d = s.disparity_exact.at<float>(v, u);
      return valid(d) && s.facade_ids.at<std::uint16_t>(v, u) == 0 && std::abs(d - s.ground.disparityAt(u, v)) > 1e-3;
    };
    int clutter = 0;
    for (int v = kRadius; v + kRadius < s.disparity_exact.rows; v += 2)
      for (int u = kRadius; u + kRadius < s.disparity_exact.cols; u += 2) {
        if (s.facade_ids.at<std::uint16_t>(v, u) > 0 && sameFacadeAround(s.facade_ids, u, v, kRadius)) {
          facade_residual_max = std::max(facade_residual_max, windowPlaneResidual(s.disparity_exact, u, v, kRadius));
          continue;
        }
        if (!is_clutter(u, v))
          continue;
        ++clutter;
        bool inside = true;
        for (int dv = -kRadius; dv <= kRadius && inside; ++dv)
          for (int du = -kRadius; du <= kRadius && inside; ++du)
            inside = is_clutter(u + du, v + dv);
        if (inside)
          clutter_residuals.push_back(windowPlaneResidual(s.disparity_exact, u, v, kRadius));
      }
    scenes_with_clutter += clutter > 0 ? 1 : 0;
  }
  EXPECT_GE(scenes_with_clutter, static_cast<int>(kSurveySeeds) / 2);
  ASSERT_FALSE(clutter_residuals.empty());
  std::nth_element(clutter_residuals.begin(), clutter_residuals.begin() + clutter_residuals.size() / 2,
                   clutter_residuals.end());
  const double median = clutter_residuals[clutter_residuals.size() / 2];
  EXPECT_LT(facade_residual_max, 2e-5);
  EXPECT_GT(median, 20.0 * facade_residual_max) << "clutter should not be planar";
}

TEST(SyntheticScene, ScaledFrameUsesScaledIntrinsics)
{
  const SyntheticScene small = generate(5);
  const SyntheticScene large = generate(5, [](Generator::Options& o) {
    o.width = 1000;
    o.height = 624;
  });
  const Generator::Options defaults;
  EXPECT_DOUBLE_EQ(large.calibration.focal_px, 2.0 * defaults.focal_px);
  EXPECT_DOUBLE_EQ(large.calibration.cx_px, 2.0 * defaults.cx_px);
  EXPECT_DOUBLE_EQ(large.calibration.cy_px, 2.0 * defaults.cy_px);
  EXPECT_DOUBLE_EQ(large.calibration.baseline_m, defaults.baseline_m);
  for (const cv::Mat* m :
       {&large.left, &large.right, &large.disparity, &large.disparity_exact, &large.building, &large.facade_ids})
    EXPECT_EQ(m->size(), cv::Size(1000, 624));

  // The same seed is the same world: the same facades, seen with four times the pixels.
  ASSERT_EQ(small.facades.size(), large.facades.size());
  for (std::size_t i = 0; i < small.facades.size(); ++i) {
    EXPECT_EQ(small.facades[i].metric.normal, large.facades[i].metric.normal);
    EXPECT_EQ(small.facades[i].metric.distance_m, large.facades[i].metric.distance_m);
    EXPECT_NEAR(large.facades[i].pixels / static_cast<double>(small.facades[i].pixels), 4.0, 0.2);
  }
  for (int v = 0; v < large.facade_ids.rows; ++v)
    for (int u = 0; u < large.facade_ids.cols; ++u) {
      const std::uint16_t id = large.facade_ids.at<std::uint16_t>(v, u);
      if (id > 0) {
        ASSERT_NEAR(large.disparity_exact.at<float>(v, u), large.facades[id - 1].disparity_plane.disparityAt(u, v),
                    kExactTolerancePx);
      }
    }
}

TEST(SyntheticScene, RightImageShowsTheLeftPixelAtItsDisparity)
{
  // Away from occlusions and facade edges, the left intensity at u reappears at u - D in the right image, up to the
  // image noise and interpolation; a wrong shift of 2 px matches clearly worse.
  double error_at_d = 0.0, error_shifted = 0.0;
  long count = 0;
  for (std::size_t k = 0; k < kPropertySeeds; ++k) {
    const SyntheticScene& s = survey(kPropertySeeds)[k];
    const cv::Mat occluded = occludedFromLeft(s.disparity_exact);
    for (int v = 3; v + 3 < s.left.rows; v += 2)
      for (int u = 3; u + 3 < s.left.cols; u += 2) {
        if (s.facade_ids.at<std::uint16_t>(v, u) == 0 || occluded.at<std::uint8_t>(v, u) ||
            !sameFacadeAround(s.facade_ids, u, v, 3))
          continue;
        const double x = u - s.disparity_exact.at<float>(v, u);
        if (x < 3.0 || x + 4.0 >= s.right.cols)
          continue;
        const double left = s.left.at<std::uint8_t>(v, u);
        error_at_d += std::abs(left - sampleRow(s.right, v, x));
        error_shifted += std::abs(left - sampleRow(s.right, v, x + 2.0));
        ++count;
      }
  }
  ASSERT_GT(count, 10000);
  error_at_d /= count;
  error_shifted /= count;
  EXPECT_LT(error_at_d, 4.0);
  EXPECT_GT(error_shifted, 1.5 * error_at_d);
}

TEST(SyntheticScene, SgbmModeMatchesTheRenderedPair)
{
  const unsigned seed = 14;
  const SyntheticScene noisy = generate(seed);
  const SyntheticScene sgbm = generate(seed, [](Generator::Options& o) { o.mode = Generator::Mode::Sgbm; });
  // Everything but the disparity is the same scene.
  EXPECT_TRUE(identical(noisy.left, sgbm.left));
  EXPECT_TRUE(identical(noisy.right, sgbm.right));
  EXPECT_TRUE(identical(noisy.disparity_exact, sgbm.disparity_exact));
  EXPECT_TRUE(identical(noisy.facade_ids, sgbm.facade_ids));
  EXPECT_TRUE(sameFacades(noisy.facades, sgbm.facades));
  ASSERT_EQ(sgbm.disparity.type(), CV_32FC1);

  long facade_pixels = 0, matched = 0, accurate = 0;
  for (int v = 0; v < sgbm.disparity.rows; ++v)
    for (int u = kDefaultBorderPx; u < sgbm.disparity.cols; ++u) {
      if (sgbm.facade_ids.at<std::uint16_t>(v, u) == 0)
        continue;
      ++facade_pixels;
      const float d = sgbm.disparity.at<float>(v, u);
      if (!valid(d))
        continue;
      ++matched;
      accurate += std::abs(d - sgbm.disparity_exact.at<float>(v, u)) < 1.0f ? 1 : 0;
    }
  ASSERT_GT(facade_pixels, 0);
  EXPECT_GT(matched, 0.5 * facade_pixels) << "StereoSGBM should match most of the textured facades";
  EXPECT_GT(accurate, 0.8 * matched) << "StereoSGBM disparity should agree with the rendered geometry";
}

TEST(SyntheticScene, NoiseAndDropoutsCanBeSwitchedOff)
{
  const SyntheticScene exact = generate(6, [](Generator::Options& o) {
    o.noise_px = 0.0;
    o.noise_px_far = 0.0;
    o.quantisation_px = 0.0;
    o.dropouts = false;
  });
  EXPECT_TRUE(identical(exact.disparity, exact.disparity_exact));

  // Dropouts off: only the sky (and noise pushing a far disparity to <= 0) is invalid.
  const SyntheticScene noisy = generate(6, [](Generator::Options& o) { o.dropouts = false; });
  const Generator::Options o;
  for (int v = 0; v < noisy.disparity.rows; ++v)
    for (int u = 0; u < noisy.disparity.cols; ++u) {
      const float exact_d = noisy.disparity_exact.at<float>(v, u);
      if (valid(exact_d) && exact_d > 5.0 * o.noise_px_far + o.quantisation_px) {
        ASSERT_TRUE(valid(noisy.disparity.at<float>(v, u))) << "at (" << u << ", " << v << ")";
      }
    }
  // The layout and images do not depend on the disparity model.
  const SyntheticScene& with_dropouts = survey(6)[5];
  EXPECT_TRUE(identical(noisy.left, with_dropouts.left));
  EXPECT_TRUE(identical(noisy.disparity_exact, with_dropouts.disparity_exact));
}

TEST(SyntheticScene, InvalidOptionsThrow)
{
  const std::vector<std::function<void(Generator::Options&)>> bad = {
      [](Generator::Options& o) { o.width = 0; },
      [](Generator::Options& o) { o.height = -5; },
      [](Generator::Options& o) { o.focal_px = 0.0; },
      [](Generator::Options& o) { o.baseline_m = -0.1; },
      [](Generator::Options& o) { o.camera_height_m = 0.0; },
      [](Generator::Options& o) {
        o.min_facades = 3;
        o.max_facades = 2;
      },
      [](Generator::Options& o) { o.min_facades = -1; },
      [](Generator::Options& o) {
        o.min_distance_m = 30.0;
        o.max_distance_m = 10.0;
      },
      [](Generator::Options& o) { o.max_tilt_deg = -1.0; },
      [](Generator::Options& o) { o.max_clutter = -1; },
      [](Generator::Options& o) { o.noise_px = -0.1; },
      [](Generator::Options& o) { o.max_range_m = 0.0; },
      [](Generator::Options& o) { o.invalid_left_border_px = -2; },
      [](Generator::Options& o) { o.cx_px = std::nan(""); },
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    Generator::Options options;
    bad[i](options);
    EXPECT_THROW(Generator(options).generate(), facade::InputError) << "case " << i;
  }
}

TEST(SyntheticScene, SceneWithoutFacadesIsValid)
{
  const SyntheticScene s = generate(2, [](Generator::Options& o) {
    o.min_facades = 0;
    o.max_facades = 0;
  });
  EXPECT_TRUE(s.facades.empty());
  EXPECT_EQ(cv::countNonZero(s.building), 0);
  EXPECT_EQ(cv::countNonZero(s.facade_ids), 0);
}

// ---- the street layout ----------------------------------------------------------------------------------------------

namespace {

constexpr unsigned kStreetSeeds = 8;  // seeds 1..8 of the street layout at 500×312: the properties every street has

Generator::Options streetOptions(unsigned seed, int width = 500, int height = 312)
{
  Generator::Options o = Generator::Options::street();
  o.seed = seed;
  o.width = width;
  o.height = height;
  o.color = true;
  return o;
}

/// Street seeds 1..count at 500×312 with colour, each generated once per test process.
std::vector<std::reference_wrapper<const SyntheticScene>> streetSurvey(unsigned count)
{
  static std::deque<SyntheticScene> scenes;
  while (scenes.size() < count)
    scenes.push_back(Generator(streetOptions(static_cast<unsigned>(scenes.size()) + 1)).generate());
  return {scenes.begin(), scenes.begin() + count};
}

constexpr std::uint8_t kBuildingClass = 11, kSkyClass = 23, kRoadClass = 7, kVegetationClass = 21;

/// cv::cvtColor(BGR2GRAY) of an 8-bit image, written out (this test links no imgproc): OpenCV 4's fixed-point
/// Y = 0.299 R + 0.587 G + 0.114 B with 15-bit coefficients 9798, 19235, 3735, rounded.
cv::Mat bgrToGray(const cv::Mat& bgr)
{
  cv::Mat gray(bgr.size(), CV_8UC1);
  for (int v = 0; v < bgr.rows; ++v)
    for (int u = 0; u < bgr.cols; ++u) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(v, u);
      gray.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>((p[0] * 3735 + p[1] * 19235 + p[2] * 9798 + 16384) >> 15);
    }
  return gray;
}

bool isCityscapesId(std::uint8_t id)
{
  for (const int known : {7, 8, 11, 17, 19, 20, 21, 22, 23, 24, 25, 26, 27, 33})
    if (id == known)
      return true;
  return false;
}

/// Residuals of a 7×7 plane fit at every sampled window whose pixels all satisfy \p inside.
template <typename Inside>
std::vector<double> windowResiduals(const SyntheticScene& s, const Inside& inside)
{
  constexpr int kRadius = 3;
  std::vector<double> residuals;
  for (int v = kRadius; v + kRadius < s.disparity_exact.rows; v += 2)
    for (int u = kRadius; u + kRadius < s.disparity_exact.cols; u += 2) {
      bool all = true;
      for (int dv = -kRadius; dv <= kRadius && all; ++dv)
        for (int du = -kRadius; du <= kRadius && all; ++du)
          all = inside(u + du, v + dv) && valid(s.disparity_exact.at<float>(v + dv, u + du));
      if (all)
        residuals.push_back(windowPlaneResidual(s.disparity_exact, u, v, kRadius));
    }
  return residuals;
}

double median(std::vector<double> values)
{
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

}  // namespace

TEST(SyntheticStreet, PresetIsAKittiLikeCamera)
{
  const SyntheticScene s = Generator(streetOptions(3, 1242, 375)).generate();
  EXPECT_EQ(s.left.size(), cv::Size(1242, 375));
  EXPECT_DOUBLE_EQ(s.calibration.focal_px, 721.5377);
  EXPECT_DOUBLE_EQ(s.calibration.cx_px, 609.5593);
  EXPECT_DOUBLE_EQ(s.calibration.cy_px, 172.854);
  EXPECT_DOUBLE_EQ(s.calibration.baseline_m, 0.54);
  // The camera stands 1.5-1.8 m above the road, level to within the preset's 1.5° of pitch and roll (and 4° of yaw).
  const facade::MetricPlane ground = s.ground.metric(s.calibration);
  EXPECT_GE(ground.distance_m, 1.5);
  EXPECT_LE(ground.distance_m, 1.8);
  EXPECT_GT(ground.normal.y(), std::cos(2.2 * kPi / 180.0));
  // The 500×312 variant is the same world through a camera with f and cx scaled by 500/1242, cy by 312/375.
  const SyntheticScene small = streetSurvey(3)[2];
  EXPECT_NEAR(small.calibration.focal_px, 721.5377 * 500.0 / 1242.0, 1e-9);
  EXPECT_NEAR(small.calibration.cy_px, 172.854 * 312.0 / 375.0, 1e-9);
  EXPECT_LT((small.ground.metric(small.calibration).normal - ground.normal).norm(), 1e-12);
}

TEST(SyntheticStreet, SameSeedGivesBitIdenticalOutput)
{
  const SyntheticScene a = Generator(streetOptions(5)).generate(), b = Generator(streetOptions(5)).generate();
  EXPECT_TRUE(identical(a.left_color, b.left_color));
  EXPECT_TRUE(identical(a.right_color, b.right_color));
  EXPECT_TRUE(identical(a.disparity, b.disparity));
  EXPECT_TRUE(identical(a.disparity_exact, b.disparity_exact));
  EXPECT_TRUE(identical(a.classes, b.classes));
  EXPECT_TRUE(identical(a.facade_ids, b.facade_ids));
  EXPECT_TRUE(sameFacades(a.facades, b.facades));
  EXPECT_FALSE(identical(a.left_color, streetSurvey(4)[3].get().left_color));
}

TEST(SyntheticStreet, GrayIsTheColourImageConvertedToGray)
{
  for (const SyntheticScene& s : streetSurvey(kStreetSeeds)) {
    ASSERT_EQ(s.left_color.type(), CV_8UC3);
    ASSERT_EQ(s.right_color.type(), CV_8UC3);
    EXPECT_TRUE(identical(bgrToGray(s.left_color), s.left));
    EXPECT_TRUE(identical(bgrToGray(s.right_color), s.right));
  }
  // Colour off: the same gray images, no colour ones.
  Generator::Options o = streetOptions(1);
  o.color = false;
  const SyntheticScene gray_only = Generator(o).generate();
  EXPECT_TRUE(gray_only.left_color.empty());
  EXPECT_TRUE(identical(gray_only.left, streetSurvey(1)[0].get().left));
  // The classic layout is gray: its colour images are three equal channels of it.
  const SyntheticScene classic = generate(3, [](Generator::Options& c) { c.color = true; });
  std::vector<cv::Mat> channels;
  cv::split(classic.left_color, channels);
  for (const cv::Mat& channel : channels)
    EXPECT_TRUE(identical(channel, survey(3)[2].get().left));
}

TEST(SyntheticStreet, ClassMapIsConsistentWithTheTruth)
{
  const auto check = [](const SyntheticScene& s) {
    ASSERT_EQ(s.classes.type(), CV_8UC1);
    ASSERT_EQ(s.classes.size(), s.left.size());
    for (int v = 0; v < s.classes.rows; ++v)
      for (int u = 0; u < s.classes.cols; ++u) {
        const std::uint8_t c = s.classes.at<std::uint8_t>(v, u);
        ASSERT_TRUE(isCityscapesId(c)) << int(c) << " at (" << u << ", " << v << ")";
        if (s.building.at<std::uint8_t>(v, u)) {
          ASSERT_EQ(c, kBuildingClass) << "at (" << u << ", " << v << ")";
        }
        // Sky has no exact disparity, and nothing else lacks one.
        ASSERT_EQ(c == kSkyClass, std::isnan(s.disparity_exact.at<float>(v, u))) << "at (" << u << ", " << v << ")";
        if (s.clutter.at<std::uint8_t>(v, u)) {
          ASSERT_TRUE(c != kBuildingClass && c != kRoadClass && c != kSkyClass) << "at (" << u << ", " << v << ")";
        }
      }
  };
  for (const SyntheticScene& s : streetSurvey(kStreetSeeds))
    check(s);
  for (const SyntheticScene& s : survey(kPropertySeeds)) {
    check(s);
    // The classic layout: facades are building, clutter vegetation, car or person, the rest road or sky.
    for (int v = 0; v < s.classes.rows; ++v)
      for (int u = 0; u < s.classes.cols; ++u) {
        const std::uint8_t c = s.classes.at<std::uint8_t>(v, u);
        ASSERT_EQ(c == kBuildingClass, s.building.at<std::uint8_t>(v, u) == 255);
        ASSERT_EQ(c == 21 || c == 24 || c == 26, s.clutter.at<std::uint8_t>(v, u) == 255);
      }
  }
}

TEST(SyntheticStreet, FacadesArePlanarWithExactPlanesAndCounts)
{
  int checked = 0;
  for (const SyntheticScene& s : streetSurvey(kStreetSeeds)) {
    std::vector<int> counted(s.facades.size() + 1, 0);
    for (int v = 0; v < s.facade_ids.rows; ++v)
      for (int u = 0; u < s.facade_ids.cols; ++u) {
        const std::uint16_t id = s.facade_ids.at<std::uint16_t>(v, u);
        ASSERT_EQ(s.building.at<std::uint8_t>(v, u) == 255, id > 0);
        ASSERT_LE(id, s.facades.size());
        ++counted[id];
        if (id == 0)
          continue;
        ASSERT_NEAR(s.disparity_exact.at<float>(v, u), s.facades[id - 1].disparity_plane.disparityAt(u, v),
                    kExactTolerancePx)
            << "facade " << id << " at (" << u << ", " << v << ")";
        ++checked;
      }
    for (std::size_t i = 0; i < s.facades.size(); ++i) {
      const SyntheticFacade& f = s.facades[i];
      EXPECT_EQ(f.id, static_cast<int>(i) + 1);
      EXPECT_EQ(f.pixels, counted[i + 1]);
      EXPECT_GT(f.distance_m, 0.0);
      const double yaw = f.yaw_deg * kPi / 180.0, tilt = f.tilt_deg * kPi / 180.0;
      const Eigen::Vector3d expected(std::sin(yaw) * std::cos(tilt), std::sin(tilt), std::cos(yaw) * std::cos(tilt));
      EXPECT_LT((f.metric.normal - expected).norm(), 1e-9);
      EXPECT_LE(std::abs(f.tilt_deg), 2.2) << "walls are vertical; the camera rolls and pitches by at most 1.5°";
      EXPECT_LT((facade::Plane::fromMetric(f.metric, s.calibration).coefficients() -
                 f.disparity_plane.coefficients())
                    .norm(),
                1e-12);
    }
  }
  EXPECT_GT(checked, 10000);
}

TEST(SyntheticStreet, RoadIsTheGroundPlane)
{
  long road = 0;
  for (const SyntheticScene& s : streetSurvey(kStreetSeeds))
    for (int v = 0; v < s.classes.rows; ++v)
      for (int u = 0; u < s.classes.cols; ++u)
        if (s.classes.at<std::uint8_t>(v, u) == kRoadClass && s.clutter.at<std::uint8_t>(v, u) == 0) {
          ASSERT_NEAR(s.disparity_exact.at<float>(v, u), s.ground.disparityAt(u, v), 1e-3)
              << "at (" << u << ", " << v << ")";
          ++road;
        }
  EXPECT_GT(road, 100000);
}

TEST(SyntheticStreet, MostFacadePixelsAreSeenAtGrazingAngles)
{
  // In a street the walls run along the view: their normals are nearly perpendicular to the optical axis. In the
  // classic scenes every facade faces the camera within 70°.
  long grazing = 0, facade_pixels = 0;
  for (const SyntheticScene& s : streetSurvey(kStreetSeeds))
    for (const SyntheticFacade& f : s.facades) {
      facade_pixels += f.pixels;
      grazing += std::abs(f.yaw_deg) > 60.0 ? f.pixels : 0;
    }
  ASSERT_GT(facade_pixels, 0);
  EXPECT_GT(grazing, 0.5 * facade_pixels);
}

TEST(SyntheticStreet, VegetationDisparityIsRaggedAndNotPlanar)
{
  // Leaf clumps with holes: a 7×7 plane fit of the exact disparity leaves large residuals on vegetation (median),
  // where a facade leaves none.
  std::vector<double> vegetation, facades;
  for (const SyntheticScene& s : streetSurvey(kStreetSeeds)) {
    const std::vector<double> veg = windowResiduals(
        s, [&s](int u, int v) { return s.classes.at<std::uint8_t>(v, u) == kVegetationClass; });
    vegetation.insert(vegetation.end(), veg.begin(), veg.end());
    for (int v = 3; v + 3 < s.facade_ids.rows; v += 2)
      for (int u = 3; u + 3 < s.facade_ids.cols; u += 2)
        if (s.facade_ids.at<std::uint16_t>(v, u) > 0 && sameFacadeAround(s.facade_ids, u, v, 3))
          facades.push_back(windowPlaneResidual(s.disparity_exact, u, v, 3));
  }
  ASSERT_GT(vegetation.size(), 200u);
  ASSERT_GT(facades.size(), 200u);
  const double facade_max = *std::max_element(facades.begin(), facades.end());
  EXPECT_LT(facade_max, 1e-4);
  EXPECT_GT(median(vegetation), 0.05) << "vegetation disparity should be ragged (px)";
  EXPECT_GT(median(vegetation), 100.0 * facade_max);
}

TEST(SyntheticStreet, StreetsHaveTheRealMixOfClasses)
{
  // Over the seeds: road, sidewalk, building, vegetation, sky, cars, poles and signs all appear; some streets show
  // few or no buildings.
  std::vector<long> count(256, 0);
  int few_buildings = 0;
  long total = 0;
  for (const SyntheticScene& s : streetSurvey(kStreetSeeds)) {
    for (int v = 0; v < s.classes.rows; ++v)
      for (int u = 0; u < s.classes.cols; ++u)
        ++count[s.classes.at<std::uint8_t>(v, u)];
    total += static_cast<long>(s.classes.total());
    few_buildings += cv::countNonZero(s.building) < 0.05 * s.building.total() ? 1 : 0;
  }
  for (const int id : {7, 8, 11, 17, 20, 21, 23, 26})
    EXPECT_GT(count[static_cast<std::size_t>(id)], total / 1000) << "class " << id;
  EXPECT_GT(count[kRoadClass], total / 8);
  EXPECT_GE(few_buildings, 1);
}

TEST(SyntheticStreet, NoisySkyGetsWrongDisparityInBlobsWhenAsked)
{
  const int border = facade::StereoMatcher::Options().num_disparities > 0
                         ? facade::StereoMatcher::Options().num_disparities
                         : 64;  // 500 px: the matcher's default band
  for (const double fraction : {0.0, 0.4}) {
    Generator::Options o = streetOptions(2);
    o.sky_disparity_fraction = fraction;
    const SyntheticScene s = Generator(o).generate();
    long sky = 0, with_disparity = 0, blob_neighbours = 0;
    for (int v = 0; v < s.classes.rows; ++v)
      for (int u = border; u + 1 < s.classes.cols; ++u) {
        if (s.classes.at<std::uint8_t>(v, u) != kSkyClass)
          continue;
        ++sky;
        if (!valid(s.disparity.at<float>(v, u)))
          continue;
        ++with_disparity;
        blob_neighbours += valid(s.disparity.at<float>(v, u + 1)) ? 1 : 0;
      }
    ASSERT_GT(sky, 1000);
    if (fraction == 0.0) {
      EXPECT_EQ(with_disparity, 0);
    } else {
      EXPECT_NEAR(with_disparity / static_cast<double>(sky), fraction, 0.05);
      EXPECT_GT(blob_neighbours, 0.9 * with_disparity) << "wrong sky disparity comes in blobs, not salt and pepper";
    }
    // The images and the rest of the disparity do not depend on it.
    EXPECT_TRUE(identical(s.left, streetSurvey(2)[1].get().left));
  }
}

TEST(SyntheticStreet, SgbmModeMatchesTheRenderedPair)
{
  // StereoSGBM on the street pair: near the truth on most textured facade pixels, and (as on real streets) it
  // returns values on much of the textureless sky.
  Generator::Options o = streetOptions(1);
  o.mode = Generator::Mode::Sgbm;
  const SyntheticScene s = Generator(o).generate();
  const SyntheticScene& noisy = streetSurvey(1)[0];
  EXPECT_TRUE(identical(s.left, noisy.left));
  EXPECT_TRUE(identical(s.disparity_exact, noisy.disparity_exact));
  long road = 0, road_accurate = 0;
  for (int v = 0; v < s.disparity.rows; ++v)
    for (int u = kDefaultBorderPx; u < s.disparity.cols; ++u) {
      const float d = s.disparity.at<float>(v, u);
      if (s.classes.at<std::uint8_t>(v, u) == kRoadClass && valid(d)) {
        ++road;
        road_accurate += std::abs(d - s.disparity_exact.at<float>(v, u)) < 1.0f ? 1 : 0;
      }
    }
  ASSERT_GT(road, 1000);
  EXPECT_GT(road_accurate, 0.7 * road);
}

TEST(SyntheticStreet, InvalidNewOptionsThrow)
{
  const std::vector<std::function<void(Generator::Options&)>> bad = {
      [](Generator::Options& o) { o.sky_disparity_fraction = 1.5; },
      [](Generator::Options& o) { o.sky_disparity_fraction = -0.1; },
      [](Generator::Options& o) { o.max_camera_pitch_deg = 20.0; },
      [](Generator::Options& o) { o.max_camera_roll_deg = -1.0; },
      [](Generator::Options& o) { o.camera_height_jitter_m = 2.0; },
      [](Generator::Options& o) { o.reference_width_px = 0.0; },
      [](Generator::Options& o) { o.reference_height_px = std::nan(""); },
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    Generator::Options options = Generator::Options::street();
    bad[i](options);
    EXPECT_THROW(Generator(options).generate(), facade::InputError) << "case " << i;
  }
}
