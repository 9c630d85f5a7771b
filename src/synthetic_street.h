#pragma once
// Internal to the library: the street layout of SyntheticSceneGenerator (Options::Layout::Street). The layout is
// sampled in synthetic_street_layout.cpp, ray cast and shaded in synthetic_street_render.cpp. Not installed.
//
// World frame: x right, y down, z forward along the street, metres; the left camera's centre is the origin and the
// road is the plane y = camera height. The camera is rotated from the world by a small yaw, pitch and roll; a
// camera ray (x, y, 1) maps to world direction R·(x, y, 1), so that the ray parameter is the camera depth Z.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "synthetic_common.h"

namespace facade {
namespace synthetic {

/// Renders the street scene of opt.seed (opt.layout == Street; opt already validated).
SyntheticScene renderStreetScene(const SyntheticSceneGenerator::Options& opt);

namespace street {

using Rgb = Eigen::Vector3d;  // linear R, G, B: a reflectance in [0, 1] or a radiance
using Mat3 = Eigen::Matrix3d;

enum class WallKind : std::uint8_t
{
  Plaster,
  Brick,
  Stone,
  Panels,
  Glass
};

/// An elliptic patch without texture on a facade or the road (blank wall, wet asphalt), in its 2-D coordinates.
struct Blank
{
  double cx, cy, rx, ry;
};

struct FacadeMaterial
{
  WallKind wall = WallKind::Plaster;
  Rgb albedo{0.6, 0.55, 0.5};
  Rgb trim{0.8, 0.8, 0.78};   // window frames, cornices, sills
  Rgb accent{0.5, 0.1, 0.1};  // shop sign band
  double floor_m = 3.2;       // storey height
  double ground_floor_m = 4.0;
  double bay_m = 3.0;  // window spacing along the facade
  double window_w_m = 1.2;
  double window_h_m = 1.6;
  double sill_m = 0.9;
  double frame_m = 0.08;
  double curtain_probability = 0.3;
  double block_w_m = 0.24;  // brick or stone block
  double block_h_m = 0.075;
  double joint_m = 0.012;
  double dirt = 0.2;  // darkening towards the ground and in streaks
  bool shop_front = false;
  bool windows = true;
  double door_along_m = 4.0;  // one door on the ground floor at this position
  std::vector<Blank> blanks;
  std::uint32_t salt = 0;
};

/// A planar rectangle of a building: base on the ground along `along`, rising vertically; `outward` points out of
/// the building (towards the street for a front).
struct FacadeRect
{
  Vec3 origin;  // lower left corner as seen from outside, on the ground
  Vec3 along;   // unit, horizontal
  Vec3 outward;
  double width_m = 0.0;
  double height_m = 0.0;
  FacadeMaterial material;
};

/// Any box standing in a yawed frame: balconies, lamp heads, traffic-light housings, building blocks for shadows.
enum class BoxKind : std::uint8_t
{
  Balcony,
  LampHead,
  TrafficLight
};

struct Box
{
  Vec3 centre;
  double cos_yaw = 1.0, sin_yaw = 0.0;  // local x = (cos, 0, -sin) in the world, local z = (sin, 0, cos)
  Vec3 half;
  BoxKind kind = BoxKind::Balcony;
  Rgb albedo{0.5, 0.5, 0.5};
  std::uint8_t class_id = kBuilding;
  std::uint32_t salt = 0;
};

enum class CylinderKind : std::uint8_t
{
  Trunk,
  Metal
};

/// A finite cylinder between a and b (no caps needed: poles end in the ground or in a lamp / sign).
struct Cylinder
{
  Vec3 a, b;
  double radius = 0.1;
  CylinderKind kind = CylinderKind::Metal;
  Rgb albedo{0.3, 0.3, 0.3};
  std::uint8_t class_id = kPole;
  std::uint32_t salt = 0;
};

enum class PlateShape : std::uint8_t
{
  Disc,
  Triangle,
  Rectangle
};

/// A traffic-sign plate, double sided (the back is bare metal).
struct Plate
{
  Vec3 centre, normal, right, up;  // normal faces the road user
  double half_m = 0.3;
  PlateShape shape = PlateShape::Disc;
  Rgb face{0.8, 0.8, 0.8};
  Rgb border{0.6, 0.05, 0.05};
  std::uint32_t salt = 0;
};

/// One clump of leaves: a sphere whose surface is perforated by a 3-D noise (light and the facade behind show
/// through the holes, as through a real crown).
struct Clump
{
  Vec3 centre;
  double radius = 0.8;
  double holes = 0.3;  // share of the clump's surface that is hole
  Rgb albedo{0.08, 0.12, 0.05};
  int plant = 0;  // index of its tree / hedge / bush
  std::uint32_t salt = 0;
};

/// A bounding sphere of one plant's clumps (for shadow rays) and its trunk-free crown centre (for shading depth).
struct Plant
{
  Vec3 centre;
  double radius = 1.0;
  int first_clump = 0, clump_count = 0;
};

enum class VehicleKind : std::uint8_t
{
  Car,
  Van
};

struct Vehicle
{
  VehicleKind kind = VehicleKind::Car;
  Vec3 ground_centre;
  double cos_yaw = 1.0, sin_yaw = 0.0;  // local x along the vehicle (front = +x), y down, z to its right
  double length_m = 4.4, width_m = 1.8, height_m = 1.45;
  Vec3 body_half, body_centre;
  Vec3 cabin_half, cabin_centre;
  double wheel_radius_m = 0.32, wheel_x_m = 1.4;
  Rgb paint{0.3, 0.3, 0.3};
  std::uint32_t salt = 0;
};

struct Human
{
  Vec3 foot;  // on the walking surface
  double height_m = 1.75;
  double cos_yaw = 1.0, sin_yaw = 0.0;  // facing direction in the ground plane: (sin, 0, cos)... local x forward
  bool cyclist = false;
  Rgb shirt{0.3, 0.3, 0.5}, trousers{0.1, 0.1, 0.15}, skin{0.45, 0.3, 0.22};
  std::uint32_t salt = 0;
};

enum class PrimitiveKind : std::uint8_t
{
  Facade,
  Box,
  Cylinder,
  Plate,
  Clump,
  Vehicle,
  Human
};

struct Primitive
{
  PrimitiveKind kind;
  int index;
  Vec3 lo, hi;  // world bounding box
};

/// The ground: road between the kerbs, raised sidewalks and verges beyond them, cross streets cutting the
/// sidewalks; lane marks, tram tracks, paving and grass are textures of these planes.
struct Ground
{
  double road_y = 1.65;   // the road plane y = road_y
  double kerb_m = 0.12;   // sidewalks stand this much higher
  double left_kerb_x = -4.0, right_kerb_x = 4.0;
  double left_sidewalk_m = 3.0, right_sidewalk_m = 3.0;  // paved width beyond the kerb; then the verge
  bool left_grass = false, right_grass = false;          // the verge (up to the buildings) is terrain, else paving
  std::vector<Eigen::Vector2d> cross_streets;            // z intervals where the road runs across
  double lane_width_m = 3.2;
  bool centre_line = true, edge_lines = false;
  bool tram = false;
  double tram_x_m = 0.0;  // centre of the double track
  bool zebra = false;     // a crossing at the first cross street
  Rgb asphalt{0.13, 0.13, 0.135};
  Rgb paving{0.35, 0.34, 0.32};
  double paving_tile_m = 0.3;
  Rgb grass{0.07, 0.11, 0.03};
  std::vector<Blank> wet;  // textureless patches of road, in (x, z)
  std::uint32_t salt = 0;
};

struct Lighting
{
  Vec3 to_sun = Vec3(0.3, -0.8, 0.5).normalized();
  Rgb sun{2.5, 2.4, 2.2};  // irradiance of the sun, normal incidence
  Rgb sky{0.5, 0.6, 0.8};  // ambient irradiance from the sky hemisphere
  double exposure = 1.0;
  bool overcast = false;
  double cloud_cover = 0.3;
  std::uint32_t sky_salt = 0;
};

/// The street scene in world coordinates, with every primitive's bounding box for binning.
struct StreetScene
{
  Mat3 rotation = Mat3::Identity();  // camera → world
  double camera_height_m = 1.65;
  Ground ground;
  double backdrop_z_m = 400.0;  // distant tree line / houses closing the view where nothing else does
  std::uint32_t backdrop_salt = 0;
  bool backdrop_urban = false;
  std::vector<FacadeRect> facades;
  std::vector<Box> boxes;
  std::vector<Box> blocks;  // building volumes, for shadow rays only
  std::vector<Cylinder> cylinders;
  std::vector<Plate> plates;
  std::vector<Clump> clumps;
  std::vector<Plant> plants;
  std::vector<Vehicle> vehicles;
  std::vector<Human> humans;
  std::vector<Primitive> primitives;
  Lighting light;
  // Image formation
  double vignetting = 0.2;  // relative fall-off at the image corner
  double blur_px = 0.6;     // optical blur, Gaussian σ
  double noise_gain = 0.03;  // shot noise: variance = gain · level + read², in 8-bit levels
  double read_noise = 1.2;
  Rgb white_balance{1.0, 1.0, 1.0};
};

/// Samples the street of opt.seed. Depends only on the seed and the scene options, not on the frame size.
StreetScene sampleStreetScene(const SyntheticSceneGenerator::Options& opt);

}  // namespace street
}  // namespace synthetic
}  // namespace facade
