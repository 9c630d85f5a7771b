// The street layout's renderer: both views ray cast through screen tiles that list the primitives whose bounds they
// see, shaded in linear RGB (sun with cast shadows, sky light, reflections on glass and paint), then imaged like a
// camera (exposure, a soft shoulder, vignetting, blur, noise, 8 bits), and the ground truth of the left view.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "facade/plane.h"
#include "facade/stereo.h"
#include "synthetic_street.h"

#include "synthetic_street_render.h"

namespace facade {
namespace synthetic {
namespace street {

using Options = SyntheticSceneGenerator::Options;

// ---- rendering -------------------------------------------------------------------------------------------------
constexpr int kTilePx = 16;
constexpr double kNearClipM = 0.05;          // bounds nearer than this to the camera plane are not projected
constexpr double kMaxGroundDepthM = 1500.0;  // beyond, the flat ground would meet the horizon: let the sky show
constexpr double kSdfHitToleranceM = 1e-4;
constexpr double kSdfLooseToleranceM = 5e-3;
constexpr int kSdfMaxSteps = 96;
constexpr double kLeafHoleScaleM = 0.16;  // wavelength of the holes in a leaf clump

// ---- ground ----------------------------------------------------------------------------------------------------
bool inCrossStreet(const Ground& g, double z)
{
  for (const Eigen::Vector2d& c : g.cross_streets)
    if (z >= c.x() && z <= c.y())
      return true;
  return false;
}

bool raised(const Ground& g, double x, double z)
{
  return (x < g.left_kerb_x || x > g.right_kerb_x) && !inCrossStreet(g, z);
}

/// The road, the raised sidewalks and the kerb faces between them.
Hit rayGround(const Ground& g, const Ray& ray)
{
  Hit hit;
  if (ray.direction.y() <= 0.0)
    return hit;
  const double top_y = g.road_y - g.kerb_m;
  const double t_top = (top_y - ray.origin.y()) / ray.direction.y();
  const double t_road = (g.road_y - ray.origin.y()) / ray.direction.y();
  const Vec3 p_top = ray.origin + t_top * ray.direction;
  if (t_top > 0.0 && raised(g, p_top.x(), p_top.z())) {
    hit = {t_top, kSidewalkId};
  } else {
    const Vec3 p_road = ray.origin + t_road * ray.direction;
    if (!raised(g, p_road.x(), p_road.z())) {
      hit = {t_road, kRoadId};
    } else {
      // Between the two heights the ray enters the raised region: through a kerb face.
      double best = t_road;
      const auto face = [&](int axis, double value) {
        if (ray.direction[axis] == 0.0)
          return;
        const double t = (value - ray.origin[axis]) / ray.direction[axis];
        if (t < t_top || t > best)
          return;
        const Vec3 q = ray.origin + (t + 1e-6) * ray.direction;
        if (raised(g, q.x(), q.z()))
          best = t;
      };
      face(0, g.left_kerb_x);
      face(0, g.right_kerb_x);
      for (const Eigen::Vector2d& c : g.cross_streets) {
        face(2, c.x());
        face(2, c.y());
      }
      hit = {best, kKerbId};
    }
  }
  if (hit.t * ray.direction.norm() > kMaxGroundDepthM)
    return {};
  return hit;
}

// ---- primitives --------------------------------------------------------------------------------------------------
double rayFacade(const FacadeRect& f, const Ray& ray)
{
  const double denom = f.outward.dot(ray.direction);
  if (denom >= 0.0)
    return kInf;
  const double t = f.outward.dot(f.origin - ray.origin) / denom;
  if (t <= 0.0)
    return kInf;
  const Vec3 r = ray.origin + t * ray.direction - f.origin;
  const double a = f.along.dot(r), b = -r.y();
  return (a >= 0.0 && a <= f.width_m && b >= 0.0 && b <= f.height_m) ? t : kInf;
}

Vec3 toBoxLocal(const Box& b, const Vec3& v)
{
  return {b.cos_yaw * v.x() - b.sin_yaw * v.z(), v.y(), b.sin_yaw * v.x() + b.cos_yaw * v.z()};
}

Vec3 fromBoxLocal(double cos_yaw, double sin_yaw, const Vec3& v)
{
  return {cos_yaw * v.x() + sin_yaw * v.z(), v.y(), -sin_yaw * v.x() + cos_yaw * v.z()};
}

/// Slab test in the box's frame; the entry parameter (or the exit when starting inside is excluded: boxes are
/// seen from outside).
double rayBox(const Box& b, const Ray& ray, int* axis_out)
{
  const Vec3 o = toBoxLocal(b, ray.origin - b.centre), d = toBoxLocal(b, ray.direction);
  double t0 = -kInf, t1 = kInf;
  int axis = 0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (std::abs(o[i]) > b.half[i])
        return kInf;
      continue;
    }
    double a = (-b.half[i] - o[i]) / d[i], c = (b.half[i] - o[i]) / d[i];
    if (a > c)
      std::swap(a, c);
    if (a > t0) {
      t0 = a;
      axis = i;
    }
    t1 = std::min(t1, c);
  }
  if (!(t0 < t1) || t0 <= 0.0)
    return kInf;
  if (axis_out)
    *axis_out = axis;
  return t0;
}

double rayCylinder(const Cylinder& c, const Ray& ray)
{
  const Vec3 axis = c.b - c.a;
  const double len = axis.norm();
  const Vec3 w = axis / len;
  const Vec3 oc = ray.origin - c.a;
  const Vec3 d_perp = ray.direction - ray.direction.dot(w) * w;
  const Vec3 o_perp = oc - oc.dot(w) * w;
  const double qa = d_perp.squaredNorm(), qb = o_perp.dot(d_perp), qc = o_perp.squaredNorm() - c.radius * c.radius;
  const double disc = qb * qb - qa * qc;
  if (qa <= 0.0 || disc <= 0.0)
    return kInf;
  const double t = (-qb - std::sqrt(disc)) / qa;
  if (t <= 0.0)
    return kInf;
  const double h = (oc + t * ray.direction).dot(w);
  return (h >= 0.0 && h <= len) ? t : kInf;
}

bool insidePlate(const Plate& p, double x, double y)
{
  const double r = p.half_m;
  switch (p.shape) {
    case PlateShape::Disc:
      return x * x + y * y <= r * r;
    case PlateShape::Rectangle:
      return std::abs(x) <= r && std::abs(y) <= 0.75 * r;
    case PlateShape::Triangle: {
      // Point up, side 2r: inside the three edges.
      const double h = std::sqrt(3.0) * r;
      const double yb = y + h / 3.0;  // from the base
      return yb >= 0.0 && yb <= h && std::abs(x) <= r * (1.0 - yb / h);
    }
  }
  return false;
}

double rayPlate(const Plate& p, const Ray& ray)
{
  const double denom = p.normal.dot(ray.direction);
  if (std::abs(denom) < 1e-12)
    return kInf;
  const double t = p.normal.dot(p.centre - ray.origin) / denom;
  if (t <= 0.0)
    return kInf;
  const Vec3 r = ray.origin + t * ray.direction - p.centre;
  return insidePlate(p, r.dot(p.right), r.dot(p.up)) ? t : kInf;
}

/// Whether the clump's surface at \p p is a hole: a 3-D noise field, so both views see the same holes. Holes grow
/// towards the clump's rim (where the surface turns away from the ray), so that its outline is ragged, not round.
bool leafHole(const Clump& c, const Vec3& p, const Vec3& direction)
{
  const Vec3 q = (p - c.centre) / kLeafHoleScaleM;
  const double n = 0.65 * valueNoise3(q, c.salt) + 0.35 * valueNoise3(2.7 * q, c.salt + 7u);
  const double facing = std::abs((p - c.centre).dot(direction)) / (c.radius * direction.norm());
  const double rim = 1.0 - facing;
  return n < 0.22 + 0.65 * c.holes + 0.45 * rim * rim;
}

double rayClump(const Clump& c, const Ray& ray, double t_limit = kInf)
{
  const Vec3 oc = ray.origin - c.centre;
  const double a = ray.direction.squaredNorm(), b = oc.dot(ray.direction), cc = oc.squaredNorm() - c.radius * c.radius;
  const double disc = b * b - a * cc;
  if (disc <= 0.0)
    return kInf;
  const double root = std::sqrt(disc);
  const double t0 = (-b - root) / a, t1 = (-b + root) / a;
  if (t0 >= t_limit)
    return kInf;  // the holes are costly: no need to look at them behind a nearer hit
  if (t0 > 0.0 && !leafHole(c, ray.origin + t0 * ray.direction, ray.direction))
    return t0;
  if (t1 > 0.0 && !leafHole(c, ray.origin + t1 * ray.direction, ray.direction))
    return t1;
  return kInf;
}

// Signed distances of the vehicles and people, in their local frames (x forward, y down, z right).
double roundBox(const Vec3& p, const Vec3& half, double round_m)
{
  const Vec3 q = p.cwiseAbs() - half + Vec3::Constant(round_m);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - round_m;
}

double capsule(const Vec3& p, const Vec3& a, const Vec3& b, double r)
{
  const Vec3 ab = b - a;
  const double h = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - a - h * ab).norm() - r;
}

Vec3 vehicleLocal(const Vehicle& v, const Vec3& p)
{
  const Vec3 r = p - v.ground_centre;
  return {v.cos_yaw * r.x() - v.sin_yaw * r.z(), r.y(), v.sin_yaw * r.x() + v.cos_yaw * r.z()};
}

double vehicleDistance(const Vehicle& v, const Vec3& q, VehiclePart* part)
{
  double d = roundBox(q - v.body_centre, v.body_half, v.kind == VehicleKind::Van ? 0.12 : 0.2);
  VehiclePart which = kBody;
  if (v.kind == VehicleKind::Car) {
    const double cabin = roundBox(q - v.cabin_centre, v.cabin_half, 0.16);
    if (cabin < d) {
      d = cabin;
      which = kCabin;
    }
  }
  constexpr double kTyreHalfWidthM = 0.11;
  for (const double sx : {-1.0, 1.0})
    for (const double sz : {-1.0, 1.0}) {
      const double dx = q.x() - sx * v.wheel_x_m, dy = q.y() + v.wheel_radius_m;
      const double dz = std::abs(q.z() - sz * (0.5 * v.width_m - kTyreHalfWidthM - 0.02)) - kTyreHalfWidthM;
      const double radial = std::hypot(dx, dy) - v.wheel_radius_m;
      const double wheel = std::min(std::max(radial, dz), 0.0) + std::hypot(std::max(radial, 0.0), std::max(dz, 0.0));
      if (wheel < d) {
        d = wheel;
        which = kWheel;
      }
    }
  if (part)
    *part = which;
  return d;
}

Vec3 humanLocal(const Human& h, const Vec3& p)
{
  const Vec3 r = p - h.foot;
  return {h.cos_yaw * r.z() + h.sin_yaw * r.x(), r.y(), -h.sin_yaw * r.z() + h.cos_yaw * r.x()};
}

double humanDistance(const Human& h, const Vec3& q, HumanPart* part)
{
  const double H = h.height_m;
  const double lift = h.cyclist ? 0.25 : 0.0;  // a rider sits above the pedals
  const Vec3 hip(h.cyclist ? -0.15 : 0.0, -0.52 * H - lift, 0.0), shoulder(h.cyclist ? 0.1 : 0.0, -0.8 * H - lift, 0.0);
  const Vec3 head(h.cyclist ? 0.15 : 0.0, -0.93 * H - lift, 0.0);
  double d = capsule(q, hip, shoulder, 0.17);
  HumanPart which = kClothTop;
  const double skull = (q - head).norm() - 0.11;
  if (skull < d) {
    d = skull;
    which = kSkinPart;
  }
  for (const double side : {-1.0, 1.0}) {
    const Vec3 foot = h.cyclist ? Vec3(0.05 * side, -0.3, 0.12 * side) : Vec3(0.08 * side, -0.06, 0.1 * side);
    const double leg = capsule(q, hip + Vec3(0.0, 0.0, 0.09 * side), foot, 0.075);
    if (leg < d) {
      d = leg;
      which = kClothBottom;
    }
    const double arm = capsule(q, shoulder + Vec3(0.0, 0.0, 0.21 * side),
                               h.cyclist ? Vec3(0.5, -1.05, 0.22 * side) : Vec3(0.05, -0.45 * H, 0.24 * side), 0.05);
    if (arm < d) {
      d = arm;
      which = kClothTop;
    }
  }
  if (h.cyclist) {
    constexpr double kWheelR = 0.34, kTube = 0.025;
    for (const double x : {-0.55, 0.55}) {
      const Vec3 c(x, -kWheelR, 0.0);
      const double ring = std::hypot(std::hypot(q.x() - c.x(), q.y() - c.y()) - kWheelR, q.z()) - kTube;
      if (ring < d) {
        d = ring;
        which = kBike;
      }
    }
    const double frame = std::min(capsule(q, Vec3(-0.55, -kWheelR, 0.0), Vec3(-0.1, -0.95, 0.0), 0.03),
                                  capsule(q, Vec3(-0.1, -0.95, 0.0), Vec3(0.55, -kWheelR, 0.0), 0.03));
    if (frame < d) {
      d = frame;
      which = kBike;
    }
  }
  if (part)
    *part = which;
  return d;
}

/// Sphere tracing inside a world box [lo, hi].
template <typename Distance>
double traceBox(const Ray& ray, const Vec3& lo, const Vec3& hi, double t_limit, const Distance& distance)
{
  double t0 = 0.0, t1 = t_limit;
  for (int i = 0; i < 3; ++i) {
    if (ray.direction[i] == 0.0) {
      if (ray.origin[i] < lo[i] || ray.origin[i] > hi[i])
        return kInf;
      continue;
    }
    double a = (lo[i] - ray.origin[i]) / ray.direction[i], b = (hi[i] - ray.origin[i]) / ray.direction[i];
    if (a > b)
      std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (!(t0 < t1))
    return kInf;
  const double step_scale = 1.0 / ray.direction.norm();
  double t = t0, d = kInf;
  for (int step = 0; step < kSdfMaxSteps && t < t1; ++step) {
    d = distance(ray.origin + t * ray.direction);
    if (d < kSdfHitToleranceM)
      return t;
    t += d * step_scale;
  }
  return (t < t1 && d < kSdfLooseToleranceM) ? t : kInf;
}

/// Where the ray enters the primitive's bounds (0 inside), +inf when it misses them.
double rayBoundsEntry(const Primitive& prim, const Ray& ray)
{
  double t0 = 0.0, t1 = kInf;
  for (int i = 0; i < 3; ++i) {
    if (ray.direction[i] == 0.0) {
      if (ray.origin[i] < prim.lo[i] || ray.origin[i] > prim.hi[i])
        return kInf;
      continue;
    }
    double a = (prim.lo[i] - ray.origin[i]) / ray.direction[i], b = (prim.hi[i] - ray.origin[i]) / ray.direction[i];
    if (a > b)
      std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1 ? t0 : kInf;
}

double intersect(const StreetScene& s, const Primitive& prim, const Ray& ray, double t_limit)
{
  switch (prim.kind) {
    case PrimitiveKind::Facade:
      return rayFacade(s.facades[static_cast<std::size_t>(prim.index)], ray);
    case PrimitiveKind::Box:
      return rayBox(s.boxes[static_cast<std::size_t>(prim.index)], ray);
    case PrimitiveKind::Cylinder:
      return rayCylinder(s.cylinders[static_cast<std::size_t>(prim.index)], ray);
    case PrimitiveKind::Plate:
      return rayPlate(s.plates[static_cast<std::size_t>(prim.index)], ray);
    case PrimitiveKind::Clump:
      return rayClump(s.clumps[static_cast<std::size_t>(prim.index)], ray, t_limit);
    case PrimitiveKind::Vehicle: {
      const Vehicle& v = s.vehicles[static_cast<std::size_t>(prim.index)];
      return traceBox(ray, prim.lo, prim.hi, t_limit,
                      [&v](const Vec3& p) { return vehicleDistance(v, vehicleLocal(v, p)); });
    }
    case PrimitiveKind::Human: {
      const Human& h = s.humans[static_cast<std::size_t>(prim.index)];
      return traceBox(ray, prim.lo, prim.hi, t_limit,
                      [&h](const Vec3& p) { return humanDistance(h, humanLocal(h, p)); });
    }
  }
  return kInf;
}

/// The far tree line or roofscape closing an open street, a vertical band at z = backdrop_z_m.
double rayBackdrop(const StreetScene& s, const Ray& ray)
{
  if (ray.direction.z() <= 0.0)
    return kInf;
  const double t = (s.backdrop_z_m - ray.origin.z()) / ray.direction.z();
  const Vec3 p = ray.origin + t * ray.direction;
  const double height =
      (s.backdrop_urban ? 12.0 : 8.0) +
      (s.backdrop_urban ? 10.0 : 14.0) * valueNoise2(p.x() / (s.backdrop_urban ? 25.0 : 12.0), 0.5, s.backdrop_salt);
  return (p.y() <= s.ground.road_y && s.ground.road_y - p.y() <= height) ? t : kInf;
}

// ---- binning -------------------------------------------------------------------------------------------------
struct Bins
{
  int cols = 0, rows = 0;
  std::vector<std::vector<int>> tiles;
};

Bins binPrimitives(const StreetScene& s, const FrameGeometry& frame, const Vec3& camera)
{
  Bins bins;
  bins.cols = (frame.width + kTilePx - 1) / kTilePx;
  bins.rows = (frame.height + kTilePx - 1) / kTilePx;
  bins.tiles.resize(static_cast<std::size_t>(bins.cols * bins.rows));
  const StereoCalibration& c = frame.calibration;
  const Mat3 to_camera = s.rotation.transpose();
  for (std::size_t i = 0; i < s.primitives.size(); ++i) {
    const Primitive& p = s.primitives[i];
    double u0 = kInf, u1 = -kInf, v0 = kInf, v1 = -kInf;
    int behind = 0;
    for (int k = 0; k < 8; ++k) {
      const Vec3 corner((k & 1) ? p.hi.x() : p.lo.x(), (k & 2) ? p.hi.y() : p.lo.y(), (k & 4) ? p.hi.z() : p.lo.z());
      const Vec3 q = to_camera * (corner - camera);
      if (q.z() < kNearClipM) {
        ++behind;
        continue;
      }
      u0 = std::min(u0, c.focal_px * q.x() / q.z() + c.cx_px);
      u1 = std::max(u1, c.focal_px * q.x() / q.z() + c.cx_px);
      v0 = std::min(v0, c.focal_px * q.y() / q.z() + c.cy_px);
      v1 = std::max(v1, c.focal_px * q.y() / q.z() + c.cy_px);
    }
    if (behind == 8)
      continue;
    if (behind > 0) {
      // Straddles the camera plane: its projection is unbounded, take the whole frame.
      u0 = v0 = 0.0;
      u1 = frame.width;
      v1 = frame.height;
    }
    const int tc0 = std::max(0, static_cast<int>(std::floor((u0 - 1.0) / kTilePx)));
    const int tc1 = std::min(bins.cols - 1, static_cast<int>(std::floor((u1 + 1.0) / kTilePx)));
    const int tr0 = std::max(0, static_cast<int>(std::floor((v0 - 1.0) / kTilePx)));
    const int tr1 = std::min(bins.rows - 1, static_cast<int>(std::floor((v1 + 1.0) / kTilePx)));
    for (int tr = tr0; tr <= tr1; ++tr)
      for (int tc = tc0; tc <= tc1; ++tc)
        bins.tiles[static_cast<std::size_t>(tr * bins.cols + tc)].push_back(static_cast<int>(i));
  }
  // Near to far: a near hit then spares the costly tests (leaf holes, sphere tracing) of what it hides.
  std::vector<double> range(s.primitives.size());
  for (std::size_t i = 0; i < s.primitives.size(); ++i)
    range[i] = (camera.cwiseMax(s.primitives[i].lo).cwiseMin(s.primitives[i].hi) - camera).norm();
  for (std::vector<int>& tile : bins.tiles)
    std::stable_sort(tile.begin(), tile.end(), [&range](int a, int b) {
      return range[static_cast<std::size_t>(a)] < range[static_cast<std::size_t>(b)];
    });
  return bins;
}

// ---- views -------------------------------------------------------------------------------------------------------
struct StreetView
{
  View view;                  // depth, surface id, blank: what the simulated camera needs
  std::vector<Rgb> radiance;  // scene radiance, linear
  std::vector<std::uint8_t> class_id;
  std::vector<std::uint8_t> clutter;
  std::vector<int> facade;  // index into StreetScene::facades, -1 = none
};

StreetView renderView(const StreetScene& s, const FrameGeometry& frame, double camera_x_m)
{
  const int n = frame.width * frame.height;
  StreetView out;
  out.view.depth.resize(static_cast<std::size_t>(n));
  out.view.surface.resize(static_cast<std::size_t>(n));
  out.view.blank.resize(static_cast<std::size_t>(n));
  out.radiance.resize(static_cast<std::size_t>(n));
  out.class_id.resize(static_cast<std::size_t>(n));
  out.clutter.resize(static_cast<std::size_t>(n));
  out.facade.resize(static_cast<std::size_t>(n));
  const Vec3 origin = s.rotation * Vec3(camera_x_m, 0.0, 0.0);
  const Bins bins = binPrimitives(s, frame, origin);
  const StereoCalibration& c = frame.calibration;
  for (int v = 0; v < frame.height; ++v)
    for (int u = 0; u < frame.width; ++u) {
      const Ray ray{origin, s.rotation * Vec3((u - c.cx_px) / c.focal_px, (v - c.cy_px) / c.focal_px, 1.0)};
      Hit best = rayGround(s.ground, ray);
      const double backdrop = rayBackdrop(s, ray);
      if (backdrop < best.t)
        best = {backdrop, kBackdropId};
      for (const int i : bins.tiles[static_cast<std::size_t>((v / kTilePx) * bins.cols + u / kTilePx)]) {
        const Primitive& prim = s.primitives[static_cast<std::size_t>(i)];
        if (best.t < kInf && rayBoundsEntry(prim, ray) >= best.t)
          continue;
        const double t = intersect(s, prim, ray, best.t);
        if (t < best.t)
          best = {t, kFirstPrimitiveId + i};
      }
      const auto k = static_cast<std::size_t>(v * frame.width + u);
      const Vec3 view = ray.direction.normalized();
      Shade shade;
      int facade = -1;
      if (best.id == kSkyId) {
        shade.radiance = skyRadiance(s, ray.direction);
        shade.class_id = kSky;
      } else {
        const Vec3 p = ray.origin + best.t * ray.direction;
        if (best.id <= kKerbId) {
          shade = shadeGround(s, best.id, p, view, best.t, c.focal_px);
        } else if (best.id == kBackdropId) {
          shade = shadeBackdrop(s, p, best.t, c.focal_px);
        } else {
          const Primitive& prim = s.primitives[static_cast<std::size_t>(best.id - kFirstPrimitiveId)];
          const auto index = static_cast<std::size_t>(prim.index);
          switch (prim.kind) {
            case PrimitiveKind::Facade:
              shade = shadeFacade(s, s.facades[index], p, view, best.t, c.focal_px);
              facade = prim.index;
              break;
            case PrimitiveKind::Box:
              shade = shadeBox(s, s.boxes[index], p, view, ray, best.t, c.focal_px);
              break;
            case PrimitiveKind::Cylinder:
              shade = shadeCylinder(s, s.cylinders[index], p, view, best.t, c.focal_px);
              break;
            case PrimitiveKind::Plate:
              shade = shadePlate(s, s.plates[index], p, view, best.t, c.focal_px);
              break;
            case PrimitiveKind::Clump:
              shade = shadeClump(s, s.clumps[index], p, view, best.t, c.focal_px);
              break;
            case PrimitiveKind::Vehicle:
              shade = shadeVehicle(s, s.vehicles[index], p, view, best.t, c.focal_px);
              break;
            case PrimitiveKind::Human:
              shade = shadeHuman(s, s.humans[index], p, best.t, c.focal_px);
              break;
          }
        }
      }
      out.view.depth[k] = best.t;
      out.view.surface[k] = best.id;
      out.view.blank[k] = shade.blank ? 1 : 0;
      out.radiance[k] = shade.radiance;
      out.class_id[k] = shade.class_id;
      out.clutter[k] = shade.clutter ? 255 : 0;
      out.facade[k] = facade;
    }
  return out;
}

/// The camera: exposure and white balance, blur, vignetting, a soft shoulder into saturation, sRGB coding, noise.
cv::Mat toColourImage(const StreetScene& s, const StreetView& view, const FrameGeometry& frame, Random& rng)
{
  cv::Mat linear(frame.height, frame.width, CV_32FC3);
  const double half_diagonal = 0.5 * std::hypot(frame.width, frame.height);
  for (int v = 0; v < frame.height; ++v) {
    auto* row = linear.ptr<cv::Vec3f>(v);
    for (int u = 0; u < frame.width; ++u) {
      const double r = std::hypot(u - 0.5 * frame.width, v - 0.5 * frame.height) / half_diagonal;
      const double gain = s.light.exposure * (1.0 - s.vignetting * r * r);
      const Rgb x = gain * view.radiance[static_cast<std::size_t>(v * frame.width + u)].cwiseProduct(s.white_balance);
      row[u] = cv::Vec3f(static_cast<float>(x.z()), static_cast<float>(x.y()), static_cast<float>(x.x()));  // BGR
    }
  }
  // Optical blur scales with the frame: blur_px is for KITTI's 1242 px width.
  const double sigma = s.blur_px * frame.width / 1242.0;
  if (sigma > 0.2)
    cv::GaussianBlur(linear, linear, cv::Size(), sigma, sigma, cv::BORDER_REFLECT);
  cv::Mat image(frame.height, frame.width, CV_8UC3);
  constexpr double kKnee = 0.8;  // linear level where the response starts to roll off into saturation
  for (int v = 0; v < frame.height; ++v) {
    const auto* in = linear.ptr<cv::Vec3f>(v);
    auto* out = image.ptr<cv::Vec3b>(v);
    for (int u = 0; u < frame.width; ++u)
      for (int ch = 0; ch < 3; ++ch) {
        double x = std::max(0.0, static_cast<double>(in[u][ch]));
        if (x > kKnee)
          x = kKnee + (1.0 - kKnee) * (1.0 - std::exp(-(x - kKnee) / (1.0 - kKnee)));
        const double srgb = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
        const double level = 255.0 * srgb;
        const double sigma_level = std::sqrt(s.noise_gain * level + s.read_noise * s.read_noise);
        out[u][ch] = static_cast<std::uint8_t>(std::clamp(std::lround(level + sigma_level * rng.normal()), 0l, 255l));
      }
  }
  return image;
}

Plane groundPlane(const StreetScene& s, const StereoCalibration& calibration)
{
  const Vec3 normal = s.rotation.transpose() * Vec3::UnitY();
  return Plane::fromMetric({normal, s.ground.road_y}, calibration);
}

}  // namespace street

SyntheticScene renderStreetScene(const SyntheticSceneGenerator::Options& opt)
{
  using namespace street;
  const FrameGeometry frame = outputFrame(opt);
  const StreetScene scene = street::sampleStreetScene(opt);
  const StreetView left = renderView(scene, frame, 0.0);
  const StreetView right = renderView(scene, frame, frame.calibration.baseline_m);

  SyntheticScene out;
  out.calibration = frame.calibration;
  Random left_noise(opt.seed, kLeftImageNoiseStream), right_noise(opt.seed, kRightImageNoiseStream);
  const cv::Mat left_colour = toColourImage(scene, left, frame, left_noise);
  const cv::Mat right_colour = toColourImage(scene, right, frame, right_noise);
  cv::cvtColor(left_colour, out.left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(right_colour, out.right, cv::COLOR_BGR2GRAY);
  if (opt.color) {
    out.left_color = left_colour;
    out.right_color = right_colour;
  }

  // Visible facades, numbered 1..N in layout order, with their exact planes in the camera frame.
  std::vector<int> pixels(scene.facades.size(), 0);
  for (const int f : left.facade)
    if (f >= 0)
      ++pixels[static_cast<std::size_t>(f)];
  std::vector<std::uint16_t> id_of(scene.facades.size(), 0);
  const Mat3 to_camera = scene.rotation.transpose();
  for (std::size_t i = 0; i < scene.facades.size(); ++i) {
    if (pixels[i] == 0)
      continue;
    const FacadeRect& f = scene.facades[i];
    SyntheticFacade sf;
    sf.id = static_cast<int>(out.facades.size()) + 1;
    // The plane's normal points from the camera (the origin) towards the wall: against the outward normal.
    sf.metric.normal = to_camera * (-f.outward);
    sf.metric.distance_m = -f.outward.dot(f.origin);
    sf.disparity_plane = Plane::fromMetric(sf.metric, frame.calibration);
    sf.distance_m = sf.metric.distance_m;
    sf.yaw_deg = std::atan2(sf.metric.normal.x(), sf.metric.normal.z()) / kDegToRad;
    sf.tilt_deg = std::asin(std::clamp(sf.metric.normal.y(), -1.0, 1.0)) / kDegToRad;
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
      const auto k = static_cast<std::size_t>(v * frame.width + u);
      const double depth = left.view.depth[k];
      out.disparity_exact.at<float>(v, u) = std::isfinite(depth) ? static_cast<float>(fb / depth) : kInvalidDisparity;
      const std::uint16_t id = left.facade[k] >= 0 ? id_of[static_cast<std::size_t>(left.facade[k])] : 0;
      out.facade_ids.at<std::uint16_t>(v, u) = id;
      out.building.at<std::uint8_t>(v, u) = id > 0 ? 255 : 0;
      out.clutter.at<std::uint8_t>(v, u) = left.clutter[k];
      out.classes.at<std::uint8_t>(v, u) = left.class_id[k];
    }
  out.ground = groundPlane(scene, frame.calibration);

  if (opt.mode == SyntheticSceneGenerator::Mode::Sgbm) {
    // The matcher a robot would run on this camera (unlike the classic layout's frozen plain SGBM).
    out.disparity =
        StereoMatcher(StereoMatcher::Options::forCalibration(frame.calibration)).compute(out.left, out.right);
  } else {
    Random disparity_noise(opt.seed, kDisparityNoiseStream);
    out.disparity = simulateCamera(left.view, right.view, frame, opt, disparity_noise);
    if (opt.sky_disparity_fraction > 0.0) {
      Random sky_noise(opt.seed, kSkyDisparityStream);
      addSkyDisparity(left.view, frame, opt, sky_noise, out.disparity);
    }
  }
  return out;
}

}  // namespace synthetic
}  // namespace facade
