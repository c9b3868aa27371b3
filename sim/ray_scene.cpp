#include "sim/ray_scene.hpp"

#include <embree3/rtcore.h>

#include "capture/color_space.hpp"

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

namespace plantrec {

namespace {

// Embree reports errors through a C callback, which must not throw; they are checked after
// each call that can fail (checkDevice) and turned into exceptions there.
void checkDevice(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("Embree error ") + std::to_string(int(e)) + " in " + what +
                             (e == RTC_ERROR_OUT_OF_MEMORY ? " (out of memory)" : ""));
}

// Geometry data kept alive beside Embree's buffers, for shading and object ids.
struct ModelData {
  TriangleMesh mesh;
  int object_base = 0;
  bool on_turntable = false;
};

}  // namespace

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene top = nullptr;        // static surroundings + the turntable instance
  RTCScene turntable = nullptr;  // models on the turntable, in the turntable's frame
  RTCGeometry instance = nullptr;
  std::vector<ModelData> models;
  std::vector<unsigned> geom_to_model_top, geom_to_model_turntable;
  Eigen::Matrix3f R_turntable = Eigen::Matrix3f::Identity();
  bool committed = false;
  mutable std::atomic<uint64_t> rays_cast{0};

  ~Impl() {
    if (top) rtcReleaseScene(top);
    if (turntable) rtcReleaseScene(turntable);
    if (device) rtcReleaseDevice(device);
  }
};

RayScene::RayScene(SceneBuild build) : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice("verbose=0");
  if (!impl_->device) throw std::runtime_error("Embree: cannot create a device (CPU without SSE2?)");
  impl_->top = rtcNewScene(impl_->device);
  impl_->turntable = rtcNewScene(impl_->device);
  const RTCBuildQuality quality = build == SceneBuild::ManyRays ? RTC_BUILD_QUALITY_HIGH : RTC_BUILD_QUALITY_LOW;
  rtcSetSceneBuildQuality(impl_->top, quality);
  rtcSetSceneBuildQuality(impl_->turntable, quality);
}

RayScene::~RayScene() = default;

int RayScene::add(const SurfaceModel& model, SceneMount mount) {
  const bool on_turntable = mount == SceneMount::Turntable;
  const TriangleMesh& m = model.mesh;
  if (m.triangles.empty()) throw std::invalid_argument("RayScene: a model without triangles");
  ModelData data;
  data.mesh = m;
  data.object_base = int(materials_.size());
  data.on_turntable = on_turntable;
  const size_t parts = std::max<size_t>(1, model.part_names.size());
  for (size_t p = 0; p < parts; ++p) {
    materials_.push_back(p < model.materials.size() ? model.materials[p] : SurfaceMaterial{});
    names_.push_back(p < model.part_names.size() ? model.part_names[p] : "part");
  }
  RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), m.vertices.size()));
  for (size_t i = 0; i < m.vertices.size(); ++i)
    v[3 * i] = m.vertices[i].x(), v[3 * i + 1] = m.vertices[i].y(), v[3 * i + 2] = m.vertices[i].z();
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), m.triangles.size()));
  for (size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      if (m.triangles[t][k] < 0 || size_t(m.triangles[t][k]) >= m.vertices.size())
        throw std::invalid_argument("RayScene: triangle index out of range");
      idx[3 * t + size_t(k)] = unsigned(m.triangles[t][k]);
    }
  rtcCommitGeometry(g);
  checkDevice(impl_->device, "building a mesh");
  const unsigned id = rtcAttachGeometry(on_turntable ? impl_->turntable : impl_->top, g);
  rtcReleaseGeometry(g);
  auto& table = on_turntable ? impl_->geom_to_model_turntable : impl_->geom_to_model_top;
  if (table.size() <= id) table.resize(id + 1, ~0u);
  table[id] = unsigned(impl_->models.size());
  impl_->models.push_back(std::move(data));
  impl_->committed = false;
  return impl_->models.back().object_base;
}

void RayScene::commit() {
  Impl& s = *impl_;
  if (!s.geom_to_model_turntable.empty() && !s.instance) {
    rtcCommitScene(s.turntable);
    s.instance = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(s.instance, s.turntable);
    rtcAttachGeometry(s.top, s.instance);
    rtcReleaseGeometry(s.instance);
  }
  setTurntableAngle(turntable_angle_);
}

void RayScene::setTurntableAngle(double radians) {
  Impl& s = *impl_;
  turntable_angle_ = radians;
  s.R_turntable = Eigen::AngleAxisf(float(radians), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  if (s.instance) {
    float xfm[12];  // 3x4 column-major
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) xfm[c * 3 + r] = s.R_turntable(r, c);
    xfm[9] = xfm[10] = xfm[11] = 0.f;
    rtcSetGeometryTransform(s.instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
    rtcCommitGeometry(s.instance);
  }
  rtcCommitScene(s.top);
  checkDevice(s.device, "building the scene");
  s.committed = true;
}

uint64_t RayScene::raysCast() const { return impl_->rays_cast.load(std::memory_order_relaxed); }

size_t RayScene::triangleCount() const {
  size_t n = 0;
  for (const auto& m : impl_->models) n += m.mesh.triangles.size();
  return n;
}

Eigen::Vector3f RayScene::albedo(const SurfaceHit& h) const {
  if (!h.hit()) return Eigen::Vector3f::Zero();
  const TriangleMesh& m = impl_->models[size_t(h.model)].mesh;
  if (m.colors.size() != m.vertices.size()) return materials_[size_t(h.object)].base_color;
  const auto& tri = m.triangles[size_t(h.triangle)];
  auto lin = [](const Rgb& c) { return Eigen::Vector3f(srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b)); };
  return (1 - h.u - h.v) * lin(m.colors[size_t(tri[0])]) + h.u * lin(m.colors[size_t(tri[1])]) +
         h.v * lin(m.colors[size_t(tri[2])]);
}

void RayScene::intersect(const Eigen::Vector3f* origins, const Eigen::Vector3f* dirs, size_t count, float tnear,
                         float tfar, SurfaceHit* hits) const {
  if (!impl_->committed) throw std::logic_error("RayScene: commit() before intersect()");
  const Impl& s = *impl_;
  s.rays_cast.fetch_add(count, std::memory_order_relaxed);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  for (size_t base = 0; base < count; base += 16) {
    const size_t n = std::min<size_t>(16, count - base);
    for (size_t i = 0; i < 16; ++i) {
      const size_t k = base + std::min(i, n - 1);
      valid[i] = i < n ? -1 : 0;
      rh.ray.org_x[i] = origins[k].x(), rh.ray.org_y[i] = origins[k].y(), rh.ray.org_z[i] = origins[k].z();
      rh.ray.dir_x[i] = dirs[k].x(), rh.ray.dir_y[i] = dirs[k].y(), rh.ray.dir_z[i] = dirs[k].z();
      rh.ray.tnear[i] = tnear;
      rh.ray.tfar[i] = tfar;
      rh.ray.time[i] = 0;
      rh.ray.mask[i] = ~0u;
      rh.ray.id[i] = unsigned(i);
      rh.ray.flags[i] = 0;
      rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, s.top, &ctx, &rh);
    for (size_t i = 0; i < n; ++i) {
      SurfaceHit& h = hits[base + i];
      h = SurfaceHit{};
      if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
      const bool inst = rh.hit.instID[0][i] != RTC_INVALID_GEOMETRY_ID;
      const auto& table = inst ? s.geom_to_model_turntable : s.geom_to_model_top;
      const unsigned model = table[rh.hit.geomID[i]];
      const ModelData& md = s.models[model];
      h.t = rh.ray.tfar[i];
      Eigen::Vector3f ng(rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]);
      if (inst) ng = s.R_turntable * ng;  // Embree reports instance hits' normals in object space
      h.normal = ng.normalized();
      h.model = int(model);
      h.triangle = int(rh.hit.primID[i]);
      h.u = rh.hit.u[i];
      h.v = rh.hit.v[i];
      const int part = md.mesh.object_ids.empty() ? 0 : md.mesh.object_ids[size_t(h.triangle)];
      h.object = md.object_base + part;
    }
  }
}

void RayScene::intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f* dirs, size_t count, float tnear,
                         float tfar, SurfaceHit* hits) const {
  std::vector<Eigen::Vector3f> o(std::min<size_t>(count, 16), origin);
  for (size_t base = 0; base < count; base += 16)
    intersect(o.data(), dirs + base, std::min<size_t>(16, count - base), tnear, tfar, hits + base);
}

}  // namespace plantrec
