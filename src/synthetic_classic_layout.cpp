// The classic layout's sampling (synthetic_classic.h): buildings (single faces and corners), their styles and
// low-texture patches, clutter in front (trees, cars, people) and the ground.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "facade/errors.h"
#include "synthetic_classic.h"
#include "synthetic_common.h"

namespace facade::synthetic::classic {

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

// ---- lighting and reflections, drawn per scene -----------------------------------------------------------------
constexpr double kMinSunElevationDeg = 25.0;
constexpr double kMaxSunElevationDeg = 60.0;
constexpr double kMinGlareGray = 200.0;  // sun on glass
constexpr double kMaxGlareGray = 240.0;
constexpr double kMinWetGray = 160.0;  // a wet patch of road mirroring the sky
constexpr double kMaxWetGray = 205.0;

// ---- low-texture patches (the simulated camera drops them) ------------------------------------------------------
constexpr int kMaxFacadeBlanks = 3;  // low-texture patches per facade (blank wall, window glare)
constexpr double kGroundBlankProbability = 0.6;
constexpr double kFacadeGlareProbability = 0.35;  // the other blank patches are plain wall
constexpr double kGroundGlareProbability = 0.3;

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

}  // namespace facade::synthetic::classic
