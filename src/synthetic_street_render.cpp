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

namespace facade {
namespace synthetic {
namespace {

using Options = SyntheticSceneGenerator::Options;
using namespace street;

// ---- rendering -------------------------------------------------------------------------------------------------
constexpr int kTilePx = 16;
constexpr double kNearClipM = 0.05;          // bounds nearer than this to the camera plane are not projected
constexpr double kMaxGroundDepthM = 1500.0;  // beyond, the flat ground would meet the horizon: let the sky show
constexpr double kShadowBiasM = 0.01;
constexpr double kMinCosIncidence = 0.15;  // footprint stretch limit on grazing surfaces
constexpr double kSdfHitToleranceM = 1e-4;
constexpr double kSdfLooseToleranceM = 5e-3;
constexpr int kSdfMaxSteps = 96;
constexpr double kNormalEpsilonM = 1e-3;
constexpr double kLeafHoleScaleM = 0.16;  // wavelength of the holes in a leaf clump
constexpr double kOppositeStreetRadiance = 0.25;  // what glass mirrors below the horizon, relative to the sky light

// Surface ids: the simulated camera's occlusion test treats one id as one convex surface.
constexpr int kSkyId = 0;
constexpr int kRoadId = 1;
constexpr int kSidewalkId = 2;
constexpr int kKerbId = 3;
constexpr int kBackdropId = 4;
constexpr int kFirstPrimitiveId = 5;

struct Ray
{
  Vec3 origin;
  Vec3 direction;  // camera z component 1: the ray parameter is the camera depth
};

struct Hit
{
  double t = kInf;
  int id = kSkyId;
};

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
double rayBox(const Box& b, const Ray& ray, int* axis_out = nullptr)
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

enum VehiclePart
{
  kBody,
  kCabin,
  kWheel
};

double vehicleDistance(const Vehicle& v, const Vec3& q, VehiclePart* part = nullptr)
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

enum HumanPart
{
  kClothTop,
  kClothBottom,
  kSkinPart,
  kBike
};

double humanDistance(const Human& h, const Vec3& q, HumanPart* part = nullptr)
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

template <typename Distance>
Vec3 gradient(const Vec3& p, const Distance& distance)
{
  Vec3 g;
  for (int i = 0; i < 3; ++i) {
    Vec3 e = Vec3::Zero();
    e[i] = kNormalEpsilonM;
    g[i] = distance(p + e) - distance(p - e);
  }
  return g.normalized();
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
      return traceBox(ray, prim.lo, prim.hi, t_limit, [&v](const Vec3& p) { return vehicleDistance(v, vehicleLocal(v, p)); });
    }
    case PrimitiveKind::Human: {
      const Human& h = s.humans[static_cast<std::size_t>(prim.index)];
      return traceBox(ray, prim.lo, prim.hi, t_limit, [&h](const Vec3& p) { return humanDistance(h, humanLocal(h, p)); });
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
  const double height = (s.backdrop_urban ? 12.0 : 8.0) +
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

// ---- light -------------------------------------------------------------------------------------------------------
Rgb skyRadiance(const StreetScene& s, const Vec3& direction)
{
  const Lighting& l = s.light;
  const Vec3 d = direction.normalized();
  const double elevation = std::max(0.0, -d.y());
  const Rgb horizon(1.0, 1.0, 1.0);
  const Rgb zenith = l.overcast ? Rgb(0.8, 0.82, 0.86) : Rgb(0.22, 0.42, 0.95);
  const Rgb base = horizon + (zenith - horizon) * std::pow(elevation, 0.45);
  const double level = 3.0 * l.sky.mean() + 0.15 * l.sun.mean();
  // Clouds on a layer high above: their texture shrinks towards the horizon, as real cloud fields do.
  const double to_layer = 1.0 / std::max(elevation, 0.04);
  const double cx = d.x() * to_layer, cz = d.z() * to_layer;
  const double cloud_field = 0.6 * valueNoise2(cx * 0.6, cz * 0.6, l.sky_salt) +
                             0.3 * valueNoise2(cx * 1.9, cz * 1.9, l.sky_salt + 1u) +
                             0.1 * valueNoise2(cx * 6.0, cz * 6.0, l.sky_salt + 2u);
  const double cover = std::clamp((cloud_field - (1.0 - l.cloud_cover)) * 4.0, 0.0, 1.0);
  const double cos_sun = d.dot(l.to_sun);
  const Rgb cloud = Rgb(0.95, 0.95, 0.95) * (1.0 + 0.3 * std::max(0.0, cos_sun)) - Rgb::Constant(0.25 * cloud_field);
  Rgb sky = level * (base * (1.0 - cover) + cloud * cover);
  const double glow = 1.5 * std::exp((cos_sun - 1.0) * 60.0) + 0.35 * std::exp((cos_sun - 1.0) * 5.0);
  return sky + glow * l.sun * (1.0 - 0.7 * cover);
}

double fresnel(double cos_incidence)
{
  const double m = 1.0 - std::clamp(std::abs(cos_incidence), 0.0, 1.0);
  return 0.04 + 0.96 * m * m * m * m * m;
}

/// What a mirror facing \p normal shows of the world: the sky above the horizon, the far side of the street below.
Rgb mirrored(const StreetScene& s, const Vec3& view, const Vec3& normal)
{
  const Vec3 r = view - 2.0 * view.dot(normal) * normal;
  if (r.y() < -0.02)
    return skyRadiance(s, r);
  return kOppositeStreetRadiance * (s.light.sky + 0.3 * s.light.sun);
}

/// Whether a shadow ray is stopped by the clump: only its entry side is tested, the far side hardly adds to a shadow.
bool shadowClump(const Clump& c, const Ray& ray)
{
  const Vec3 oc = ray.origin - c.centre;
  const double b = oc.dot(ray.direction), cc = oc.squaredNorm() - c.radius * c.radius;
  const double disc = b * b - cc;  // the sun direction is a unit vector
  if (disc <= 0.0)
    return false;
  const double t0 = -b - std::sqrt(disc);
  return t0 > 0.0 && !leafHole(c, ray.origin + t0 * ray.direction, ray.direction);
}

/// 1 where the sun reaches \p p, 0 in the shadow of a building, a plant or a vehicle (their boxes).
double sunlight(const StreetScene& s, const Vec3& p)
{
  const Ray ray{p, s.light.to_sun};
  for (const Box& b : s.blocks)
    if (rayBox(b, ray) < kInf)
      return 0.0;
  for (const Plant& plant : s.plants) {
    const Vec3 oc = ray.origin - plant.centre;
    const double b = oc.dot(ray.direction), c = oc.squaredNorm() - plant.radius * plant.radius;
    if (b * b - c <= 0.0 || (b > 0.0 && c > 0.0))
      continue;
    for (int i = plant.first_clump; i < plant.first_clump + plant.clump_count; ++i)
      if (shadowClump(s.clumps[static_cast<std::size_t>(i)], ray))
        return 0.0;
  }
  for (const Vehicle& v : s.vehicles) {
    Box box;
    box.centre = v.ground_centre + Vec3(0.0, -0.5 * v.height_m, 0.0);
    box.cos_yaw = v.cos_yaw;
    box.sin_yaw = v.sin_yaw;
    box.half = Vec3(0.5 * v.length_m, 0.5 * v.height_m, 0.5 * v.width_m);
    if (rayBox(box, ray) < kInf)
      return 0.0;
  }
  return 1.0;
}

/// Radiance of a lambertian surface of \p albedo with normal \p n (unit, towards the viewer) at \p p.
Rgb lit(const StreetScene& s, const Vec3& p, const Vec3& n, const Rgb& albedo, double occlusion = 1.0)
{
  const double cos_sun = n.dot(s.light.to_sun);
  const double direct = cos_sun > 0.0 ? cos_sun * sunlight(s, p + kShadowBiasM * n) : 0.0;
  const double sky_view = occlusion * (0.55 + 0.45 * std::max(-1.0, std::min(1.0, -n.y())));
  return albedo.cwiseProduct(direct * s.light.sun + sky_view * s.light.sky);
}

double footprint(double depth, double focal_px, double cos_incidence)
{
  return depth / focal_px / std::max(std::abs(cos_incidence), kMinCosIncidence);
}

bool inBlank(const std::vector<Blank>& blanks, double x, double y)
{
  for (const Blank& b : blanks) {
    const double dx = (x - b.cx) / b.rx, dy = (y - b.cy) / b.ry;
    if (dx * dx + dy * dy < 1.0)
      return true;
  }
  return false;
}

// ---- materials ---------------------------------------------------------------------------------------------------
struct Shade
{
  Rgb radiance = Rgb::Zero();
  std::uint8_t class_id = kUnlabelled;
  bool blank = false;
  bool facade = false;
  bool clutter = false;
};

/// A facade's reflectance at (a, b) metres (along, up), and its glass: \p glass in [0, 1] is how much of the pixel is
/// window pane, whose look is the interior (\p interior) plus the mirrored world.
Rgb facadeAlbedo(const FacadeMaterial& m, double height_m, double a, double b, double fp,
                 double& glass, Rgb& interior)
{
  glass = 0.0;
  interior = Rgb::Zero();
  Rgb wall = m.albedo;
  switch (m.wall) {
    case WallKind::Brick:
    case WallKind::Stone: {
      const double row = std::floor(b / m.block_h_m);
      const double offset = (static_cast<std::int64_t>(row) & 1) ? 0.5 * m.block_w_m : 0.0;
      const double joint = 1.0 - (1.0 - filteredPulse(b, m.block_h_m, m.joint_m, fp)) *
                                     (1.0 - filteredPulse(a + offset, m.block_w_m, m.joint_m, fp));
      const double variation =
          resolvable(m.block_w_m, fp) * 0.25 *
          (cellValue(static_cast<std::int64_t>(std::floor((a + offset) / m.block_w_m)), static_cast<std::int64_t>(row), 3,
                     m.salt) -
           0.5);
      wall = wall * (1.0 + variation) * (1.0 - joint) + Rgb(0.55, 0.53, 0.5) * joint;
      break;
    }
    case WallKind::Panels: {
      const double joint = 1.0 - (1.0 - filteredPulse(a, m.bay_m * 0.5, 0.03, fp)) *
                                     (1.0 - filteredPulse(b, 0.5 * m.floor_m, 0.03, fp));
      wall *= 1.0 - 0.35 * joint;
      break;
    }
    case WallKind::Plaster:
    case WallKind::Glass:
      break;
  }
  static constexpr Octave kStains[] = {{6.0, 0.08}, {1.5, 0.06}, {0.4, 0.05}, {0.08, 0.05}};
  wall *= 1.0 + fbm2(a, b, kStains, fp, m.salt);
  // Weathering: darker near the ground and in streaks running down from the sills.
  static constexpr Octave kStreaks[] = {{0.8, 1.0}};
  const double streak = 0.5 + 0.5 * fbm2(a, b * 0.08, kStreaks, fp, m.salt + 3u);
  wall *= 1.0 - m.dirt * (0.5 * std::exp(-b / 1.2) + 0.25 * streak);
  // Plinth, string courses between the storeys, the cornice at the top: the trim colour, with a shadow line below.
  constexpr double kPlinthM = 0.5, kCourseM = 0.22, kCorniceM = 0.6;
  if (b < kPlinthM)
    wall = 0.6 * m.trim + Rgb::Constant(0.05);
  const double upper = b - m.ground_floor_m;
  const double course = upper > -kCourseM ? filteredPulse(upper + kCourseM, m.floor_m, kCourseM, fp) : 0.0;
  const double cornice = filteredPulse(b - (height_m - kCorniceM), 1e6, kCorniceM, fp);
  const double band = std::min(1.0, course + cornice);
  const double under = filteredPulse(upper + kCourseM + 0.06, m.floor_m, 0.06, fp);
  wall = wall * (1.0 - band) + m.trim * band * 0.95;
  wall *= 1.0 - 0.35 * under;

  if (!m.windows)
    return wall;
  // The ground floor: a shop front (glazing and a sign band) or a door and windows.
  double pane = 0.0, frame = 0.0;
  std::int64_t cell_x = static_cast<std::int64_t>(std::floor(a / m.bay_m)), cell_y = -1;
  if (b < m.ground_floor_m) {
    if (m.shop_front) {
      const double sign_lo = m.ground_floor_m - 0.9, sign_hi = m.ground_floor_m - 0.3;
      if (b > sign_lo && b < sign_hi)
        return m.accent * (1.0 + 0.5 * filteredPulse(a, 0.6, 0.35, fp) * (b > sign_lo + 0.15 && b < sign_hi - 0.15));
      const double pillar = 0.35;
      pane = filteredPulse(a - pillar, m.bay_m * 1.5, m.bay_m * 1.5 - 2.0 * pillar, fp) *
             filteredPulse(b - 0.4, 1e6, sign_lo - 0.55, fp);
      frame = filteredPulse(a - pillar + 0.06, m.bay_m * 1.5, m.bay_m * 1.5 - 2.0 * pillar + 0.12, fp) *
                  filteredPulse(b - 0.34, 1e6, sign_lo - 0.43, fp) -
              pane;
      cell_x = static_cast<std::int64_t>(std::floor(a / (1.5 * m.bay_m)));
    } else {
      constexpr double kDoorHalfM = 0.6, kDoorM = 2.3;
      if (std::abs(a - m.door_along_m) < kDoorHalfM && b < kDoorM)
        return Rgb(0.12, 0.07, 0.04) * (1.0 + 0.4 * filteredPulse(a - m.door_along_m + kDoorHalfM, 0.4, 0.05, fp));
      const double x0 = 0.5 * (m.bay_m - m.window_w_m);
      pane = filteredPulse(a - x0, m.bay_m, m.window_w_m, fp) * filteredPulse(b - 1.2, 1e6, m.ground_floor_m - 2.0, fp);
      frame = filteredPulse(a - x0 + m.frame_m, m.bay_m, m.window_w_m + 2.0 * m.frame_m, fp) *
                  filteredPulse(b - 1.2 + m.frame_m, 1e6, m.ground_floor_m - 2.0 + 2.0 * m.frame_m, fp) -
              pane;
    }
  } else if (b < height_m - kCorniceM - 0.3) {
    const double x0 = 0.5 * (m.bay_m - m.window_w_m);
    const double y = upper - m.sill_m;
    cell_y = static_cast<std::int64_t>(std::floor(upper / m.floor_m));
    pane = filteredPulse(a - x0, m.bay_m, m.window_w_m, fp) * filteredPulse(y, m.floor_m, m.window_h_m, fp);
    frame = filteredPulse(a - x0 + m.frame_m, m.bay_m, m.window_w_m + 2.0 * m.frame_m, fp) *
                filteredPulse(y + m.frame_m, m.floor_m, m.window_h_m + 2.0 * m.frame_m, fp) -
            pane;
    // The sill below each window.
    const double sill = filteredPulse(a - x0 + 0.1, m.bay_m, m.window_w_m + 0.2, fp) *
                        filteredPulse(y + m.frame_m + 0.08, m.floor_m, 0.08, fp);
    frame = std::min(1.0 - pane, std::max(0.0, frame) + sill);
  }
  frame = std::max(0.0, frame);
  if (pane + frame <= 0.0)
    return wall;
  // Behind the glass: a dark room, or a curtain or blind (per window, from the window's cell).
  const double pick = cellValue(cell_x, cell_y, 11, m.salt);
  const double local_y = b - (cell_y < 0 ? 0.0 : m.ground_floor_m + cell_y * m.floor_m + m.sill_m);
  if (pick < m.curtain_probability) {
    const double drop = m.window_h_m * (0.3 + 0.7 * cellValue(cell_x, cell_y, 12, m.salt));
    const Rgb curtain = Rgb(0.55, 0.52, 0.45) * (0.6 + 0.6 * cellValue(cell_x, cell_y, 13, m.salt));
    const bool covered = local_y > m.window_h_m - drop;
    interior = covered ? Rgb(curtain * (1.0 + 0.15 * filteredPulse(a, 0.12, 0.06, fp))) : Rgb::Constant(0.03);
  } else {
    interior = Rgb::Constant(0.02 + 0.05 * cellValue(cell_x, cell_y, 14, m.salt));
  }
  glass = pane;
  return wall * (1.0 - pane - frame) + m.trim * frame;
}

Shade shadeFacade(const StreetScene& s, const FacadeRect& f, const Vec3& p, const Vec3& view, double depth,
                  double focal_px)
{
  Shade out;
  out.class_id = kBuilding;
  out.facade = true;
  const Vec3 r = p - f.origin;
  const double a = f.along.dot(r), b = -r.y();
  const double fp = footprint(depth, focal_px, view.dot(f.outward));
  if (inBlank(f.material.blanks, a, b)) {
    out.blank = true;
    out.radiance = lit(s, p, f.outward, f.material.albedo);
    return out;
  }
  double glass = 0.0;
  Rgb interior;
  const Rgb albedo = facadeAlbedo(f.material, f.height_m, a, b, fp, glass, interior);
  out.radiance = lit(s, p, f.outward, albedo);
  if (glass > 0.0) {
    const double k = fresnel(view.dot(f.outward));
    const Rgb behind = interior.cwiseProduct(s.light.sky + 0.3 * s.light.sun);
    out.radiance += glass * ((1.0 - k) * behind + k * mirrored(s, view, f.outward));
  }
  return out;
}

Shade shadeGround(const StreetScene& s, int id, const Vec3& p, const Vec3& view, double depth, double focal_px)
{
  const Ground& g = s.ground;
  Shade out;
  const double fp = footprint(depth, focal_px, view.y());
  const bool left = p.x() < 0.5 * (g.left_kerb_x + g.right_kerb_x);
  if (id == kKerbId) {
    out.class_id = kSidewalk;
    static constexpr Octave kConcrete[] = {{0.5, 0.08}, {0.05, 0.08}};
    const Vec3 n = std::abs(p.x() - g.left_kerb_x) < 1e-3 ? Vec3::UnitX()
                   : std::abs(p.x() - g.right_kerb_x) < 1e-3 ? Vec3(-Vec3::UnitX())
                   : inCrossStreet(g, p.z() - 1e-3) ? Vec3::UnitZ() : Vec3(-Vec3::UnitZ());
    const Rgb albedo = Rgb(0.42, 0.41, 0.39) * (1.0 + fbm2(p.x() + p.z(), p.y(), kConcrete, fp, g.salt + 9u));
    out.radiance = lit(s, p, n.dot(view) < 0.0 ? n : Vec3(-n), albedo);
    return out;
  }
  const Vec3 up = -Vec3::UnitY();
  if (id == kSidewalkId) {
    const double from_kerb = left ? g.left_kerb_x - p.x() : p.x() - g.right_kerb_x;
    const double sidewalk = left ? g.left_sidewalk_m : g.right_sidewalk_m;
    const bool grass = (left ? g.left_grass : g.right_grass) && from_kerb > sidewalk;
    if (grass) {
      out.class_id = kTerrain;
      static constexpr Octave kGrass[] = {{3.0, 0.25}, {0.6, 0.2}, {0.1, 0.3}, {0.03, 0.3}};
      const double n = fbm2(p.x(), p.z(), kGrass, fp, g.salt + 5u);
      const Rgb dry(0.16, 0.13, 0.07);
      const double mix = std::clamp(0.5 + 1.5 * fbm2(p.x() * 0.3, p.z() * 0.3, kGrass, fp, g.salt + 6u), 0.0, 1.0);
      out.radiance = lit(s, p, up, (g.grass * (1.0 - 0.5 * mix) + dry * 0.5 * mix) * (1.0 + n));
      return out;
    }
    out.class_id = kSidewalk;
    // Paving: tiles in rows along the street, joints darker, each stone a little different.
    const double tile = g.paving_tile_m;
    const double row = std::floor(p.z() / tile);
    const double shift = (static_cast<std::int64_t>(row) & 1) ? 0.5 * tile : 0.0;
    const double joint = 1.0 - (1.0 - filteredPulse(p.z(), tile, 0.012, fp)) *
                                   (1.0 - filteredPulse(p.x() + shift, tile * 1.5, 0.012, fp));
    const double stone = resolvable(tile, fp) * 0.3 *
                         (cellValue(static_cast<std::int64_t>(std::floor((p.x() + shift) / (1.5 * tile))),
                                    static_cast<std::int64_t>(row), 21, g.salt) - 0.5);
    static constexpr Octave kGrit[] = {{1.5, 0.08}, {0.05, 0.1}};
    const Rgb albedo = g.paving * (1.0 + stone + fbm2(p.x(), p.z(), kGrit, fp, g.salt + 7u)) * (1.0 - 0.45 * joint);
    out.radiance = lit(s, p, up, albedo);
    return out;
  }
  out.class_id = kRoad;
  if (inBlank(g.wet, p.x(), p.z())) {
    out.blank = true;
    out.radiance = 0.5 * lit(s, p, up, g.asphalt) + 0.5 * mirrored(s, view, up);
    return out;
  }
  static constexpr Octave kAsphalt[] = {{8.0, 0.12}, {2.0, 0.1}, {0.4, 0.1}, {0.08, 0.15}, {0.02, 0.15}};
  Rgb albedo = g.asphalt * (1.0 + fbm2(p.x(), p.z(), kAsphalt, fp, g.salt));
  // Patches of newer asphalt.
  if (cellValue(static_cast<std::int64_t>(std::floor(p.x() / 3.0)), static_cast<std::int64_t>(std::floor(p.z() / 7.0)), 4,
                g.salt) < 0.12)
    albedo *= 0.75;
  // Worn lane centres: the tyres polish two darker stripes per lane.
  const double lane = std::fmod(p.x() - g.left_kerb_x + 100.0 * g.lane_width_m, g.lane_width_m) / g.lane_width_m;
  albedo *= 1.0 - 0.12 * (std::exp(-std::pow((lane - 0.3) / 0.08, 2)) + std::exp(-std::pow((lane - 0.7) / 0.08, 2)));
  const Rgb paint(0.7, 0.7, 0.66);
  double mark = 0.0;
  const double centre_x = 0.5 * (g.left_kerb_x + g.right_kerb_x);
  if (g.centre_line)
    mark += filteredPulse(p.x() - centre_x + 0.06, 1e6, 0.12, fp) * filteredPulse(p.z(), 9.0, 3.0, fp);
  if (g.edge_lines) {
    mark += filteredPulse(p.x() - g.left_kerb_x - 0.3, 1e6, 0.12, fp);
    mark += filteredPulse(p.x() - g.right_kerb_x + 0.42, 1e6, 0.12, fp);
  }
  if (g.zebra && !g.cross_streets.empty()) {
    const double z0 = g.cross_streets.front().x() - 4.5;
    mark += filteredPulse(p.z() - z0, 1e6, 3.0, fp) * filteredPulse(p.x() - g.left_kerb_x - 0.5, 1.0, 0.5, fp);
  }
  albedo = albedo * (1.0 - std::min(1.0, mark)) + paint * std::min(1.0, mark);
  // Tram tracks: two rails of a 1.435 m gauge per track, polished steel heads next to their grooves.
  Rgb spec = Rgb::Zero();
  if (g.tram)
    for (const double track : {-1.6, 1.6})
      for (const double rail : {-0.7175, 0.7175}) {
        const double x = p.x() - (g.tram_x_m + track + rail);
        const double head = filteredPulse(x + 0.035, 1e6, 0.07, fp), groove = filteredPulse(x - 0.035, 1e6, 0.04, fp);
        albedo = albedo * (1.0 - head - groove) + Rgb(0.3, 0.3, 0.3) * head + Rgb(0.03, 0.03, 0.03) * groove;
        spec += head * 0.3 * mirrored(s, view, up);
      }
  out.radiance = lit(s, p, up, albedo) + spec;
  return out;
}

Shade shadeClump(const StreetScene& s, const Clump& c, const Vec3& p, const Vec3& view, double depth, double focal_px)
{
  Shade out;
  out.class_id = kVegetation;
  out.clutter = true;
  Vec3 n = (p - c.centre).normalized();
  if (n.dot(view) > 0.0)
    n = -n;  // the inside of the far wall of the clump, seen through a hole
  // Each leaf tilts its own way: perturb the normal with a 3-D noise at leaf size.
  const Vec3 q = p / 0.09;
  const Vec3 wobble(valueNoise3(q, c.salt + 1u) - 0.5, valueNoise3(q, c.salt + 2u) - 0.5, valueNoise3(q, c.salt + 3u) - 0.5);
  n = (n + 1.4 * wobble).normalized();
  if (n.dot(view) > 0.0)
    n = (n - 2.0 * n.dot(view) * view).normalized();
  const double fp = footprint(depth, focal_px, 1.0);
  static constexpr Octave kLeaves[] = {{0.4, 0.25}, {0.12, 0.35}, {0.04, 0.35}};
  const Rgb albedo = c.albedo * std::max(0.2, 1.0 + fbm3(p, kLeaves, fp, c.salt + 4u));
  const Plant& plant = s.plants[static_cast<std::size_t>(c.plant)];
  const double outer = std::clamp((p - plant.centre).norm() / std::max(plant.radius, 1e-6), 0.0, 1.0);
  out.radiance = lit(s, p, n, albedo, 0.35 + 0.65 * outer);
  return out;
}

Shade shadeCylinder(const StreetScene& s, const Cylinder& c, const Vec3& p, const Vec3& view, double depth,
                    double focal_px)
{
  Shade out;
  out.class_id = c.class_id;
  out.clutter = true;
  const Vec3 w = (c.b - c.a).normalized();
  const Vec3 r = p - c.a;
  Vec3 n = (r - r.dot(w) * w).normalized();
  if (n.dot(view) > 0.0)
    n = -n;
  const double fp = footprint(depth, focal_px, n.dot(view));
  Rgb albedo = c.albedo;
  if (c.kind == CylinderKind::Trunk) {
    static constexpr Octave kBark[] = {{0.5, 0.2}, {0.08, 0.3}, {0.02, 0.2}};
    const double around = std::atan2(n.x(), n.z()) * c.radius;
    albedo *= std::max(0.2, 1.0 + fbm2(around * 3.0, r.dot(w), kBark, fp, c.salt));
    out.radiance = lit(s, p, n, albedo);
  } else {
    out.radiance = lit(s, p, n, albedo) + 0.3 * fresnel(n.dot(view)) * mirrored(s, view, n);
  }
  return out;
}

Shade shadeBox(const StreetScene& s, const Box& b, const Vec3& p, const Vec3& view, const Ray& ray, double depth,
               double focal_px)
{
  Shade out;
  out.class_id = b.class_id;
  out.clutter = b.class_id != kBuilding;
  int axis = 0;
  rayBox(b, ray, &axis);
  const Vec3 local = toBoxLocal(b, p - b.centre);
  Vec3 n_local = Vec3::Zero();
  n_local[axis] = local[axis] > 0.0 ? 1.0 : -1.0;
  const Vec3 n = fromBoxLocal(b.cos_yaw, b.sin_yaw, n_local);
  const double fp = footprint(depth, focal_px, n.dot(view));
  Rgb albedo = b.albedo;
  Rgb emitted = Rgb::Zero();
  switch (b.kind) {
    case BoxKind::Balcony: {
      // A railing of bars over a slab edge.
      const double bars = filteredPulse(local.x() + local.z(), 0.12, 0.03, fp);
      albedo = local.y() > b.half.y() - 0.2 ? Rgb(b.albedo * 0.8) : Rgb(b.albedo * (1.0 - 0.5 * bars));
      break;
    }
    case BoxKind::LampHead:
      if (n_local.y() > 0.5)
        emitted = Rgb(0.4, 0.38, 0.3);  // the diffuser seen from below
      break;
    case BoxKind::TrafficLight: {
      // Three lamps on the face towards the road users; one of them lit.
      const int lit_lamp = static_cast<int>(b.salt % 3u);
      if (axis == 2 && n_local.z() < 0.0)
        for (int k = 0; k < 3; ++k) {
          const double cy = (k - 1) * 0.28;
          if (std::hypot(local.x(), local.y() - cy) < 0.1) {
            const Rgb colour = k == 0 ? Rgb(1.0, 0.1, 0.05) : k == 1 ? Rgb(1.0, 0.6, 0.05) : Rgb(0.1, 0.9, 0.3);
            emitted = k == lit_lamp ? Rgb(3.0 * colour) : Rgb(0.05 * colour);
          }
        }
      break;
    }
  }
  out.radiance = lit(s, p, n, albedo) + emitted.cwiseProduct(s.light.sky + 0.2 * s.light.sun);
  return out;
}

Shade shadePlate(const StreetScene& s, const Plate& plate, const Vec3& p, const Vec3& view, double depth,
                 double focal_px)
{
  Shade out;
  out.class_id = kTrafficSign;
  out.clutter = true;
  const bool front = plate.normal.dot(view) < 0.0;
  const Vec3 n = front ? plate.normal : Vec3(-plate.normal);
  const Vec3 r = p - plate.centre;
  const double x = r.dot(plate.right), y = r.dot(plate.up);
  Rgb albedo(0.45, 0.45, 0.45);
  if (front) {
    // The border is the part of the plate outside a copy shrunk by 20 %.
    Plate inner = plate;
    inner.half_m *= 0.8;
    albedo = insidePlate(inner, x, y) ? plate.face : plate.border;
    const double fp = footprint(depth, focal_px, n.dot(view));
    if (insidePlate(inner, x, y) && plate.shape != PlateShape::Triangle)
      albedo *= 1.0 - 0.8 * filteredPulse(x + 0.05, 1e6, 0.1, fp) * (std::abs(y) < 0.5 * inner.half_m);
  }
  out.radiance = lit(s, p, n, albedo);
  return out;
}

Shade shadeVehicle(const StreetScene& s, const Vehicle& v, const Vec3& p, const Vec3& view, double depth,
                   double focal_px)
{
  Shade out;
  out.class_id = v.kind == VehicleKind::Van ? kTruck : kCar;
  out.clutter = true;
  const auto distance = [&v](const Vec3& x) { return vehicleDistance(v, vehicleLocal(v, x)); };
  const Vec3 n = gradient(p, distance);
  const Vec3 q = vehicleLocal(v, p);
  VehiclePart part;
  vehicleDistance(v, q, &part);
  const Vec3 n_local(v.cos_yaw * n.x() - v.sin_yaw * n.z(), n.y(), v.sin_yaw * n.x() + v.cos_yaw * n.z());
  const double fp = footprint(depth, focal_px, n.dot(view));
  if (part == kWheel) {
    const double radial = std::hypot(std::abs(q.x()) - v.wheel_x_m, q.y() + v.wheel_radius_m) / v.wheel_radius_m;
    const Rgb albedo = radial < 0.6 && std::abs(n_local.z()) > 0.7 ? Rgb(0.35, 0.35, 0.36) : Rgb(0.03, 0.03, 0.03);
    out.radiance = lit(s, p, n, albedo);
    return out;
  }
  const double top = v.body_centre.y() - v.body_half.y();  // y of the top of the body (y down)
  bool window = false;
  if (v.kind == VehicleKind::Car)
    window = part == kCabin && std::abs(n_local.y()) < 0.75 && q.y() > v.cabin_centre.y() - v.cabin_half.y() + 0.06;
  else
    window = std::abs(n_local.y()) < 0.75 && q.y() < -(v.height_m - 0.9) && q.y() > -(v.height_m - 0.12) &&
             (q.x() > 0.5 * v.length_m - 1.3 || std::abs(n_local.x()) > 0.7);
  Rgb albedo = v.paint;
  Rgb emitted = Rgb::Zero();
  const double end = std::abs(q.x()) - (0.5 * v.length_m - 0.08);
  if (!window && end > 0.0 && std::abs(n_local.x()) > 0.6) {
    const bool front = q.x() * n_local.x() > 0.0 && q.x() > 0.0;
    if (q.y() < top + 0.35 && q.y() > top + 0.12 && std::abs(q.z()) > 0.5 * v.width_m - 0.4)
      emitted = front ? Rgb(0.5, 0.5, 0.45) : Rgb(0.5, 0.02, 0.02);
    else if (std::abs(q.z()) < 0.26 && q.y() > -0.55 && q.y() < -0.43)
      albedo = Rgb(0.75, 0.75, 0.7);  // number plate
    else if (q.y() > -0.45)
      albedo = Rgb(0.06, 0.06, 0.06);  // bumper
  }
  if (window) {
    const double k = fresnel(n.dot(view));
    out.radiance = 0.02 * (s.light.sky + 0.2 * s.light.sun) + k * mirrored(s, view, n) * 0.9;
    return out;
  }
  static constexpr Octave kDirt[] = {{0.5, 0.05}};
  albedo *= 1.0 + fbm3(q, kDirt, fp, v.salt);
  out.radiance = lit(s, p, n, albedo) + 0.5 * fresnel(n.dot(view)) * mirrored(s, view, n) +
                 emitted.cwiseProduct(s.light.sky);
  return out;
}

Shade shadeHuman(const StreetScene& s, const Human& h, const Vec3& p, double depth, double focal_px)
{
  Shade out;
  out.clutter = true;
  const auto distance = [&h](const Vec3& x) { return humanDistance(h, humanLocal(h, x)); };
  const Vec3 n = gradient(p, distance);
  HumanPart part;
  humanDistance(h, humanLocal(h, p), &part);
  out.class_id = part == kBike ? kBicycle : h.cyclist ? kRider : kPerson;
  const Rgb albedo = part == kBike ? Rgb(0.1, 0.1, 0.12) : part == kSkinPart ? h.skin : part == kClothTop ? h.shirt : h.trousers;
  static constexpr Octave kCloth[] = {{0.15, 0.1}, {0.04, 0.1}};
  out.radiance = lit(s, p, n, albedo * (1.0 + fbm3(p, kCloth, footprint(depth, focal_px, 1.0), h.salt)));
  return out;
}

Shade shadeBackdrop(const StreetScene& s, const Vec3& p, double depth, double focal_px)
{
  Shade out;
  out.clutter = !s.backdrop_urban;
  out.class_id = s.backdrop_urban ? kBuilding : kVegetation;
  const double fp = footprint(depth, focal_px, 1.0);
  static constexpr Octave kFar[] = {{6.0, 0.3}, {1.5, 0.3}, {0.5, 0.2}};
  const Rgb base = s.backdrop_urban ? Rgb(0.35, 0.32, 0.3) : Rgb(0.06, 0.09, 0.04);
  const Rgb albedo = base * std::max(0.2, 1.0 + fbm2(p.x(), p.y(), kFar, fp, s.backdrop_salt + 1u));
  // Aerial perspective: far things take the colour of the sky light.
  const double haze = 1.0 - std::exp(-depth / 900.0);
  const Rgb sky = skyRadiance(s, Vec3(p.x(), -0.02 * p.z(), p.z()));
  out.radiance = (1.0 - haze) * lit(s, p, Vec3(0.0, 0.0, -1.0), albedo, 0.8) + haze * 0.8 * sky;
  return out;
}

// ---- views -------------------------------------------------------------------------------------------------------
struct StreetView
{
  View view;                     // depth, surface id, blank: what the simulated camera needs
  std::vector<Rgb> radiance;     // scene radiance, linear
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

}  // namespace

SyntheticScene renderStreetScene(const Options& opt)
{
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
    out.disparity = StereoMatcher(StereoMatcher::Options::forCalibration(frame.calibration)).compute(out.left, out.right);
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
