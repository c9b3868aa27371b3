// Internal to capture/: one reader per scan folder layout.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "capture/scan.hpp"

namespace plantrec::detail {

Scan readNativeScan(const std::filesystem::path& folder);
Scan readOpen3DScan(const std::filesystem::path& folder, const ScanOpenOptions& options);
Scan readTumScan(const std::filesystem::path& folder, const ScanOpenOptions& options);

// The regular files in `dir` whose extension (any case) is one of `extensions` (".png", …),
// sorted by name (any zero-padding); none when `dir` is no folder.
std::vector<std::filesystem::path> filesWithExtensions(const std::filesystem::path& dir,
                                                       const std::vector<std::string>& extensions);
extern const std::vector<std::string> kDepthFrameExtensions, kColorFrameExtensions;

// Open3D PinholeCameraIntrinsic JSON (width, height, column-major intrinsic_matrix).
CameraIntrinsics readOpen3DIntrinsics(const std::filesystem::path& file);
// Parses a JSON file; throws std::runtime_error naming the file on a syntax error.
nlohmann::json readJsonFile(const std::filesystem::path& file);

}  // namespace plantrec::detail
