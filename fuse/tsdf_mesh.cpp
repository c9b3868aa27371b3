// TsdfVolume::extractMesh: marching tetrahedra over both sides' TSDFs, then welding.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "fuse/tsdf_blocks.hpp"

namespace plantrec {

using namespace detail;

SurfaceCoverage TsdfVolume::surfaceCoverage() const {
  const Impl& s = *impl_;
  // t = sdf / truncation: within half a voxel of the surface.
  const float near = float(0.5 * s.o.voxel / s.o.truncation);
  SurfaceCoverage c;
  for (const Eigen::Vector3i& b : s.order)
    for (int i = 0; i < kVoxels; ++i) {
      const Voxel* x = s.voxel(b * kB + voxelInBlock(i));
      for (int side = 0; x && side < (s.o.two_sided ? 2 : 1); ++side) {
        if (x->weight[side] == 0.f || x->views[side] == 0 || std::abs(x->tsdf[side]) > near) continue;
        (x->views[side] == 1 ? c.seen_once : c.seen_more)++;
      }
    }
  return c;
}

namespace {

// Marching tetrahedra (Doi & Koide 1991, "An efficient method of triangulating equi-valued
// surfaces by using tetrahedral cells"): each cube cut into 6 tetrahedra around its 0-6
// diagonal; a tetrahedron's zero crossing is a triangle (1-3 split) or a quad (2-2 split). No
// case table and no ambiguous faces, unlike marching cubes.
constexpr int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
constexpr int kTetrahedra[6][4] = {{0, 5, 1, 6}, {0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}};
constexpr float kWeldQuantum = 1e6f;  // 1/m: vertices equal to a micrometre are one

// A cube's corners on one side: signed distances, positions, colours.
struct Cube {
  float sd[8];
  Eigen::Vector3f pos[8], col[8];
};

// The cube at voxel g when every corner was seen near the surface by min_views views and the
// surface crosses it.
bool cubeAt(const TsdfVolume::Impl& s, const Eigen::Vector3i& g, int side, int min_views, Cube& c) {
  const float vox = float(s.o.voxel);
  bool pos_any = false, neg_any = false;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3i at = g + Eigen::Vector3i(kCorner[k][0], kCorner[k][1], kCorner[k][2]);
    const Voxel* x = s.voxel(at);
    if (!x || x->weight[side] == 0.f || x->views[side] < min_views) return false;
    c.sd[k] = x->tsdf[side];
    c.pos[k] = (at.cast<float>() + Eigen::Vector3f::Constant(0.5f)) * vox;
    c.col[k] = Eigen::Vector3f(x->rgb[0], x->rgb[1], x->rgb[2]) / 256.f;
    pos_any |= c.sd[k] >= 0, neg_any |= c.sd[k] < 0;
  }
  return pos_any && neg_any;
}

// The zero crossing of one tetrahedron into `mesh` (unwelded), facing free space.
void emitTetrahedron(const Cube& c, const int* t, TriangleMesh& mesh) {
  std::array<Eigen::Vector3f, 4> pts, cols;  // a tetrahedron's crossing has 3 or 4 corners
  size_t corners = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) {
      const float sa = c.sd[t[a]], sb = c.sd[t[b]];
      if ((sa < 0) == (sb < 0)) continue;
      const float f = sa / (sa - sb);
      pts[corners] = c.pos[t[a]] + f * (c.pos[t[b]] - c.pos[t[a]]);
      cols[corners++] = c.col[t[a]] + f * (c.col[t[b]] - c.col[t[a]]);
    }
  if (corners < 3) return;
  // Outward (towards free space): along the tetrahedron's sdf gradient.
  Eigen::Vector3f grad = Eigen::Vector3f::Zero(), centre = Eigen::Vector3f::Zero();
  for (int a = 0; a < 4; ++a) centre += c.pos[t[a]] / 4;
  for (int a = 0; a < 4; ++a) grad += c.sd[t[a]] * (c.pos[t[a]] - centre);
  auto emit = [&](int a, int b, int d) {
    const Eigen::Vector3f n = (pts[size_t(b)] - pts[size_t(a)]).cross(pts[size_t(d)] - pts[size_t(a)]);
    if (n.dot(grad) < 0) std::swap(b, d);
    const int base = int(mesh.vertices.size());
    for (int k : {a, b, d}) {
      mesh.vertices.push_back(pts[size_t(k)]);
      const Eigen::Vector3f cc = cols[size_t(k)];
      mesh.colors.push_back({uint8_t(std::clamp(cc.x(), 0.f, 255.f)), uint8_t(std::clamp(cc.y(), 0.f, 255.f)),
                             uint8_t(std::clamp(cc.z(), 0.f, 255.f))});
    }
    mesh.triangles.emplace_back(base, base + 1, base + 2);
  };
  emit(0, 1, 2);
  if (corners == 4) emit(1, 3, 2);  // the quad of a 2-2 split: edges (01,02,03,12,13,23) order
}

// Quantised vertex position -> welded vertex: open addressing with linear probing in a
// power-of-two table kept at most half full, instead of std::unordered_map's node per vertex; with
// the mesh's arrays reserved, welding a 24-view sugarcane's mesh (3.0 M vertices emitted, 0.57 M
// welded) 0.35 -> 0.27 s, the mesh byte for byte the same. (Merging each block's vertices first,
// in parallel, then across blocks: 0.28 s — the cross-block table's cache misses stay.)
// capture/flat_hash_index.hpp's FlatHashIndex is the same table on packed keys, but its 21 bits
// per axis hold ±1 m at this micrometre quantum, less than a scene spans: here the key is the
// three ints.
class WeldIndex {
 public:
  explicit WeldIndex(size_t expected) {
    size_t n = 1024;
    while (n < 2 * expected) n *= 2;
    resize(n);
  }
  // The welded vertex stored for q, or `fresh`, now stored for it (then `inserted`).
  int findOrInsert(const Eigen::Vector3i& q, int fresh, bool& inserted) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    for (size_t i = slot(q);; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.value < 0) {
        s = {q, fresh};
        ++size_, inserted = true;
        return fresh;
      }
      if (s.q == q) return inserted = false, s.value;
    }
  }

 private:
  struct Slot {
    Eigen::Vector3i q = Eigen::Vector3i::Zero();
    int value = -1;  // -1: empty
  };
  size_t slot(const Eigen::Vector3i& q) const {
    uint64_t h = uint64_t(uint32_t(q.x())) * 0x9E3779B97F4A7C15ull ^ uint64_t(uint32_t(q.y())) * 0xC2B2AE3D27D4EB4Full ^
                 uint64_t(uint32_t(q.z())) * 0x165667B19E3779F9ull;
    return size_t(h ^ (h >> 29)) & mask_;
  }
  void resize(size_t n) {
    slots_.assign(n, Slot{});
    mask_ = n - 1, size_ = 0;
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    resize(2 * old.size());
    bool inserted = false;
    for (const Slot& s : old)
      if (s.value >= 0) findOrInsert(s.q, s.value, inserted);
  }
  std::vector<Slot> slots_;
  size_t mask_ = 0, size_ = 0;
};

// Welding: the tetrahedra emit each crossing once per triangle; equal vertices (quantised by
// kWeldQuantum) merge, so the mesh is connected and a third of the size. The parts are taken in
// order, as one mesh.
TriangleMesh weld(const std::vector<TriangleMesh>& parts) {
  size_t vertices = 0;
  for (const auto& p : parts) vertices += p.vertices.size();
  size_t triangles = 0;
  for (const auto& p : parts) triangles += p.triangles.size();
  WeldIndex index(vertices / 3);  // each welded vertex is emitted by about three triangles
  TriangleMesh welded;
  welded.vertices.reserve(vertices / 3), welded.colors.reserve(vertices / 3), welded.triangles.reserve(triangles);
  std::vector<int> remap;
  for (const auto& part : parts) {
    remap.resize(part.vertices.size());
    for (size_t i = 0; i < part.vertices.size(); ++i) {
      const Eigen::Vector3i q = (part.vertices[i] * kWeldQuantum).array().round().cast<int>();
      bool fresh = false;
      remap[i] = index.findOrInsert(q, int(welded.vertices.size()), fresh);
      if (fresh) welded.vertices.push_back(part.vertices[i]), welded.colors.push_back(part.colors[i]);
    }
    for (const auto& t : part.triangles) {
      const Eigen::Vector3i w(remap[size_t(t[0])], remap[size_t(t[1])], remap[size_t(t[2])]);
      if (w[0] != w[1] && w[1] != w[2] && w[0] != w[2]) welded.triangles.push_back(w);
    }
  }
  welded.computeVertexNormals();
  return welded;
}

}  // namespace

// Each block (and side) is cut on its own thread into a mesh of its own; the parts are joined in
// block order, so the mesh is the one a single thread makes.
TriangleMesh TsdfVolume::extractMesh(int min_views) const {
  const Impl& s = *impl_;
  const size_t blocks = s.order.size(), sides = s.o.two_sided ? 2 : 1;
  std::vector<TriangleMesh> parts(sides * blocks);
#pragma omp parallel for schedule(dynamic, 64)
  for (long k = 0; k < long(parts.size()); ++k) {
    const int side = int(size_t(k) / blocks);
    const Eigen::Vector3i& b = s.order[size_t(k) % blocks];
    Cube c;
    for (int i = 0; i < kVoxels; ++i)
      if (cubeAt(s, b * kB + voxelInBlock(i), side, min_views, c))
        for (const auto& tet : kTetrahedra) emitTetrahedron(c, tet, parts[size_t(k)]);
  }
  return weld(parts);
}

}  // namespace plantrec
