#include "fuse/plant_isolation.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "capture/preprocess.hpp"

namespace plantrec {
namespace {

// Below this smallest eigenvalue of Σ (I − z zᵀ) the axes are too close to parallel to meet.
constexpr double kMinAxesSpread = 1e-3;

struct WorldPoints {
  PointCloud above;                        // the points above the floor band, world frame
  std::vector<std::pair<size_t, size_t>> source;  // (view, index) of each point of `above`
  std::vector<std::pair<size_t, size_t>> low;     // floor-band points: (view, index)
  std::vector<Eigen::Vector3d> low_world;
};

WorldPoints gather(const std::vector<const PointCloud*>& clouds, const std::vector<Eigen::Isometry3d>& T,
                   const std::vector<bool>& registered, const Eigen::Vector3d& up, double floor_d, double band) {
  WorldPoints w;
  for (size_t v = 0; v < clouds.size(); ++v) {
    if (!registered[v] || !clouds[v]) continue;
    const Eigen::Isometry3f Tf = T[v].cast<float>();
    for (size_t k = 0; k < clouds[v]->size(); ++k) {
      const Eigen::Vector3f p = Tf * clouds[v]->points[k];
      if (!p.allFinite()) continue;
      if (up.dot(p.cast<double>()) + floor_d < band) {
        w.low.emplace_back(v, k), w.low_world.push_back(p.cast<double>());
      } else {
        w.above.points.push_back(p), w.source.emplace_back(v, k);
      }
    }
  }
  return w;
}

struct ObjectExtent {
  double nearest = std::numeric_limits<double>::infinity();  // horizontal distance from the focus vertical
  double farthest = 0;
  double lowest = std::numeric_limits<double>::infinity();   // height above the floor
  double foot = 0;  // horizontal reach of its points within `ground_contact` of the floor
};

double horizontal(const Eigen::Vector3d& p, const Eigen::Vector3d& focus, const Eigen::Vector3d& up) {
  const Eigen::Vector3d d = p - focus;
  return (d - d.dot(up) * up).norm();
}

ObjectExtent extentOf(const std::vector<size_t>& cluster, const PointCloud& pts, const Eigen::Vector3d& focus,
                      const Eigen::Vector3d& up, double floor_d, double ground_contact) {
  ObjectExtent e;
  for (size_t i : cluster) {
    const Eigen::Vector3d p = pts.points[i].cast<double>();
    const double r = horizontal(p, focus, up), h = up.dot(p) + floor_d;
    e.nearest = std::min(e.nearest, r), e.farthest = std::max(e.farthest, r), e.lowest = std::min(e.lowest, h);
    if (h < ground_contact) e.foot = std::max(e.foot, r);
  }
  return e;
}

// The plant: the largest object passing within aim_radius of the focus vertical; else the one
// nearest to it.
size_t plantObject(const std::vector<std::vector<size_t>>& clusters, const std::vector<ObjectExtent>& ext, double aim_radius) {
  size_t best = clusters.size();
  for (size_t c = 0; c < clusters.size(); ++c)
    if (ext[c].nearest <= aim_radius && (best == clusters.size() || clusters[c].size() > clusters[best].size())) best = c;
  if (best < clusters.size()) return best;
  for (size_t c = 0; c < clusters.size(); ++c)
    if (best == clusters.size() || ext[c].nearest < ext[best].nearest) best = c;
  return best;
}

}  // namespace

std::optional<Eigen::Vector3d> opticalAxesFocus(const std::vector<Eigen::Isometry3d>& T) {
  // min_x Σ |(I − z zᵀ)(x − c)|²  ⇒  Σ (I − z zᵀ) x = Σ (I − z zᵀ) c.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& P : T) {
    const Eigen::Vector3d z = P.linear().col(2);
    const Eigen::Matrix3d M = Eigen::Matrix3d::Identity() - z * z.transpose();
    A += M, b += M * P.translation();
  }
  if (T.size() < 2) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A / double(T.size()));
  if (es.eigenvalues()[0] < kMinAxesSpread) return std::nullopt;
  return Eigen::Vector3d(A.ldlt().solve(b));
}

PlantIsolationResult isolatePlantInWorld(const std::vector<const PointCloud*>& clouds, const std::vector<Eigen::Isometry3d>& T,
                                         const std::vector<bool>& registered, const Eigen::Vector3d& up, double floor_d,
                                         const PlantIsolationOptions& o) {
  PlantIsolationResult out;
  out.keep.resize(clouds.size());
  std::vector<Eigen::Isometry3d> cams;
  for (size_t v = 0; v < clouds.size(); ++v) {
    if (clouds[v]) out.keep[v].assign(clouds[v]->size(), registered[v] ? 1 : 0);
    if (clouds[v] && registered[v]) out.points_in += clouds[v]->size(), cams.push_back(T[v]);
  }
  out.points_kept = out.points_in;
  const auto focus = opticalAxesFocus(cams);
  if (!focus) return out;
  const WorldPoints w = gather(clouds, T, registered, up, floor_d, o.floor_band);
  const auto clusters = voxelClusters(w.above, o.gap, 1);
  if (clusters.empty()) return out;
  std::vector<ObjectExtent> ext;
  for (const auto& c : clusters) ext.push_back(extentOf(c, w.above, *focus, up, floor_d, o.ground_contact));
  const size_t plant = plantObject(clusters, ext, o.aim_radius);
  if (ext[plant].nearest > o.max_focus_miss) return out;
  // Kept: the plant, and what floats within its reach (nothing of it on the floor).
  std::vector<char> kept(clusters.size(), 0);
  for (size_t c = 0; c < clusters.size(); ++c)
    kept[c] = c == plant || (ext[c].lowest >= o.ground_contact && ext[c].nearest <= ext[plant].farthest + o.reach_margin);
  for (auto& k : out.keep) std::fill(k.begin(), k.end(), 0);
  out.points_kept = 0;
  for (size_t c = 0; c < clusters.size(); ++c) {
    if (!kept[c]) continue;
    ++out.objects_kept;
    for (size_t i : clusters[c]) out.keep[w.source[i].first][w.source[i].second] = 1, ++out.points_kept;
  }
  // Floor-band points under the plant's foot (the pot's lowest centimetres) stay.
  for (size_t i = 0; i < w.low.size(); ++i)
    if (horizontal(w.low_world[i], *focus, up) <= ext[plant].foot + o.gap / 2)
      out.keep[w.low[i].first][w.low[i].second] = 1, ++out.points_kept;
  out.applied = true;
  out.objects = int(clusters.size());
  out.focus = *focus;
  out.reach_m = ext[plant].farthest;
  return out;
}

}  // namespace plantrec
