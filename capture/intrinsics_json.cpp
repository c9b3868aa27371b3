#include "capture/intrinsics_json.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace plantrec {

nlohmann::json intrinsicsToJson(const CameraIntrinsics& K) {
  const auto& d = K.distortion;
  return {{"width", K.width}, {"height", K.height}, {"fx", K.fx}, {"fy", K.fy},
          {"cx", K.cx},       {"cy", K.cy},         {"distortion", {d.k1, d.k2, d.p1, d.p2, d.k3}}};
}

namespace {
// An image size: a whole number of pixels (512.9 is refused, not cut to 512).
int pixelCount(const nlohmann::json& j, const char* key, int fallback) {
  if (!j.contains(key)) return fallback;
  const auto& v = j.at(key);
  if (!v.is_number_integer() || v.get<long long>() <= 0 || v.get<long long>() > 100000)
    throw std::invalid_argument(std::string(key) + " must be a whole number of pixels in [1, 100000]");
  return v.get<int>();
}
}  // namespace

void updateIntrinsicsFromJson(const nlohmann::json& j, CameraIntrinsics& K) {
  K.width = pixelCount(j, "width", K.width);
  K.height = pixelCount(j, "height", K.height);
  K.fx = j.value("fx", K.fx);
  K.fy = j.value("fy", K.fy);
  K.cx = j.value("cx", K.cx);
  K.cy = j.value("cy", K.cy);
  if (j.contains("distortion")) {
    const auto d = j.at("distortion").get<std::vector<double>>();
    if (d.size() != 5) throw std::invalid_argument("distortion must have 5 values [k1, k2, p1, p2, k3]");
    K.distortion = {d[0], d[1], d[2], d[3], d[4]};
  }
}

}  // namespace plantrec
