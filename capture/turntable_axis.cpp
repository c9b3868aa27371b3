#include "capture/turntable_axis.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "capture/preprocess.hpp"
#include "capture/random.hpp"

namespace plantrec {
namespace {

// An orthonormal basis (e1, e2) of the plane normal to n.
std::pair<Eigen::Vector3d, Eigen::Vector3d> planeBasis(const Eigen::Vector3d& n) {
  const Eigen::Vector3d helper = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = n.cross(helper).normalized();
  return {e1, n.cross(e1)};
}

}  // namespace

Eigen::Isometry3d TurntableAxis::turn(double angle) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, direction).toRotationMatrix();
  T.translation() = point - T.linear() * point;
  return T;
}

std::optional<Circle2d> fitCircle(const std::vector<Eigen::Vector2d>& pts) {
  if (pts.size() < 3) return std::nullopt;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : pts) mean += p / double(pts.size());
  Eigen::MatrixXd A(pts.size(), 3);
  Eigen::VectorXd b(pts.size());
  for (size_t k = 0; k < pts.size(); ++k) {  // centred for conditioning
    const Eigen::Vector2d q = pts[k] - mean;
    A.row(Eigen::Index(k)) << q.x(), q.y(), 1;
    b(Eigen::Index(k)) = -q.squaredNorm();
  }
  const auto qr = A.colPivHouseholderQr();
  if (qr.rank() < 3) return std::nullopt;
  const Eigen::Vector3d def = qr.solve(b);
  const double r2 = 0.25 * (def.x() * def.x() + def.y() * def.y()) - def.z();
  if (!(r2 > 0) || !def.allFinite()) return std::nullopt;
  return Circle2d{mean - 0.5 * def.head<2>(), std::sqrt(r2)};
}

namespace {

constexpr size_t kMinPoints = 30;           // static points, wall points, circle support
constexpr double kNearMargin = 0.1;         // m beyond max_radius from the plant's median
constexpr double kNormalRadius = 0.015;     // m: normals of the static points
constexpr double kWallMaxUpCos = 0.3;       // |n · up| below this: a vertical surface (wall, rim)
constexpr double kSliceHeight = 0.01;       // m: a pot wall is a cone, each height its own radius
constexpr size_t kMinSlicePoints = 10;
constexpr double kRingTolerance = 0.005;    // m about a slice's median radius
constexpr int kRansacIterations = 300;
constexpr double kMaxCentreOffset = 0.15;   // m: the turntable is under the plant
constexpr int kRefinementRounds = 2;

// The static points of vertical surfaces near the plant (pot wall, disc rim), in the plane
// normal to up, sliced by height: the disc's top and the soil fill their projection and would
// support any circle.
struct WallSlices {
  Eigen::Vector3d up, e1, e2;
  std::map<int, std::vector<Eigen::Vector2d>> slices;
  double height = 0;  // their mean height along up
  Eigen::Vector2d flat(const Eigen::Vector3f& p) const { return {p.cast<double>().dot(e1), p.cast<double>().dot(e2)}; }
};

Eigen::Vector2d horizontalMedian(const PointCloud& moving, const WallSlices& w) {
  std::vector<double> xs, ys;
  for (const auto& p : moving.points) xs.push_back(w.flat(p).x()), ys.push_back(w.flat(p).y());
  std::nth_element(xs.begin(), xs.begin() + long(xs.size() / 2), xs.end());
  std::nth_element(ys.begin(), ys.begin() + long(ys.size() / 2), ys.end());
  return {xs[xs.size() / 2], ys[ys.size() / 2]};
}

bool sliceWalls(const PointCloud& static_points, const Eigen::Vector2d& plant, double max_radius, WallSlices& w) {
  std::vector<size_t> near;
  for (size_t i = 0; i < static_points.size(); ++i)
    if ((w.flat(static_points.points[i]) - plant).norm() < max_radius + kNearMargin) near.push_back(i);
  PointCloud local = static_points.select(near);
  if (local.size() < kMinPoints) return false;
  estimateNormals(local, kNormalRadius, Eigen::Vector3f::Zero());
  size_t count = 0;
  for (size_t i = 0; i < local.size(); ++i)
    if (std::abs(local.normals[i].cast<double>().dot(w.up)) < kWallMaxUpCos) {
      const double h = local.points[i].cast<double>().dot(w.up);
      w.slices[int(std::floor(h / kSliceHeight))].push_back(w.flat(local.points[i]));
      w.height += h, ++count;
    }
  for (auto it = w.slices.begin(); it != w.slices.end();) it = it->second.size() < kMinSlicePoints ? w.slices.erase(it) : std::next(it);
  if (count < kMinPoints || w.slices.empty()) return false;
  w.height /= double(count);
  return true;
}

// Concentric support of a centre: per slice, the points within kRingTolerance of the slice's
// median radius about it (that radius within [min_radius, max_radius]); `radii` receives
// (slice, median radius) of the slices that count.
size_t concentricSupport(const WallSlices& w, const Eigen::Vector2d& c, double min_radius, double max_radius,
                         std::vector<std::pair<int, double>>* radii) {
  size_t n = 0;
  for (const auto& [key, pts] : w.slices) {
    std::vector<double> r;
    for (const auto& p : pts) r.push_back((p - c).norm());
    std::vector<double> sorted = r;
    std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
    const double median = sorted[sorted.size() / 2];
    if (median < min_radius || median > max_radius) continue;
    size_t in = 0;
    for (double x : r) in += std::abs(x - median) < kRingTolerance;
    if (in < kMinSlicePoints) continue;
    n += in;
    if (radii) radii->emplace_back(key, median);
  }
  return n;
}

// RANSAC: 3 points of one slice propose a centre; the best supported one, near the plant.
std::optional<Eigen::Vector2d> ransacCentre(const WallSlices& w, const Eigen::Vector2d& plant, double min_radius,
                                            double max_radius, uint64_t seed) {
  std::vector<const std::vector<Eigen::Vector2d>*> slice_list;
  for (const auto& [key, pts] : w.slices) slice_list.push_back(&pts);
  SeededRng rng(seed);
  std::optional<Eigen::Vector2d> best;
  size_t best_support = 0;
  for (int it = 0; it < kRansacIterations; ++it) {
    const auto& pts = *slice_list[size_t(rng.uniformInt(0, int(slice_list.size()) - 1))];
    auto pick = [&] { return pts[size_t(rng.uniformInt(0, int(pts.size()) - 1))]; };
    const auto c = fitCircle({pick(), pick(), pick()});
    if (!c || c->radius < min_radius || c->radius > max_radius || (c->centre - plant).norm() > kMaxCentreOffset) continue;
    const size_t n = concentricSupport(w, c->centre, min_radius, max_radius, nullptr);
    if (n > best_support) best_support = n, best = c->centre;
  }
  if (best_support < kMinPoints) return std::nullopt;
  return best;
}

// Kåsa with a shared centre and a constant per slice (x² + y² + D x + E y + F_s = 0) over the
// inliers, kRefinementRounds times.
Eigen::Vector2d refineCentre(const WallSlices& w, Eigen::Vector2d centre, double min_radius, double max_radius) {
  for (int round = 0; round < kRefinementRounds; ++round) {
    std::vector<std::pair<int, double>> radii;
    concentricSupport(w, centre, min_radius, max_radius, &radii);
    std::vector<std::pair<size_t, Eigen::Vector2d>> rows;  // slice column, point
    for (size_t s = 0; s < radii.size(); ++s)
      for (const auto& p : w.slices.at(radii[s].first))
        if (std::abs((p - centre).norm() - radii[s].second) < kRingTolerance) rows.emplace_back(s, p);
    if (rows.size() < 3 + radii.size()) break;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(Eigen::Index(rows.size()), Eigen::Index(2 + radii.size()));
    Eigen::VectorXd b(Eigen::Index(rows.size()));
    for (size_t k = 0; k < rows.size(); ++k) {
      const Eigen::Vector2d q = rows[k].second - centre;  // centred on the current estimate
      A(Eigen::Index(k), 0) = q.x(), A(Eigen::Index(k), 1) = q.y(), A(Eigen::Index(k), Eigen::Index(2 + rows[k].first)) = 1;
      b(Eigen::Index(k)) = -q.squaredNorm();
    }
    const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
    if (!x.allFinite()) break;
    centre -= 0.5 * x.head<2>();
  }
  return centre;
}

std::optional<TurntableAxis> axisThrough(const WallSlices& w, const Eigen::Vector2d& centre, double min_radius, double max_radius) {
  std::vector<std::pair<int, double>> radii;
  TurntableAxis axis;
  axis.support = concentricSupport(w, centre, min_radius, max_radius, &radii);
  if (radii.empty()) return std::nullopt;
  axis.direction = w.up;
  axis.point = centre.x() * w.e1 + centre.y() * w.e2 + w.height * w.up;
  for (const auto& [key, r] : radii) axis.radius += r / double(radii.size());
  size_t n = 0;
  for (const auto& [key, r] : radii)
    for (const auto& p : w.slices.at(key))
      if (std::abs((p - centre).norm() - r) < kRingTolerance) axis.rms += std::pow((p - centre).norm() - r, 2), ++n;
  axis.rms = std::sqrt(axis.rms / double(std::max<size_t>(1, n)));
  return axis;
}

}  // namespace

std::optional<TurntableAxis> axisFromStaticPoints(const PointCloud& static_points, const PointCloud& moving,
                                                  const Eigen::Vector3d& up_in, double min_radius, double max_radius,
                                                  uint64_t seed) {
  if (moving.empty() || static_points.size() < kMinPoints || !(up_in.norm() > 0)) return std::nullopt;
  WallSlices w;
  w.up = up_in.normalized();
  std::tie(w.e1, w.e2) = planeBasis(w.up);
  const Eigen::Vector2d plant = horizontalMedian(moving, w);  // the turntable is under it
  if (!sliceWalls(static_points, plant, max_radius, w)) return std::nullopt;
  const auto centre = ransacCentre(w, plant, min_radius, max_radius, seed);
  if (!centre) return std::nullopt;
  return axisThrough(w, refineCentre(w, *centre, min_radius, max_radius), min_radius, max_radius);
}

std::optional<TurntableAxis> axisFromCameraCentres(const std::vector<Eigen::Vector3d>& c, const Eigen::Vector3d& up) {
  if (c.size() < 5) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : c) mean += p / double(c.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : c) C += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (n.dot(up) < 0) n = -n;
  const auto [e1, e2] = planeBasis(n);
  std::vector<Eigen::Vector2d> flat;
  for (const auto& p : c) flat.emplace_back((p - mean).dot(e1), (p - mean).dot(e2));
  const auto circle = fitCircle(flat);
  if (!circle) return std::nullopt;
  TurntableAxis axis;
  axis.direction = n;
  axis.point = mean + circle->centre.x() * e1 + circle->centre.y() * e2;
  axis.radius = circle->radius;
  axis.support = c.size();
  for (const auto& f : flat) axis.rms += std::pow((f - circle->centre).norm() - circle->radius, 2) / double(c.size());
  axis.rms = std::sqrt(axis.rms);
  return axis;
}

}  // namespace plantrec
