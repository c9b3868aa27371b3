#include "traits/soil_reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "capture/median.hpp"
#include "capture/turntable_axis.hpp"

namespace plantrec {
namespace {

constexpr double kBaseBand = 0.10;        // m: the lowest points that give the axis (as fuse/plant_frame.cpp)
constexpr double kSlice = 0.01;           // m: slice thickness of the pot search
constexpr double kMaxPotHeight = 0.6;     // m
constexpr double kMinPotRadius = 0.04, kMaxPotRadius = 0.30;  // m: pots of phenotyping (10-60 cm across)
constexpr double kWallBand = 0.015;       // m: a wall's points lie this close to its median radius
constexpr double kWallShare = 0.6;        // ... at least this share of a slice
constexpr double kMaxRadiusStep = 0.03;   // m: a pot's radius changes by less from slice to slice
constexpr size_t kMinSlicePoints = 20;
constexpr double kInnerShare = 0.85;      // of the pot's radius: the wall search ignores what lies nearer the axis
constexpr double kSoilDepth = 0.15;       // m below the rim the soil may lie
constexpr double kSoilInner = 0.8;        // of the rim radius: soil points lie inside it
constexpr double kStemClear = 0.03;       // m: the stalk base stands on the soil; not soil
constexpr double kUpwardNormal = 0.8;     // n_z of a soil point
constexpr double kWallNormal = 0.5;       // |n_z| of a wall's point below this
constexpr size_t kMinSoilPoints = 30;

struct Slice {
  double radius = 0;  // median distance from the axis
  bool wall = false;
};

// Inside a pot (inner > 0), what lies within `inner` of the axis — soil, stalk — is not wall.
Slice sliceAt(std::vector<double> r, double inner) {
  Slice s;
  r.erase(std::remove_if(r.begin(), r.end(), [&](double x) { return x < inner; }), r.end());
  if (r.size() < kMinSlicePoints) return s;
  s.radius = median(r);
  const size_t on = size_t(std::count_if(r.begin(), r.end(), [&](double x) { return std::abs(x - s.radius) < kWallBand; }));
  s.wall = s.radius >= kMinPotRadius && s.radius <= kMaxPotRadius && double(on) >= kWallShare * double(r.size());
  return s;
}

// The highest slice of a pot's wall about `axis`, from the foot up (its radius in `radius`);
// below 2: no pot.
int potTop(const PointCloud& c, double floor_z, const Eigen::Vector2d& axis, double& radius) {
  const int slices = int(kMaxPotHeight / kSlice);
  std::vector<std::vector<double>> radii(static_cast<size_t>(slices));
  for (const auto& p : c.points) {
    const int k = int(std::floor((p.z() - floor_z) / kSlice));
    if (k >= 0 && k < slices) radii[size_t(k)].push_back((p.head<2>().cast<double>() - axis).norm());
  }
  int top = -1;
  radius = 0;
  for (int k = 0; k < slices; ++k) {
    const Slice s = sliceAt(radii[size_t(k)], top >= 0 ? kInnerShare * radius : 0.0);
    if (!s.wall || (top >= 0 && std::abs(s.radius - radius) > kMaxRadiusStep)) {
      if (k <= 1 && top < 0) continue;  // the foot's first centimetres may be thin or cut by the floor
      break;
    }
    top = k, radius = s.radius;
  }
  return top;
}

}  // namespace

const char* soilReferenceName(SoilReferenceKind k) {
  switch (k) {
    case SoilReferenceKind::PotSoil: return "pot soil";
    case SoilReferenceKind::PotRim: return "pot rim";
    case SoilReferenceKind::Floor: return "floor";
  }
  return "?";
}

SoilReference findSoilReference(const PointCloud& c) {
  if (c.empty()) throw std::invalid_argument("no points to find the soil reference in");
  SoilReference ref;
  std::vector<double> z;
  for (const auto& p : c.points) z.push_back(p.z());
  std::sort(z.begin(), z.end());
  ref.floor_z = z[z.size() / 200];  // the 0.5th percentile: a stray point below does not count
  std::vector<double> bx, by;
  for (const auto& p : c.points)
    if (p.z() < ref.floor_z + kBaseBand) bx.push_back(p.x()), by.push_back(p.y());
  ref.axis = Eigen::Vector2d(median(bx), median(by));
  ref.z = ref.floor_z;
  double radius = 0;
  int top = potTop(c, ref.floor_z, ref.axis, radius);
  // The median of the foot's points is off the pot's centre where the model holds more of one
  // side of it (floor kept beside it, a side seen more): then the centre of a circle through the
  // foot's upright surfaces.
  if (top < 2 && c.hasNormals()) {
    std::vector<Eigen::Vector2d> foot;
    for (size_t i = 0; i < c.size(); ++i)
      if (c.points[i].z() < ref.floor_z + kBaseBand && std::abs(c.normals[i].z()) < kWallNormal)
        foot.emplace_back(c.points[i].x(), c.points[i].y());
    const std::optional<Circle2d> circle = fitCircle(foot);
    if (circle && circle->radius >= kMinPotRadius && circle->radius <= kMaxPotRadius) {
      const int circle_top = potTop(c, ref.floor_z, circle->centre, radius);
      if (circle_top >= 2) top = circle_top, ref.axis = circle->centre;
    }
  }
  if (top < 2) return ref;  // no pot: the floor
  ref.pot_radius = radius;
  ref.pot_rim_z = ref.floor_z + (top + 1) * kSlice;
  ref.kind = SoilReferenceKind::PotRim;
  ref.z = *ref.pot_rim_z;
  // The soil: upward-facing points inside the rim, below it.
  if (!c.hasNormals()) return ref;
  std::vector<double> soil;
  for (size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector3f& p = c.points[i];
    const double r = (p.head<2>().cast<double>() - ref.axis).norm();
    if (r < kStemClear || r > kSoilInner * radius || p.z() > *ref.pot_rim_z || p.z() < *ref.pot_rim_z - kSoilDepth) continue;
    if (std::abs(c.normals[i].z()) > kUpwardNormal) soil.push_back(p.z());  // horizontal, whichever way it faces
  }
  if (soil.size() >= kMinSoilPoints) ref.kind = SoilReferenceKind::PotSoil, ref.z = median(soil);
  return ref;
}

}  // namespace plantrec
