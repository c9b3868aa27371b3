#include "traits/plant_measurement.hpp"

#include <pcl/point_types.h>
#include <pcl/surface/convex_hull.h>

#include <Eigen/Dense>
#include <algorithm>
#include <stdexcept>
#include <unordered_set>

#include "capture/flat_hash_index.hpp"
#include "capture/turntable_axis.hpp"

namespace plantrec {
namespace {

constexpr size_t kMinStemDiameterPoints = 10;
constexpr size_t kMinHullPoints = 4;

// The hull's facets (qhull through PCL) and its volume by the divergence theorem: the sum of the
// signed tetrahedra from an inner point to each facet's triangles (qhull orients nothing for us,
// so each is taken in absolute value: the inner point sees every facet from inside).
double convexHullVolume(const PointCloud& c, const std::vector<size_t>& idx) {
  if (idx.size() < kMinHullPoints) return 0;
  pcl::PointCloud<pcl::PointXYZ>::Ptr pts(new pcl::PointCloud<pcl::PointXYZ>);
  for (size_t i : idx) pts->push_back(pcl::PointXYZ(c.points[i].x(), c.points[i].y(), c.points[i].z()));
  pcl::ConvexHull<pcl::PointXYZ> hull;
  hull.setInputCloud(pts);
  hull.setDimension(3);
  pcl::PointCloud<pcl::PointXYZ> vertices;
  std::vector<pcl::Vertices> facets;
  hull.reconstruct(vertices, facets);
  if (vertices.empty()) return 0;
  Eigen::Vector3d inner = Eigen::Vector3d::Zero();
  for (const auto& v : vertices) inner += v.getVector3fMap().cast<double>() / double(vertices.size());
  double volume = 0;
  for (const auto& f : facets)
    for (size_t k = 1; k + 1 < f.vertices.size(); ++k) {
      const Eigen::Vector3d a = vertices[f.vertices[0]].getVector3fMap().cast<double>() - inner;
      const Eigen::Vector3d b = vertices[f.vertices[k]].getVector3fMap().cast<double>() - inner;
      const Eigen::Vector3d d = vertices[f.vertices[k + 1]].getVector3fMap().cast<double>() - inner;
      volume += std::abs(a.dot(b.cross(d))) / 6;
    }
  return volume;
}

// The top view rasterised into cells of side `cell`: a cell holding a point is covered. A raster
// counts every cell the outline crosses as covered, though such a cell is covered by half on
// average (a strip of width w covers w/c + 1 cells across, its two edge cells half each): the
// cells with an empty 4-neighbour count half.
double projectedArea(const PointCloud& c, const std::vector<size_t>& idx, double cell) {
  FlatHashIndex cells;
  std::vector<Eigen::Vector2i> keys;
  for (size_t i : idx) {
    const Eigen::Vector2i k = (c.points[i].head<2>().cast<double>() / cell).array().floor().cast<int>();
    if (cells.insert(packVoxelKey(k.x(), k.y(), 0), uint32_t(keys.size())) == keys.size()) keys.push_back(k);
  }
  const auto occupied = [&](int x, int y) { return cells.find(packVoxelKey(x, y, 0)) != FlatHashIndex::kNone; };
  double covered = 0;
  for (const Eigen::Vector2i& k : keys) {
    const bool inner = occupied(k.x() + 1, k.y()) && occupied(k.x() - 1, k.y()) && occupied(k.x(), k.y() + 1) && occupied(k.x(), k.y() - 1);
    covered += inner ? 1.0 : 0.5;
  }
  return covered * cell * cell;
}

}  // namespace

std::optional<double> circleDiameter(const std::vector<Eigen::Vector2d>& pts) {
  const std::optional<Circle2d> c = fitCircle(pts);
  return c ? std::optional<double>(2 * c->radius) : std::nullopt;
}

PointCloud surfaceSamples(const TriangleMesh& mesh, double spacing, uint64_t seed) {
  const size_t count = size_t(std::max(1.0, mesh.area() / (spacing * spacing)));
  return mesh.samplePoints(count, seed);
}

PointCloud measurementPoints(const TriangleMesh& mesh, const PointCloud& cloud) {
  return mesh.triangles.empty() ? cloud : surfaceSamples(mesh);
}

PlantMeasurement measurePlant(const PointCloud& c, const PlantMeasurementOptions& o) {
  if (c.empty()) throw std::invalid_argument("the model has no points to measure");
  PlantMeasurement m;
  m.reference = findSoilReference(c);
  m.organs = segmentOrgans(c, m.reference, o.organs);
  std::vector<size_t> plant;
  for (size_t i = 0; i < c.size(); ++i)
    if (m.organs.organ[i] != Organ::Pot) plant.push_back(i);
  if (plant.empty())
    throw std::invalid_argument("nothing stands above the soil reference (" + std::string(soilReferenceName(m.reference.kind)) +
                                " at z = " + std::to_string(m.reference.z) + " m): no plant to measure");
  m.plant_points = plant.size();
  const double z0 = m.reference.z;
  std::vector<double> h;
  Eigen::AlignedBox3d box;
  for (size_t i : plant) h.push_back(c.points[i].z() - z0), box.extend(c.points[i].cast<double>());
  std::sort(h.begin(), h.end());
  m.height_m = h.back();
  const size_t top = std::max<size_t>(1, size_t(o.top_share * double(h.size())));
  for (size_t k = h.size() - top; k < h.size(); ++k) m.height_top10_m += h[k] / double(top);
  m.bounding_box_m = box.sizes();
  m.bounding_box_m.z() = m.height_m;  // from the soil reference up
  std::vector<Eigen::Vector2d> ring;
  const double zs = z0 + o.stem_diameter_height;
  for (size_t i = 0; i < c.size(); ++i)
    if (m.organs.organ[i] == Organ::Stem && std::abs(c.points[i].z() - zs) <= 0.5 * o.stem_diameter_band)
      ring.push_back(c.points[i].head<2>().cast<double>());
  if (ring.size() >= kMinStemDiameterPoints) m.stem_diameter_m = circleDiameter(ring);
  m.stem_height_m = m.organs.stem.centres.empty() ? 0 : m.organs.stem.top_z - z0;
  m.leaves = m.organs.leaves;
  for (const auto& l : m.leaves) m.leaf_area_m2 += l.area;
  m.projected_area_m2 = projectedArea(c, plant, o.projection_cell);
  m.convex_hull_volume_m3 = convexHullVolume(c, plant);
  return m;
}

}  // namespace plantrec
