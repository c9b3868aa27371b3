// The outputs of `plantrec reconstruct` (DESIGN.md): trajectory.log, cloud.ply, mesh.ply,
// mesh.glb and report.json, each written atomically.
#pragma once

#include <filesystem>
#include <string>
#include <nlohmann/json_fwd.hpp>

#include "fuse/reconstruction.hpp"

namespace plantrec {

// `evaluation` (may be null) is added to report.json under "evaluation", `provenance` (may be
// null: version, command line, options) under "plantrec". docs/outputs.md lists every field.
void writeReconstruction(const std::filesystem::path& out, const Reconstruction& rec, const Scan& scan,
                         const nlohmann::json* evaluation, const nlohmann::json* provenance = nullptr);

nlohmann::json reconstructionReport(const Reconstruction& rec, const Scan& scan);

// The outputs' frame in words (PLY header comments, the summary).
std::string frameDescription(UpSource up);

}  // namespace plantrec
