#pragma once
// Internal to the library: what the classic and the street scene renderers share (random numbers, procedural
// noise, the per-view buffers and the simulated stereo camera). Not installed.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "facade/calibration.h"
#include "facade/synthetic_scene.h"

namespace facade {
namespace synthetic {

using Vec3 = Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kInvalidDisparity = std::numeric_limits<float>::quiet_NaN();

// ---- random numbers (portable: no std distributions, whose output differs between standard libraries) ----------
class Random
{
public:
  Random(unsigned seed, std::uint32_t stream)
  {
    std::seed_seq sequence{static_cast<std::uint32_t>(seed), stream};
    engine_.seed(sequence);
  }

  double uniform()
  {
    const std::uint64_t high = engine_() >> 5;
    const std::uint64_t low = engine_() >> 6;
    return (static_cast<double>(high) * 67108864.0 + static_cast<double>(low)) / 9007199254740992.0;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int uniformInt(int lo, int hi) { return std::min(hi, lo + static_cast<int>(uniform() * (hi - lo + 1))); }
  bool chance(double probability) { return uniform() < probability; }
  std::uint32_t bits() { return static_cast<std::uint32_t>(engine_()); }

  /// Standard normal by Marsaglia's polar method (no trigonometry: the image noise draws millions).
  double normal()
  {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double x, y, r2;
    do {
      x = 2.0 * uniform() - 1.0;
      y = 2.0 * uniform() - 1.0;
      r2 = x * x + y * y;
    } while (r2 >= 1.0 || r2 == 0.0);
    const double scale = std::sqrt(-2.0 * std::log(r2) / r2);
    spare_ = y * scale;
    has_spare_ = true;
    return x * scale;
  }

private:
  std::mt19937 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Independent streams, so that e.g. the noise model never changes the layout.
enum Stream : std::uint32_t
{
  kLayoutStream = 1,
  kLeftImageNoiseStream = 2,
  kRightImageNoiseStream = 3,
  kDisparityNoiseStream = 4,
  kSkyDisparityStream = 5,  // the wrong sky disparity of Options::sky_disparity_fraction
  kStreetLayoutStream = 6   // the street layout draws from its own stream: it shares no draw with the classic one
};

// ---- procedural texture ------------------------------------------------------------------------------------------
inline std::uint32_t hashCell(std::int64_t x, std::int64_t y, std::int64_t z, std::uint32_t salt)
{
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^
                    static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ull ^ (static_cast<std::uint64_t>(salt) << 17);
  h ^= h >> 31;
  h *= 0xD6E8FEB86659FD93ull;
  h ^= h >> 32;
  return static_cast<std::uint32_t>(h);
}

inline double cellValue(std::int64_t x, std::int64_t y, std::int64_t z, std::uint32_t salt)
{
  return hashCell(x, y, z, salt) * (1.0 / 4294967296.0);
}

inline double smooth(double t)
{
  return t * t * (3.0 - 2.0 * t);
}

/// Value noise in [0, 1) with unit wavelength.
inline double valueNoise2(double x, double y, std::uint32_t salt)
{
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double tx = smooth(x - fx), ty = smooth(y - fy);
  const double v00 = cellValue(ix, iy, 0, salt), v10 = cellValue(ix + 1, iy, 0, salt);
  const double v01 = cellValue(ix, iy + 1, 0, salt), v11 = cellValue(ix + 1, iy + 1, 0, salt);
  return (v00 + (v10 - v00) * tx) + ((v01 + (v11 - v01) * tx) - (v00 + (v10 - v00) * tx)) * ty;
}

inline double valueNoise3(const Vec3& p, std::uint32_t salt)
{
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy), iz = static_cast<std::int64_t>(fz);
  const double tx = smooth(p.x() - fx), ty = smooth(p.y() - fy), tz = smooth(p.z() - fz);
  double layer[2];
  for (int k = 0; k < 2; ++k) {
    const double v00 = cellValue(ix, iy, iz + k, salt), v10 = cellValue(ix + 1, iy, iz + k, salt);
    const double v01 = cellValue(ix, iy + 1, iz + k, salt), v11 = cellValue(ix + 1, iy + 1, iz + k, salt);
    const double a = v00 + (v10 - v00) * tx, b = v01 + (v11 - v01) * tx;
    layer[k] = a + (b - a) * ty;
  }
  return layer[0] + (layer[1] - layer[0]) * tz;
}

/// Weight of a feature of \p wavelength_m seen through a pixel footprint of \p footprint_m: fades out what the pixel
/// cannot resolve, so distant texture is smooth instead of aliased (and the same in both views).
inline double resolvable(double wavelength_m, double footprint_m)
{
  return std::clamp((wavelength_m / footprint_m - 1.0) * 0.5, 0.0, 1.0);
}

/// One octave of zero-mean noise per (wavelength, amplitude) pair, band-limited to the footprint.
struct Octave
{
  double wavelength_m;
  double amplitude;
};

template <std::size_t N>
inline double fbm2(double x, double y, const Octave (&octaves)[N], double footprint_m, std::uint32_t salt)
{
  double sum = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    const double w = resolvable(octaves[i].wavelength_m, footprint_m);
    if (w > 0.0)
      sum += w * octaves[i].amplitude *
             (2.0 * valueNoise2(x / octaves[i].wavelength_m, y / octaves[i].wavelength_m, salt + 101u * i) - 1.0);
  }
  return sum;
}

template <std::size_t N>
inline double fbm3(const Vec3& p, const Octave (&octaves)[N], double footprint_m, std::uint32_t salt)
{
  double sum = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    const double w = resolvable(octaves[i].wavelength_m, footprint_m);
    if (w > 0.0)
      sum += w * octaves[i].amplitude * (2.0 * valueNoise3(p / octaves[i].wavelength_m, salt + 101u * i) - 1.0);
  }
  return sum;
}

/// Fraction of [x - width/2, x + width/2] covered by the pulses [k·period, k·period + duty): the box-filtered pulse
/// train, exact for any filter width.
inline double filteredPulse(double x, double period, double duty, double filter_width)
{
  const auto integral = [&](double t) {
    const double cell = std::floor(t / period);
    return cell * duty + std::min(t - cell * period, duty);
  };
  if (filter_width < 1e-9) {
    const double r = x - std::floor(x / period) * period;
    return r < duty ? 1.0 : 0.0;
  }
  return (integral(x + 0.5 * filter_width) - integral(x - 0.5 * filter_width)) / filter_width;
}

// ---- signed distance fields ----------------------------------------------------------------------------------------
// The outward unit normal of a signed distance field at p, by central differences kNormalEpsilonM apart.
constexpr double kNormalEpsilonM = 1e-3;

template <typename Distance>
Vec3 distanceGradient(const Vec3& p, const Distance& distance)
{
  Vec3 g;
  for (int i = 0; i < 3; ++i) {
    Vec3 e = Vec3::Zero();
    e[i] = kNormalEpsilonM;
    g[i] = distance(p + e) - distance(p - e);
  }
  return g.normalized();
}

// ---- frame and per-view buffers ----------------------------------------------------------------------------------
struct FrameGeometry
{
  StereoCalibration calibration;
  int width;
  int height;
};

struct View
{
  std::vector<double> depth;  // Z, +inf for sky
  std::vector<std::int32_t> surface;
  std::vector<std::uint8_t> blank;  // on a low-texture patch
  std::vector<float> gray;          // noise-free intensity
};

// ---- simulated stereo camera (synthetic_camera.cpp) --------------------------------------------------------------

/// The output frame of the options: f and cx scaled by width / reference_width_px, cy by height /
/// reference_height_px, B as given.
FrameGeometry outputFrame(const SyntheticSceneGenerator::Options& o);

/// StereoMatcher's default num_disparities for the width (width / 8 rounded up to 16, at least 64): the columns a
/// matcher leaves without a match.
int defaultBorderPx(int width);

/// Mode::Noisy: what an onboard stereo camera reports from the two views' z-buffers: noise growing with depth,
/// quantisation, and its dropouts (Options::dropouts). Sky (infinite depth) is invalid.
cv::Mat simulateCamera(const View& left, const View& right, const FrameGeometry& frame,
                       const SyntheticSceneGenerator::Options& opt, Random& rng);

/// Options::sky_disparity_fraction: gives about that share of the sky pixels (depth +inf in \p left) a wrong,
/// noisy disparity, in blobs, as a matcher returns on textureless sky. Draws only from \p rng.
void addSkyDisparity(const View& left, const FrameGeometry& frame, const SyntheticSceneGenerator::Options& opt,
                     Random& rng, cv::Mat& disparity);

// ---- Cityscapes label ids of SyntheticScene::classes ------------------------------------------------------------
enum CityscapesId : std::uint8_t
{
  kUnlabelled = 0,
  kRoad = 7,
  kSidewalk = 8,
  kBuilding = 11,
  kWall = 12,
  kFence = 13,
  kPole = 17,
  kTrafficLight = 19,
  kTrafficSign = 20,
  kVegetation = 21,
  kTerrain = 22,
  kSky = 23,
  kPerson = 24,
  kRider = 25,
  kCar = 26,
  kTruck = 27,
  kBicycle = 33
};

}  // namespace synthetic
}  // namespace facade
