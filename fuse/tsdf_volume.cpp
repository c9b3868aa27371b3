#include "fuse/tsdf_volume.hpp"

#include <stdexcept>
#include <string>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "capture/pixel_rays.hpp"
#include "fuse/tsdf_blocks.hpp"

namespace plantrec {
namespace {

using namespace detail;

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
    float radial, xd, yd;
    distort(x, y, r2, radial, xd, yd);
    const float uf = fx * xd + cx + 0.5f, vf = fy * yd + cy + 0.5f;
    if (!(uf >= 0 && vf >= 0 && uf < float(width) && vf < float(height))) return false;
    u = int(uf), v = int(vf);
    return true;
  }
  // Normalised undistorted (x, y), r² = x² + y² -> distorted (xd, yd); radial = R(r²).
  void distort(float x, float y, float r2, float& radial, float& xd, float& yd) const {
    radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  }
  // The projection with the distortion linearised about a block's centre c (normalised image
  // coordinates x0, y0): (u, v) = (u0, v0) + F·J_D·(x − x0, y − y0), J_D the Jacobian of the
  // Brown–Conrady map. A block spans δ < 0.02 in x, y at 0.6 m; the second-order rest,
  // ~|D''| δ²/2 < 1e-4, is < 0.05 px: it changes a pixel only within that of a rounding edge.
  // The perspective division stays exact.
  struct Linearised {
    bool valid = false;
    float x0, y0, u0, v0, ux, uy, vx, vy;
  };
  Linearised linearise(const Eigen::Vector3f& c) const {
    Linearised L;
    if (!(c.z() > 0.05f)) return L;
    const float x = c.x() / c.z(), y = c.y() / c.z(), r2 = x * x + y * y;
    if (r2 > 0.8f * max_r2) return L;  // near the field's edge: the exact projection per voxel
    float radial, xd, yd;
    distort(x, y, r2, radial, xd, yd);
    const float dradial = k1 + r2 * (2 * k2 + 3 * k3 * r2);  // dR/d(r²)
    const float dxx = radial + 2 * x * x * dradial + 2 * p1 * y + 6 * p2 * x;
    const float dxy = 2 * x * y * dradial + 2 * p1 * x + 2 * p2 * y;  // = dyd/dx
    const float dyy = radial + 2 * y * y * dradial + 6 * p1 * y + 2 * p2 * x;
    L = {true, x, y, fx * xd + cx + 0.5f, fy * yd + cy + 0.5f, fx * dxx, fx * dxy, fy * dxy, fy * dyy};
    return L;
  }
  // Where each voxel of a block projects (pixel index v·width + u, or -1) and its camera depth;
  // pc0 is voxel 0 in the camera frame, the columns of `step` the camera-frame steps along the
  // block's axes. With the projection linearised, a loop the compiler vectorises.
  void projectBlock(const Eigen::Vector3f& pc0, const Eigen::Matrix3f& step, int* pixel, float* depth_cam) const {
    const Linearised L = linearise(pc0 + step * Eigen::Vector3f::Constant(0.5f * (kB - 1)));
    if (!L.valid) {
      for (int i = 0; i < kVoxels; ++i) {
        const Eigen::Vector3f pc = pc0 + step * voxelInBlock(i).cast<float>();
        int u, v;
        pixel[i] = (*this)(pc, u, v) ? v * width + u : -1;
        depth_cam[i] = pc.z();
      }
      return;
    }
    const float w = float(width), h = float(height);
    for (int i = 0; i < kVoxels; ++i) {
      const float a = float(i % kB), b = float((i / kB) % kB), c = float(i / (kB * kB));  // voxelInBlock(i), as scalars
      const float X = pc0.x() + step(0, 0) * a + step(0, 1) * b + step(0, 2) * c;
      const float Y = pc0.y() + step(1, 0) * a + step(1, 1) * b + step(1, 2) * c;
      const float Z = pc0.z() + step(2, 0) * a + step(2, 1) * b + step(2, 2) * c;
      const float iz = 1.f / Z, dx = X * iz - L.x0, dy = Y * iz - L.y0;
      const float uf = L.u0 + L.ux * dx + L.uy * dy, vf = L.v0 + L.vx * dx + L.vy * dy;
      const bool ok = (Z > 0.f) & (uf >= 0.f) & (vf >= 0.f) & (uf < w) & (vf < h);
      pixel[i] = ok ? int(vf * float(ok)) * width + int(uf * float(ok)) : -1;  // no conversion of a value out of range
      depth_cam[i] = Z;
    }
  }
};

// One measurement into a voxel: the running weighted means of t = min(1, sdf / trunc), weights
// w = 1/d² (Curless & Levoy 1996's cumulative update D ← (W D + w d) / (W + w), W ← W + w, with
// W capped), and of the colour within the band, on the side its first view set: two-sided, a
// thin leaf seen from the back does not cancel what its front left. `view`: voxel -> camera.
void updateVoxel(Voxel& x, float sdf, float w, float trunc, const Eigen::Vector3f& view, const int8_t* view_q,
                 bool two_sided, const cv::Vec3b* bgr) {
  if (x.reference[0] == 0 && x.reference[1] == 0 && x.reference[2] == 0)
    for (int k = 0; k < 3; ++k) x.reference[k] = view_q[k];
  const int side = two_sided && view.x() * x.reference[0] + view.y() * x.reference[1] + view.z() * x.reference[2] < 0 ? 1 : 0;
  const float t = std::min(1.f, sdf * (1.f / trunc));
  x.tsdf[side] = (x.tsdf[side] * x.weight[side] + t * w) / (x.weight[side] + w);
  x.weight[side] = std::min(x.weight[side] + w, 1e4f);
  if (sdf < trunc && x.views[side] < 255) ++x.views[side];
  if (bgr && std::abs(sdf) < trunc) {
    const float inv = 1.f / (x.color_weight + w);
    for (int k = 0; k < 3; ++k)
      x.rgb[k] = uint16_t((float(x.rgb[k]) * x.color_weight + 256.f * float((*bgr)[2 - k]) * w) * inv + 0.5f);
    x.color_weight += w;
  }
}

}  // namespace

TsdfVolume::TsdfVolume(const TsdfOptions& options) : impl_(std::make_unique<Impl>()) {
  // Thrown here, before any parallel region (an exception cannot leave one).
  if (!(options.voxel >= 1e-4 && options.voxel <= 1))
    throw std::invalid_argument("TSDF: voxel must be in [1e-4, 1] m, got " + std::to_string(options.voxel));
  if (!(options.truncation >= 2 * options.voxel && options.truncation <= 1))
    throw std::invalid_argument("TSDF: truncation must be in [2 voxels, 1 m], got " + std::to_string(options.truncation));
  if (!(options.max_depth > 0 && options.max_depth <= 100))
    throw std::invalid_argument("TSDF: max_depth must be in (0, 100] m");
  impl_->o = options;
}
TsdfVolume::~TsdfVolume() = default;
TsdfVolume::TsdfVolume(TsdfVolume&&) noexcept = default;
size_t TsdfVolume::blockCount() const { return impl_->storage.size(); }

namespace {

// Per pixel the depth in metres and its weight 1/d², together (the voxel loop reads both
// from one random pixel); 0, 0 where invalid or beyond max_depth.
struct DepthPixel {
  float depth, weight;
};
std::vector<DepthPixel> depthPixels(const cv::Mat& depth, double depth_scale, const CameraIntrinsics& K,
                                    const std::vector<Eigen::Vector3f>& rays, double max_depth_m, float range_offset) {
  std::vector<DepthPixel> px(size_t(K.width) * size_t(K.height), DepthPixel{0.f, 0.f});
  const float to_m = float(1.0 / depth_scale), max_depth = float(max_depth_m);
  for (int v = 0; v < K.height; ++v) {
    const uint16_t* row = depth.ptr<uint16_t>(v);
    for (int u = 0; u < K.width; ++u) {
      const size_t k = size_t(v) * size_t(K.width) + size_t(u);
      const float z = row[u] ? rangeCorrectedDepth(float(row[u]) * to_m, rays[k], range_offset) : 0.f;
      if (z > 0 && z <= max_depth) px[k] = {z, 1.f / (z * z)};
    }
  }
  return px;
}

// 1. The blocks that the truncation band around each measurement touches (every second pixel:
//    2 px are < 6 mm at 1 m, a block 12 mm; five samples across the band), created where new,
//    each listed once, in pixel order (deterministic). Bands of rows look their blocks up side
//    by side (the volume's hash table is only read); a small direct-mapped table of a band's
//    keys answers the repeats first (neighbouring samples mostly share a block). Then, in band
//    order, the new blocks are created and each block is listed once by a per-frame stamp.
//    (The random probes of the hash table were a third of the frame.)
std::vector<uint32_t> touchedBlocks(TsdfVolume::Impl& s, const std::vector<DepthPixel>& px, const std::vector<Eigen::Vector3f>& rays,
                                    const CameraIntrinsics& K, const Eigen::Isometry3f& T) {
  const uint32_t frame = ++s.frames;
  const float trunc = float(s.o.truncation), inv_block = 1.f / (float(s.o.voxel) * kB);
  struct Sample {
    uint64_t key;
    uint32_t block;  // FlatHashIndex::kNone: not in the volume yet
    Eigen::Vector3i coords;
  };
  constexpr int kBands = 8;  // fixed: the same listing for any thread count
  std::array<std::vector<Sample>, kBands> bands;
  const size_t width = size_t(K.width);
#pragma omp parallel for schedule(dynamic, 1)
  for (int band = 0; band < kBands; ++band) {
    std::vector<uint64_t> recent(1024, UINT64_MAX);
    std::vector<Sample>& out = bands[size_t(band)];
    const int v0 = 2 * (band * ((K.height + 1) / 2) / kBands), v1 = 2 * ((band + 1) * ((K.height + 1) / 2) / kBands);
    for (int v = v0; v < v1; v += 2)
      for (size_t u = 0; u < width; u += 2) {
        const size_t k = size_t(v) * width + u;
        const float z = px[k].depth;
        if (z == 0) continue;
        for (float dz : {-trunc, -0.5f * trunc, 0.f, 0.5f * trunc, trunc}) {
          const Eigen::Vector3f p = T * (rays[k] * (z + dz)) * inv_block;
          const Eigen::Vector3i b(floorToInt(p.x()), floorToInt(p.y()), floorToInt(p.z()));
          const uint64_t key = blockKey(b.x(), b.y(), b.z());
          uint64_t& seen = recent[size_t((key * 0x9E3779B97F4A7C15ull) >> 54)];
          if (seen == key) continue;
          seen = key;
          out.push_back({key, s.index.find(key), b});
        }
      }
  }
  std::vector<uint32_t> touched;
  for (const auto& band : bands)
    for (const Sample& x : band) {
      uint32_t i = x.block;
      if (i == FlatHashIndex::kNone) {
        i = s.index.insert(x.key, uint32_t(s.storage.size()));
        if (i == s.storage.size()) s.storage.add(), s.order.push_back(x.coords), s.stamp.push_back(0);
      }
      if (s.stamp[i] != frame) s.stamp[i] = frame, touched.push_back(i);
    }
  return touched;
}

}  // namespace

void TsdfVolume::integrate(const cv::Mat& depth, double depth_scale, const CameraIntrinsics& K,
                           const Eigen::Isometry3d& T_world_cam, const cv::Mat& color, double range_offset) {
  Impl& s = *impl_;
  const float vox = float(s.o.voxel), trunc = float(s.o.truncation);
  const auto rays_table = sharedPixelRays(K);
  const VoxelProjector project(K, *rays_table);
  const Eigen::Isometry3f T = T_world_cam.cast<float>(), T_inv = T_world_cam.inverse().cast<float>();
  const Eigen::Vector3f cam = T.translation();
  const std::vector<DepthPixel> px = depthPixels(depth, depth_scale, K, *rays_table, s.o.max_depth, float(range_offset));
  const std::vector<uint32_t> touched = touchedBlocks(s, px, *rays_table, K, T);
  // 2. Every voxel of those blocks from the pixel it projects to (projective distance
  //    sdf = d(u,v) - z_cam, truncated to [-trunc, trunc], weight 1/d²). The camera-frame
  //    position steps by the columns of R_cam_world · voxel along the block's axes. What the
  //    loop reads per pixel sits together (depth, weight) and every option is a local: writes
  //    to voxels would otherwise make the compiler reload them per voxel.
  const bool with_color = !color.empty(), two_sided = s.o.two_sided;
  const Eigen::Matrix3f step = T_inv.linear() * vox;
  const cv::Mat color_c = with_color && !color.isContinuous() ? color.clone() : color;
  const cv::Vec3b* rgb = with_color ? color_c.ptr<cv::Vec3b>() : nullptr;  // BGR, by pixel index
#pragma omp parallel for schedule(dynamic, 8)
  for (long bi = 0; bi < long(touched.size()); ++bi) {
    Block& blk = s.storage[touched[size_t(bi)]];
    const Eigen::Vector3f origin = (s.order[touched[size_t(bi)]] * kB).cast<float>() * vox + Eigen::Vector3f::Constant(0.5f * vox);
    // Side test per block (its centre's view direction): a block spans < 2° at 1 m.
    const Eigen::Vector3f view = (cam - (origin + Eigen::Vector3f::Constant(0.5f * (kB - 1) * vox))).normalized();
    int8_t view_q[3];
    for (int k = 0; k < 3; ++k) view_q[k] = int8_t(view[k] * 127.f + (view[k] < 0 ? -0.5f : 0.5f));
    alignas(16) int pixel[kVoxels];
    alignas(16) float depth_cam[kVoxels];
    project.projectBlock(T_inv * origin, step, pixel, depth_cam);
    for (int i = 0; i < kVoxels; ++i) {
      if (pixel[i] < 0) continue;
      const DepthPixel& p = px[size_t(pixel[i])];
      if (p.depth == 0) continue;
      const float sdf = p.depth - depth_cam[i];
      if (sdf < -trunc) continue;  // well behind the surface: unknown
      updateVoxel(blk.v[size_t(i)], sdf, p.weight, trunc, view, view_q, two_sided, rgb ? rgb + pixel[i] : nullptr);
    }
  }
}

}  // namespace plantrec
