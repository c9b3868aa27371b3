#include "traits/voxel_graph.hpp"

#include <limits>
#include <queue>

#include "capture/flat_hash_index.hpp"

namespace plantrec {

VoxelGraph buildVoxelGraph(const PointCloud& cloud, double voxel, int reach) {
  VoxelGraph g;
  FlatHashIndex index;
  std::vector<Eigen::Vector3i> coords;
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  g.point_node.reserve(cloud.size());
  for (const auto& p : cloud.points) {
    const Eigen::Vector3i c = (p.cast<double>() / voxel).array().floor().cast<int>();
    const uint32_t id = index.insert(packVoxelKey(c.x(), c.y(), c.z()), uint32_t(coords.size()));
    if (id == coords.size()) coords.push_back(c), sum.emplace_back(Eigen::Vector3d::Zero()), count.push_back(0);
    sum[id] += p.cast<double>(), ++count[id];
    g.point_node.push_back(id);
  }
  for (size_t v = 0; v < coords.size(); ++v) g.node.push_back(sum[v] / count[v]);
  g.edges.resize(coords.size());
  for (uint32_t v = 0; v < coords.size(); ++v)
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const Eigen::Vector3i n = coords[v] + Eigen::Vector3i(dx, dy, dz);
          const uint32_t w = index.find(packVoxelKey(n.x(), n.y(), n.z()));
          if (w != FlatHashIndex::kNone && w != v) g.edges[v].emplace_back(w, (g.node[v] - g.node[w]).norm());
        }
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
