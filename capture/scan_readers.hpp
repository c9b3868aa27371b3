// Internal to capture/: one reader per scan folder layout.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "capture/scan.hpp"

namespace plantrec::detail {

Scan readNativeScan(const std::filesystem::path& folder);
Scan readOpen3DScan(const std::filesystem::path& folder);
Scan readTumScan(const std::filesystem::path& folder, const ScanOpenOptions& options);

// Open3D PinholeCameraIntrinsic JSON (width, height, column-major intrinsic_matrix).
CameraIntrinsics readOpen3DIntrinsics(const std::filesystem::path& file);
// Parses a JSON file; throws std::runtime_error naming the file on a syntax error.
nlohmann::json readJsonFile(const std::filesystem::path& file);

}  // namespace plantrec::detail
