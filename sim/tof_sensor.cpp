#include "sim/tof_sensor.hpp"

#include <algorithm>
#include <cmath>

#include "capture/pixel_rays.hpp"
#include "capture/random.hpp"

namespace plantrec {
namespace {

// What the pixel mixture needs of one ray.
struct Sample {
  float z = 0;          // depth along the optical axis, 0 = miss
  float cos_theta = 0;  // incidence
  float amplitude = 0;  // IR amplitude of this ray's return
  float ambient_weight = 0;  // reflectivity · (1 + n_z)/2: the daylight it returns (Mixture::background)
  int object = -1;
};

// Ray directions have z = 1 in the camera frame, so the hit parameter t is the depth; the
// range is t |d|. Amplitude = gain · reflectivity · cos θ / range² (Lambertian return).
Sample toSample(const SurfaceHit& h, const Eigen::Vector3f& dir, float len, const RayScene& scene, double gain) {
  Sample s;
  if (!h.hit()) return s;
  const float range = h.t * len;
  s.z = h.t;
  s.cos_theta = std::abs(h.normal.dot(dir)) / len;
  const float reflectivity = scene.material(h.object).ir_reflectivity;
  const float nz = h.normal.dot(dir) > 0 ? -h.normal.z() : h.normal.z();  // the side facing the camera
  s.ambient_weight = reflectivity * 0.5f * (1.0f + nz);
  s.amplitude = float(gain * reflectivity * s.cos_theta / (double(range) * range));
  s.object = h.object;
  return s;
}

// The 5 rays of a pixel: centre (weight 1/2) and 4 corners (1/8 each).
struct PixelRays {
  Sample s[5];
  int n = 5;
};
constexpr float kWeight[5] = {0.5f, 0.125f, 0.125f, 0.125f, 0.125f};

// An edge pixel: some rays miss while others hit, or the centre is off the plane through the
// corners (on a plane the centre depth is the mean of either diagonal's corners: TL+BR, TR+BL).
bool isEdge(const PixelRays& p, double tol) {
  int misses = 0;
  for (int k = 0; k < p.n; ++k) misses += p.s[k].z <= 0;
  if (misses > 0) return misses < p.n;
  return std::abs(p.s[0].z - 0.5 * (p.s[1].z + p.s[4].z)) > tol || std::abs(p.s[0].z - 0.5 * (p.s[2].z + p.s[3].z)) > tol;
}

// Counter streams of the per-pixel noise.
enum Stream : uint64_t { kLateralU = 0, kLateralV = 1, kAxial = 2, kConfidence = 3, kDropout = 100, kMultipath = 101 };

// The amplitude-weighted mixture of a pixel's rays: a flying pixel where their depths differ.
struct Mixture {
  double amplitude = 0, depth = 0;
  double cos_theta = 1;  // of the ray that contributes most
  // Background (ambient) amplitude the pixel integrates besides its signal, of that ray's
  // surface: daylight from above falls on a surface in proportion to the sky it sees,
  // (1 + n_z)/2 for an isotropic sky (the view factor of a tilted surface, Liu & Jordan 1963):
  // the floor gets all, a wall half.
  double background = 0;
};

Mixture mixRays(const PixelRays& p, double ambient) {
  Mixture m;
  double zsum = 0, best = -1;
  for (int k = 0; k < p.n; ++k) {
    const double w = (p.n == 1 ? 1.0f : kWeight[k]) * p.s[k].amplitude;
    m.amplitude += w;
    zsum += w * p.s[k].z;
    if (w > best) best = w, m.cos_theta = p.s[k].cos_theta, m.background = ambient * p.s[k].ambient_weight;
  }
  if (m.amplitude > 0) m.depth = zsum / m.amplitude;
  return m;
}


// libfreenect2's validity tests: too weak (hard limit, then a rising chance below the soft
// one), too low a signal-to-noise ratio under ambient light (speckle), grazing incidence.
bool keepPixel(const Mixture& mix, const TofSensorModel& m, const CounterRng& rng, double cos_grazing) {
  const double A = mix.amplitude;
  if (A <= 0 || A < m.min_amplitude) return false;
  if (A < m.soft_amplitude && rng.uniform(kDropout) < (m.soft_amplitude - A) / (m.soft_amplitude - m.min_amplitude))
    return false;
  if (m.min_snr > 0 && A / std::sqrt(A + mix.background) + m.snr_spread * rng.normal(kConfidence) < m.min_snr) return false;
  return mix.cos_theta >= cos_grazing;
}

// Multipath: light bounced off nearby surfaces arrives late and adds a second, longer path to
// the pixel's phasor, so the measured depth grows (Fuchs 2010, "Multipath interference
// compensation in time-of-flight camera images"; Freedman et al. 2014, "SRA: fast removal of
// general multipath for ToF sensors"). Not their light transport: a Monte-Carlo estimate of how
// much bright surface the point sees nearby — two cosine-distributed probe rays from the hit
// (the diffuse bounce's distribution), each adding half its hit's reflectivity times
// (1 − distance / range) — the exposure (0..1) that scales multipath_bias.
double multipathExposure(const RayScene& scene, const Eigen::Vector3f& at, const Eigen::Vector3f& normal,
                         const CounterRng& rng, double range) {
  const Eigen::Vector3f o = at + 1e-3f * normal;
  const Eigen::Vector3f t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
  double exposure = 0;
  for (uint64_t k = 0; k < 2; ++k) {
    const double phi = 2 * M_PI * rng.uniform(kMultipath + 2 * k), ct = std::sqrt(rng.uniform(kMultipath + 2 * k + 1));
    const float st = float(std::sqrt(1 - ct * ct));
    const Eigen::Vector3f d = float(ct) * normal + st * (float(std::cos(phi)) * t1 + float(std::sin(phi)) * t2);
    SurfaceHit hit;
    scene.intersect(&o, &d, 1, 0.f, float(range), &hit);
    if (hit.hit()) exposure += 0.5 * scene.material(hit.object).ir_reflectivity * (1.0 - hit.t / range);
  }
  return exposure;
}

// Optical crosstalk: light scattered inside the lens and between neighbouring sensor pixels
// moves a share `eps` of each pixel's signal to each 4-neighbour, as phasors (Mure-Dubois &
// Hügli 2007, "Real-time scattering compensation for time-of-flight camera"). Amplitude-weighted
// depths approximate the phasor sum for the short ranges involved. On a smooth surface it is a
// no-op to first order; beside a near, bright edge the dim far pixel is pulled towards it — the
// trails of flying pixels real frames show on the background side of leaves and pots.
Mixture withCrosstalk(const Mixture* mixture, int W, int H, int u, int v, double eps) {
  Mixture mix = mixture[size_t(v) * W + u];
  const double own = 1.0 - 4.0 * eps;  // the point-spread function conserves the light
  double amplitude = own * mix.amplitude, zsum = own * mix.amplitude * mix.depth;
  const int nb[4][2] = {{u - 1, v}, {u + 1, v}, {u, v - 1}, {u, v + 1}};
  for (const auto& n : nb) {
    if (n[0] < 0 || n[1] < 0 || n[0] >= W || n[1] >= H) continue;
    const Mixture& o = mixture[size_t(n[1]) * W + n[0]];
    amplitude += eps * o.amplitude, zsum += eps * o.amplitude * o.depth;
  }
  if (mix.amplitude <= 0) return mix;  // left invalid: halos into empty space are not modelled
  mix.depth = zsum / amplitude, mix.amplitude = amplitude;
  return mix;
}

// The measured depth: intensity-related bias, then axial noise (Fankhauser, plus the shot
// noise of the ambient light in quadrature; TofSensorModel documents both).
double noisyDepth(double z, const Mixture& mix, const TofSensorModel& m, const CounterRng& rng) {
  const double A = mix.amplitude;
  if (m.intensity_bias != 0) z += m.intensityBias(A);
  double sigma = m.axialSigmaFromCos(z, mix.cos_theta);
  if (m.ambient > 0 && m.ambient_noise > 0) {
    const double shot = m.ambient_noise * std::sqrt(mix.background) / A;
    sigma = std::sqrt(sigma * sigma + shot * shot);
  }
  return z + sigma * rng.normal(kAxial);
}

template <typename T>
T* scratch(std::vector<T>& buffer, size_t n) {
  if (buffer.size() < n) buffer.resize(n);
  return buffer.data();
}

// What every pass over one frame shares: the scene, the model, the rays and the camera pose.
struct FramePass {
  const RayScene& scene;
  const TofSensorModel& m;
  const std::vector<Eigen::Vector3f>& centre_rays;  // per pixel, camera frame
  const std::vector<Eigen::Vector3f>& corner_rays;  // (W+1) x (H+1)
  int W, H;
  Eigen::Matrix3f R;
  Eigen::Vector3f origin;
  float tnear, tfar;
  int cornerStride() const { return W + 1; }
};

// Pass 1: a ray through every pixel centre (and, for multipath, the surface normal facing the camera).
void castCentreRays(const FramePass& f, Sample* centre, Eigen::Vector3f* centre_normal) {
  const double gain = f.m.amplitude_gain;
#pragma omp parallel
  {
    std::vector<Eigen::Vector3f> dirs(static_cast<size_t>(f.W));
    std::vector<SurfaceHit> hits(static_cast<size_t>(f.W));
#pragma omp for schedule(dynamic, 4)
    for (int v = 0; v < f.H; ++v) {
      const Eigen::Vector3f* rays = &f.centre_rays[size_t(v) * f.W];
      for (int u = 0; u < f.W; ++u) dirs[size_t(u)] = f.R * rays[u];
      f.scene.intersect(f.origin, dirs.data(), size_t(f.W), f.tnear, f.tfar, hits.data());
      for (int u = 0; u < f.W; ++u) {
        const SurfaceHit& h = hits[size_t(u)];
        centre[size_t(v) * f.W + u] = toSample(h, dirs[size_t(u)], rays[u].norm(), f.scene, gain);
        if (centre_normal)
          centre_normal[size_t(v) * f.W + u] = h.normal.dot(dirs[size_t(u)]) > 0 ? Eigen::Vector3f(-h.normal) : h.normal;
      }
    }
  }
}

// Pass 2a: the pixels that may see more than one surface. On a smooth surface the 5-ray
// mixture equals the centre ray to second order, so corners are cast only where the centre
// rays' 3x3 neighbourhood is not locally planar or mixes hits with misses (adaptive supersampling).
void markEdgePixels(const FramePass& f, const Sample* centre, uint8_t* needs_corners) {
  const float tol = float(f.m.edge_depth_spread);
  const int W = f.W, H = f.H;
#pragma omp parallel for schedule(dynamic, 8)
  for (int v = 0; v < H; ++v) {
    const Sample* rows[3] = {centre + size_t(std::max(v - 1, 0)) * W, centre + size_t(v) * W,
                             centre + size_t(std::min(v + 1, H - 1)) * W};
    for (int u = 0; u < W; ++u) {
      const int l = std::max(u - 1, 0), r = std::min(u + 1, W - 1);
      const float c = rows[1][u].z;
      // Opposite neighbour pairs through the centre: left-right, up-down and the diagonals.
      const float pairs[4][2] = {{rows[1][l].z, rows[1][r].z}, {rows[0][u].z, rows[2][u].z},
                                 {rows[0][l].z, rows[2][r].z}, {rows[0][r].z, rows[2][l].z}};
      bool edge = false;
      for (const auto& p : pairs) {
        // A miss beside a hit, or a kink: the centre off the line through the pair.
        if ((p[0] > 0) != (c > 0) || (p[1] > 0) != (c > 0) || (c > 0 && std::abs(p[0] + p[1] - 2 * c) > 2 * tol)) {
          edge = true;
          break;
        }
      }
      needs_corners[size_t(v) * W + u] = edge;
    }
  }
}

// Pass 2b: the corner rays of the marked pixels, shared between neighbours.
void castCornerRays(const FramePass& f, const uint8_t* needs_corners, Sample* corner) {
  const int W = f.W, H = f.H, Wc = f.cornerStride();
  const double gain = f.m.amplitude_gain;
#pragma omp parallel
  {
    std::vector<Eigen::Vector3f> dirs(static_cast<size_t>(Wc)), cam(static_cast<size_t>(Wc));
    std::vector<SurfaceHit> hits(static_cast<size_t>(Wc));
    std::vector<int> columns(static_cast<size_t>(Wc));
#pragma omp for schedule(dynamic, 4)
    for (int v = 0; v <= H; ++v) {
      // Corner (u, v) touches pixels (u-1..u, v-1..v).
      int n = 0;
      for (int u = 0; u <= W; ++u) {
        bool need = false;
        for (int y = v - 1; y <= v && !need; ++y)
          for (int x = u - 1; x <= u; ++x)
            if (x >= 0 && y >= 0 && x < W && y < H && needs_corners[size_t(y) * W + x]) need = true;
        if (!need) continue;
        columns[size_t(n)] = u;
        cam[size_t(n)] = f.corner_rays[size_t(v) * Wc + u];
        dirs[size_t(n)] = f.R * cam[size_t(n)];
        ++n;
      }
      f.scene.intersect(f.origin, dirs.data(), size_t(n), f.tnear, f.tfar, hits.data());
      for (int k = 0; k < n; ++k)
        corner[size_t(v) * Wc + columns[size_t(k)]] = toSample(hits[size_t(k)], dirs[size_t(k)], cam[size_t(k)].norm(), f.scene, gain);
    }
  }
}

// Ray direction (camera frame) through any sub-pixel position, bilinear in the corner table.
Eigen::Vector3f rayAt(const FramePass& f, double x, double y) {
  const int Wc = f.cornerStride();
  const double gx = std::clamp(x + 0.5, 0.0, double(f.W) - 1e-6), gy = std::clamp(y + 0.5, 0.0, double(f.H) - 1e-6);
  const int i = int(gx), j = int(gy);
  const float fx = float(gx - i), fy = float(gy - j);
  const auto& c = f.corner_rays;
  return Eigen::Vector3f((1 - fy) * ((1 - fx) * c[size_t(j) * Wc + i] + fx * c[size_t(j) * Wc + i + 1]) +
                         fy * ((1 - fx) * c[size_t(j + 1) * Wc + i] + fx * c[size_t(j + 1) * Wc + i + 1]));
}

// Lateral noise: at an edge the pixel sees the scene shifted by N(0, σ_lateral) pixels; its
// five rays are cast again there.
void resampleEdge(const FramePass& f, int u, int v, const CounterRng& rng, PixelRays& p) {
  const double x = u + f.m.lateral_noise_px * rng.normal(kLateralU), y = v + f.m.lateral_noise_px * rng.normal(kLateralV);
  const double off[5][2] = {{0, 0}, {-0.5, -0.5}, {0.5, -0.5}, {-0.5, 0.5}, {0.5, 0.5}};
  Eigen::Vector3f cam[5], dirs[5];
  SurfaceHit hits[5];
  for (int k = 0; k < 5; ++k) cam[k] = rayAt(f, x + off[k][0], y + off[k][1]), dirs[k] = f.R * cam[k];
  f.scene.intersect(f.origin, dirs, 5, f.tnear, f.tfar, hits);
  for (int k = 0; k < 5; ++k) p.s[k] = toSample(hits[k], dirs[k], cam[k].norm(), f.scene, f.m.amplitude_gain);
}

// Pass 3: each pixel mixes its rays; edges are re-sampled with lateral jitter. Fills the truth
// images when `out` has them.
void mixPixels(const FramePass& f, const Sample* centre, const Sample* corner, const uint8_t* needs_corners, uint64_t seed,
               uint64_t frame, DepthRender& out, Mixture* mixture) {
  const int W = f.W, Wc = f.cornerStride();
  const bool with_truth = !out.truth.empty();
#pragma omp parallel for schedule(dynamic, 4)
  for (int v = 0; v < f.H; ++v) {
    for (int u = 0; u < W; ++u) {
      const size_t pix = size_t(v) * W + u;
      mixture[pix] = Mixture{};
      PixelRays p;
      p.s[0] = centre[pix];
      if (corner && needs_corners[pix]) {
        p.s[1] = corner[size_t(v) * Wc + u], p.s[2] = corner[size_t(v) * Wc + u + 1];
        p.s[3] = corner[size_t(v + 1) * Wc + u], p.s[4] = corner[size_t(v + 1) * Wc + u + 1];
      } else {
        p.n = 1;
      }
      if (with_truth) {
        out.truth.at<float>(v, u) = p.s[0].z;
        out.object_id.at<int>(v, u) = p.s[0].object;
      }
      if (p.s[0].z <= 0 && (p.n == 1 || (p.s[1].z <= 0 && p.s[2].z <= 0 && p.s[3].z <= 0 && p.s[4].z <= 0))) continue;
      if (p.n == 5 && f.m.lateral_noise_px > 0 && isEdge(p, f.m.edge_depth_spread)) resampleEdge(f, u, v, CounterRng(seed, frame, pix), p);
      mixture[pix] = mixRays(p, f.m.ambient);
    }
  }
}

// Pass 4: crosstalk, then libfreenect2's validity tests, multipath and noise, into the depth image.
void measurePixels(const FramePass& f, const Mixture* mixture, const Sample* centre, const Eigen::Vector3f* centre_normal,
                   uint64_t seed, uint64_t frame, DepthRender& out) {
  const TofSensorModel& m = f.m;
  const int W = f.W;
  const bool with_truth = !out.amplitude.empty();
  const double cos_grazing = std::cos(m.max_incidence_deg * M_PI / 180.0);
#pragma omp parallel for schedule(dynamic, 4)
  for (int v = 0; v < f.H; ++v) {
    uint16_t* depth_row = out.depth.ptr<uint16_t>(v);
    for (int u = 0; u < W; ++u) {
      const size_t pix = size_t(v) * W + u;
      const Mixture mix = m.crosstalk > 0 ? withCrosstalk(mixture, W, f.H, u, v, m.crosstalk) : mixture[pix];
      if (with_truth) out.amplitude.at<float>(v, u) = float(mix.amplitude);
      if (mix.amplitude <= 0) continue;
      const CounterRng rng(seed, frame, pix);
      if (!keepPixel(mix, m, rng, cos_grazing)) continue;
      double z = mix.depth;
      if (centre_normal && centre[pix].z > 0) {
        const Eigen::Vector3f at = f.origin + f.R * f.centre_rays[pix] * centre[pix].z;
        z += m.multipath_bias * multipathExposure(f.scene, at, centre_normal[pix], rng, m.multipath_range);
      }
      z = noisyDepth(z, mix, m, rng);
      if (z < m.min_depth || z > m.max_depth) continue;
      if (m.quantisation > 0) z = std::floor(z / m.quantisation + 0.5) * m.quantisation;
      depth_row[u] = uint16_t(std::min(65535.0, std::floor(z * 1000.0 + 0.5)));  // z > 0: floor(x+.5) rounds
    }
  }
}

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
                              uint64_t frame, RenderTruth truth) const {
  const bool with_truth = truth == RenderTruth::With;
  const TofSensorModel& m = model_;
  const int W = m.depth.width, H = m.depth.height;
  const FramePass f{scene, m, centre_rays_, corner_rays_, W, H, T_world_cam.rotation().cast<float>(),
                    T_world_cam.translation().cast<float>(), float(0.5 * m.min_depth), float(2.0 * m.max_depth)};
  static thread_local std::vector<Sample> centre_buf, corner_buf;
  static thread_local std::vector<Eigen::Vector3f> normal_buf;
  static thread_local std::vector<uint8_t> needs_buf;
  static thread_local std::vector<Mixture> mixture_buf;
  Sample* centre = scratch(centre_buf, size_t(W) * H);
  Eigen::Vector3f* centre_normal = m.multipath_bias > 0 ? scratch(normal_buf, size_t(W) * H) : nullptr;
  castCentreRays(f, centre, centre_normal);
  Sample* corner = nullptr;
  uint8_t* needs_corners = nullptr;
  if (m.mixed_pixels) {
    corner = scratch(corner_buf, size_t(f.cornerStride()) * (H + 1));
    needs_corners = scratch(needs_buf, size_t(W) * H);
    markEdgePixels(f, centre, needs_corners);
    castCornerRays(f, needs_corners, corner);
  }
  DepthRender out;
  out.depth = cv::Mat::zeros(H, W, CV_16UC1);
  if (with_truth) {
    out.truth = cv::Mat::zeros(H, W, CV_32FC1);
    out.object_id = cv::Mat(H, W, CV_32SC1, cv::Scalar(-1));
    out.amplitude = cv::Mat::zeros(H, W, CV_32FC1);
  }
  Mixture* mixture = scratch(mixture_buf, size_t(W) * H);
  mixPixels(f, centre, corner, needs_corners, seed, frame, out, mixture);
  measurePixels(f, mixture, centre, centre_normal, seed, frame, out);
  return out;
}

}  // namespace plantrec
