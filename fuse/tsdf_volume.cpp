#include "fuse/tsdf_volume.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <new>
#include <memory>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "capture/pixel_rays.hpp"
#include "capture/flat_hash_index.hpp"

namespace plantrec {
namespace {

constexpr int kB = 4;  // voxels per block side

// All bytes zero = never seen (a TSDF value without weight is never read): blocks are zeroed
// memory, allocated in chunks, instead of being constructed one by one.
struct Voxel {
  float tsdf[2];
  float weight[2];
  float color_weight;
  uint16_t rgb[3];       // colour average, 8.8 fixed point
  int8_t reference[3];   // first view direction (voxel -> camera), × 127; 0: not seen yet
  uint8_t views[2];      // frames that saw the surface within the truncation, per side
};
struct Block {
  Voxel v[kB * kB * kB];
};
static_assert(std::is_trivial_v<Block>, "blocks are allocated as zeroed memory");

// Blocks in chunks that never move, zeroed when allocated: by calloc, which takes a chunk of
// this size as fresh zero pages from the system (no memset; the pages fault in where the
// integration's threads first write them). Bench tsdf, fresh volume: 11.4 -> see the note.
class BlockPool {
 public:
  size_t size() const { return size_; }
  Block& operator[](size_t i) { return chunks_[i / kChunk].get()[i % kChunk]; }
  const Block& operator[](size_t i) const { return chunks_[i / kChunk].get()[i % kChunk]; }
  void add() {
    if (size_ % kChunk == 0) {
      Block* chunk = static_cast<Block*>(std::calloc(kChunk, sizeof(Block)));
      if (!chunk) throw std::bad_alloc();
      chunks_.emplace_back(chunk);
    }
    ++size_;
  }

 private:
  struct Free {
    void operator()(Block* b) const { std::free(b); }
  };
  static constexpr size_t kChunk = 256;  // 512 KB
  std::vector<std::unique_ptr<Block, Free>> chunks_;
  size_t size_ = 0;
};

uint64_t blockKey(int x, int y, int z) { return packVoxelKey(x, y, z); }
Eigen::Vector3i blockCoords(uint64_t key) {  // inverse of packVoxelKey: 21-bit two's complement
  auto field = [&](int shift) {
    const int v = int((key >> shift) & 0x1fffff);
    return v >= (1 << 20) ? v - (1 << 21) : v;
  };
  return {field(42), field(21), field(0)};
}
int floorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// Brown–Conrady projection (CameraIntrinsics::project) in float, for the voxel loop; pixels
// by rounding. Points outside the lens' valid field (r² beyond the image corners') are
// rejected: the distortion polynomial folds them back into the image otherwise.
struct VoxelProjector {
  float fx, fy, cx, cy, k1, k2, k3, p1, p2, max_r2;
  int width, height;
  explicit VoxelProjector(const CameraIntrinsics& K, const std::vector<Eigen::Vector3f>& rays)
      : fx(float(K.fx)), fy(float(K.fy)), cx(float(K.cx)), cy(float(K.cy)), k1(float(K.distortion.k1)),
        k2(float(K.distortion.k2)), k3(float(K.distortion.k3)), p1(float(K.distortion.p1)), p2(float(K.distortion.p2)),
        max_r2(0.f), width(K.width), height(K.height) {
    for (const auto& r : {rays.front(), rays[size_t(K.width) - 1], rays[rays.size() - size_t(K.width)], rays.back()})
      max_r2 = std::max(max_r2, 1.1f * r.head<2>().squaredNorm());
  }
  bool operator()(const Eigen::Vector3f& p, int& u, int& v) const {
    if (!(p.z() > 0)) return false;
    const float iz = 1.f / p.z(), x = p.x() * iz, y = p.y() * iz;
    const float r2 = x * x + y * y;
    if (r2 > max_r2) return false;
    const float radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const float xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    const float yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    const float uf = fx * xd + cx + 0.5f, vf = fy * yd + cy + 0.5f;
    if (!(uf >= 0 && vf >= 0 && uf < float(width) && vf < float(height))) return false;
    u = int(uf), v = int(vf);
    return true;
  }
};

}  // namespace

struct TsdfVolume::Impl {
  TsdfOptions o;
  FlatHashIndex index;            // block key -> position in storage
  BlockPool storage;           // blocks in allocation order
  std::vector<Eigen::Vector3i> order;  // block coordinates in allocation order (deterministic iteration)

  Block* block(const Eigen::Vector3i& b) {  // found or created
    const uint32_t i = index.insert(blockKey(b.x(), b.y(), b.z()), uint32_t(storage.size()));
    if (i == storage.size()) storage.add(), order.push_back(b);
    return &storage[i];
  }
  const Voxel* voxel(const Eigen::Vector3i& g) const {
    const Eigen::Vector3i b(floorDiv(g.x(), kB), floorDiv(g.y(), kB), floorDiv(g.z(), kB));
    const uint32_t i = index.find(blockKey(b.x(), b.y(), b.z()));
    if (i == FlatHashIndex::kNone) return nullptr;
    const Eigen::Vector3i l = g - kB * b;
    return &storage[i].v[size_t((l.z() * kB + l.y()) * kB + l.x())];
  }
};

TsdfVolume::TsdfVolume(const TsdfOptions& options) : impl_(std::make_unique<Impl>()) { impl_->o = options; }
TsdfVolume::~TsdfVolume() = default;
TsdfVolume::TsdfVolume(TsdfVolume&&) noexcept = default;
size_t TsdfVolume::blockCount() const { return impl_->storage.size(); }

void TsdfVolume::integrate(const cv::Mat& depth, double depth_scale, const CameraIntrinsics& K,
                           const Eigen::Isometry3d& T_world_cam, const cv::Mat& color) {
  Impl& s = *impl_;
  const float vox = float(s.o.voxel), trunc = float(s.o.truncation), block_size = vox * kB;
  const auto rays_table = sharedPixelRays(K);
  const std::vector<Eigen::Vector3f>& rays = *rays_table;
  const VoxelProjector project(K, rays);
  const Eigen::Isometry3f T = T_world_cam.cast<float>(), T_inv = T_world_cam.inverse().cast<float>();
  const Eigen::Vector3f cam = T.translation();
  // Depth in metres, 0 where invalid or beyond max_depth.
  std::vector<float> z_m(size_t(K.width) * K.height, 0.f);
  for (int v = 0; v < K.height; ++v) {
    const uint16_t* row = depth.ptr<uint16_t>(v);
    for (int u = 0; u < K.width; ++u) {
      const float z = float(row[u] / depth_scale);
      if (z > 0 && z <= float(s.o.max_depth)) z_m[size_t(v) * K.width + u] = z;
    }
  }
  // 1. The blocks that the truncation band around each measurement touches (every second
  //    pixel: 2 px are < 6 mm at 1 m, a block 12 mm; five samples across the band), in key
  //    order, allocated once.
  std::vector<uint64_t> keys;
  for (int v = 0; v < K.height; v += 2)
    for (int u = 0; u < K.width; u += 2) {
      const float z = z_m[size_t(v) * K.width + u];
      if (z == 0) continue;
      for (float dz : {-trunc, -0.5f * trunc, 0.f, 0.5f * trunc, trunc}) {
        const Eigen::Vector3f p = T * (rays[size_t(v) * K.width + u] * (z + dz));
        const Eigen::Vector3i b = (p / block_size).array().floor().cast<int>();
        keys.push_back(blockKey(b.x(), b.y(), b.z()));
      }
    }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  s.index.reserve(s.storage.size() + keys.size());  // one rehash at most, not one per doubling
  std::vector<Block*> ptr(keys.size());
  std::vector<Eigen::Vector3i> coords(keys.size());
  for (size_t k = 0; k < keys.size(); ++k) ptr[k] = s.block(coords[k] = blockCoords(keys[k]));
  // 2. Every voxel of those blocks from the pixel it projects to (projective distance
  //    sdf = d(u,v) - z_cam, truncated to [-trunc, trunc], weight 1/d²). The camera-frame
  //    position steps by the columns of R_cam_world · voxel along the block's axes.
  const Eigen::Matrix3f step = T_inv.linear() * vox;
  const bool with_color = !color.empty();
  const float inv_trunc = 1.f / trunc;
  std::vector<float> inv_d2(z_m.size(), 0.f);  // the weight 1/d² per pixel
  for (size_t k = 0; k < z_m.size(); ++k)
    if (z_m[k] > 0) inv_d2[k] = 1.f / (z_m[k] * z_m[k]);
#pragma omp parallel for schedule(dynamic, 8)
  for (long bi = 0; bi < long(keys.size()); ++bi) {
    Block& blk = *ptr[size_t(bi)];
    const Eigen::Vector3f origin = (coords[size_t(bi)] * kB).cast<float>() * vox + Eigen::Vector3f::Constant(0.5f * vox);
    // Side test per block (its centre's view direction): a block spans < 2° at 1 m.
    const Eigen::Vector3f view = (cam - (origin + Eigen::Vector3f::Constant(0.5f * (kB - 1) * vox))).normalized();
    const Eigen::Vector3f pc0 = T_inv * origin;
    int i = 0;
    for (int zi = 0; zi < kB; ++zi)
      for (int yi = 0; yi < kB; ++yi) {
        Eigen::Vector3f pc = pc0 + step.col(2) * float(zi) + step.col(1) * float(yi);
        for (int xi = 0; xi < kB; ++xi, ++i, pc += step.col(0)) {
          int u, v;
          if (!project(pc, u, v)) continue;
          const float d = z_m[size_t(v) * K.width + u];
          if (d == 0) continue;
          const float sdf = d - pc.z();
          if (sdf < -trunc) continue;  // well behind the surface: unknown
          const float t = std::min(1.f, sdf * inv_trunc), w = inv_d2[size_t(v) * K.width + u];
          Voxel& x = blk.v[size_t(i)];
          if (x.reference[0] == 0 && x.reference[1] == 0 && x.reference[2] == 0)
            for (int k = 0; k < 3; ++k) x.reference[k] = int8_t(view[k] * 127.f + (view[k] < 0 ? -0.5f : 0.5f));
          const int side =
              s.o.two_sided && view.x() * x.reference[0] + view.y() * x.reference[1] + view.z() * x.reference[2] < 0 ? 1 : 0;
          x.tsdf[side] = (x.tsdf[side] * x.weight[side] + t * w) / (x.weight[side] + w);
          x.weight[side] = std::min(x.weight[side] + w, 1e4f);
          if (sdf < trunc && x.views[side] < 255) ++x.views[side];
          if (with_color && std::abs(sdf) < trunc) {
            const cv::Vec3b c = color.at<cv::Vec3b>(v, u);
            for (int k = 0; k < 3; ++k)
              x.rgb[k] = uint16_t((x.rgb[k] * x.color_weight + 256.f * float(c[2 - k]) * w) / (x.color_weight + w) + 0.5f);
            x.color_weight += w;
          }
        }
      }
  }
}

TriangleMesh TsdfVolume::extractMesh(int min_views) const {
  const Impl& s = *impl_;
  TriangleMesh mesh;
  const float vox = float(s.o.voxel);
  // Marching tetrahedra: each cube cut into 6 tetrahedra around its 0-6 diagonal.
  static const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  static const int tets[6][4] = {{0, 5, 1, 6}, {0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}};
  for (int side = 0; side < (s.o.two_sided ? 2 : 1); ++side) {
    for (const Eigen::Vector3i& b : s.order) {
      for (int i = 0; i < kB * kB * kB; ++i) {
        const Eigen::Vector3i g = b * kB + Eigen::Vector3i(i % kB, (i / kB) % kB, i / (kB * kB));
        float sd[8];
        Eigen::Vector3f pos[8], col[8];
        bool ok = true;
        for (int c = 0; c < 8 && ok; ++c) {
          const Voxel* x = s.voxel(g + Eigen::Vector3i(corner[c][0], corner[c][1], corner[c][2]));
          if (!x || x->weight[side] == 0.f || x->views[side] < min_views) ok = false;
          else {
            sd[c] = x->tsdf[side];
            pos[c] = ((g + Eigen::Vector3i(corner[c][0], corner[c][1], corner[c][2])).cast<float>() + Eigen::Vector3f::Constant(0.5f)) * vox;
            col[c] = Eigen::Vector3f(x->rgb[0], x->rgb[1], x->rgb[2]) / 256.f;
          }
        }
        if (!ok) continue;
        bool pos_any = false, neg_any = false;
        for (float v : sd) pos_any |= v >= 0, neg_any |= v < 0;
        if (!pos_any || !neg_any) continue;
        for (const auto& tet : tets) {
          std::vector<Eigen::Vector3f> pts, cols;
          const int* t = tet;
          for (int a = 0; a < 4; ++a)
            for (int bb = a + 1; bb < 4; ++bb) {
              const float sa = sd[t[a]], sb = sd[t[bb]];
              if ((sa < 0) == (sb < 0)) continue;
              const float f = sa / (sa - sb);
              pts.push_back(pos[t[a]] + f * (pos[t[bb]] - pos[t[a]]));
              cols.push_back(col[t[a]] + f * (col[t[bb]] - col[t[a]]));
            }
          if (pts.size() < 3) continue;
          // Outward (towards free space): along the tetrahedron's sdf gradient.
          Eigen::Vector3f grad = Eigen::Vector3f::Zero(), centre = Eigen::Vector3f::Zero();
          for (int a = 0; a < 4; ++a) centre += pos[t[a]] / 4;
          for (int a = 0; a < 4; ++a) grad += sd[t[a]] * (pos[t[a]] - centre);
          auto emit = [&](int a, int c, int d) {
            Eigen::Vector3f n = (pts[size_t(c)] - pts[size_t(a)]).cross(pts[size_t(d)] - pts[size_t(a)]);
            if (n.dot(grad) < 0) std::swap(c, d);
            const int base = int(mesh.vertices.size());
            for (int k : {a, c, d}) {
              mesh.vertices.push_back(pts[size_t(k)]);
              const Eigen::Vector3f cc = cols[size_t(k)];
              mesh.colors.push_back({uint8_t(std::clamp(cc.x(), 0.f, 255.f)), uint8_t(std::clamp(cc.y(), 0.f, 255.f)),
                                     uint8_t(std::clamp(cc.z(), 0.f, 255.f))});
            }
            mesh.triangles.emplace_back(base, base + 1, base + 2);
          };
          emit(0, 1, 2);
          if (pts.size() == 4) emit(1, 3, 2);  // the quad of a 2-2 split: edges (01,02,03,12,13,23) order
        }
      }
    }
  }
  // Welding: the tetrahedra emit each crossing once per triangle; merge equal vertices
  // (quantised to a micrometre) so the mesh is connected and a third of the size.
  struct QuantisedHash {
    size_t operator()(const Eigen::Vector3i& q) const {
      return size_t(uint32_t(q.x())) * 73856093u ^ size_t(uint32_t(q.y())) * 19349663u ^ size_t(uint32_t(q.z())) * 83492791u;
    }
  };
  std::unordered_map<Eigen::Vector3i, int, QuantisedHash> index;  // exact quantised position -> welded vertex
  TriangleMesh welded;
  std::vector<int> remap(mesh.vertices.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3i q = (mesh.vertices[i] * 1e6f).array().round().cast<int>();
    auto [it, fresh] = index.emplace(q, int(welded.vertices.size()));
    if (fresh) welded.vertices.push_back(mesh.vertices[i]), welded.colors.push_back(mesh.colors[i]);
    remap[i] = it->second;
  }
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3i w(remap[size_t(t[0])], remap[size_t(t[1])], remap[size_t(t[2])]);
    if (w[0] != w[1] && w[1] != w[2] && w[0] != w[2]) welded.triangles.push_back(w);
  }
  welded.computeVertexNormals();
  return welded;
}

}  // namespace plantrec
