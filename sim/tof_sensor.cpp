#include "sim/tof_sensor.hpp"

#include <algorithm>
#include <cmath>

#include "capture/pixel_rays.hpp"
#include "sim/random.hpp"

namespace plantrec {
namespace {

// What the pixel mixture needs of one ray.
struct Sample {
  float z = 0;        // depth along the optical axis, 0 = miss
  float range = 0;    // distance along the ray
  float cos_theta = 0;
  float reflectivity = 0;
  int object = -1;
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // world frame, facing the camera
};

Sample toSample(const SurfaceHit& h, const Eigen::Vector3f& dir_world, const RayScene& scene) {
  Sample s;
  if (!h.hit()) return s;
  const float len = dir_world.norm();
  s.z = h.t;  // directions have unit z in the camera frame, so t is the depth
  s.range = h.t * len;
  s.cos_theta = std::abs(h.normal.dot(dir_world)) / len;
  s.reflectivity = scene.material(h.object).ir_reflectivity;
  s.object = h.object;
  s.normal = h.normal.dot(dir_world) > 0 ? Eigen::Vector3f(-h.normal) : h.normal;
  return s;
}

// Counter streams of the per-pixel noise.
enum Stream : uint64_t { kLateralU = 0, kLateralV = 1, kAxial = 2, kDropout = 100, kMultipath = 101 };

}  // namespace

TofSensor::TofSensor(TofSensorModel model) : model_(std::move(model)) {
  model_.validate("sensor");
  const auto& K = model_.depth;
  centre_rays_ = pixelRays(K);
  corner_rays_.resize(size_t(K.width + 1) * (K.height + 1));
  for (int v = 0; v <= K.height; ++v)
    for (int u = 0; u <= K.width; ++u)
      corner_rays_[size_t(v) * (K.width + 1) + u] = K.rayThrough(Eigen::Vector2d(u - 0.5, v - 0.5)).cast<float>();
}

DepthRender TofSensor::render(const RayScene& scene, const Eigen::Isometry3d& T_world_cam, uint64_t seed,
                              uint64_t frame, bool with_truth) const {
  const TofSensorModel& m = model_;
  const int W = m.depth.width, H = m.depth.height, Wc = W + 1;
  const Eigen::Matrix3f R = T_world_cam.rotation().cast<float>();
  const Eigen::Vector3f origin = T_world_cam.translation().cast<float>();
  const float tnear = float(0.5 * m.min_depth), tfar = float(2.0 * m.max_depth);
  const bool mixed = m.mixed_pixels;

  // Pass 1: primary rays through the pixel centres and corners.
  std::vector<Sample> centre(size_t(W) * H), corner(mixed ? size_t(Wc) * (H + 1) : 0);
#pragma omp parallel
  {
    std::vector<Eigen::Vector3f> dirs(static_cast<size_t>(Wc));
    std::vector<SurfaceHit> hits(static_cast<size_t>(Wc));
#pragma omp for schedule(dynamic, 4)
    for (int v = 0; v <= H; ++v) {
      if (mixed) {
        for (int u = 0; u < Wc; ++u) dirs[size_t(u)] = R * corner_rays_[size_t(v) * Wc + u];
        scene.intersect(origin, dirs.data(), size_t(Wc), tnear, tfar, hits.data());
        for (int u = 0; u < Wc; ++u) corner[size_t(v) * Wc + u] = toSample(hits[size_t(u)], dirs[size_t(u)], scene);
      }
      if (v == H) continue;
      for (int u = 0; u < W; ++u) dirs[size_t(u)] = R * centre_rays_[size_t(v) * W + u];
      scene.intersect(origin, dirs.data(), size_t(W), tnear, tfar, hits.data());
      for (int u = 0; u < W; ++u) centre[size_t(v) * W + u] = toSample(hits[size_t(u)], dirs[size_t(u)], scene);
    }
  }

  DepthRender out;
  out.depth = cv::Mat::zeros(H, W, CV_16UC1);
  if (with_truth) {
    out.truth = cv::Mat::zeros(H, W, CV_32FC1);
    out.object_id = cv::Mat(H, W, CV_32SC1, cv::Scalar(-1));
    out.amplitude = cv::Mat::zeros(H, W, CV_32FC1);
  }
  const double cos_grazing = std::cos(m.max_incidence_deg * M_PI / 180.0);
  auto amplitudeOf = [&](const Sample& s) {
    return s.z > 0 ? m.amplitude_gain * s.reflectivity * s.cos_theta / (double(s.range) * s.range) : 0.0;
  };
  // Ray direction (camera frame) through any sub-pixel position, bilinear in the corner table.
  auto rayAt = [&](double x, double y) {
    const double gx = std::clamp(x + 0.5, 0.0, double(W) - 1e-6), gy = std::clamp(y + 0.5, 0.0, double(H) - 1e-6);
    const int i = int(gx), j = int(gy);
    const float fx = float(gx - i), fy = float(gy - j);
    const auto& c = corner_rays_;
    return Eigen::Vector3f((1 - fy) * ((1 - fx) * c[size_t(j) * Wc + i] + fx * c[size_t(j) * Wc + i + 1]) +
                           fy * ((1 - fx) * c[size_t(j + 1) * Wc + i] + fx * c[size_t(j + 1) * Wc + i + 1]));
  };

  // Pass 2: each pixel mixes its rays; edges are re-sampled with lateral jitter.
#pragma omp parallel for schedule(dynamic, 4)
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const size_t pix = size_t(v) * W + u;
      const CounterRng rng(seed, frame, pix);
      Sample s[5];
      double w[5] = {0.5, 0.125, 0.125, 0.125, 0.125};
      int n = 1;
      s[0] = centre[pix];
      if (mixed) {
        s[1] = corner[size_t(v) * Wc + u], s[2] = corner[size_t(v) * Wc + u + 1];
        s[3] = corner[size_t(v + 1) * Wc + u], s[4] = corner[size_t(v + 1) * Wc + u + 1];
        n = 5;
      } else {
        w[0] = 1.0;
      }
      if (with_truth) {
        out.truth.at<float>(v, u) = s[0].z;
        out.object_id.at<int>(v, u) = s[0].object;
      }
      auto spread = [&]() {
        float lo = INFINITY, hi = 0;
        int misses = 0;
        for (int k = 0; k < n; ++k) {
          if (s[k].z > 0) lo = std::min(lo, s[k].z), hi = std::max(hi, s[k].z);
          else ++misses;
        }
        return (misses > 0 && misses < n) || (hi > lo && hi - lo > m.edge_depth_spread);
      };
      if (mixed && m.lateral_noise_px > 0 && spread()) {
        // Lateral noise: at an edge the pixel sees the scene shifted by N(0, σ_lateral) pixels.
        const double x = u + m.lateral_noise_px * rng.normal(kLateralU), y = v + m.lateral_noise_px * rng.normal(kLateralV);
        const double off[5][2] = {{0, 0}, {-0.5, -0.5}, {0.5, -0.5}, {-0.5, 0.5}, {0.5, 0.5}};
        Eigen::Vector3f dirs[5];
        SurfaceHit hits[5];
        for (int k = 0; k < 5; ++k) dirs[k] = R * rayAt(x + off[k][0], y + off[k][1]);
        scene.intersect(origin, dirs, 5, tnear, tfar, hits);
        for (int k = 0; k < 5; ++k) s[k] = toSample(hits[k], dirs[k], scene);
      }
      double A = 0, zsum = 0, best = -1, cos_dom = 1;
      for (int k = 0; k < n; ++k) {
        const double a = w[k] * amplitudeOf(s[k]);
        A += a;
        zsum += a * s[k].z;
        if (a > best) best = a, cos_dom = s[k].cos_theta;
      }
      if (with_truth) out.amplitude.at<float>(v, u) = float(A);
      if (A <= 0 || A < m.min_amplitude) continue;  // too weak: libfreenect2 drops it
      if (A < m.soft_amplitude && rng.uniform(kDropout) < (m.soft_amplitude - A) / (m.soft_amplitude - m.min_amplitude))
        continue;
      if (cos_dom < cos_grazing) continue;  // grazing incidence
      double z = zsum / A;  // the amplitude-weighted mixture: a flying pixel at an edge
      if (m.multipath_bias > 0 && centre[pix].z > 0) {
        // Multipath: light bounced off nearby surfaces arrives late. Two probe rays from the
        // hit into the hemisphere; the nearer and brighter what they find, the larger the bias.
        const Sample& c = centre[pix];
        const Eigen::Vector3f p = origin + R * centre_rays_[pix] * c.z + 1e-3f * c.normal;
        const Eigen::Vector3f t1 = c.normal.unitOrthogonal(), t2 = c.normal.cross(t1);
        double exposure = 0;
        for (uint64_t k = 0; k < 2; ++k) {
          const double phi = 2 * M_PI * rng.uniform(kMultipath + 2 * k), ct = std::sqrt(rng.uniform(kMultipath + 2 * k + 1));
          const float st = float(std::sqrt(1 - ct * ct));
          const Eigen::Vector3f d = float(ct) * c.normal + st * (float(std::cos(phi)) * t1 + float(std::sin(phi)) * t2);
          SurfaceHit hit;
          scene.intersect(&p, &d, 1, 0.f, float(m.multipath_range), &hit);
          if (hit.hit()) exposure += 0.5 * scene.material(hit.object).ir_reflectivity * (1.0 - hit.t / m.multipath_range);
        }
        z += m.multipath_bias * exposure;
      }
      const double theta = std::acos(std::clamp(cos_dom, 0.0, 1.0));
      z += m.axialSigma(z, theta) * rng.normal(kAxial);
      if (z < m.min_depth || z > m.max_depth) continue;
      if (m.quantisation > 0) z = std::round(z / m.quantisation) * m.quantisation;
      out.depth.at<uint16_t>(v, u) = uint16_t(std::min(65535.0, std::round(z * 1000.0)));
    }
  }
  return out;
}

}  // namespace plantrec
