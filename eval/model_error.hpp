// Model errors against the ground-truth surface (DESIGN.md): precision = share of model points
// within τ of the truth, recall = share of truth surface samples within τ of the model,
// F = 2PR/(P+R), at τ = 5 and 10 mm; Chamfer distance = mean of both directions' mean
// nearest distances.
#pragma once

#include <vector>

#include "capture/point_cloud.hpp"
#include "capture/triangle_mesh.hpp"

namespace plantrec {

struct FScore {
  double tau_mm = 0, precision = 0, recall = 0, f = 0;
};

struct ModelError {
  std::vector<FScore> scores;  // one per τ
  double chamfer_mm = 0;
  size_t model_points = 0, truth_samples = 0;
};

// `model` points (a fused cloud, or a mesh's vertices) in the truth's frame; the truth surface
// is sampled uniformly (one sample per `sample_spacing`² of area, seeded).
ModelError modelError(const PointCloud& model, const TriangleMesh& truth, const std::vector<double>& taus_mm = {5, 10},
                      double sample_spacing = 0.002, uint64_t seed = 1);

}  // namespace plantrec
