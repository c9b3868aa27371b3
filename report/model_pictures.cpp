#include "report/model_pictures.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "capture/color_space.hpp"
#include "capture/image_codecs.hpp"
#include "capture/surface_model.hpp"
#include "sim/ray_scene.hpp"

namespace plantrec {
namespace {

// An orthographic camera: rays along `dir`, the picture's up along `up`, right = dir x up
// (a right-handed camera looking along dir).
struct OrthoView {
  const char* name;
  Eigen::Vector3f dir, up;
};

const OrthoView kViews[] = {
    {"from +x (first view)", {-1, 0, 0}, {0, 0, 1}}, {"from +y", {0, -1, 0}, {0, 0, 1}},
    {"from -x", {1, 0, 0}, {0, 0, 1}},              {"from -y", {0, 1, 0}, {0, 0, 1}},
    {"from above (x up)", {0, 0, -1}, {1, 0, 0}},
};

cv::Mat castPicture(const RayScene& scene, const OrthoView& v, const Eigen::Vector3f& centre, float across, float depth,
                    const ModelPictureOptions& o) {
  const int n = o.size_px;
  const Eigen::Vector3f right = v.dir.cross(v.up);
  const float pixel = across / float(n);
  cv::Mat bgr(n, n, CV_8UC3, cv::Scalar(255, 255, 255));
#pragma omp parallel for schedule(dynamic, 8)
  for (int row = 0; row < n; ++row) {
    std::vector<Eigen::Vector3f> origins(static_cast<size_t>(n)), dirs(static_cast<size_t>(n), v.dir);
    std::vector<SurfaceHit> hits(static_cast<size_t>(n));
    for (int col = 0; col < n; ++col)
      origins[size_t(col)] = centre - depth * v.dir + right * ((float(col) + 0.5f - 0.5f * float(n)) * pixel) -
                             v.up * ((float(row) + 0.5f - 0.5f * float(n)) * pixel);
    scene.intersect(origins.data(), dirs.data(), size_t(n), 0.f, 2 * depth, hits.data());
    for (int col = 0; col < n; ++col) {
      const SurfaceHit& h = hits[size_t(col)];
      if (!h.hit()) continue;
      // Two-sided Lambert under a light along the view: the TSDF mesh has leaves seen from both sides.
      const float shade = o.ambient + (1 - o.ambient) * std::abs(h.normal.dot(v.dir));
      const Eigen::Vector3f c = scene.albedo(h) * shade;
      bgr.at<cv::Vec3b>(row, col) = cv::Vec3b(linearToSrgb(c.z()), linearToSrgb(c.y()), linearToSrgb(c.x()));
    }
  }
  return bgr;
}

}  // namespace

std::vector<ModelPicture> renderModelPictures(const TriangleMesh& mesh, const ModelPictureOptions& o) {
  std::vector<ModelPicture> out;
  if (mesh.triangles.empty()) return out;
  SurfaceModel model;
  model.addPart("model", mesh, {});
  RayScene scene(SceneBuild::FewRays);
  scene.add(model, SceneMount::Fixed);
  scene.commit();
  const Eigen::AlignedBox3f box = mesh.bounds();
  const float extent = box.sizes().maxCoeff();
  const float across = extent / float(1 - 2 * o.margin);
  for (const OrthoView& v : kViews) {
    const cv::Mat bgr = castPicture(scene, v, box.center(), across, 2 * extent + 1, o);
    ModelPicture p;
    p.view = v.name;
    p.metres_across = across;
    if (const auto png = encodePng(bgr)) p.png.assign(png->begin(), png->end());
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace plantrec
