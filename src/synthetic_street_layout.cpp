// The street layout: where the road, buildings, plants, vehicles, poles, signs and people stand, what they are made
// of, and the light. Everything is drawn from one Random stream in a fixed order, so a seed is one street.

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "synthetic_street.h"

namespace facade {
namespace synthetic {
namespace street {
namespace {

using Options = SyntheticSceneGenerator::Options;

// ---- street ------------------------------------------------------------------------------------------------------
constexpr double kMinRoadWidthM = 6.5;  // kerb to kerb
constexpr double kMaxRoadWidthM = 15.0;
constexpr double kMinSidewalkM = 1.5;
constexpr double kMaxSidewalkM = 4.5;
constexpr double kMaxCameraYawDeg = 4.0;  // the car is not exactly aligned with the street
constexpr double kStreetStartZ = -15.0;   // rows begin behind the camera so that the frame edges are covered
constexpr double kStreetEndZ = 160.0;
constexpr double kFieldSideProbability = 0.25;  // a side without a row of buildings: trees, hedges, fields
constexpr double kCrossStreetProbability = 0.55;
constexpr double kClosedEndProbability = 0.35;  // a building across the far end of the street

// ---- buildings ---------------------------------------------------------------------------------------------------
constexpr double kMinBuildingWidthM = 6.0;
constexpr double kMaxBuildingWidthM = 30.0;
constexpr double kMinBuildingHeightM = 6.0;
constexpr double kMaxBuildingHeightM = 25.0;
constexpr double kBuildingDepthM = 12.0;
constexpr double kGapProbability = 0.2;  // between two buildings of a row
constexpr double kSetBackProbability = 0.3;
constexpr double kMaxFrontYawDeg = 4.0;  // a front is not always parallel to the street
constexpr double kBalconyProbability = 0.3;

// ---- street furniture, plants, traffic -----------------------------------------------------------------------------
constexpr double kStreetTreeProbability = 0.6;  // a side lined with trees
constexpr double kHedgeProbability = 0.4;       // front gardens with hedges, where there is a verge
constexpr double kParkedRowProbability = 0.7;
constexpr double kVanProbability = 0.15;
constexpr int kMaxDrivingVehicles = 4;
constexpr int kMaxPedestrians = 6;
constexpr double kCyclistProbability = 0.4;

double skewedHeight(Random& rng)
{
  return kMinBuildingHeightM + (kMaxBuildingHeightM - kMinBuildingHeightM) * std::pow(rng.uniform(), 1.7);
}

Rgb jitter(const Rgb& c, double relative, Random& rng)
{
  const double gain = 1.0 + relative * rng.uniform(-1.0, 1.0);
  return (c * gain).cwiseMin(0.95);
}

Rgb pick(const std::vector<Rgb>& palette, Random& rng)
{
  return palette[static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(palette.size()) - 1))];
}

FacadeMaterial sampleFacadeMaterial(double width_m, double height_m, Random& rng)
{
  // Reflectances of common facade finishes (linear): plaster tints, brick, sandstone, concrete panels, glass.
  static const std::vector<Rgb> kPlaster = {{0.78, 0.72, 0.60}, {0.80, 0.79, 0.75}, {0.72, 0.58, 0.38},
                                            {0.76, 0.62, 0.56}, {0.62, 0.62, 0.60}, {0.80, 0.74, 0.50},
                                            {0.60, 0.66, 0.62}, {0.58, 0.52, 0.46}, {0.70, 0.48, 0.36}};
  static const std::vector<Rgb> kBrick = {
      {0.42, 0.18, 0.11}, {0.50, 0.28, 0.17}, {0.35, 0.22, 0.16}, {0.55, 0.42, 0.30}};
  static const std::vector<Rgb> kStone = {{0.58, 0.46, 0.34}, {0.50, 0.48, 0.44}, {0.62, 0.55, 0.45}};
  static const std::vector<Rgb> kPanel = {{0.55, 0.55, 0.53}, {0.45, 0.45, 0.47}, {0.65, 0.62, 0.56}};
  static const std::vector<Rgb> kTrim = {
      {0.85, 0.85, 0.82}, {0.30, 0.20, 0.12}, {0.15, 0.15, 0.15}, {0.60, 0.58, 0.52}};
  static const std::vector<Rgb> kAccent = {
      {0.55, 0.05, 0.04}, {0.05, 0.15, 0.45}, {0.10, 0.35, 0.10}, {0.70, 0.55, 0.05}, {0.85, 0.85, 0.85}};
  FacadeMaterial m;
  const double pick_wall = rng.uniform();
  m.wall = pick_wall < 0.5    ? WallKind::Plaster
           : pick_wall < 0.72 ? WallKind::Brick
           : pick_wall < 0.84 ? WallKind::Stone
           : pick_wall < 0.94 ? WallKind::Panels
                              : WallKind::Glass;
  switch (m.wall) {
    case WallKind::Plaster:
      m.albedo = jitter(pick(kPlaster, rng), 0.15, rng);
      break;
    case WallKind::Brick:
      m.albedo = jitter(pick(kBrick, rng), 0.15, rng);
      break;
    case WallKind::Stone:
      m.albedo = jitter(pick(kStone, rng), 0.1, rng);
      break;
    case WallKind::Panels:
    case WallKind::Glass:
      m.albedo = jitter(pick(kPanel, rng), 0.1, rng);
      break;
  }
  m.trim = pick(kTrim, rng);
  m.accent = pick(kAccent, rng);
  m.floor_m = rng.uniform(2.9, 3.6);
  m.ground_floor_m = rng.uniform(3.2, 4.6);
  m.bay_m = rng.uniform(2.3, 4.0);
  m.window_w_m = rng.uniform(0.9, 0.62 * m.bay_m);
  m.window_h_m = rng.uniform(1.2, 0.62 * m.floor_m);
  m.sill_m = rng.uniform(0.7, m.floor_m - m.window_h_m - 0.3);
  m.frame_m = rng.uniform(0.05, 0.12);
  m.curtain_probability = rng.uniform(0.1, 0.6);
  if (m.wall == WallKind::Brick) {
    m.block_w_m = rng.uniform(0.22, 0.28);
    m.block_h_m = rng.uniform(0.065, 0.085);
    m.joint_m = 0.012;
  } else {
    m.block_w_m = rng.uniform(0.5, 0.9);
    m.block_h_m = rng.uniform(0.25, 0.4);
    m.joint_m = 0.01;
  }
  if (m.wall == WallKind::Glass) {
    m.window_w_m = m.bay_m - rng.uniform(0.12, 0.3);
    m.window_h_m = m.floor_m - rng.uniform(0.3, 0.6);
    m.sill_m = 0.5 * (m.floor_m - m.window_h_m);
    m.frame_m = 0.04;
  }
  m.dirt = rng.uniform(0.05, 0.4);
  m.shop_front = rng.chance(0.35);
  m.windows = rng.chance(0.95);
  m.door_along_m = rng.uniform(1.0, std::max(1.5, width_m - 2.0));
  // Textureless patches, as a matcher meets them: freshly painted wall, a big blank gable.
  const int blanks = rng.uniformInt(0, 2);
  for (int i = 0; i < blanks; ++i)
    m.blanks.push_back({rng.uniform(0.0, width_m), rng.uniform(1.0, std::min(height_m, 12.0)), rng.uniform(0.8, 2.5),
                        rng.uniform(0.6, 2.0)});
  m.salt = rng.bits();
  return m;
}

Primitive bounds(PrimitiveKind kind, int index, const Vec3& lo, const Vec3& hi)
{
  return {kind, index, lo, hi};
}

void addFacade(StreetScene& s, const FacadeRect& f)
{
  const Vec3 a = f.origin, b = f.origin + f.width_m * f.along, up(0.0, -f.height_m, 0.0);
  const Vec3 lo = a.cwiseMin(b).cwiseMin(a + up).cwiseMin(b + up), hi = a.cwiseMax(b).cwiseMax(a + up).cwiseMax(b + up);
  s.facades.push_back(f);
  s.primitives.push_back(bounds(PrimitiveKind::Facade, static_cast<int>(s.facades.size()) - 1, lo, hi));
}

Vec3 boxExtent(const Box& b)
{
  // Half-extent of the yawed box's world bounding box.
  const double ex = std::abs(b.cos_yaw) * b.half.x() + std::abs(b.sin_yaw) * b.half.z();
  const double ez = std::abs(b.sin_yaw) * b.half.x() + std::abs(b.cos_yaw) * b.half.z();
  return {ex, b.half.y(), ez};
}

void addBox(StreetScene& s, const Box& b)
{
  const Vec3 e = boxExtent(b);
  s.boxes.push_back(b);
  s.primitives.push_back(bounds(PrimitiveKind::Box, static_cast<int>(s.boxes.size()) - 1, b.centre - e, b.centre + e));
}

void addCylinder(StreetScene& s, const Cylinder& c)
{
  const Vec3 r = Vec3::Constant(c.radius);
  s.cylinders.push_back(c);
  s.primitives.push_back(bounds(PrimitiveKind::Cylinder, static_cast<int>(s.cylinders.size()) - 1,
                                c.a.cwiseMin(c.b) - r, c.a.cwiseMax(c.b) + r));
}

void addPlate(StreetScene& s, const Plate& p)
{
  const Vec3 e = p.half_m * (p.right.cwiseAbs() + p.up.cwiseAbs()) + Vec3::Constant(0.01);
  s.plates.push_back(p);
  s.primitives.push_back(
      bounds(PrimitiveKind::Plate, static_cast<int>(s.plates.size()) - 1, p.centre - e, p.centre + e));
}

/// A plant of leaf clumps: a crown envelope (an ellipsoid of radii rh, rv about centre) filled with clumps.
void addCrown(StreetScene& s, const Vec3& centre, double rh, double rv, int clumps, double clump_r, double holes,
              const Rgb& albedo, Random& rng)
{
  Plant plant;
  plant.centre = centre;
  plant.first_clump = static_cast<int>(s.clumps.size());
  double extent = 0.0;
  for (int i = 0; i < clumps; ++i) {
    // Rejection sampling in the unit ball, biased outwards: the leaves of a crown are at its surface.
    Vec3 q;
    do
      q = Vec3(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    while (q.squaredNorm() > 1.0);
    q *= std::pow(q.norm(), -0.4);  // push to the envelope (q/|q|^0.4 has |q|^0.6 ≥ |q|)
    Clump c;
    c.centre = centre + Vec3(q.x() * rh, q.y() * rv, q.z() * rh);
    c.radius = clump_r * rng.uniform(0.6, 1.3);
    c.holes = std::clamp(holes + rng.uniform(-0.1, 0.1), 0.0, 0.8);
    c.albedo = jitter(albedo, 0.25, rng);
    c.plant = static_cast<int>(s.plants.size());
    c.salt = rng.bits();
    extent = std::max(extent, (c.centre - centre).norm() + c.radius);
    s.clumps.push_back(c);
    const Vec3 r = Vec3::Constant(c.radius);
    s.primitives.push_back(
        bounds(PrimitiveKind::Clump, static_cast<int>(s.clumps.size()) - 1, c.centre - r, c.centre + r));
  }
  plant.radius = extent;
  plant.clump_count = clumps;
  s.plants.push_back(plant);
}

Rgb foliageColour(Random& rng)
{
  static const std::vector<Rgb> kFoliage = {{0.06, 0.10, 0.035}, {0.08, 0.13, 0.04}, {0.05, 0.09, 0.045},
                                            {0.10, 0.14, 0.05},  {0.07, 0.11, 0.03}, {0.16, 0.10, 0.04},
                                            {0.20, 0.13, 0.05}};
  return jitter(pick(kFoliage, rng), 0.2, rng);
}

void addTree(StreetScene& s, double x, double z, double ground_y, double scale, Random& rng)
{
  const double trunk_h = rng.uniform(1.8, 3.5) * scale;
  const double rh = rng.uniform(1.6, 3.6) * scale, rv = rng.uniform(1.8, 4.2) * scale;
  Cylinder trunk;
  trunk.a = Vec3(x, ground_y, z);
  trunk.b = Vec3(x + rng.uniform(-0.3, 0.3), ground_y - trunk_h - rv, z + rng.uniform(-0.3, 0.3));
  trunk.radius = rng.uniform(0.12, 0.35) * scale;
  trunk.kind = CylinderKind::Trunk;
  trunk.albedo = jitter(Rgb(0.13, 0.11, 0.09), 0.3, rng);
  trunk.class_id = kVegetation;
  trunk.salt = rng.bits();
  addCylinder(s, trunk);
  const Vec3 centre(trunk.b.x(), ground_y - trunk_h - rv, trunk.b.z());
  // A few branches into the crown, seen through its holes.
  const int branches = rng.uniformInt(2, 4);
  for (int i = 0; i < branches; ++i) {
    Cylinder b = trunk;
    b.a = Vec3(x, ground_y - trunk_h, z);
    b.b = centre + Vec3(rng.uniform(-0.7, 0.7) * rh, rng.uniform(-0.5, 0.3) * rv, rng.uniform(-0.7, 0.7) * rh);
    b.radius = 0.4 * trunk.radius;
    b.salt = rng.bits();
    addCylinder(s, b);
  }
  const int clumps = static_cast<int>(rng.uniform(50.0, 100.0) * std::sqrt(scale));
  addCrown(s, centre, rh, rv, clumps, rng.uniform(0.45, 0.8) * scale, rng.uniform(0.25, 0.5), foliageColour(rng), rng);
}

void addHedge(StreetScene& s, double x, double z0, double z1, double ground_y, Random& rng)
{
  const double height = rng.uniform(0.7, 1.8), depth = rng.uniform(0.5, 1.0);
  const Rgb albedo = foliageColour(rng);
  const double r = 0.5 * std::min(height, depth) + 0.15;
  Plant plant;
  plant.centre = Vec3(x, ground_y - 0.5 * height, 0.5 * (z0 + z1));
  plant.radius = 0.5 * (z1 - z0) + height;
  plant.first_clump = static_cast<int>(s.clumps.size());
  for (double z = z0; z < z1; z += 0.7 * r) {
    for (double y = ground_y - r; y > ground_y - height; y -= 0.8 * r) {
      Clump c;
      c.centre = Vec3(x + rng.uniform(-0.3, 0.3) * depth, y + rng.uniform(-0.1, 0.1), z + rng.uniform(-0.1, 0.1));
      c.radius = r * rng.uniform(0.85, 1.2);
      c.holes = 0.08;
      c.albedo = jitter(albedo, 0.15, rng);
      c.plant = static_cast<int>(s.plants.size());
      c.salt = rng.bits();
      s.clumps.push_back(c);
      const Vec3 e = Vec3::Constant(c.radius);
      s.primitives.push_back(
          bounds(PrimitiveKind::Clump, static_cast<int>(s.clumps.size()) - 1, c.centre - e, c.centre + e));
    }
  }
  plant.clump_count = static_cast<int>(s.clumps.size()) - plant.first_clump;
  s.plants.push_back(plant);
}

void addBush(StreetScene& s, double x, double z, double ground_y, Random& rng)
{
  const double r = rng.uniform(0.5, 1.3);
  addCrown(s, Vec3(x, ground_y - 0.8 * r, z), r, 0.8 * r, rng.uniformInt(6, 14), 0.45 * r, 0.15, foliageColour(rng),
           rng);
}

/// The facade rows of one side: side = -1 left, +1 right. line_x is where the fronts stand.
void addBuildingRow(StreetScene& s, int side, double line_x, double ground_y, double end_z, Random& rng)
{
  double z = kStreetStartZ + rng.uniform(-8.0, 0.0);
  const Ground& g = s.ground;
  while (z < end_z) {
    if (rng.chance(kGapProbability)) {
      const double gap = rng.uniform(2.0, 14.0);
      if (rng.chance(0.6))
        addTree(s, line_x + side * rng.uniform(2.0, 6.0), z + 0.5 * gap, ground_y, rng.uniform(0.8, 1.3), rng);
      z += gap;
      continue;
    }
    // A building never stands in a cross street; the corner building ends at its edge.
    bool in_cross = false;
    for (const Eigen::Vector2d& cross : g.cross_streets)
      if (z >= cross.x() && z < cross.y()) {
        z = cross.y();
        in_cross = true;
      }
    if (in_cross)
      continue;
    double width = rng.uniform(kMinBuildingWidthM, kMaxBuildingWidthM);
    for (const Eigen::Vector2d& cross : g.cross_streets)
      if (z < cross.x() && z + width > cross.x())
        width = cross.x() - z;
    if (width < kMinBuildingWidthM / 2.0) {
      z += width;
      continue;
    }
    const double height = skewedHeight(rng);
    const double set_back = rng.chance(kSetBackProbability) ? rng.uniform(1.0, 5.0) : rng.uniform(0.0, 0.4);
    const double yaw = rng.chance(0.3) ? rng.uniform(-kMaxFrontYawDeg, kMaxFrontYawDeg) * kDegToRad : 0.0;
    const double front_x = line_x + side * set_back;
    // Front face: outward normal towards the street (-side in x), rotated by yaw about the vertical.
    const Vec3 outward(-side * std::cos(yaw), 0.0, std::sin(yaw) * side);
    const Vec3 along(-outward.z(), 0.0, outward.x());
    const Vec3 forward = along.z() > 0.0 ? along : Vec3(-along);
    FacadeRect front;
    front.origin = Vec3(front_x, ground_y, z);
    front.along = forward;
    front.outward = outward;
    front.width_m = width;
    front.height_m = height;
    front.material = sampleFacadeMaterial(width, height, rng);
    addFacade(s, front);
    // The near side wall, facing the camera (seen at a gap, a set-back or a cross street).
    if (z > 0.5) {
      FacadeRect wall;
      wall.origin = front.origin;
      wall.outward = -forward;
      wall.along = Vec3(side * forward.z(), 0.0, -side * forward.x());  // away from the street
      wall.width_m = kBuildingDepthM;
      wall.height_m = height;
      wall.material = front.material;
      wall.material.shop_front = false;
      wall.material.windows = rng.chance(0.5);
      wall.material.salt = rng.bits();
      wall.material.blanks.clear();
      addFacade(s, wall);
    }
    // Shadow volume of the block.
    Box block;
    block.centre = front.origin + 0.5 * width * forward + Vec3(side * 0.5 * kBuildingDepthM, -0.5 * height, 0.0);
    block.cos_yaw = forward.z();
    block.sin_yaw = forward.x();
    block.half = Vec3(0.5 * kBuildingDepthM, 0.5 * height, 0.5 * width);
    s.blocks.push_back(block);
    // Balconies on upper storeys: building in the classes, not part of the facade plane.
    if (rng.chance(kBalconyProbability) && height > 8.0) {
      const double depth = rng.uniform(0.6, 1.2), bw = rng.uniform(1.8, 3.0), parapet = rng.uniform(0.9, 1.1);
      const Rgb colour = rng.chance(0.5) ? front.material.trim : front.material.albedo;
      const double bay = front.material.bay_m * std::ceil(bw / front.material.bay_m + 0.5);
      for (double a = bay * 0.5 + rng.uniform(0.0, 1.0); a + 0.5 * bw < width; a += bay)
        for (double level = front.material.ground_floor_m + front.material.floor_m; level + 2.0 < height;
             level += front.material.floor_m) {
          Box b;
          b.centre = front.origin + a * forward + depth * 0.5 * outward + Vec3(0.0, -(level + 0.5 * parapet), 0.0);
          b.cos_yaw = forward.z();
          b.sin_yaw = forward.x();
          b.half = Vec3(0.5 * depth, 0.5 * parapet, 0.5 * bw);
          b.kind = BoxKind::Balcony;
          b.albedo = colour;
          b.class_id = kBuilding;
          b.salt = rng.bits();
          addBox(s, b);
        }
    }
    z += width + (rng.chance(0.5) ? 0.0 : rng.uniform(0.0, 0.5));
  }
}

void addStreetLamp(StreetScene& s, int side, double kerb_x, double z, double ground_y, Random& rng)
{
  const double height = rng.uniform(5.5, 9.0), arm = rng.uniform(0.8, 2.2);
  const double x = kerb_x + side * rng.uniform(0.3, 0.7);
  Cylinder pole;
  pole.a = Vec3(x, ground_y, z);
  pole.b = Vec3(x, ground_y - height, z);
  pole.radius = rng.uniform(0.06, 0.1);
  pole.albedo = jitter(Rgb(0.25, 0.26, 0.26), 0.4, rng);
  pole.salt = rng.bits();
  addCylinder(s, pole);
  Cylinder a = pole;
  a.a = pole.b;
  a.b = pole.b + Vec3(-side * arm, 0.0, 0.0);
  a.radius = 0.04;
  addCylinder(s, a);
  Box head;
  head.centre = a.b + Vec3(0.0, 0.08, 0.0);
  head.half = Vec3(0.35, 0.08, 0.18);
  head.kind = BoxKind::LampHead;
  head.albedo = Rgb(0.3, 0.3, 0.3);
  head.class_id = kPole;
  head.salt = rng.bits();
  addBox(s, head);
}

void addSign(StreetScene& s, int side, double kerb_x, double z, double ground_y, Random& rng)
{
  const double x = kerb_x + side * rng.uniform(0.3, 0.8);
  const double height = rng.uniform(2.2, 3.0);
  Cylinder pole;
  pole.a = Vec3(x, ground_y, z);
  pole.b = Vec3(x, ground_y - height, z);
  pole.radius = 0.035;
  pole.albedo = Rgb(0.45, 0.45, 0.45);
  pole.salt = rng.bits();
  addCylinder(s, pole);
  // Red-bordered white (prohibition, warning), blue (mandatory, information), yellow (priority).
  static const std::vector<Rgb> kFaces = {{0.8, 0.8, 0.78}, {0.04, 0.12, 0.5}, {0.8, 0.65, 0.05}};
  Plate p;
  const double yaw = rng.uniform(-15.0, 15.0) * kDegToRad;
  p.normal = Vec3(std::sin(yaw), 0.0, -std::cos(yaw));  // facing the oncoming traffic (the camera)
  p.up = Vec3(0.0, -1.0, 0.0);
  p.right = p.up.cross(p.normal).normalized();
  p.half_m = rng.uniform(0.3, 0.45);
  p.centre = pole.b + Vec3(0.0, p.half_m, -0.05);
  const double shape = rng.uniform();
  p.shape = shape < 0.5 ? PlateShape::Disc : shape < 0.8 ? PlateShape::Triangle : PlateShape::Rectangle;
  p.face = pick(kFaces, rng);
  p.border = p.face.z() > 0.3 && p.face.x() < 0.2 ? Rgb(0.8, 0.8, 0.8) : Rgb(0.6, 0.04, 0.04);
  p.salt = rng.bits();
  addPlate(s, p);
}

void addTrafficLight(StreetScene& s, int side, double kerb_x, double z, double ground_y, Random& rng)
{
  const double x = kerb_x + side * rng.uniform(0.3, 0.8);
  const double height = rng.uniform(2.6, 3.4);
  Cylinder pole;
  pole.a = Vec3(x, ground_y, z);
  pole.b = Vec3(x, ground_y - height, z);
  pole.radius = 0.06;
  pole.albedo = Rgb(0.3, 0.3, 0.3);
  pole.salt = rng.bits();
  addCylinder(s, pole);
  Box housing;
  housing.centre = pole.b + Vec3(0.0, -0.45, -0.12);
  housing.half = Vec3(0.16, 0.45, 0.1);
  housing.kind = BoxKind::TrafficLight;
  housing.albedo = Rgb(0.03, 0.03, 0.03);
  housing.class_id = kTrafficLight;
  housing.salt = rng.bits();
  addBox(s, housing);
}

Vehicle makeVehicle(VehicleKind kind, const Vec3& ground_centre, double yaw, Random& rng)
{
  static const std::vector<Rgb> kPaint = {{0.02, 0.02, 0.02}, {0.7, 0.7, 0.7},    {0.35, 0.36, 0.38},
                                          {0.15, 0.15, 0.16}, {0.45, 0.04, 0.03}, {0.04, 0.08, 0.3},
                                          {0.5, 0.5, 0.52},   {0.1, 0.2, 0.12},   {0.75, 0.74, 0.7}};
  Vehicle v;
  v.kind = kind;
  v.ground_centre = ground_centre;
  v.cos_yaw = std::cos(yaw);
  v.sin_yaw = std::sin(yaw);
  if (kind == VehicleKind::Car) {
    v.length_m = rng.uniform(3.7, 4.9);
    v.width_m = rng.uniform(1.65, 1.9);
    v.height_m = rng.uniform(1.4, 1.65);
    const double body_top = rng.uniform(0.85, 1.0);
    v.body_half = Vec3(0.5 * v.length_m, 0.5 * (body_top - 0.2), 0.5 * v.width_m);
    v.body_centre = Vec3(0.0, -0.5 * (body_top + 0.2), 0.0);
    v.cabin_half = Vec3(rng.uniform(0.25, 0.32) * v.length_m, 0.5 * (v.height_m - body_top) + 0.08, 0.44 * v.width_m);
    v.cabin_centre = Vec3(rng.uniform(-0.12, 0.0) * v.length_m, -0.5 * (v.height_m + body_top) + 0.08, 0.0);
  } else {
    v.length_m = rng.uniform(4.8, 6.0);
    v.width_m = rng.uniform(1.9, 2.1);
    v.height_m = rng.uniform(1.9, 2.6);
    v.body_half = Vec3(0.5 * v.length_m, 0.5 * (v.height_m - 0.25), 0.5 * v.width_m);
    v.body_centre = Vec3(0.0, -0.5 * (v.height_m + 0.25), 0.0);
    v.cabin_half = Vec3::Zero();
    v.cabin_centre = v.body_centre;
  }
  v.wheel_radius_m = kind == VehicleKind::Car ? rng.uniform(0.29, 0.34) : 0.36;
  v.wheel_x_m = 0.5 * v.length_m - 0.18 * v.length_m;
  v.paint = kind == VehicleKind::Van && rng.chance(0.6) ? Rgb(0.78, 0.78, 0.76) : jitter(pick(kPaint, rng), 0.1, rng);
  v.salt = rng.bits();
  return v;
}

void addVehicle(StreetScene& s, const Vehicle& v)
{
  // Never on the camera's own car (which is about 2 m wide and 5 m long around the camera).
  constexpr double kEgoHalfWidthM = 1.2, kEgoRearM = -8.0, kEgoFrontM = 6.0;
  if (std::abs(v.ground_centre.x()) < 0.5 * v.width_m + kEgoHalfWidthM && v.ground_centre.z() > kEgoRearM &&
      v.ground_centre.z() < kEgoFrontM)
    return;
  const double ex = std::abs(v.cos_yaw) * 0.5 * v.length_m + std::abs(v.sin_yaw) * 0.5 * v.width_m + 0.05;
  const double ez = std::abs(v.sin_yaw) * 0.5 * v.length_m + std::abs(v.cos_yaw) * 0.5 * v.width_m + 0.05;
  s.vehicles.push_back(v);
  s.primitives.push_back(bounds(PrimitiveKind::Vehicle, static_cast<int>(s.vehicles.size()) - 1,
                                v.ground_centre + Vec3(-ex, -v.height_m - 0.05, -ez),
                                v.ground_centre + Vec3(ex, 0.01, ez)));
}

void addHuman(StreetScene& s, const Human& h)
{
  const double r = h.cyclist ? 1.0 : 0.45;
  s.humans.push_back(h);
  const double top = h.height_m + (h.cyclist ? 0.45 : 0.0) + 0.05;
  s.primitives.push_back(bounds(PrimitiveKind::Human, static_cast<int>(s.humans.size()) - 1,
                                h.foot + Vec3(-r, -top, -r), h.foot + Vec3(r, 0.01, r)));
}

Human makeHuman(const Vec3& foot, double yaw, bool cyclist, Random& rng)
{
  static const std::vector<Rgb> kCloth = {{0.03, 0.03, 0.04}, {0.5, 0.5, 0.5},   {0.1, 0.12, 0.25}, {0.4, 0.05, 0.05},
                                          {0.7, 0.68, 0.6},   {0.15, 0.25, 0.1}, {0.3, 0.2, 0.12}};
  static const std::vector<Rgb> kSkin = {{0.55, 0.38, 0.3}, {0.4, 0.26, 0.18}, {0.2, 0.12, 0.08}};
  Human h;
  h.foot = foot;
  h.height_m = rng.uniform(1.55, 1.95);
  h.cos_yaw = std::cos(yaw);
  h.sin_yaw = std::sin(yaw);
  h.cyclist = cyclist;
  h.shirt = pick(kCloth, rng);
  h.trousers = pick(kCloth, rng) * 0.6;
  h.skin = pick(kSkin, rng);
  h.salt = rng.bits();
  return h;
}

Lighting sampleLighting(Random& rng)
{
  Lighting l;
  l.overcast = rng.chance(0.2);
  const double azimuth = rng.uniform(-kPi, kPi);
  const double elevation = rng.uniform(15.0, 60.0) * kDegToRad;
  l.to_sun =
      Vec3(std::cos(elevation) * std::sin(azimuth), -std::sin(elevation), std::cos(elevation) * std::cos(azimuth));
  // Colour temperature: a low sun is warmer.
  const double warmth = std::clamp(1.0 - (elevation / kDegToRad - 15.0) / 45.0, 0.0, 1.0) * rng.uniform(0.5, 1.0);
  const Rgb sun_colour(1.0 + 0.12 * warmth, 1.0, 1.0 - 0.25 * warmth);
  const double sun = l.overcast ? rng.uniform(0.0, 0.4) : rng.uniform(2.0, 3.2);
  l.sun = sun * sun_colour;
  const double sky = l.overcast ? rng.uniform(0.9, 1.4) : rng.uniform(0.45, 0.8);
  l.sky = sky * (l.overcast ? Rgb(1.0, 1.0, 1.02) : Rgb(0.8, 0.92, 1.15));
  l.cloud_cover = l.overcast ? 1.0 : rng.uniform(0.0, 0.6);
  // Exposure for the scene's mid tones; then an error of up to half a stop either way, as an auto exposure makes.
  const double mid = 0.3 * (0.55 * l.sun.mean() + l.sky.mean());
  l.exposure = 0.22 / mid * std::pow(2.0, rng.uniform(-0.5, 0.5));
  l.sky_salt = rng.bits();
  return l;
}

/// The road, kerbs, sidewalks, markings and surfaces.
void sampleGround(Ground& g, double ground_y, Random& rng)
{
  g.road_y = ground_y;
  g.kerb_m = rng.uniform(0.08, 0.16);
  const double road = rng.uniform(kMinRoadWidthM, kMaxRoadWidthM);
  // The car drives in the right half (traffic on the right), or anywhere on a narrow street.
  const double offset = rng.uniform(-0.1, 0.3) * road;
  g.left_kerb_x = -0.5 * road - offset;
  g.right_kerb_x = 0.5 * road - offset;
  g.left_sidewalk_m = rng.uniform(kMinSidewalkM, kMaxSidewalkM);
  g.right_sidewalk_m = rng.uniform(kMinSidewalkM, kMaxSidewalkM);
  g.lane_width_m = road / std::max(1.0, std::round(road / 3.3));
  g.centre_line = rng.chance(0.7);
  g.edge_lines = rng.chance(0.3);
  g.tram = road > 10.0 && rng.chance(0.35);
  g.tram_x_m = g.left_kerb_x + road * rng.uniform(0.35, 0.65);
  g.asphalt = jitter(Rgb(0.12, 0.12, 0.125), 0.3, rng);
  static const std::vector<Rgb> kPaving = {
      {0.36, 0.35, 0.33}, {0.30, 0.28, 0.26}, {0.40, 0.30, 0.26}, {0.25, 0.25, 0.25}};
  g.paving = jitter(pick(kPaving, rng), 0.15, rng);
  g.paving_tile_m = rng.chance(0.5) ? rng.uniform(0.25, 0.5) : rng.uniform(0.1, 0.16);
  g.grass = jitter(rng.chance(0.7) ? Rgb(0.07, 0.11, 0.03) : Rgb(0.14, 0.13, 0.06), 0.2, rng);
  if (rng.chance(kCrossStreetProbability)) {
    const double z0 = rng.uniform(12.0, 60.0), w = rng.uniform(7.0, 14.0);
    g.cross_streets.emplace_back(z0, z0 + w);
    g.zebra = rng.chance(0.4);
  }
  if (rng.chance(0.3))
    g.wet.push_back({rng.uniform(g.left_kerb_x + 1.0, g.right_kerb_x - 1.0), rng.uniform(8.0, 30.0),
                     rng.uniform(0.8, 2.0), rng.uniform(1.5, 4.0)});
  g.salt = rng.bits();
}

/// One side of the street (-1 left, 1 right): a building row with hedges and bushes or a field of trees, street
/// trees, lamps, signs, traffic lights and parked vehicles. True when it holds a building row.
bool populateSide(StreetScene& s, int side, double ground_y, double end_z, Random& rng)
{
  Ground& g = s.ground;  // which verge is grass
  bool any_row = false;
  const double kerb_x = side < 0 ? g.left_kerb_x : g.right_kerb_x;
  const double sidewalk = side < 0 ? g.left_sidewalk_m : g.right_sidewalk_m;
  const bool field = rng.chance(kFieldSideProbability);
  const double verge = field ? 0.0 : (rng.chance(0.5) ? rng.uniform(0.0, 0.5) : rng.uniform(1.5, 6.0));
  const bool grass = field || (verge > 1.0 && rng.chance(0.6));
  (side < 0 ? g.left_grass : g.right_grass) = grass;
  const double line_x = kerb_x + side * (sidewalk + verge);
  if (!field) {
    any_row = true;
    addBuildingRow(s, side, line_x, ground_y - g.kerb_m, end_z, rng);
    if (verge > 1.0 && rng.chance(kHedgeProbability)) {
      for (double z = kStreetStartZ; z < end_z; z += rng.uniform(8.0, 25.0)) {
        const double len = rng.uniform(4.0, 14.0);
        addHedge(s, line_x - side * rng.uniform(0.5, 0.9), z, z + len, ground_y - g.kerb_m, rng);
        z += len;
      }
    }
    if (verge > 1.0)
      for (int i = rng.uniformInt(0, 4); i > 0; --i)
        addBush(s, line_x - side * rng.uniform(0.8, verge), rng.uniform(2.0, 60.0), ground_y - g.kerb_m, rng);
  } else {
    // Fields: clusters of trees, hedges and bushes at varied distance from the road.
    for (double z = kStreetStartZ + rng.uniform(0.0, 6.0); z < end_z; z += rng.uniform(5.0, 16.0)) {
      const double x = kerb_x + side * (sidewalk + rng.uniform(1.0, 25.0));
      if (rng.chance(0.6))
        addTree(s, x, z, ground_y - g.kerb_m, rng.uniform(0.9, 1.6), rng);
      else if (rng.chance(0.5))
        addHedge(s, x, z, z + rng.uniform(4.0, 12.0), ground_y - g.kerb_m, rng);
      else
        addBush(s, x, z, ground_y - g.kerb_m, rng);
    }
  }
  // Street trees along the kerb.
  if (rng.chance(field ? 0.3 : kStreetTreeProbability)) {
    const double spacing = rng.uniform(7.0, 14.0);
    for (double z = kStreetStartZ + rng.uniform(0.0, spacing); z < end_z; z += spacing * rng.uniform(0.8, 1.25)) {
      bool in_cross = false;
      for (const Eigen::Vector2d& c : g.cross_streets)
        in_cross = in_cross || (z > c.x() - 1.0 && z < c.y() + 1.0);
      if (!in_cross)
        addTree(s, kerb_x + side * rng.uniform(0.7, 1.4), z, ground_y - g.kerb_m, rng.uniform(0.8, 1.2), rng);
    }
  }
  // Lamps and signs.
  for (double z = rng.uniform(-5.0, 20.0); z < std::min(end_z, 120.0); z += rng.uniform(18.0, 40.0))
    addStreetLamp(s, side, kerb_x, z, ground_y - g.kerb_m, rng);
  for (int i = rng.uniformInt(0, 3); i > 0; --i)
    addSign(s, side, kerb_x, rng.uniform(6.0, 70.0), ground_y - g.kerb_m, rng);
  for (const Eigen::Vector2d& c : g.cross_streets)
    if (rng.chance(0.6))
      addTrafficLight(s, side, kerb_x, c.x() - rng.uniform(0.5, 2.0), ground_y - g.kerb_m, rng);
  // Parked vehicles along the kerb.
  if (rng.chance(kParkedRowProbability)) {
    for (double z = kStreetStartZ + rng.uniform(0.0, 5.0); z < std::min(end_z, 110.0);) {
      const VehicleKind kind = rng.chance(kVanProbability) ? VehicleKind::Van : VehicleKind::Car;
      const double gap = rng.chance(0.25) ? rng.uniform(3.0, 15.0) : rng.uniform(0.4, 1.5);
      Vehicle v = makeVehicle(kind, Vec3::Zero(), 0.0, rng);
      const double centre_z = z + 0.5 * v.length_m;
      bool in_cross = false;
      for (const Eigen::Vector2d& c : g.cross_streets)
        in_cross = in_cross || (centre_z > c.x() - 4.0 && centre_z < c.y() + 3.0);
      const double x = kerb_x - side * (0.5 * v.width_m + rng.uniform(0.1, 0.4));
      const double yaw_v = (rng.chance(0.5) ? 0.0 : kPi) + rng.uniform(-3.0, 3.0) * kDegToRad - 0.5 * kPi;
      if (!in_cross) {
        Vehicle placed = makeVehicle(kind, Vec3(x, ground_y, centre_z), yaw_v, rng);
        addVehicle(s, placed);
        z += placed.length_m + gap;
      } else {
        z += v.length_m + gap;
      }
    }
  }
  return any_row;
}

/// The closed end of the street: a building across it at \p end_z.
void addClosedEnd(StreetScene& s, double ground_y, double end_z, Random& rng)
{
  const Ground& g = s.ground;
  FacadeRect f;
  const double half = 0.5 * (g.right_kerb_x - g.left_kerb_x) + 25.0;
  const double centre = 0.5 * (g.right_kerb_x + g.left_kerb_x);
  f.origin = Vec3(centre + half, ground_y - g.kerb_m, end_z + 3.0);
  f.along = Vec3(-1.0, 0.0, 0.0);
  f.outward = Vec3(0.0, 0.0, -1.0);
  f.width_m = 2.0 * half;
  f.height_m = skewedHeight(rng);
  f.material = sampleFacadeMaterial(f.width_m, f.height_m, rng);
  addFacade(s, f);
  Box block;
  block.centre = Vec3(centre, ground_y - 0.5 * f.height_m, end_z + 3.0 + 0.5 * kBuildingDepthM);
  block.half = Vec3(half, 0.5 * f.height_m, 0.5 * kBuildingDepthM);
  s.blocks.push_back(block);
}

/// Traffic on the road ahead: same direction in the camera's lane and to its left, oncoming on the left.
void addTraffic(StreetScene& s, double ground_y, Random& rng)
{
  const Ground& g = s.ground;
  const int driving = rng.uniformInt(0, kMaxDrivingVehicles);
  for (int i = 0; i < driving; ++i) {
    const double lane_x = rng.uniform(g.left_kerb_x + 1.5, g.right_kerb_x - 1.5);
    const double z = rng.uniform(8.0, 80.0);
    const bool oncoming = lane_x < 0.0 && rng.chance(0.6);
    const double yaw_v = (oncoming ? 0.5 * kPi : -0.5 * kPi) + rng.uniform(-3.0, 3.0) * kDegToRad;
    const VehicleKind kind = rng.chance(kVanProbability) ? VehicleKind::Van : VehicleKind::Car;
    bool clear = true;
    for (const Vehicle& other : s.vehicles)
      clear = clear && (Eigen::Vector2d(other.ground_centre.x() - lane_x, other.ground_centre.z() - z).norm() > 6.0);
    Vehicle v = makeVehicle(kind, Vec3(lane_x, ground_y, z), yaw_v, rng);
    if (clear)
      addVehicle(s, v);
  }
}

/// People on the sidewalks, cyclists at the road's edge.
void addPeople(StreetScene& s, double ground_y, Random& rng)
{
  const Ground& g = s.ground;
  const int people = rng.uniformInt(0, kMaxPedestrians);
  for (int i = 0; i < people; ++i) {
    const int side = rng.chance(0.5) ? -1 : 1;
    const double kerb_x = side < 0 ? g.left_kerb_x : g.right_kerb_x;
    const bool cyclist = rng.chance(kCyclistProbability);
    const double z = rng.uniform(5.0, 50.0);
    const double x = cyclist
                         ? kerb_x - side * rng.uniform(0.6, 1.2)
                         : kerb_x + side * rng.uniform(0.5, (side < 0 ? g.left_sidewalk_m : g.right_sidewalk_m) - 0.3);
    const double foot_y = cyclist ? ground_y : ground_y - g.kerb_m;
    const double heading = (rng.chance(0.5) ? 0.0 : kPi) + rng.uniform(-0.3, 0.3);
    bool clear = true;
    for (const Vehicle& v : s.vehicles)
      clear = clear && (Eigen::Vector2d(v.ground_centre.x() - x, v.ground_centre.z() - z).norm() > 3.5);
    Human h = makeHuman(Vec3(x, foot_y, z), heading, cyclist, rng);
    if (clear)
      addHuman(s, h);
  }
}

}  // namespace

StreetScene sampleStreetScene(const Options& opt)
{
  Random rng(opt.seed, kStreetLayoutStream);
  StreetScene s;
  s.camera_height_m = opt.camera_height_m + rng.uniform(-1.0, 1.0) * opt.camera_height_jitter_m;
  const double yaw = rng.uniform(-kMaxCameraYawDeg, kMaxCameraYawDeg) * kDegToRad;
  const double pitch = rng.uniform(-1.0, 1.0) * opt.max_camera_pitch_deg * kDegToRad;
  const double roll = rng.uniform(-1.0, 1.0) * opt.max_camera_roll_deg * kDegToRad;
  s.rotation = (Eigen::AngleAxisd(yaw, Vec3::UnitY()) * Eigen::AngleAxisd(pitch, Vec3::UnitX()) *
                Eigen::AngleAxisd(roll, Vec3::UnitZ()))
                   .toRotationMatrix();
  const double ground_y = s.camera_height_m;

  sampleGround(s.ground, ground_y, rng);

  const bool closed_end = rng.chance(kClosedEndProbability);
  const double end_z = closed_end ? rng.uniform(50.0, 150.0) : kStreetEndZ;
  const int sides[2] = {-1, 1};
  bool any_row = false;
  for (const int side : sides)
    any_row = populateSide(s, side, ground_y, end_z, rng) || any_row;
  if (closed_end)  // the far end: a building across the street
    addClosedEnd(s, ground_y, end_z, rng);
  addTraffic(s, ground_y, rng);
  addPeople(s, ground_y, rng);
  s.backdrop_z_m = closed_end ? 1e9 : rng.uniform(250.0, 450.0);
  s.backdrop_urban = any_row && rng.chance(0.5);
  s.backdrop_salt = rng.bits();
  s.light = sampleLighting(rng);
  s.vignetting = rng.uniform(0.1, 0.35);
  s.blur_px = rng.uniform(0.45, 0.8);
  s.noise_gain = rng.uniform(0.01, 0.05);
  s.read_noise = rng.uniform(0.8, 1.8);
  s.white_balance = Rgb(rng.uniform(0.92, 1.08), 1.0, rng.uniform(0.92, 1.08));
  return s;
}

}  // namespace street
}  // namespace synthetic
}  // namespace facade
