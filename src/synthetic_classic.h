#pragma once
// The classic layout of SyntheticSceneGenerator (private to libfacade's evaluation library): the scene model, what
// the layout sampling (synthetic_classic_layout.cpp) and the ray caster and shading (synthetic_classic_render.cpp)
// share. The street layout has its own (synthetic_street.h); both use synthetic_common.h.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "facade/synthetic_scene.h"
#include "synthetic_common.h"

namespace facade::synthetic::classic {

using Options = SyntheticSceneGenerator::Options;

constexpr double kMinFaceDepthM = 2.5;  // no facade comes nearer than this depth at its base

// ---- low-texture patches (the simulated camera drops them) ------------------------------------------------------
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

inline const BlankPatch* findBlank(const std::vector<BlankPatch>& blanks, double x, double y)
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

// ---- rays ----------------------------------------------------------------------------------------------------------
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

/// The nearest surface along \p ray (only the facades with \p facades_only).
Hit castRay(const Scene& scene, const Ray& ray, bool facades_only = false);

/// The frame's scene, drawn from the options' seed (synthetic_classic_layout.cpp).
Scene sampleScene(const Options& opt);

/// Depth, surface, texture-less flag and gray level of every pixel seen from a camera at \p camera_x_m.
View renderView(const Scene& scene, const FrameGeometry& frame, double camera_x_m);

/// The 8-bit image of a view with the camera's noise.
cv::Mat toImage(const View& view, const FrameGeometry& frame, Random& rng);

}  // namespace facade::synthetic::classic
