// Camera intrinsics as the JSON objects of scan.json and sensor presets:
// {"width", "height", "fx", "fy", "cx", "cy", "distortion": [k1, k2, p1, p2, k3]}.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "capture/camera.hpp"

namespace plantrec {

nlohmann::json intrinsicsToJson(const CameraIntrinsics& K);
// Overwrites the fields present in `j`; throws std::invalid_argument for a distortion that is
// not 5 numbers (nlohmann's exceptions for wrongly typed values).
void updateIntrinsicsFromJson(const nlohmann::json& j, CameraIntrinsics& K);

}  // namespace plantrec
