#pragma once
// What the street renderer's ray casting (synthetic_street_render.cpp) and its shading (synthetic_street_shading.cpp)
// share (private to libfacade's evaluation library; the scene model is synthetic_street.h).

#include <vector>

#include <Eigen/Core>

#include "synthetic_street.h"

namespace facade::synthetic::street {

constexpr double kShadowBiasM = 0.01;
constexpr double kMinCosIncidence = 0.15;         // footprint stretch limit on grazing surfaces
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

enum VehiclePart
{
  kBody,
  kCabin,
  kWheel
};

enum HumanPart
{
  kClothTop,
  kClothBottom,
  kSkinPart,
  kBike
};

// ---- geometry (synthetic_street_render.cpp) ------------------------------------------------------------------------
Vec3 fromBoxLocal(double cos_yaw, double sin_yaw, const Vec3& v);
Vec3 toBoxLocal(const Box& b, const Vec3& v);
double humanDistance(const Human& h, const Vec3& q, HumanPart* part = nullptr);
Vec3 humanLocal(const Human& h, const Vec3& p);
bool inCrossStreet(const Ground& g, double z);
bool insidePlate(const Plate& p, double x, double y);
/// Whether the clump's surface at \p p is a hole: a 3-D noise field, so both views see the same holes. Holes grow
/// towards the clump's rim (where the surface turns away from the ray), so that its outline is ragged, not round.
bool leafHole(const Clump& c, const Vec3& p, const Vec3& direction);
/// Slab test in the box's frame; the entry parameter (or the exit when starting inside is excluded: boxes are
/// seen from outside).
double rayBox(const Box& b, const Ray& ray, int* axis_out = nullptr);
double vehicleDistance(const Vehicle& v, const Vec3& q, VehiclePart* part = nullptr);
Vec3 vehicleLocal(const Vehicle& v, const Vec3& p);

// ---- shading (synthetic_street_shading.cpp) ------------------------------------------------------------------------
struct Shade
{
  Rgb radiance = Rgb::Zero();
  std::uint8_t class_id = kUnlabelled;
  bool blank = false;
  bool facade = false;
  bool clutter = false;
};

Shade shadeBackdrop(const StreetScene& s, const Vec3& p, double depth, double focal_px);
Shade shadeBox(const StreetScene& s, const Box& b, const Vec3& p, const Vec3& view, const Ray& ray, double depth,
               double focal_px);
Shade shadeClump(const StreetScene& s, const Clump& c, const Vec3& p, const Vec3& view, double depth, double focal_px);
Shade shadeCylinder(const StreetScene& s, const Cylinder& c, const Vec3& p, const Vec3& view, double depth,
                    double focal_px);
Shade shadeFacade(const StreetScene& s, const FacadeRect& f, const Vec3& p, const Vec3& view, double depth,
                  double focal_px);
Shade shadeGround(const StreetScene& s, int id, const Vec3& p, const Vec3& view, double depth, double focal_px);
Shade shadeHuman(const StreetScene& s, const Human& h, const Vec3& p, double depth, double focal_px);
Shade shadePlate(const StreetScene& s, const Plate& plate, const Vec3& p, const Vec3& view, double depth,
                 double focal_px);
Shade shadeVehicle(const StreetScene& s, const Vehicle& v, const Vec3& p, const Vec3& view, double depth,
                   double focal_px);
Rgb skyRadiance(const StreetScene& s, const Vec3& direction);

}  // namespace facade::synthetic::street
