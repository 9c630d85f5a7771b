// The classic layout's ray caster and shading (synthetic_classic.h): signed-distance and analytic shapes, the gray
// level of every surface, the per-view buffers and the image.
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

// ---- rendering ---------------------------------------------------------------------------------------------------
constexpr double kSdfHitToleranceM = 1e-4;
constexpr double kSdfLooseToleranceM = 5e-3;  // accepted when the step budget runs out on a grazing ray
constexpr int kSdfMaxSteps = 96;
constexpr double kMinCosIncidence = 0.15;  // footprint stretch limit on grazing surfaces
constexpr double kAmbient = 0.45;
constexpr double kDiffuse = 0.55;
constexpr double kSkyHorizonGray = 212.0;
constexpr double kSkyZenithDropGray = 55.0;
constexpr double kSkyCloudGray = 3.0;
constexpr double kImageNoiseGray = 1.5;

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
Hit castRay(const Scene& scene, const Ray& ray, bool facades_only)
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

}  // namespace facade::synthetic::classic
