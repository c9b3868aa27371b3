#include "sim/tof_sensor_model.hpp"
#include "capture/input_error.hpp"

#include <algorithm>
#include <cmath>
#include <vector>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "capture/atomic_file.hpp"
#include "capture/intrinsics_json.hpp"
#include "capture/trajectory.hpp"

namespace plantrec {

using nlohmann::json;

namespace {
// The daylight preset (see setAmbientPreset).
constexpr double kDaylightAmbient = 1000, kDaylightAmbientNoise = 0.047, kDaylightMinSnr = 1.25;
constexpr double kDaylightSnrSpread = 1.34, kDaylightIntensityBias = 0.003, kDaylightCrosstalk = 0.05;
}  // namespace

double TofSensorModel::axialSigma(double z, double theta) const {
  const auto& a = axial_noise;
  const double t = std::min(theta, M_PI / 2 - 1e-3);
  const double mm = a[0] + a[1] * z + a[2] * z * z + a[3] * z * std::sqrt(z) * t * t / ((M_PI / 2 - t) * (M_PI / 2 - t));
  return noise_scale * std::max(0.0, mm) * 1e-3;
}

double TofSensorModel::intensityBias(double amplitude) const {
  return intensity_bias * std::max(0.0, 1.0 - amplitude / amplitude_gain);
}

double TofSensorModel::axialSigmaFromCos(double z, double cos_theta) const {
  // f(c) = θ²/(π/2 − θ)² with θ = acos c, tabulated over c in [0, 1] (f is smooth there but for
  // c -> 0, where pixels drop at the grazing limit anyway).
  constexpr int kN = 4096;
  static const std::vector<double> table = [] {
    std::vector<double> t(kN + 1);
    for (int i = 0; i <= kN; ++i) {
      const double th = std::min(std::acos(double(i) / kN), M_PI / 2 - 1e-3);
      t[size_t(i)] = th * th / ((M_PI / 2 - th) * (M_PI / 2 - th));
    }
    return t;
  }();
  const double f = std::clamp(cos_theta, 0.0, 1.0) * kN;
  const int i = std::min(int(f), kN - 1);
  const double angle = table[size_t(i)] + (f - i) * (table[size_t(i) + 1] - table[size_t(i)]);
  const auto& a = axial_noise;
  const double mm = a[0] + a[1] * z + a[2] * z * z + a[3] * z * std::sqrt(z) * angle;
  return noise_scale * std::max(0.0, mm) * 1e-3;
}

void TofSensorModel::validate(const std::string& what) const {
  auto fail = [&](const std::string& why) { throw std::invalid_argument(what + ": " + why); };
  depth.validate(what + ": depth intrinsics");
  color.validate(what + ": colour intrinsics");
  if (!(min_depth > 0) || !(max_depth > min_depth) || max_depth > 60) fail("need 0 < min_depth < max_depth <= 60 m");
  for (double v : axial_noise)
    if (!std::isfinite(v)) fail("axial_noise has a non-finite coefficient");
  if (!(noise_scale >= 0) || noise_scale > 100) fail("noise_scale must be in [0, 100]");
  if (!(lateral_noise_px >= 0) || lateral_noise_px > 20) fail("lateral_noise_px must be in [0, 20]");
  if (!(quantisation >= 0) || quantisation > 0.1) fail("quantisation must be in [0, 0.1] m");
  if (!(amplitude_gain > 0)) fail("amplitude_gain must be positive");
  if (!(min_amplitude >= 0) || !(soft_amplitude >= min_amplitude)) fail("need 0 <= min_amplitude <= soft_amplitude");
  if (!(max_incidence_deg > 0) || max_incidence_deg > 90) fail("max_incidence_deg must be in (0, 90]");
  if (!(edge_depth_spread > 0)) fail("edge_depth_spread must be positive");
  if (!(multipath_bias >= 0) || !(multipath_range > 0)) fail("multipath_bias >= 0 and multipath_range > 0");
  if (!(ambient >= 0) || ambient > 1e7) fail("ambient must be in [0, 1e7]");
  if (!(ambient_noise >= 0) || ambient_noise > 10) fail("ambient_noise must be in [0, 10]");
  if (!(min_snr >= 0) || min_snr > 100) fail("min_snr must be in [0, 100]");
  if (!(snr_spread > 0) || snr_spread > 100) fail("snr_spread must be in (0, 100]");
  if (!(std::abs(intensity_bias) <= 0.1)) fail("intensity_bias must be within +-0.1 m");
  if (!(crosstalk >= 0) || crosstalk > 0.25) fail("crosstalk must be in [0, 0.25]");
}

void TofSensorModel::setAmbientPreset(const std::string& preset) {
  if (preset == "indoor") {
    ambient = 0, ambient_noise = 0, min_snr = 0, snr_spread = 1, intensity_bias = 0, crosstalk = 0;
    return;
  }
  if (preset == "daylight") {
    // Fitted with `plantrec stats --fit-sensor` to the real greenhouse recording's statistics
    // (../shared/data/kinect-v2-greenhouse/stats.json; bench `sim` shows the fit).
    ambient = kDaylightAmbient, ambient_noise = kDaylightAmbientNoise, min_snr = kDaylightMinSnr;
    snr_spread = kDaylightSnrSpread;
    intensity_bias = kDaylightIntensityBias, crosstalk = kDaylightCrosstalk;
    return;
  }
  throw std::invalid_argument("unknown ambient light '" + preset + "' (known: indoor, daylight)");
}


TofSensorModel readSensorPreset(const std::filesystem::path& path) {
  TofSensorModel m;
  try {
    const json j = json::parse(readFileBytes(path));
    m.name = j.value("name", m.name);
    if (j.contains("depth")) updateIntrinsicsFromJson(j.at("depth"), m.depth);
    if (j.contains("color")) updateIntrinsicsFromJson(j.at("color"), m.color);
    if (j.contains("T_color_depth")) {
      const auto v = j.at("T_color_depth").get<std::vector<double>>();
      if (v.size() != 16) throw std::invalid_argument("T_color_depth must be 16 numbers (row-major 4x4)");
      Eigen::Matrix4d M;
      for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = v[size_t(i)];
      m.T_color_depth = rigidFromMatrix(M, "T_color_depth");
    }
    m.min_depth = j.value("min_depth", m.min_depth);
    m.max_depth = j.value("max_depth", m.max_depth);
    if (j.contains("axial_noise")) {
      const auto a = j.at("axial_noise").get<std::vector<double>>();
      if (a.size() != 4) throw std::invalid_argument("axial_noise must be 4 coefficients [a0, a1, a2, a3]");
      m.axial_noise = {a[0], a[1], a[2], a[3]};
    }
    m.noise_scale = j.value("noise_scale", m.noise_scale);
    m.lateral_noise_px = j.value("lateral_noise_px", m.lateral_noise_px);
    m.quantisation = j.value("quantisation", m.quantisation);
    m.amplitude_gain = j.value("amplitude_gain", m.amplitude_gain);
    m.min_amplitude = j.value("min_amplitude", m.min_amplitude);
    m.soft_amplitude = j.value("soft_amplitude", m.soft_amplitude);
    m.max_incidence_deg = j.value("max_incidence_deg", m.max_incidence_deg);
    m.mixed_pixels = j.value("mixed_pixels", m.mixed_pixels);
    m.edge_depth_spread = j.value("edge_depth_spread", m.edge_depth_spread);
    m.multipath_bias = j.value("multipath_bias", m.multipath_bias);
    m.multipath_range = j.value("multipath_range", m.multipath_range);
    if (j.contains("ambient_preset")) m.setAmbientPreset(j.at("ambient_preset").get<std::string>());
    m.ambient = j.value("ambient", m.ambient);
    m.ambient_noise = j.value("ambient_noise", m.ambient_noise);
    m.min_snr = j.value("min_snr", m.min_snr);
    m.snr_spread = j.value("snr_spread", m.snr_spread);
    m.intensity_bias = j.value("intensity_bias", m.intensity_bias);
    m.crosstalk = j.value("crosstalk", m.crosstalk);
    m.validate("sensor preset");
  } catch (const json::exception& e) {
    throw InputError(path.string() + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(path.string() + ": " + e.what());
  }
  return m;
}

void writeSensorPreset(const std::filesystem::path& path, const TofSensorModel& m) {
  json j;
  j["name"] = m.name;
  j["depth"] = intrinsicsToJson(m.depth);
  j["color"] = intrinsicsToJson(m.color);
  std::vector<double> T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T.push_back(m.T_color_depth.matrix()(r, c));
  j["T_color_depth"] = T;
  j["min_depth"] = m.min_depth;
  j["max_depth"] = m.max_depth;
  j["axial_noise"] = m.axial_noise;
  j["noise_scale"] = m.noise_scale;
  j["lateral_noise_px"] = m.lateral_noise_px;
  j["quantisation"] = m.quantisation;
  j["amplitude_gain"] = m.amplitude_gain;
  j["min_amplitude"] = m.min_amplitude;
  j["soft_amplitude"] = m.soft_amplitude;
  j["max_incidence_deg"] = m.max_incidence_deg;
  j["mixed_pixels"] = m.mixed_pixels;
  j["edge_depth_spread"] = m.edge_depth_spread;
  j["multipath_bias"] = m.multipath_bias;
  j["multipath_range"] = m.multipath_range;
  j["ambient"] = m.ambient;
  j["ambient_noise"] = m.ambient_noise;
  j["min_snr"] = m.min_snr;
  j["snr_spread"] = m.snr_spread;
  j["intensity_bias"] = m.intensity_bias;
  j["crosstalk"] = m.crosstalk;
  writeFileAtomic(path, j.dump(2) + "\n");
}

}  // namespace plantrec
