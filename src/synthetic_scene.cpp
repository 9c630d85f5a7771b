#include "facade/synthetic_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "facade/errors.h"
#include "facade/stereo.h"
#include "synthetic_common.h"
#include "synthetic_street.h"

namespace facade {
namespace {

using namespace synthetic;  // the renderers' shared toolkit (synthetic_common.h)
using Options = SyntheticSceneGenerator::Options;

// ---- frame -------------------------------------------------------------------------------------------------------
constexpr int kMinFramePx = 16;
constexpr int kMaxFramePx = 16384;
constexpr int kMaxFacadesLimit = 16;
constexpr double kMaxCameraTiltDeg = 10.0;  // street camera pitch / roll: beyond this it is no longer "level"

// ---- layout ------------------------------------------------------------------------------------------------------
constexpr double kMaxSingleYawDeg = 60.0;      // yaw of a lone facade
constexpr double kMaxCornerYawDeg = 70.0;      // faces of a corner building: never closer to edge-on than this
constexpr double kMaxViewIncidenceDeg = 72.0;  // between a facade's normal and the view ray to its anchor
constexpr double kMinFacadeWidthM = 6.0;
constexpr double kMaxFacadeWidthM = 30.0;
constexpr double kMinFacadeHeightM = 6.0;
constexpr double kMaxFacadeHeightM = 25.0;
constexpr double kFacadeHeightSkew = 2.0;          // height = min + (max - min) u^skew: mostly low-rise, median 10.8 m
constexpr double kMinVisibleWidthM = 3.0;          // after cutting a facade at kMinFaceDepthM
constexpr double kMinFaceDepthM = 2.5;             // no facade comes nearer than this depth at its base
constexpr double kMinPlaneDistanceFraction = 0.5;  // of min_distance_m: steep side walls may come nearer
constexpr double kNearRangeM = 14.0;               // the primary building is this near with kNearPrimaryProbability
constexpr double kNearPrimaryProbability = 0.9;
constexpr double kPrimaryColumnMin = 0.15;  // primary anchor column, as a fraction of the width
constexpr double kPrimaryColumnMax = 0.85;
constexpr double kOtherColumnMin = 0.05;
constexpr double kOtherColumnMax = 0.95;
constexpr double kCornerProbability = 0.5;  // a building with two faces sharing an edge, when 2+ facades remain
constexpr double kConvexCornerProbability = 0.6;
constexpr double kMinConvexDihedralDeg = 75.0;  // outside corner of a building
constexpr double kMaxConvexDihedralDeg = 105.0;
constexpr double kMinConcaveDihedralDeg = 50.0;  // inside corner (two buildings meeting, an L-shaped block)
constexpr double kMaxConcaveDihedralDeg = 110.0;
constexpr double kCornerOverlapM = 2.0;      // faces run past the shared edge; the other face's plane cuts them
constexpr double kBuildingClearanceM = 1.0;  // between base lines of different buildings
constexpr int kMaxPlacementAttempts = 40;
constexpr int kMaxLayoutAttempts = 16;
constexpr int kCoarseGridCols = 63;  // visibility check of a layout, independent of the frame size
constexpr int kCoarseGridRows = 39;
constexpr int kMinCoarseSamples = 5;  // ≈ 0.2 % of the frame: each facade must show at least this much

// ---- clutter -----------------------------------------------------------------------------------------------------
constexpr double kTreeProbability = 0.35;
constexpr double kCarProbability = 0.4;           // the rest are people
constexpr double kClutterMaxRangeFraction = 0.8;  // of max_distance_m, when no facade is behind
constexpr double kClutterFacadeClearanceM = 0.5;
constexpr double kClutterSpacingM = 0.3;
constexpr double kTreeMinRangeM = 7.0;
constexpr double kCarMinRangeM = 5.0;
constexpr double kPersonMinRangeM = 3.5;
constexpr double kClutterColumnMin = 0.02;
constexpr double kClutterColumnMax = 0.98;
constexpr double kClutterProbeHeightM = 0.5;  // above the ground: the ray probing for a facade behind clutter

// ---- rendering ---------------------------------------------------------------------------------------------------
constexpr double kSdfHitToleranceM = 1e-4;
constexpr double kSdfLooseToleranceM = 5e-3;  // accepted when the step budget runs out on a grazing ray
constexpr int kSdfMaxSteps = 96;
constexpr double kNormalEpsilonM = 1e-3;
constexpr double kMinCosIncidence = 0.15;  // footprint stretch limit on grazing surfaces
constexpr double kAmbient = 0.45;
constexpr double kDiffuse = 0.55;
constexpr double kMinSunElevationDeg = 25.0;
constexpr double kMaxSunElevationDeg = 60.0;
constexpr double kSkyHorizonGray = 212.0;
constexpr double kSkyZenithDropGray = 55.0;
constexpr double kSkyCloudGray = 3.0;
constexpr double kMinGlareGray = 200.0;  // sun on glass
constexpr double kMaxGlareGray = 240.0;
constexpr double kMinWetGray = 160.0;  // a wet patch of road mirroring the sky
constexpr double kMaxWetGray = 205.0;
constexpr double kImageNoiseGray = 1.5;

// ---- low-texture patches (the simulated camera drops them) ------------------------------------------------------
constexpr int kMaxFacadeBlanks = 3;                // low-texture patches per facade (blank wall, window glare)
constexpr double kGroundBlankProbability = 0.6;
constexpr double kFacadeGlareProbability = 0.35;  // the other blank patches are plain wall
constexpr double kGroundGlareProbability = 0.3;
constexpr double kBlankEdgeWobble = 0.3;

/// A patch with no texture (blank wall, glare on glass, a puddle) in some surface's 2-D coordinates, metres.
struct BlankPatch
{
  double cx, cy, rx, ry;
  double glare_gray;  // > 0: a flat reflection of this gray level; 0: the surface's own albedo without texture
  std::uint32_t salt;

  bool contains(double x, double y) const
  {
    const double dx = (x - cx) / rx, dy = (y - cy) / ry;
    const double wobble = kBlankEdgeWobble * (valueNoise2(x / 0.8, y / 0.8, salt) - 0.5);
    return dx * dx + dy * dy + wobble < 1.0;
  }
};

const BlankPatch* findBlank(const std::vector<BlankPatch>& blanks, double x, double y)
{
  for (const BlankPatch& b : blanks)
    if (b.contains(x, y))
      return &b;
  return nullptr;
}

// ---- scene model -------------------------------------------------------------------------------------------------
enum class WallStyle
{
  Brick,
  Plaster,
  Panels,
  Glass
};

struct FacadeStyle
{
  WallStyle wall = WallStyle::Plaster;
  double albedo = 150.0;  // gray level of the wall, before shading
  double floor_m = 3.2;   // storey height
  double bay_m = 3.0;     // window spacing along the facade
  double window_w_m = 1.2;
  double window_h_m = 1.5;
  double sill_m = 0.9;  // window bottom above the storey's floor
  double frame_m = 0.08;
  double glass = 60.0;  // gray level of the glass
  double frame_gray = 200.0;
  double plinth_m = 0.5;  // darker band at the foot of the wall
  double brick_w_m = 0.24;
  double brick_h_m = 0.075;
  double mortar_m = 0.012;
  double panel_w_m = 1.5;
  std::uint32_t salt = 0;
};

struct HalfSpace
{
  Vec3 normal;
  double offset;  // keeps X with normal·X >= offset
};

/// A planar rectangle: base line on the ground along `along`, rising along `up` (tilted), optionally cut by the
/// plane of the other face of its corner.
struct Facade
{
  MetricPlane plane;
  double yaw_deg = 0.0;
  double tilt_deg = 0.0;
  Vec3 anchor = Vec3::Zero();  // on the ground, origin of the facade's (along, up) coordinates
  Vec3 along = Vec3::UnitX();
  Vec3 up = -Vec3::UnitY();
  double along_min_m = 0.0;
  double along_max_m = 0.0;
  double height_m = 0.0;
  std::optional<HalfSpace> cut;
  FacadeStyle style;
  std::vector<BlankPatch> blanks;
};

struct Ellipsoid
{
  Vec3 centre;
  Vec3 radii;
  double bump_m;  // depth relief of the leaves along the view ray
  int surface;
};

struct Trunk
{
  double x, z, radius, y_top;
  int surface;
};

struct Tree
{
  std::vector<Ellipsoid> lobes;
  Trunk trunk;
  Vec3 bound_centre;
  double bound_radius;
  double albedo;
  std::uint32_t salt;
};

struct Car
{
  Vec3 ground_centre;
  double cos_yaw, sin_yaw;
  Vec3 body_half, body_centre;  // local frame: x along the car, y down, z across
  Vec3 cabin_half, cabin_centre;
  double body_round_m, cabin_round_m;
  double length_m;
  Vec3 bound_half;  // local bounding box, centred on bound_centre (local frame)
  Vec3 bound_centre;
  double albedo;
  int body_surface;  // body and cabin are separate convex primitives (see visibleInRight)
  int cabin_surface;
  std::uint32_t salt;
};

struct Person
{
  Vec3 foot, shoulder;  // body capsule axis end points
  double radius;
  Vec3 head;
  double head_radius;
  double waist_y;
  double bound_radius;  // vertical bounding cylinder about the body axis, from the ground to bound_top_y
  double bound_top_y;
  double shirt, trousers;
  int surface;
  std::uint32_t salt;
};

enum class SurfaceKind : std::uint8_t
{
  Sky,
  Ground,
  Facade,
  Leaves,
  Bark,
  Car,
  Person
};

/// What a surface id refers to: ids are 0 = sky, 1 = ground, 2.. = facades, then the clutter primitives.
struct SurfaceRef
{
  SurfaceKind kind;
  int index;  // into the vector of its kind
};

constexpr int kSkySurface = 0;
constexpr int kGroundSurface = 1;
constexpr int kFirstFacadeSurface = 2;

struct Ground
{
  double height_m = 0.0;
  double albedo = 100.0;
  double lane_x_m = 0.0;
  bool has_lane = false;
  std::vector<BlankPatch> blanks;  // in (x, z)
  std::uint32_t salt = 0;
};

struct Scene
{
  Ground ground;
  std::vector<Facade> facades;
  std::vector<Tree> trees;
  std::vector<Car> cars;
  std::vector<Person> people;
  std::vector<SurfaceRef> surfaces;
  Vec3 to_sun = -Vec3::UnitY();
  std::uint32_t sky_salt = 0;
};

// ---- geometry ----------------------------------------------------------------------------------------------------
struct Ray
{
  Vec3 origin;
  Vec3 direction;  // z = 1, so the ray parameter is the depth Z
};

struct Hit
{
  double depth = kInf;
  int surface = kSkySurface;
};

/// Nearest root > 0 of the ray with a sphere, and the far one; false when missed.
bool raySphere(const Ray& ray, const Vec3& centre, double radius, double& t_near, double& t_far)
{
  const Vec3 oc = ray.origin - centre;
  const double a = ray.direction.squaredNorm();
  const double b = oc.dot(ray.direction);
  const double c = oc.squaredNorm() - radius * radius;
  const double disc = b * b - a * c;
  if (disc <= 0.0)
    return false;
  const double root = std::sqrt(disc);
  t_near = (-b - root) / a;
  t_far = (-b + root) / a;
  return t_far > 0.0;
}

double rayEllipsoid(const Ray& ray, const Ellipsoid& e)
{
  const Vec3 oc = (ray.origin - e.centre).cwiseQuotient(e.radii);
  const Vec3 dir = ray.direction.cwiseQuotient(e.radii);
  const double a = dir.squaredNorm();
  const double b = oc.dot(dir);
  const double c = oc.squaredNorm() - 1.0;
  const double disc = b * b - a * c;
  if (disc <= 0.0)
    return kInf;
  const double t = (-b - std::sqrt(disc)) / a;
  return t > 0.0 ? t : kInf;
}

/// The relief of leaves: a displacement along the ray, a function of the 3-D point so both views agree.
double leafRelief(const Ellipsoid& e, const Vec3& p, std::uint32_t salt)
{
  static constexpr Octave kRelief[] = {{0.6, 0.6}, {0.25, 0.4}};
  return e.bump_m * fbm3(p, kRelief, 0.0, salt);
}

double rayTrunk(const Ray& ray, const Trunk& trunk, double ground_y)
{
  const double ox = ray.origin.x() - trunk.x, oz = ray.origin.z() - trunk.z;
  const double dx = ray.direction.x(), dz = ray.direction.z();
  const double a = dx * dx + dz * dz;
  const double b = ox * dx + oz * dz;
  const double c = ox * ox + oz * oz - trunk.radius * trunk.radius;
  const double disc = b * b - a * c;
  if (disc <= 0.0)
    return kInf;
  const double t = (-b - std::sqrt(disc)) / a;
  if (t <= 0.0)
    return kInf;
  const double y = ray.origin.y() + t * ray.direction.y();
  return (y >= trunk.y_top && y <= ground_y) ? t : kInf;
}

double roundBoxDistance(const Vec3& p, const Vec3& half, double round_m)
{
  const Vec3 q = p.cwiseAbs() - half + Vec3::Constant(round_m);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - round_m;
}

Vec3 carLocal(const Car& car, const Vec3& p)
{
  const Vec3 r = p - car.ground_centre;
  return {car.cos_yaw * r.x() - car.sin_yaw * r.z(), r.y(), car.sin_yaw * r.x() + car.cos_yaw * r.z()};
}

double carBodyDistance(const Car& car, const Vec3& p)
{
  return roundBoxDistance(carLocal(car, p) - car.body_centre, car.body_half, car.body_round_m);
}

double carCabinDistance(const Car& car, const Vec3& p)
{
  return roundBoxDistance(carLocal(car, p) - car.cabin_centre, car.cabin_half, car.cabin_round_m);
}

double carDistance(const Car& car, const Vec3& p)
{
  return std::min(carBodyDistance(car, p), carCabinDistance(car, p));
}

double personDistance(const Person& person, const Vec3& p)
{
  const Vec3 axis = person.shoulder - person.foot;
  const double h = std::clamp((p - person.foot).dot(axis) / axis.squaredNorm(), 0.0, 1.0);
  const double body = (p - person.foot - h * axis).norm() - person.radius;
  const double head = (p - person.head).norm() - person.head_radius;
  return std::min(body, head);
}

/// The ray interval inside the axis-aligned box centre ± half (slab test); false when missed.
bool rayBox(const Vec3& origin, const Vec3& direction, const Vec3& centre, const Vec3& half, double& t_near,
            double& t_far)
{
  t_near = -kInf;
  t_far = kInf;
  for (int i = 0; i < 3; ++i) {
    const double lo = centre[i] - half[i] - origin[i], hi = centre[i] + half[i] - origin[i];
    if (direction[i] == 0.0) {
      if (lo > 0.0 || hi < 0.0)
        return false;
      continue;
    }
    double t0 = lo / direction[i], t1 = hi / direction[i];
    if (t0 > t1)
      std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  return t_near < t_far && t_far > 0.0;
}

/// The ray interval inside a vertical cylinder (axis through (x, z)) between y_top and y_bottom (y down).
bool rayVerticalCylinder(const Ray& ray, double x, double z, double radius, double y_top, double y_bottom,
                         double& t_near, double& t_far)
{
  const double ox = ray.origin.x() - x, oz = ray.origin.z() - z;
  const double dx = ray.direction.x(), dz = ray.direction.z();
  const double a = dx * dx + dz * dz;
  const double b = ox * dx + oz * dz;
  const double c = ox * ox + oz * oz - radius * radius;
  const double disc = b * b - a * c;
  if (a <= 0.0 || disc <= 0.0)
    return false;
  const double root = std::sqrt(disc);
  t_near = (-b - root) / a;
  t_far = (-b + root) / a;
  if (ray.direction.y() != 0.0) {
    double t0 = (y_top - ray.origin.y()) / ray.direction.y(), t1 = (y_bottom - ray.origin.y()) / ray.direction.y();
    if (t0 > t1)
      std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  } else if (ray.origin.y() < y_top || ray.origin.y() > y_bottom) {
    return false;
  }
  return t_near < t_far && t_far > 0.0;
}

/// Sphere tracing of a signed distance over the ray interval [t_near, t_far] of its bounding volume.
template <typename Distance>
double traceDistance(const Ray& ray, double t_near, double t_far, double t_limit, const Distance& distance)
{
  if (t_near >= t_limit)
    return kInf;
  const double step_scale = 1.0 / ray.direction.norm();
  double t = std::max(t_near, 0.0);
  const double t_end = std::min(t_far, t_limit);
  double d = kInf;
  for (int step = 0; step < kSdfMaxSteps && t < t_end; ++step) {
    d = distance(ray.origin + t * ray.direction);
    if (d < kSdfHitToleranceM)
      return t;
    t += d * step_scale;
  }
  return (t < t_end && d < kSdfLooseToleranceM) ? t : kInf;
}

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

/// Facade coordinates (along, up) of a point on its plane.
Eigen::Vector2d facadeCoordinates(const Facade& f, const Vec3& p)
{
  const Vec3 r = p - f.anchor;
  return {f.along.dot(r), f.up.dot(r)};
}

double rayFacade(const Ray& ray, const Facade& f)
{
  const double denom = f.plane.normal.dot(ray.direction);
  if (denom <= 0.0)
    return kInf;
  const double t = (f.plane.distance_m - f.plane.normal.dot(ray.origin)) / denom;
  if (t <= 0.0)
    return kInf;
  const Vec3 p = ray.origin + t * ray.direction;
  const Eigen::Vector2d c = facadeCoordinates(f, p);
  if (c.x() < f.along_min_m || c.x() > f.along_max_m || c.y() < 0.0 || c.y() > f.height_m)
    return kInf;
  if (f.cut && f.cut->normal.dot(p) < f.cut->offset)
    return kInf;
  return t;
}

/// The nearest surface along the ray (the z-buffer of one pixel). Facades only when \p facades_only.
Hit castRay(const Scene& scene, const Ray& ray, bool facades_only = false)
{
  Hit best;
  const auto consider = [&best](double t, int surface) {
    if (t < best.depth) {
      best.depth = t;
      best.surface = surface;
    }
  };
  if (!facades_only && ray.direction.y() > 0.0)
    consider((scene.ground.height_m - ray.origin.y()) / ray.direction.y(), kGroundSurface);
  for (std::size_t i = 0; i < scene.facades.size(); ++i)
    consider(rayFacade(ray, scene.facades[i]), kFirstFacadeSurface + static_cast<int>(i));
  if (facades_only)
    return best;

  for (const Tree& tree : scene.trees) {
    double t_near, t_far;
    if (!raySphere(ray, tree.bound_centre, tree.bound_radius, t_near, t_far) || t_near >= best.depth)
      continue;
    for (const Ellipsoid& lobe : tree.lobes) {
      const double t = rayEllipsoid(ray, lobe);
      if (t < kInf)
        consider(t + leafRelief(lobe, ray.origin + t * ray.direction, tree.salt) / ray.direction.norm(), lobe.surface);
    }
    consider(rayTrunk(ray, tree.trunk, scene.ground.height_m), tree.trunk.surface);
  }
  for (const Car& car : scene.cars) {
    double t_near, t_far;
    const Vec3 local_origin = carLocal(car, ray.origin);
    const Vec3 local_direction(car.cos_yaw * ray.direction.x() - car.sin_yaw * ray.direction.z(), ray.direction.y(),
                               car.sin_yaw * ray.direction.x() + car.cos_yaw * ray.direction.z());
    if (!rayBox(local_origin, local_direction, car.bound_centre, car.bound_half, t_near, t_far))
      continue;
    consider(traceDistance(ray, t_near, t_far, best.depth, [&car](const Vec3& p) { return carBodyDistance(car, p); }),
             car.body_surface);
    consider(traceDistance(ray, t_near, t_far, best.depth, [&car](const Vec3& p) { return carCabinDistance(car, p); }),
             car.cabin_surface);
  }
  for (const Person& person : scene.people) {
    double t_near, t_far;
    if (rayVerticalCylinder(ray, person.foot.x(), person.foot.z(), person.bound_radius, person.bound_top_y,
                            scene.ground.height_m, t_near, t_far))
      consider(
          traceDistance(ray, t_near, t_far, best.depth, [&person](const Vec3& p) { return personDistance(person, p); }),
          person.surface);
  }
  return best;
}

// ---- shading -----------------------------------------------------------------------------------------------------
double lambert(const Scene& scene, const Vec3& outward_normal)
{
  return kAmbient + kDiffuse * std::max(0.0, outward_normal.dot(scene.to_sun));
}

/// Pixel footprint in metres on a surface at \p depth seen at \p cos_incidence.
double footprint(double depth, double focal_px, double cos_incidence)
{
  return depth / focal_px / std::max(std::abs(cos_incidence), kMinCosIncidence);
}

double skyGray(const Scene& scene, const Vec3& direction)
{
  const Vec3 unit = direction.normalized();
  const double elevation = std::max(0.0, -unit.y());
  const double azimuth = std::atan2(unit.x(), unit.z());
  const double cloud = valueNoise2(azimuth * 3.0, elevation * 6.0, scene.sky_salt) - 0.5;
  return kSkyHorizonGray - kSkyZenithDropGray * elevation + 2.0 * kSkyCloudGray * cloud;
}

double groundGray(const Scene& scene, const Vec3& p, double footprint_m, bool& blank)
{
  const Ground& g = scene.ground;
  const double shade = lambert(scene, -Vec3::UnitY());
  if (const BlankPatch* patch = findBlank(g.blanks, p.x(), p.z())) {
    blank = true;
    return patch->glare_gray > 0.0 ? patch->glare_gray : g.albedo * shade;
  }
  static constexpr Octave kAsphalt[] = {{2.0, 10.0}, {0.5, 9.0}, {0.15, 12.0}, {0.05, 14.0}};
  double albedo = g.albedo + fbm2(p.x(), p.z(), kAsphalt, footprint_m, g.salt);
  if (g.has_lane) {
    constexpr double kLaneWidthM = 0.12, kDashM = 3.0, kDashPeriodM = 9.0, kLaneGray = 215.0;
    const double across = filteredPulse(p.x() - g.lane_x_m + 0.5 * kLaneWidthM, 1e6, kLaneWidthM, footprint_m);
    const double dash = filteredPulse(p.z(), kDashPeriodM, kDashM, footprint_m);
    albedo += across * dash * (kLaneGray - albedo);
  }
  return albedo * shade;
}

double wallGray(const FacadeStyle& s, double a, double b, double footprint_m)
{
  double albedo = s.albedo;
  switch (s.wall) {
    case WallStyle::Brick: {
      const double row = std::floor(b / s.brick_h_m);
      const double offset = (static_cast<std::int64_t>(row) & 1) ? 0.5 * s.brick_w_m : 0.0;
      const double horizontal = filteredPulse(b, s.brick_h_m, s.mortar_m, footprint_m);
      const double vertical = filteredPulse(a + offset, s.brick_w_m, s.mortar_m, footprint_m);
      const double mortar = 1.0 - (1.0 - horizontal) * (1.0 - vertical);
      const double brick_variation = resolvable(s.brick_w_m, footprint_m) * 40.0 *
                                     (cellValue(static_cast<std::int64_t>(std::floor((a + offset) / s.brick_w_m)),
                                                static_cast<std::int64_t>(row), 7, s.salt) -
                                      0.5);
      albedo = (albedo + brick_variation) * (1.0 - mortar) + (albedo + 55.0) * mortar;
      break;
    }
    case WallStyle::Panels: {
      constexpr double kJointM = 0.03;
      const double joint_h = filteredPulse(a, s.panel_w_m, kJointM, footprint_m);
      const double joint_v = filteredPulse(b, 0.5 * s.floor_m, kJointM, footprint_m);
      const double joint = 1.0 - (1.0 - joint_h) * (1.0 - joint_v);
      albedo -= 50.0 * joint;
      break;
    }
    case WallStyle::Plaster:
    case WallStyle::Glass:
      break;
  }
  static constexpr Octave kWallNoise[] = {{3.0, 10.0}, {0.7, 8.0}, {0.2, 7.0}, {0.06, 6.0}};
  return albedo + fbm2(a, b, kWallNoise, footprint_m, s.salt);
}

double facadeGray(const Scene& scene, const Facade& f, const Vec3& p, double footprint_m, bool& blank)
{
  const FacadeStyle& s = f.style;
  const Eigen::Vector2d c = facadeCoordinates(f, p);
  const double a = c.x(), b = c.y();
  const double shade = lambert(scene, -f.plane.normal);
  if (const BlankPatch* patch = findBlank(f.blanks, a, b)) {
    blank = true;
    return patch->glare_gray > 0.0 ? patch->glare_gray : s.albedo * shade;
  }

  double wall = wallGray(s, a, b, footprint_m);
  if (b < s.plinth_m)
    wall *= 0.7;

  // Windows: a separable grid of frames and panes above the ground storey's sill, below the top storey's lintel.
  double pane = 0.0, frame = 0.0;
  if (b > s.sill_m && b < f.height_m - 0.6) {
    const double pane_x0 = 0.5 * (s.bay_m - s.window_w_m);
    const double pane_y0 = s.sill_m;
    const double px = filteredPulse(a - pane_x0, s.bay_m, s.window_w_m, footprint_m);
    const double py = filteredPulse(b - pane_y0, s.floor_m, s.window_h_m, footprint_m);
    const double fx = filteredPulse(a - pane_x0 + s.frame_m, s.bay_m, s.window_w_m + 2.0 * s.frame_m, footprint_m);
    const double fy = filteredPulse(b - pane_y0 + s.frame_m, s.floor_m, s.window_h_m + 2.0 * s.frame_m, footprint_m);
    pane = px * py;
    frame = std::max(0.0, fx * fy - pane);
  }
  static constexpr Octave kReflection[] = {{4.0, 18.0}, {1.0, 8.0}};
  const double glass = s.glass + fbm2(a, b, kReflection, footprint_m, s.salt + 17u);
  const double albedo = wall * (1.0 - pane - frame) + s.frame_gray * frame + glass * pane;
  return albedo * shade;
}

double leavesGray(const Scene& scene, const Tree& tree, const Ellipsoid& lobe, const Vec3& on_lobe, double footprint_m)
{
  const Vec3 normal = (on_lobe - lobe.centre).cwiseQuotient(lobe.radii.cwiseProduct(lobe.radii)).normalized();
  static constexpr Octave kLeaves[] = {{0.5, 18.0}, {0.18, 26.0}, {0.07, 30.0}};
  const double albedo = tree.albedo + fbm3(on_lobe - tree.bound_centre, kLeaves, footprint_m, tree.salt + 3u);
  return albedo * lambert(scene, normal);
}

double barkGray(const Scene& scene, const Tree& tree, const Vec3& p, double footprint_m)
{
  const Vec3 normal(p.x() - tree.trunk.x, 0.0, p.z() - tree.trunk.z);
  static constexpr Octave kBark[] = {{0.3, 12.0}, {0.05, 12.0}};
  const double angle = std::atan2(normal.x(), normal.z()) * tree.trunk.radius;
  const double albedo = 70.0 + fbm2(angle * 4.0, p.y(), kBark, footprint_m, tree.salt + 5u);
  return albedo * lambert(scene, normal.normalized());
}

double carGray(const Scene& scene, const Car& car, const Vec3& p, double footprint_m)
{
  const auto distance = [&car](const Vec3& q) { return carDistance(car, q); };
  const Vec3 normal = distanceGradient(p, distance);
  const Vec3 local = carLocal(car, p);
  double albedo = car.albedo;
  const bool in_cabin = local.y() < car.body_centre.y() - car.body_half.y() + 0.02;
  constexpr double kWheelRadiusM = 0.33;
  const double wheel_x = 0.32 * car.length_m;
  const double wheel_y = -kWheelRadiusM;  // wheel centre height above the ground (y down)
  const bool in_wheel =
      std::hypot(std::abs(local.x()) - wheel_x, local.y() - wheel_y) < kWheelRadiusM && std::abs(normal.y()) < 0.8;
  if (in_cabin && std::abs(normal.y()) < 0.75)
    albedo = 40.0;  // windows
  else if (in_wheel)
    albedo = 28.0;
  static constexpr Octave kPaint[] = {{0.8, 6.0}, {0.1, 4.0}};
  albedo += fbm3(local, kPaint, footprint_m, car.salt);
  return albedo * lambert(scene, normal);
}

double personGray(const Scene& scene, const Person& person, const Vec3& p, double footprint_m)
{
  const auto distance = [&person](const Vec3& q) { return personDistance(person, q); };
  const Vec3 normal = distanceGradient(p, distance);
  double albedo = p.y() > person.waist_y ? person.trousers : person.shirt;
  if ((p - person.head).norm() < person.head_radius + 0.01)
    albedo = 150.0;
  static constexpr Octave kCloth[] = {{0.2, 8.0}, {0.05, 8.0}};
  albedo += fbm3(p - person.foot, kCloth, footprint_m, person.salt);
  return albedo * lambert(scene, normal);
}

/// The unnoised gray level of a hit; \p blank is set on the low-texture patches the simulated camera cannot match.
double surfaceGray(const Scene& scene, const Ray& ray, const Hit& hit, double focal_px, bool& blank)
{
  blank = false;
  const SurfaceRef& ref = scene.surfaces[static_cast<std::size_t>(hit.surface)];
  if (ref.kind == SurfaceKind::Sky)
    return skyGray(scene, ray.direction);
  const Vec3 p = ray.origin + hit.depth * ray.direction;
  const Vec3 view = ray.direction.normalized();
  switch (ref.kind) {
    case SurfaceKind::Ground:
      return groundGray(scene, p, footprint(hit.depth, focal_px, view.y()), blank);
    case SurfaceKind::Facade: {
      const Facade& f = scene.facades[static_cast<std::size_t>(ref.index)];
      return facadeGray(scene, f, p, footprint(hit.depth, focal_px, view.dot(f.plane.normal)), blank);
    }
    case SurfaceKind::Leaves: {
      const Tree& tree = scene.trees[static_cast<std::size_t>(ref.index)];
      for (const Ellipsoid& lobe : tree.lobes)
        if (lobe.surface == hit.surface) {
          // Texture and shading live on the undisplaced lobe, the same 3-D point in both views.
          const double t = rayEllipsoid(ray, lobe);
          return leavesGray(scene, tree, lobe, ray.origin + t * ray.direction, footprint(hit.depth, focal_px, 1.0));
        }
      return tree.albedo;
    }
    case SurfaceKind::Bark: {
      const Tree& tree = scene.trees[static_cast<std::size_t>(ref.index)];
      return barkGray(scene, tree, p, footprint(hit.depth, focal_px, 1.0));
    }
    case SurfaceKind::Car:
      return carGray(scene, scene.cars[static_cast<std::size_t>(ref.index)], p, footprint(hit.depth, focal_px, 1.0));
    case SurfaceKind::Person:
      return personGray(scene, scene.people[static_cast<std::size_t>(ref.index)], p,
                        footprint(hit.depth, focal_px, 1.0));
    case SurfaceKind::Sky:
      break;
  }
  return 0.0;
}

// ---- layout sampling ---------------------------------------------------------------------------------------------
Vec3 horizontalViewDirection(const FrameGeometry& frame, double u)
{
  return Vec3((u - frame.calibration.cx_px) / frame.calibration.focal_px, 0.0, 1.0).normalized();
}

Vec3 facadeNormal(double yaw_deg, double tilt_deg)
{
  const double yaw = yaw_deg * kDegToRad, tilt = tilt_deg * kDegToRad;
  return {std::sin(yaw) * std::cos(tilt), std::sin(tilt), std::cos(yaw) * std::cos(tilt)};
}

/// Angle between a horizontal view direction and the facade normal of \p yaw_deg, in degrees.
double incidenceDeg(const Vec3& view, double yaw_deg)
{
  return std::acos(std::clamp(view.dot(facadeNormal(yaw_deg, 0.0)), -1.0, 1.0)) / kDegToRad;
}

FacadeStyle sampleStyle(Random& rng)
{
  FacadeStyle s;
  const double pick = rng.uniform();
  s.wall = pick < 0.35   ? WallStyle::Brick
           : pick < 0.65 ? WallStyle::Plaster
           : pick < 0.85 ? WallStyle::Panels
                         : WallStyle::Glass;
  s.albedo = rng.uniform(90.0, 190.0);
  s.floor_m = rng.uniform(2.9, 3.8);
  s.bay_m = rng.uniform(2.2, 4.0);
  s.window_w_m = rng.uniform(0.8, 0.6 * s.bay_m);
  s.window_h_m = rng.uniform(1.1, 0.6 * s.floor_m);
  s.sill_m = rng.uniform(0.7, s.floor_m - s.window_h_m - 0.3);
  s.frame_m = rng.uniform(0.05, 0.12);
  s.glass = rng.uniform(35.0, 90.0);
  s.frame_gray = rng.uniform(150.0, 230.0);
  s.plinth_m = rng.uniform(0.3, 0.8);
  s.brick_w_m = rng.uniform(0.21, 0.29);
  s.brick_h_m = rng.uniform(0.065, 0.085);
  s.panel_w_m = rng.uniform(1.2, 2.5);
  if (s.wall == WallStyle::Glass) {
    s.window_w_m = s.bay_m - rng.uniform(0.15, 0.35);  // curtain wall: thin mullions, storey-high panes
    s.window_h_m = s.floor_m - rng.uniform(0.3, 0.6);
    s.sill_m = 0.5 * (s.floor_m - s.window_h_m);
    s.frame_m = 0.04;
  }
  s.salt = rng.bits();
  return s;
}

/// A facade rising from the ground line through \p anchor, covering [along_min, along_max] along its base.
std::optional<Facade> makeFacade(const Options& opt, const Vec3& anchor, double yaw_deg, double tilt_deg,
                                 double along_min, double along_max, double height_m, Random& rng)
{
  Facade f;
  f.yaw_deg = yaw_deg;
  f.tilt_deg = tilt_deg;
  f.plane.normal = facadeNormal(yaw_deg, tilt_deg);
  f.plane.distance_m = f.plane.normal.dot(anchor);
  if (f.plane.distance_m < kMinPlaneDistanceFraction * opt.min_distance_m)
    return std::nullopt;
  const double yaw = yaw_deg * kDegToRad, tilt = tilt_deg * kDegToRad;
  f.along = Vec3(std::cos(yaw), 0.0, -std::sin(yaw));
  f.up = Vec3(std::sin(yaw) * std::sin(tilt), -std::cos(tilt), std::cos(yaw) * std::sin(tilt));
  f.anchor = anchor;
  // Keep the base line beyond kMinFaceDepthM, so the camera never stands at (or behind) a wall.
  if (f.along.z() < 0.0)
    along_max = std::min(along_max, (anchor.z() - kMinFaceDepthM) / -f.along.z());
  else if (f.along.z() > 0.0)
    along_min = std::max(along_min, -(anchor.z() - kMinFaceDepthM) / f.along.z());
  if (along_max - along_min < kMinVisibleWidthM)
    return std::nullopt;
  f.along_min_m = along_min;
  f.along_max_m = along_max;
  f.height_m = height_m;
  f.style = sampleStyle(rng);
  const int blanks = rng.uniformInt(0, kMaxFacadeBlanks);
  for (int i = 0; i < blanks; ++i) {
    BlankPatch patch;
    patch.cx = rng.uniform(along_min, along_max);
    patch.cy = rng.uniform(1.0, std::min(height_m, 12.0));
    patch.rx = rng.uniform(0.8, 2.5);
    patch.ry = rng.uniform(0.6, 2.0);
    patch.glare_gray = rng.chance(kFacadeGlareProbability) ? rng.uniform(kMinGlareGray, kMaxGlareGray) : 0.0;
    patch.salt = rng.bits();
    f.blanks.push_back(patch);
  }
  return f;
}

/// Base line of a facade on the ground, in (x, z).
struct BaseSegment
{
  Eigen::Vector2d a, b;
};

BaseSegment baseSegment(const Facade& f)
{
  const Vec3 p0 = f.anchor + f.along_min_m * f.along, p1 = f.anchor + f.along_max_m * f.along;
  return {{p0.x(), p0.z()}, {p1.x(), p1.z()}};
}

double pointSegmentDistance(const Eigen::Vector2d& p, const BaseSegment& s)
{
  const Eigen::Vector2d d = s.b - s.a;
  const double h = std::clamp((p - s.a).dot(d) / std::max(d.squaredNorm(), 1e-12), 0.0, 1.0);
  return (p - s.a - h * d).norm();
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  return a.x() * b.y() - a.y() * b.x();
}

double segmentDistance(const BaseSegment& s, const BaseSegment& t)
{
  const Eigen::Vector2d r = s.b - s.a, q = t.b - t.a;
  const double denom = cross2(r, q);
  if (std::abs(denom) > 1e-12) {
    const double u = cross2(t.a - s.a, q) / denom, v = cross2(t.a - s.a, r) / denom;
    if (u >= 0.0 && u <= 1.0 && v >= 0.0 && v <= 1.0)
      return 0.0;
  }
  return std::min({pointSegmentDistance(s.a, t), pointSegmentDistance(s.b, t), pointSegmentDistance(t.a, s),
                   pointSegmentDistance(t.b, s)});
}

bool clearOfBuildings(const std::vector<Facade>& placed, const std::vector<Facade>& building)
{
  for (const Facade& other : placed)
    for (const Facade& mine : building)
      if (segmentDistance(baseSegment(other), baseSegment(mine)) < kBuildingClearanceM)
        return false;
  return true;
}

double sampleHeight(Random& rng)
{
  return kMinFacadeHeightM + (kMaxFacadeHeightM - kMinFacadeHeightM) * std::pow(rng.uniform(), kFacadeHeightSkew);
}

/// Where a building stands: a view column in the frame, then a range along it (in that order: the draws define the
/// scene), giving the horizontal view direction and the point on the ground the building is anchored at.
struct Placement
{
  Vec3 view;
  Vec3 anchor;
};

Placement samplePlacement(const Options& opt, const FrameGeometry& frame, bool primary, bool near, Random& rng)
{
  const double column =
      primary ? rng.uniform(kPrimaryColumnMin, kPrimaryColumnMax) : rng.uniform(kOtherColumnMin, kOtherColumnMax);
  const Vec3 view = horizontalViewDirection(frame, column * frame.width);
  const double range =
      primary && near
          ? rng.uniform(opt.min_distance_m, std::max(opt.min_distance_m, std::min(kNearRangeM, opt.max_distance_m)))
          : rng.uniform(opt.min_distance_m, opt.max_distance_m);
  return {view, Vec3(range * view.x(), opt.camera_height_m, range * view.z())};
}

std::vector<Facade> sampleSingleBuilding(const Options& opt, const FrameGeometry& frame, bool primary, bool near,
                                         Random& rng)
{
  const auto [view, anchor] = samplePlacement(opt, frame, primary, near, rng);
  const double yaw = rng.uniform(-kMaxSingleYawDeg, kMaxSingleYawDeg);
  const double tilt = rng.uniform(-opt.max_tilt_deg, opt.max_tilt_deg);
  const double width = rng.uniform(kMinFacadeWidthM, kMaxFacadeWidthM);
  const double height = sampleHeight(rng);
  if (incidenceDeg(view, yaw) > kMaxViewIncidenceDeg)
    return {};
  std::optional<Facade> f = makeFacade(opt, anchor, yaw, tilt, -0.5 * width, 0.5 * width, height, rng);
  if (!f)
    return {};
  return {*f};
}

/// Two faces of one block meeting at a vertical edge: the left face ends at the corner, the right one starts there.
/// Each runs past the corner and is cut by the other's plane, so the shared edge is exact even when tilted.
std::vector<Facade> sampleCornerBuilding(const Options& opt, const FrameGeometry& frame, bool primary, bool near,
                                         Random& rng)
{
  const auto [view, corner] = samplePlacement(opt, frame, primary, near, rng);
  const bool convex = rng.chance(kConvexCornerProbability);
  double yaw_left, yaw_right;
  if (convex) {
    // Outside corner: the left face comes nearer towards the corner (yaw > 0), the right one recedes.
    const double dihedral = rng.uniform(kMinConvexDihedralDeg, kMaxConvexDihedralDeg);
    yaw_left = rng.uniform(dihedral - kMaxCornerYawDeg, kMaxCornerYawDeg);
    yaw_right = yaw_left - dihedral;
  } else {
    const double dihedral = rng.uniform(kMinConcaveDihedralDeg, kMaxConcaveDihedralDeg);
    yaw_left = rng.uniform(-kMaxCornerYawDeg, kMaxCornerYawDeg - dihedral);
    yaw_right = yaw_left + dihedral;
  }
  const double tilt_left = rng.uniform(-opt.max_tilt_deg, opt.max_tilt_deg);
  const double tilt_right = rng.uniform(-opt.max_tilt_deg, opt.max_tilt_deg);
  const double width_left = rng.uniform(kMinFacadeWidthM, kMaxFacadeWidthM);
  const double width_right = rng.uniform(kMinFacadeWidthM, kMaxFacadeWidthM);
  const double height = sampleHeight(rng);
  if (incidenceDeg(view, yaw_left) > kMaxViewIncidenceDeg || incidenceDeg(view, yaw_right) > kMaxViewIncidenceDeg)
    return {};
  std::optional<Facade> left = makeFacade(opt, corner, yaw_left, tilt_left, -width_left, kCornerOverlapM, height, rng);
  std::optional<Facade> right =
      makeFacade(opt, corner, yaw_right, tilt_right, -kCornerOverlapM, width_right, height, rng);
  if (!left || !right || left->along_max_m < kCornerOverlapM || right->along_min_m > -kCornerOverlapM)
    return {};
  // Outside corner: each face is the part behind the other's plane; inside corner: the part in front of it.
  const double sign = convex ? 1.0 : -1.0;
  left->cut = HalfSpace{sign * right->plane.normal, sign * right->plane.distance_m};
  right->cut = HalfSpace{sign * left->plane.normal, sign * left->plane.distance_m};
  return {*left, *right};
}

/// Samples of a coarse grid over the reference frame where each facade is the nearest facade.
std::vector<int> coarseFacadeSamples(const Scene& scene, const FrameGeometry& frame)
{
  std::vector<int> samples(scene.facades.size(), 0);
  const StereoCalibration& c = frame.calibration;
  for (int row = 0; row < kCoarseGridRows; ++row)
    for (int col = 0; col < kCoarseGridCols; ++col) {
      const double u = (col + 0.5) * frame.width / kCoarseGridCols;
      const double v = (row + 0.5) * frame.height / kCoarseGridRows;
      const Ray ray{Vec3::Zero(), Vec3((u - c.cx_px) / c.focal_px, (v - c.cy_px) / c.focal_px, 1.0)};
      const Hit hit = castRay(scene, ray, /*facades_only=*/true);
      if (hit.surface >= kFirstFacadeSurface)
        ++samples[static_cast<std::size_t>(hit.surface - kFirstFacadeSurface)];
    }
  return samples;
}

/// Whether \p building stands clear of the facades already placed and, with them, leaves every facade visible.
bool acceptBuilding(Scene& scene, const FrameGeometry& frame, const std::vector<Facade>& building)
{
  if (building.empty() || !clearOfBuildings(scene.facades, building))
    return false;
  const std::size_t before = scene.facades.size();
  scene.facades.insert(scene.facades.end(), building.begin(), building.end());
  const std::vector<int> samples = coarseFacadeSamples(scene, frame);
  const bool visible = std::all_of(samples.begin(), samples.end(), [](int n) { return n >= kMinCoarseSamples; });
  if (!visible)
    scene.facades.resize(before);
  return visible;
}

void sampleFacades(const Options& opt, const FrameGeometry& frame, Random& rng, Scene& scene)
{
  const int count = rng.uniformInt(opt.min_facades, opt.max_facades);
  const bool near_primary = rng.chance(kNearPrimaryProbability);
  int remaining = count;
  while (remaining > 0) {
    const bool primary = scene.facades.empty();
    const bool corner = remaining >= 2 && rng.chance(kCornerProbability);
    for (int attempt = 0; attempt < kMaxPlacementAttempts; ++attempt) {
      const std::vector<Facade> building = corner ? sampleCornerBuilding(opt, frame, primary, near_primary, rng)
                                                  : sampleSingleBuilding(opt, frame, primary, near_primary, rng);
      if (acceptBuilding(scene, frame, building))
        break;
    }
    remaining -= corner ? 2 : 1;
  }
}

/// Depth along the horizontal ray of column u (kClutterProbeHeightM above the ground) to the first facade.
double facadeRangeBehind(const Scene& scene, const Options& opt, const FrameGeometry& frame, double u)
{
  const Ray probe{Vec3(0.0, opt.camera_height_m - kClutterProbeHeightM, 0.0),
                  Vec3((u - frame.calibration.cx_px) / frame.calibration.focal_px, 0.0, 1.0)};
  const Hit hit = castRay(scene, probe, /*facades_only=*/true);
  return hit.depth * probe.direction.norm();
}

int addSurface(Scene& scene, SurfaceKind kind, int index)
{
  scene.surfaces.push_back({kind, index});
  return static_cast<int>(scene.surfaces.size()) - 1;
}

Tree makeTree(Scene& scene, const Vec3& foot, Random& rng)
{
  Tree tree;
  const double ground_y = foot.y();
  const double trunk_radius = rng.uniform(0.12, 0.25);
  const double crown_base = rng.uniform(1.8, 3.0);
  const double crown_r = rng.uniform(1.2, 2.4);
  const double crown_rv = rng.uniform(1.2, 2.6);
  const Vec3 crown_centre(foot.x(), ground_y - crown_base - crown_rv, foot.z());
  const int index = static_cast<int>(scene.trees.size());
  const int lobes = rng.uniformInt(3, 5);
  double bump = rng.uniform(0.06, 0.12);
  tree.lobes.push_back({crown_centre, Vec3(0.75 * crown_r, 0.75 * crown_rv, 0.75 * crown_r), bump,
                        addSurface(scene, SurfaceKind::Leaves, index)});
  for (int i = 0; i < lobes; ++i) {
    const Vec3 offset(rng.uniform(-0.45, 0.45) * crown_r, rng.uniform(-0.4, 0.4) * crown_rv,
                      rng.uniform(-0.45, 0.45) * crown_r);
    const double scale = rng.uniform(0.5, 0.75);
    tree.lobes.push_back({crown_centre + offset, Vec3(scale * crown_r, scale * crown_rv, scale * crown_r), bump,
                          addSurface(scene, SurfaceKind::Leaves, index)});
  }
  tree.trunk = {foot.x(), foot.z(), trunk_radius, crown_centre.y(), addSurface(scene, SurfaceKind::Bark, index)};
  const double top = crown_centre.y() - 1.2 * crown_rv;
  const double half_height = 0.5 * (ground_y - top);
  tree.bound_centre = Vec3(foot.x(), ground_y - half_height, foot.z());
  tree.bound_radius = std::hypot(half_height, 1.3 * crown_r) + 2.0 * bump;
  tree.albedo = rng.uniform(60.0, 110.0);
  tree.salt = rng.bits();
  return tree;
}

Car makeCar(Scene& scene, const Vec3& foot, double yaw_deg, Random& rng)
{
  Car car;
  car.ground_centre = foot;
  car.cos_yaw = std::cos(yaw_deg * kDegToRad);
  car.sin_yaw = std::sin(yaw_deg * kDegToRad);
  car.length_m = rng.uniform(3.8, 4.8);
  const double width = rng.uniform(1.6, 1.9);
  constexpr double kBodyBottomM = 0.18, kBodyTopM = 0.95, kRoofM = 1.45;
  car.body_half = Vec3(0.5 * car.length_m, 0.5 * (kBodyTopM - kBodyBottomM), 0.5 * width);
  car.body_centre = Vec3(0.0, -0.5 * (kBodyTopM + kBodyBottomM), 0.0);
  car.cabin_half = Vec3(0.28 * car.length_m, 0.5 * (kRoofM - kBodyTopM) + 0.1, 0.45 * width);
  car.cabin_centre = Vec3(-0.05 * car.length_m, -0.5 * (kRoofM + kBodyTopM) + 0.1, 0.0);
  car.body_round_m = 0.22;
  car.cabin_round_m = 0.18;
  constexpr double kBoundMarginM = 0.02;
  car.bound_centre = Vec3(0.0, -0.5 * kRoofM, 0.0);
  car.bound_half = Vec3(0.5 * car.length_m, 0.5 * kRoofM, 0.5 * width) + Vec3::Constant(kBoundMarginM);
  car.albedo = rng.uniform(40.0, 220.0);
  car.body_surface = addSurface(scene, SurfaceKind::Car, static_cast<int>(scene.cars.size()));
  car.cabin_surface = addSurface(scene, SurfaceKind::Car, static_cast<int>(scene.cars.size()));
  car.salt = rng.bits();
  return car;
}

Person makePerson(Scene& scene, const Vec3& foot, Random& rng)
{
  Person person;
  person.radius = rng.uniform(0.15, 0.2);
  const double height = rng.uniform(1.55, 1.9);
  person.head_radius = 0.11;
  person.foot = foot + Vec3(0.0, -person.radius, 0.0);
  person.shoulder = foot + Vec3(0.0, -(height - 2.2 * person.head_radius - 0.5 * person.radius), 0.0);
  person.head = foot + Vec3(0.0, -(height - person.head_radius), 0.0);
  person.waist_y = foot.y() - 0.5 * height;
  constexpr double kBoundMarginM = 0.02;
  person.bound_radius = std::max(person.radius, person.head_radius) + kBoundMarginM;
  person.bound_top_y = foot.y() - height - kBoundMarginM;
  person.shirt = rng.uniform(40.0, 220.0);
  person.trousers = rng.uniform(30.0, 140.0);
  person.surface = addSurface(scene, SurfaceKind::Person, static_cast<int>(scene.people.size()));
  person.salt = rng.bits();
  return person;
}

void sampleClutter(const Options& opt, const FrameGeometry& frame, Random& rng, Scene& scene)
{
  struct Footprint
  {
    Eigen::Vector2d centre;
    double radius;
  };
  std::vector<Footprint> taken;
  const int count = rng.uniformInt(0, opt.max_clutter);
  for (int i = 0; i < count; ++i) {
    const double pick = rng.uniform();
    const SurfaceKind kind = pick < kTreeProbability                     ? SurfaceKind::Leaves
                             : pick < kTreeProbability + kCarProbability ? SurfaceKind::Car
                                                                         : SurfaceKind::Person;
    const double radius = kind == SurfaceKind::Leaves ? 2.4 : kind == SurfaceKind::Car ? 2.4 : 0.3;
    const double min_range = kind == SurfaceKind::Leaves ? kTreeMinRangeM
                             : kind == SurfaceKind::Car  ? kCarMinRangeM
                                                         : kPersonMinRangeM;
    for (int attempt = 0; attempt < kMaxPlacementAttempts; ++attempt) {
      const double u = rng.uniform(kClutterColumnMin, kClutterColumnMax) * frame.width;
      const double behind =
          std::min(facadeRangeBehind(scene, opt, frame, u), kClutterMaxRangeFraction * opt.max_distance_m);
      const double lo = min_range + radius, hi = behind - radius - kClutterFacadeClearanceM;
      if (hi < lo)
        continue;
      const double range = rng.uniform(lo, hi);
      const Vec3 view = horizontalViewDirection(frame, u);
      const Vec3 foot(range * view.x(), opt.camera_height_m, range * view.z());
      const Eigen::Vector2d centre(foot.x(), foot.z());
      const bool overlaps = std::any_of(taken.begin(), taken.end(), [&](const Footprint& other) {
        return (other.centre - centre).norm() < other.radius + radius + kClutterSpacingM;
      });
      if (overlaps)
        continue;
      taken.push_back({centre, radius});
      if (kind == SurfaceKind::Leaves) {
        scene.trees.push_back(makeTree(scene, foot, rng));
      } else if (kind == SurfaceKind::Car) {
        const double yaw = rng.chance(0.5) ? rng.uniform(-10.0, 10.0) : rng.uniform(-90.0, 90.0);
        scene.cars.push_back(makeCar(scene, foot, yaw, rng));
      } else {
        scene.people.push_back(makePerson(scene, foot, rng));
      }
      break;
    }
  }
}

void sampleGround(const Options& opt, const FrameGeometry& frame, Random& rng, Scene& scene)
{
  Ground& g = scene.ground;
  g.height_m = opt.camera_height_m;
  g.albedo = rng.uniform(80.0, 120.0);
  g.has_lane = rng.chance(0.6);
  g.lane_x_m = rng.uniform(-3.0, 3.0);
  g.salt = rng.bits();
  if (rng.chance(kGroundBlankProbability)) {
    const double z = rng.uniform(5.0, 15.0);
    const Vec3 view = horizontalViewDirection(frame, rng.uniform(0.2, 0.8) * frame.width);
    BlankPatch patch;
    patch.cx = z * view.x() / view.z();
    patch.cy = z;
    patch.rx = rng.uniform(0.8, 2.0);
    patch.ry = rng.uniform(1.0, 3.0);
    patch.glare_gray = rng.chance(kGroundGlareProbability) ? rng.uniform(kMinWetGray, kMaxWetGray) : 0.0;
    patch.salt = rng.bits();
    g.blanks.push_back(patch);
  }
}

/// The layout is sampled in a frame of the reference size, so that it does not depend on the output resolution.
Scene sampleScene(const Options& opt)
{
  FrameGeometry reference;
  reference.calibration = {opt.focal_px, opt.baseline_m, opt.cx_px, opt.cy_px};
  reference.width = static_cast<int>(std::lround(opt.reference_width_px));
  reference.height = static_cast<int>(std::lround(opt.reference_height_px));
  Random rng(opt.seed, kLayoutStream);
  for (int attempt = 0;; ++attempt) {
    Scene scene;
    scene.surfaces = {{SurfaceKind::Sky, 0}, {SurfaceKind::Ground, 0}};
    sampleGround(opt, reference, rng, scene);
    sampleFacades(opt, reference, rng, scene);
    if (static_cast<int>(scene.facades.size()) < opt.min_facades && attempt + 1 < kMaxLayoutAttempts)
      continue;
    for (std::size_t i = 0; i < scene.facades.size(); ++i)
      addSurface(scene, SurfaceKind::Facade, static_cast<int>(i));
    sampleClutter(opt, reference, rng, scene);
    const double sun_azimuth = rng.uniform(-kPi, kPi);
    const double sun_elevation = rng.uniform(kMinSunElevationDeg, kMaxSunElevationDeg) * kDegToRad;
    scene.to_sun = Vec3(std::cos(sun_elevation) * std::sin(sun_azimuth), -std::sin(sun_elevation),
                        std::cos(sun_elevation) * std::cos(sun_azimuth));
    scene.sky_salt = rng.bits();
    return scene;
  }
}

// ---- rendering ---------------------------------------------------------------------------------------------------

View renderView(const Scene& scene, const FrameGeometry& frame, double camera_x_m)
{
  const int n = frame.width * frame.height;
  View view;
  view.depth.resize(static_cast<std::size_t>(n));
  view.surface.resize(static_cast<std::size_t>(n));
  view.blank.resize(static_cast<std::size_t>(n));
  view.gray.resize(static_cast<std::size_t>(n));
  const StereoCalibration& c = frame.calibration;
  for (int v = 0; v < frame.height; ++v)
    for (int u = 0; u < frame.width; ++u) {
      const Ray ray{Vec3(camera_x_m, 0.0, 0.0), Vec3((u - c.cx_px) / c.focal_px, (v - c.cy_px) / c.focal_px, 1.0)};
      const Hit hit = castRay(scene, ray);
      bool blank = false;
      const double gray = surfaceGray(scene, ray, hit, c.focal_px, blank);
      const auto i = static_cast<std::size_t>(v * frame.width + u);
      view.depth[i] = hit.depth;
      view.surface[i] = hit.surface;
      view.blank[i] = blank ? 1 : 0;
      view.gray[i] = static_cast<float>(gray);
    }
  return view;
}

cv::Mat toImage(const View& view, const FrameGeometry& frame, Random& rng)
{
  cv::Mat image(frame.height, frame.width, CV_8UC1);
  for (int v = 0; v < frame.height; ++v) {
    auto* row = image.ptr<std::uint8_t>(v);
    for (int u = 0; u < frame.width; ++u) {
      const double gray = view.gray[static_cast<std::size_t>(v * frame.width + u)] + kImageNoiseGray * rng.normal();
      row[u] = static_cast<std::uint8_t>(std::clamp(std::lround(gray), 0l, 255l));
    }
  }
  return image;
}


void validate(const Options& o)
{
  const auto require = [](bool ok, const std::string& what) {
    if (!ok)
      throw InputError("SyntheticSceneGenerator::Options: " + what);
  };
  require(o.width >= kMinFramePx && o.height >= kMinFramePx && o.width <= kMaxFramePx && o.height <= kMaxFramePx,
          "width and height must be in " + std::to_string(kMinFramePx) + ".." + std::to_string(kMaxFramePx) + " px");
  require(std::isfinite(o.focal_px) && o.focal_px > 0.0, "focal_px must be > 0");
  require(std::isfinite(o.baseline_m) && o.baseline_m > 0.0, "baseline_m must be > 0");
  require(std::isfinite(o.cx_px) && std::isfinite(o.cy_px), "cx_px and cy_px must be finite");
  require(std::isfinite(o.camera_height_m) && o.camera_height_m > 0.0, "camera_height_m must be > 0");
  require(o.min_facades >= 0 && o.min_facades <= o.max_facades && o.max_facades <= kMaxFacadesLimit,
          "need 0 <= min_facades <= max_facades <= " + std::to_string(kMaxFacadesLimit));
  require(std::isfinite(o.min_distance_m) && std::isfinite(o.max_distance_m) && o.min_distance_m >= kMinFaceDepthM &&
              o.min_distance_m < o.max_distance_m,
          "need " + std::to_string(kMinFaceDepthM) + " <= min_distance_m < max_distance_m");
  require(o.max_tilt_deg >= 0.0 && o.max_tilt_deg <= 30.0, "max_tilt_deg must be in [0, 30]");
  require(o.max_clutter >= 0, "max_clutter must be >= 0");
  require(o.quantisation_px >= 0.0 && o.noise_px >= 0.0 && o.noise_px_far >= 0.0,
          "quantisation_px, noise_px and noise_px_far must be >= 0");
  require(o.max_range_m > 0.0, "max_range_m must be > 0");
  require(o.invalid_left_border_px >= -1, "invalid_left_border_px must be >= -1");
  require(o.layout == SyntheticSceneGenerator::Layout::Classic || o.layout == SyntheticSceneGenerator::Layout::Street,
          "unknown layout");
  require(std::isfinite(o.reference_width_px) && std::isfinite(o.reference_height_px) &&
              o.reference_width_px >= kMinFramePx && o.reference_height_px >= kMinFramePx &&
              o.reference_width_px <= kMaxFramePx && o.reference_height_px <= kMaxFramePx,
          "reference_width_px and reference_height_px must be in " + std::to_string(kMinFramePx) + ".." +
              std::to_string(kMaxFramePx) + " px");
  require(o.sky_disparity_fraction >= 0.0 && o.sky_disparity_fraction <= 1.0,
          "sky_disparity_fraction must be in [0, 1]");
  require(o.max_camera_pitch_deg >= 0.0 && o.max_camera_pitch_deg <= kMaxCameraTiltDeg &&
              o.max_camera_roll_deg >= 0.0 && o.max_camera_roll_deg <= kMaxCameraTiltDeg,
          "max_camera_pitch_deg and max_camera_roll_deg must be in [0, " + std::to_string(kMaxCameraTiltDeg) + "]");
  require(o.camera_height_jitter_m >= 0.0 && o.camera_height_jitter_m < 0.5 * o.camera_height_m,
          "camera_height_jitter_m must be in [0, camera_height_m / 2)");
}

/// The Cityscapes class of a classic scene's surface: trunks are vegetation, as Cityscapes labels them.
std::uint8_t cityscapesId(SurfaceKind kind)
{
  switch (kind) {
    case SurfaceKind::Sky:
      return kSky;
    case SurfaceKind::Ground:
      return kRoad;
    case SurfaceKind::Facade:
      return kBuilding;
    case SurfaceKind::Leaves:
    case SurfaceKind::Bark:
      return kVegetation;
    case SurfaceKind::Car:
      return kCar;
    case SurfaceKind::Person:
      return kPerson;
  }
  return kUnlabelled;
}

}  // namespace

SyntheticSceneGenerator::Options SyntheticSceneGenerator::Options::street()
{
  // KITTI's rectified camera 2 and its rig (README of ../shared/data): f, cx, cy for 1242×375, B ≈ 0.54 m, the
  // camera 1.65 m above the road.
  Options o;
  o.layout = Layout::Street;
  o.width = 1242;
  o.height = 375;
  o.reference_width_px = 1242.0;
  o.reference_height_px = 375.0;
  o.focal_px = 721.5377;
  o.cx_px = 609.5593;
  o.cy_px = 172.854;
  o.baseline_m = 0.54;
  o.camera_height_m = 1.65;
  o.camera_height_jitter_m = 0.15;
  o.max_camera_pitch_deg = 1.5;
  o.max_camera_roll_deg = 1.5;
  // The noise model's depth range and the camera's useful range for a 0.54 m baseline.
  o.min_distance_m = 5.0;
  o.max_distance_m = 60.0;
  o.noise_px = 0.1;
  o.noise_px_far = 0.3;
  o.max_range_m = 80.0;
  o.sky_disparity_fraction = 0.4;
  return o;
}

SyntheticScene SyntheticSceneGenerator::generate() const
{
  const Options& opt = options_;
  validate(opt);
  if (opt.layout == Layout::Street)
    return renderStreetScene(opt);
  const FrameGeometry frame = outputFrame(opt);
  const Scene scene = sampleScene(opt);
  const View left = renderView(scene, frame, 0.0);
  const View right = renderView(scene, frame, frame.calibration.baseline_m);

  SyntheticScene out;
  out.calibration = frame.calibration;
  Random left_noise(opt.seed, kLeftImageNoiseStream), right_noise(opt.seed, kRightImageNoiseStream);
  out.left = toImage(left, frame, left_noise);
  out.right = toImage(right, frame, right_noise);

  // Facades hidden in this frame are dropped; the visible ones are numbered 1..N in layout order.
  std::vector<int> pixels(scene.facades.size(), 0);
  for (const std::int32_t s : left.surface)
    if (s >= kFirstFacadeSurface)
      if (scene.surfaces[static_cast<std::size_t>(s)].kind == SurfaceKind::Facade)
        ++pixels[static_cast<std::size_t>(s - kFirstFacadeSurface)];
  std::vector<std::uint16_t> id_of(scene.facades.size(), 0);
  for (std::size_t i = 0; i < scene.facades.size(); ++i) {
    if (pixels[i] == 0)
      continue;
    const Facade& f = scene.facades[i];
    SyntheticFacade sf;
    sf.id = static_cast<int>(out.facades.size()) + 1;
    sf.metric = f.plane;
    sf.disparity_plane = Plane::fromMetric(f.plane, frame.calibration);
    sf.distance_m = f.plane.distance_m;
    sf.yaw_deg = f.yaw_deg;
    sf.tilt_deg = f.tilt_deg;
    sf.pixels = pixels[i];
    id_of[i] = static_cast<std::uint16_t>(sf.id);
    out.facades.push_back(sf);
  }

  out.disparity_exact.create(frame.height, frame.width, CV_32FC1);
  out.building.create(frame.height, frame.width, CV_8UC1);
  out.facade_ids.create(frame.height, frame.width, CV_16UC1);
  out.clutter.create(frame.height, frame.width, CV_8UC1);
  out.classes.create(frame.height, frame.width, CV_8UC1);
  const double fb = frame.calibration.focalBaseline();
  for (int v = 0; v < frame.height; ++v)
    for (int u = 0; u < frame.width; ++u) {
      const auto i = static_cast<std::size_t>(v * frame.width + u);
      const double depth = left.depth[i];
      out.disparity_exact.at<float>(v, u) = std::isfinite(depth) ? static_cast<float>(fb / depth) : kInvalidDisparity;
      const std::int32_t s = left.surface[i];
      const SurfaceKind kind = scene.surfaces[static_cast<std::size_t>(s)].kind;
      const bool facade = kind == SurfaceKind::Facade;
      const bool clutter = kind == SurfaceKind::Leaves || kind == SurfaceKind::Bark || kind == SurfaceKind::Car ||
                           kind == SurfaceKind::Person;
      out.clutter.at<std::uint8_t>(v, u) = clutter ? 255 : 0;
      out.classes.at<std::uint8_t>(v, u) = cityscapesId(kind);
      const std::uint16_t id = facade ? id_of[static_cast<std::size_t>(s - kFirstFacadeSurface)] : 0;
      out.facade_ids.at<std::uint16_t>(v, u) = id;
      out.building.at<std::uint8_t>(v, u) = id > 0 ? 255 : 0;
    }
  out.ground = Plane::fromMetric({Vec3::UnitY(), opt.camera_height_m}, frame.calibration);

  if (opt.mode == Mode::Sgbm) {
    // StereoSGBM as it ran when these scenes were made (no band matching, no texture gate): a fixed reference.
    out.disparity = StereoMatcher(StereoMatcher::Options::plainSgbm()).compute(out.left, out.right);
  } else {
    Random disparity_noise(opt.seed, kDisparityNoiseStream);
    out.disparity = simulateCamera(left, right, frame, opt, disparity_noise);
    if (opt.sky_disparity_fraction > 0.0) {
      Random sky_noise(opt.seed, kSkyDisparityStream);
      addSkyDisparity(left, frame, opt, sky_noise, out.disparity);
    }
  }
  if (opt.color) {
    cv::cvtColor(out.left, out.left_color, cv::COLOR_GRAY2BGR);
    cv::cvtColor(out.right, out.right_color, cv::COLOR_GRAY2BGR);
  }
  return out;
}

cv::Mat noisyBuildingProbability(const cv::Mat& building, const ProbabilityNoise& noise)
{
  if (building.empty() || building.type() != CV_8UC1)
    throw InputError("noisyBuildingProbability: the building mask must be a non-empty CV_8UC1 image");
  if (!(noise.contrast >= 0.0 && noise.smooth_sigma >= 0.0 && noise.smooth_scale_px > 0.0 && noise.pixel_sigma >= 0.0))
    throw InputError("noisyBuildingProbability: contrast and sigmas must be >= 0, smooth_scale_px > 0");
  std::mt19937 rng(noise.seed);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  cv::Mat smooth(building.size(), CV_32FC1);
  for (auto it = smooth.begin<float>(); it != smooth.end<float>(); ++it)
    *it = gauss(rng);
  const double blur_px = noise.smooth_scale_px * building.cols / 500.0;
  cv::GaussianBlur(smooth, smooth, cv::Size(), blur_px, blur_px, cv::BORDER_REFLECT);
  // Blurring white noise shrinks its deviation; rescale the field to the asked one.
  cv::Scalar mean, deviation;
  cv::meanStdDev(smooth, mean, deviation);
  const double gain = deviation[0] > 0.0 ? noise.smooth_sigma / deviation[0] : 0.0;
  cv::Mat probability(building.size(), CV_32FC1);
  for (int v = 0; v < building.rows; ++v)
    for (int u = 0; u < building.cols; ++u) {
      const double sign = building.at<std::uint8_t>(v, u) != 0 ? 1.0 : -1.0;
      const double p = 0.5 + sign * noise.contrast + gain * (smooth.at<float>(v, u) - mean[0]) +
                       noise.pixel_sigma * gauss(rng);
      probability.at<float>(v, u) = static_cast<float>(std::clamp(p, 0.0, 1.0));
    }
  return probability;
}

}  // namespace facade
