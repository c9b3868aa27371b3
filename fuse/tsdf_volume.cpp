#include "fuse/tsdf_volume.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_set>
#include <vector>

#include "capture/pixel_rays.hpp"

namespace plantrec {
namespace {

constexpr int kB = 8;  // voxels per block side

struct Voxel {
  float tsdf[2] = {1.f, 1.f};
  float weight[2] = {0.f, 0.f};
  float rgb[3] = {0.f, 0.f, 0.f};
  float color_weight = 0.f;
  Eigen::Vector3f reference = Eigen::Vector3f::Zero();  // first view direction (voxel -> camera)
};
struct Block {
  std::array<Voxel, kB * kB * kB> v;
};

uint64_t blockKey(int x, int y, int z) {
  return (uint64_t(uint32_t(x) & 0x1fffff) << 42) | (uint64_t(uint32_t(y) & 0x1fffff) << 21) | uint64_t(uint32_t(z) & 0x1fffff);
}
int floorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

struct TsdfVolume::Impl {
  TsdfOptions o;
  std::unordered_map<uint64_t, std::unique_ptr<Block>> blocks;
  std::vector<Eigen::Vector3i> order;  // block coordinates in allocation order (deterministic iteration)

  Block* block(const Eigen::Vector3i& b, bool create) {
    const uint64_t k = blockKey(b.x(), b.y(), b.z());
    auto it = blocks.find(k);
    if (it != blocks.end()) return it->second.get();
    if (!create) return nullptr;
    order.push_back(b);
    return (blocks[k] = std::make_unique<Block>()).get();
  }
  const Voxel* voxel(const Eigen::Vector3i& g) const {
    const Eigen::Vector3i b(floorDiv(g.x(), kB), floorDiv(g.y(), kB), floorDiv(g.z(), kB));
    auto it = blocks.find(blockKey(b.x(), b.y(), b.z()));
    if (it == blocks.end()) return nullptr;
    const Eigen::Vector3i l = g - kB * b;
    return &it->second->v[size_t((l.z() * kB + l.y()) * kB + l.x())];
  }
};

TsdfVolume::TsdfVolume(const TsdfOptions& options) : impl_(std::make_unique<Impl>()) { impl_->o = options; }
TsdfVolume::~TsdfVolume() = default;
TsdfVolume::TsdfVolume(TsdfVolume&&) noexcept = default;
size_t TsdfVolume::blockCount() const { return impl_->blocks.size(); }

void TsdfVolume::integrate(const cv::Mat& depth, double depth_scale, const CameraIntrinsics& K,
                           const Eigen::Isometry3d& T_world_cam, const cv::Mat& color) {
  Impl& s = *impl_;
  const double vox = s.o.voxel, trunc = s.o.truncation, block_size = vox * kB;
  const auto rays = pixelRays(K);
  const Eigen::Isometry3f T = T_world_cam.cast<float>(), T_inv = T_world_cam.inverse().cast<float>();
  const Eigen::Vector3f cam = T.translation();
  // 1. Allocate the blocks that the truncation band around each measurement touches.
  std::vector<Eigen::Vector3i> touched;
  {
    std::unordered_set<uint64_t> seen;
    for (int v = 0; v < K.height; v += 2)
      for (int u = 0; u < K.width; u += 2) {
        const double z = depth.at<uint16_t>(v, u) / depth_scale;
        if (z <= 0 || z > s.o.max_depth) continue;
        for (double dz : {-trunc, 0.0, trunc}) {
          const Eigen::Vector3f p = T * (rays[size_t(v) * K.width + u] * float(z + dz));
          const Eigen::Vector3i b = (p / float(block_size)).array().floor().cast<int>();
          if (seen.insert(blockKey(b.x(), b.y(), b.z())).second) touched.push_back(b);
        }
      }
  }
  std::sort(touched.begin(), touched.end(), [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  std::vector<Block*> ptr;
  for (const auto& b : touched) ptr.push_back(s.block(b, true));
  // 2. Update every voxel of those blocks from the pixel it projects to (projective distance).
#pragma omp parallel for schedule(dynamic, 4)
  for (long bi = 0; bi < long(touched.size()); ++bi) {
    Block& blk = *ptr[size_t(bi)];
    const Eigen::Vector3i base = touched[size_t(bi)] * kB;
    for (int i = 0; i < kB * kB * kB; ++i) {
      const Eigen::Vector3i g = base + Eigen::Vector3i(i % kB, (i / kB) % kB, i / (kB * kB));
      const Eigen::Vector3f pw = (g.cast<float>() + Eigen::Vector3f::Constant(0.5f)) * float(vox);
      const Eigen::Vector3f pc = T_inv * pw;
      if (pc.z() <= 0) continue;
      const auto uv = K.project(pc.cast<double>());
      if (!uv || !K.inImage(*uv)) continue;
      const int u = int(std::lround(uv->x())), v = int(std::lround(uv->y()));
      const double d = depth.at<uint16_t>(v, u) / depth_scale;
      if (d <= 0 || d > s.o.max_depth) continue;
      const double sdf = d - pc.z();
      if (sdf < -trunc) continue;  // well behind the surface: unknown
      const float t = float(std::min(1.0, sdf / trunc));
      const float w = float(1.0 / (d * d));
      Voxel& x = blk.v[size_t(i)];
      const Eigen::Vector3f view = (cam - pw).normalized();
      if (x.reference.squaredNorm() == 0) x.reference = view;
      const int side = s.o.two_sided && view.dot(x.reference) < 0 ? 1 : 0;
      x.tsdf[side] = (x.tsdf[side] * x.weight[side] + t * w) / (x.weight[side] + w);
      x.weight[side] = std::min(x.weight[side] + w, 1e4f);
      if (!color.empty() && std::abs(sdf) < trunc) {
        const cv::Vec3b c = color.at<cv::Vec3b>(v, u);
        for (int k = 0; k < 3; ++k) x.rgb[k] = (x.rgb[k] * x.color_weight + float(c[2 - k]) * w) / (x.color_weight + w);
        x.color_weight += w;
      }
    }
  }
}

TriangleMesh TsdfVolume::extractMesh(double min_weight) const {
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
          if (!x || x->weight[side] <= min_weight || x->weight[side] == 0.f) ok = false;
          else {
            sd[c] = x->tsdf[side];
            pos[c] = ((g + Eigen::Vector3i(corner[c][0], corner[c][1], corner[c][2])).cast<float>() + Eigen::Vector3f::Constant(0.5f)) * vox;
            col[c] = Eigen::Vector3f(x->rgb[0], x->rgb[1], x->rgb[2]);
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
  std::unordered_map<uint64_t, int> index;
  TriangleMesh welded;
  std::vector<int> remap(mesh.vertices.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3i q = (mesh.vertices[i] * 1e6f).array().round().cast<int>();
    const uint64_t key = (uint64_t(uint32_t(q.x())) * 73856093ull) ^ (uint64_t(uint32_t(q.y())) * 19349663ull << 20) ^
                         (uint64_t(uint32_t(q.z())) * 83492791ull << 40);
    auto [it, fresh] = index.emplace(key, int(welded.vertices.size()));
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
