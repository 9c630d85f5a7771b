// The street renderer's shading (synthetic_street_render.h): sky light, sun with cast shadows, reflections on glass
// and paint, and the materials of facades, ground, trees, poles, boxes, plates, vehicles and people, in linear RGB.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "synthetic_street_render.h"

namespace facade::synthetic::street {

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

/// A facade's reflectance at (a, b) metres (along, up), and its glass: \p glass in [0, 1] is how much of the pixel is
/// window pane, whose look is the interior (\p interior) plus the mirrored world.
Rgb facadeAlbedo(const FacadeMaterial& m, double height_m, double a, double b, double fp, double& glass, Rgb& interior)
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
      const double variation = resolvable(m.block_w_m, fp) * 0.25 *
                               (cellValue(static_cast<std::int64_t>(std::floor((a + offset) / m.block_w_m)),
                                          static_cast<std::int64_t>(row), 3, m.salt) -
                                0.5);
      wall = wall * (1.0 + variation) * (1.0 - joint) + Rgb(0.55, 0.53, 0.5) * joint;
      break;
    }
    case WallKind::Panels: {
      const double joint =
          1.0 - (1.0 - filteredPulse(a, m.bay_m * 0.5, 0.03, fp)) * (1.0 - filteredPulse(b, 0.5 * m.floor_m, 0.03, fp));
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
    const Vec3 n = std::abs(p.x() - g.left_kerb_x) < 1e-3    ? Vec3::UnitX()
                   : std::abs(p.x() - g.right_kerb_x) < 1e-3 ? Vec3(-Vec3::UnitX())
                   : inCrossStreet(g, p.z() - 1e-3)          ? Vec3::UnitZ()
                                                             : Vec3(-Vec3::UnitZ());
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
                                    static_cast<std::int64_t>(row), 21, g.salt) -
                          0.5);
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
  if (cellValue(static_cast<std::int64_t>(std::floor(p.x() / 3.0)), static_cast<std::int64_t>(std::floor(p.z() / 7.0)),
                4, g.salt) < 0.12)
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
  const Vec3 wobble(valueNoise3(q, c.salt + 1u) - 0.5, valueNoise3(q, c.salt + 2u) - 0.5,
                    valueNoise3(q, c.salt + 3u) - 0.5);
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
  const Vec3 n = distanceGradient(p, distance);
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
  out.radiance =
      lit(s, p, n, albedo) + 0.5 * fresnel(n.dot(view)) * mirrored(s, view, n) + emitted.cwiseProduct(s.light.sky);
  return out;
}

Shade shadeHuman(const StreetScene& s, const Human& h, const Vec3& p, double depth, double focal_px)
{
  Shade out;
  out.clutter = true;
  const auto distance = [&h](const Vec3& x) { return humanDistance(h, humanLocal(h, x)); };
  const Vec3 n = distanceGradient(p, distance);
  HumanPart part;
  humanDistance(h, humanLocal(h, p), &part);
  out.class_id = part == kBike ? kBicycle : h.cyclist ? kRider : kPerson;
  const Rgb albedo = part == kBike       ? Rgb(0.1, 0.1, 0.12)
                     : part == kSkinPart ? h.skin
                     : part == kClothTop ? h.shirt
                                         : h.trousers;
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

}  // namespace facade::synthetic::street
