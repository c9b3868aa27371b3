#include "traits/voxel_graph.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <queue>
#include <tuple>

#include "capture/flat_hash_index.hpp"

namespace plantrec {
namespace {

// The occupied voxels of a cloud: node ids in the order of their first point.
struct Voxels {
  std::vector<Eigen::Vector3i> coords;
  std::vector<Eigen::Vector3d> centroid;
  std::vector<uint32_t> point_node;
};

Voxels occupiedVoxels(const PointCloud& cloud, double voxel) {
  Voxels out;
  FlatHashIndex index;
  std::vector<int> count;
  out.point_node.reserve(cloud.size());
  for (const auto& p : cloud.points) {
    const Eigen::Vector3i c = (p.cast<double>() / voxel).array().floor().cast<int>();
    const uint32_t id = index.insert(packVoxelKey(c.x(), c.y(), c.z()), uint32_t(out.coords.size()));
    if (id == out.coords.size()) out.coords.push_back(c), out.centroid.emplace_back(Eigen::Vector3d::Zero()), count.push_back(0);
    out.centroid[id] += p.cast<double>(), ++count[id];
    out.point_node.push_back(id);
  }
  for (size_t v = 0; v < out.coords.size(); ++v) out.centroid[v] /= count[v];
  return out;
}

// The voxels in rows along x: node ids sorted by (z, y, x), each (y, z) row a run of them. A
// node's neighbours within ±reach lie in (2 reach + 1)² rows, the same for its whole row; walked
// in x order, each of those rows is swept once per row, not searched once per node: traits of a
// 24-view plant's 1 M-triangle mesh, graph building 0.5 -> 0.08 s, where (2 reach + 1)³ hash
// lookups per node (125) were a quarter of `plantrec traits`.
struct VoxelRows {
  std::vector<uint32_t> order;   // node ids, row by row, x ascending
  std::vector<uint32_t> start;   // per row: its first entry in `order`; then order.size()
  FlatHashIndex row_of;          // packVoxelKey(0, y, z) -> row
};

VoxelRows voxelRows(const std::vector<Eigen::Vector3i>& c) {
  VoxelRows r;
  r.order.resize(c.size());
  std::iota(r.order.begin(), r.order.end(), 0u);
  std::sort(r.order.begin(), r.order.end(), [&](uint32_t a, uint32_t b) {
    return std::make_tuple(c[a].z(), c[a].y(), c[a].x()) < std::make_tuple(c[b].z(), c[b].y(), c[b].x());
  });
  for (uint32_t k = 0; k < r.order.size(); ++k) {
    const Eigen::Vector3i& p = c[r.order[k]];
    if (k == 0 || p.y() != c[r.order[k - 1]].y() || p.z() != c[r.order[k - 1]].z()) {
      r.row_of.insert(packVoxelKey(0, p.y(), p.z()), uint32_t(r.start.size()));
      r.start.push_back(k);
    }
  }
  r.start.push_back(uint32_t(r.order.size()));
  return r;
}

// Edges of the nodes of row `row` to every node within ±reach voxels on each axis, in the order
// of dz, then dy, then dx ascending (that of the nested loop over the (2 reach + 1)³ offsets).
void rowEdges(const Voxels& vox, const VoxelRows& rows, uint32_t row, int reach, VoxelGraph& g) {
  const Eigen::Vector3i& first = vox.coords[rows.order[rows.start[row]]];
  std::vector<std::pair<uint32_t, uint32_t>> runs;  // per neighbour row: [cursor, end) in `order`
  for (int dz = -reach; dz <= reach; ++dz)
    for (int dy = -reach; dy <= reach; ++dy) {
      const uint32_t r = rows.row_of.find(packVoxelKey(0, first.y() + dy, first.z() + dz));
      if (r != FlatHashIndex::kNone) runs.emplace_back(rows.start[r], rows.start[r + 1]);
    }
  std::vector<std::pair<uint32_t, double>> edges;
  for (uint32_t k = rows.start[row]; k < rows.start[row + 1]; ++k) {
    const uint32_t v = rows.order[k];
    const int x = vox.coords[v].x();
    edges.clear();
    for (auto& [cursor, end] : runs) {
      while (cursor < end && vox.coords[rows.order[cursor]].x() < x - reach) ++cursor;  // x only grows along the row
      for (uint32_t j = cursor; j < end && vox.coords[rows.order[j]].x() <= x + reach; ++j)
        if (const uint32_t w = rows.order[j]; w != v) edges.emplace_back(w, (vox.centroid[v] - vox.centroid[w]).norm());
    }
    g.edges[v].assign(edges.begin(), edges.end());
  }
}

}  // namespace

VoxelGraph buildVoxelGraph(const PointCloud& cloud, double voxel, int reach) {
  Voxels vox = occupiedVoxels(cloud, voxel);
  const VoxelRows rows = voxelRows(vox.coords);
  VoxelGraph g;
  g.edges.resize(vox.coords.size());
  for (uint32_t row = 0; row + 1 < rows.start.size(); ++row) rowEdges(vox, rows, row, reach, g);
  g.node = std::move(vox.centroid);
  g.point_node = std::move(vox.point_node);
  return g;
}

void geodesics(const VoxelGraph& g, const std::vector<uint32_t>& sources, std::vector<double>& dist,
               std::vector<uint32_t>& parent) {
  dist.assign(g.node.size(), std::numeric_limits<double>::infinity());
  parent.assign(g.node.size(), 0);
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (uint32_t s : sources) dist[s] = 0, parent[s] = s, queue.emplace(0.0, s);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[v]) continue;
    for (const auto& [w, len] : g.edges[v])
      if (d + len < dist[w]) dist[w] = d + len, parent[w] = v, queue.emplace(dist[w], w);
  }
}

}  // namespace plantrec
