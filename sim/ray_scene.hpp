// An Embree 3 scene of surface models: the plant (optionally on a turntable that rotates it
// about the world z axis) and static surroundings. Thread-safe queries after commit().
#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <vector>

#include "capture/surface_model.hpp"

namespace plantrec {

struct SurfaceHit {
  float t = std::numeric_limits<float>::infinity();  // ray parameter (units of the direction)
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // unit geometric normal, world frame
  int object = -1;                                   // scene-wide object id, -1 for a miss
  int model = -1, triangle = -1;
  float u = 0, v = 0;                                // barycentrics of the hit
  bool hit() const { return object >= 0; }
};

// Where a model stands: still in the room, or on the turntable (it turns with the plant).
enum class SceneMount { Fixed, Turntable };

// How much the BVH build may cost against the rays it then saves (Embree's build qualities).
// ManyRays (high: spatial splits) pays where millions of rays follow, as in a simulated scan;
// FewRays (low) where a build is followed by one picture's rays. Measured (a 24-view plant's
// 1.0 M-triangle TSDF mesh, five 420 px pictures, 2 cores): build 0.63 s high, 0.29 s low; the
// pictures came out byte for byte the same, and took 10 ms each to cast either way.
enum class SceneBuild { ManyRays, FewRays };

class RayScene {
 public:
  explicit RayScene(SceneBuild build = SceneBuild::ManyRays);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // Adds a model; its parts get consecutive scene-wide object ids, starting at the returned one.
  // Models on the turntable turn with setTurntableAngle(). Call commit() after the last add.
  int add(const SurfaceModel& model, SceneMount mount);
  void commit();
  // Rotates the turntable models by `radians` about the world z axis (and commits).
  void setTurntableAngle(double radians);
  double turntableAngle() const { return turntable_angle_; }

  size_t triangleCount() const;
  int objectCount() const { return int(materials_.size()); }
  const SurfaceMaterial& material(int object) const { return materials_[size_t(object)]; }
  const std::string& objectName(int object) const { return names_[size_t(object)]; }
  // Interpolated vertex colour (linear RGB) at a hit, or the part's base colour.
  Eigen::Vector3f albedo(const SurfaceHit& hit) const;

  // Intersects `count` rays (origins and directions, world frame) with t in [tnear, tfar].
  // Packets of 16; call from many threads at once on disjoint outputs.
  void intersect(const Eigen::Vector3f* origins, const Eigen::Vector3f* directions, size_t count, float tnear,
                 float tfar, SurfaceHit* hits) const;
  // Rays intersected since construction (for throughput figures).
  uint64_t raysCast() const;
  // Same origin for every ray (a camera).
  void intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f* directions, size_t count, float tnear,
                 float tfar, SurfaceHit* hits) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<SurfaceMaterial> materials_;
  std::vector<std::string> names_;
  double turntable_angle_ = 0;
};

}  // namespace plantrec
