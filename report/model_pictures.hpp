// Pictures of a fused model for people: orthographic views from four sides and from above,
// ray-cast with plantrec's own Embree scene (sim/ray_scene.hpp), shaded by the model's colours.
#pragma once

#include <string>
#include <vector>

#include "capture/triangle_mesh.hpp"

namespace plantrec {

struct ModelPictureOptions {
  int size_px = 420;             // width and height of each picture
  double margin = 0.08;          // empty border around the model, share of the picture
  float ambient = 0.3f;          // shade of a surface seen edge-on; 1 - ambient follows |n . view|
};

struct ModelPicture {
  std::string view;              // "from +x (first view)", ..., "from above"
  double metres_across = 0;      // the scene width one picture spans (the same for all five)
  std::vector<unsigned char> png;
};

// Five pictures of `mesh` (z up: the plant frame), all at one scale. Empty for an empty mesh.
std::vector<ModelPicture> renderModelPictures(const TriangleMesh& mesh, const ModelPictureOptions& o = {});

}  // namespace plantrec
