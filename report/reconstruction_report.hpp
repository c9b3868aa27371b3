// report.html: one self-contained page (no network) that shows a person what a reconstruction
// did — pictures of the fused model, the cameras and pose-graph edges from above, every view
// (registered or not, and why), the errors against ground truth beside the ceiling, the traits.
// Built from the reconstruction folder's own files, so `plantrec report OUT` can make it again.
#pragma once

#include <filesystem>
#include <vector>

#include "capture/triangle_mesh.hpp"
#include "report/model_pictures.hpp"

namespace plantrec {

// Writes `folder`/report.html (and model.png, the model from +x, for file browsers and the batch
// summary; not where there is no mesh) from its report.json (required), trajectory.log, traits.json and
// the fused mesh: `mesh` when the caller holds it (reconstruct), else the folder's mesh.ply.
// Throws InputError naming the file when report.json is missing or not a reconstruction's.
void writeReconstructionReportHtml(const std::filesystem::path& folder, const TriangleMesh* mesh = nullptr);
// ... with the pictures of `mesh` already rendered (renderModelPictures): reconstruct renders them
// while it writes the model and measures the traits.
void writeReconstructionReportHtml(const std::filesystem::path& folder, const TriangleMesh& mesh,
                                   const std::vector<ModelPicture>& pictures);

}  // namespace plantrec
