// The outputs of `plantrec reconstruct` (DESIGN.md): trajectory.log, cloud.ply, mesh.ply,
// mesh.glb and report.json, each written atomically.
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>

#include "fuse/reconstruction.hpp"

namespace plantrec {

// `evaluation` (may be null) is added to report.json under "evaluation".
void writeReconstruction(const std::filesystem::path& out, const Reconstruction& rec, const Scan& scan,
                         const nlohmann::json* evaluation);

nlohmann::json reconstructionReport(const Reconstruction& rec, const Scan& scan);

}  // namespace plantrec
