// The parameters of a simulated time-of-flight depth camera (defaults: Kinect v2), read from
// and written to a JSON sensor preset (assets/sensors/kinect_v2.json).
#pragma once

#include <array>
#include <filesystem>
#include <string>

#include "capture/camera.hpp"

namespace plantrec {

struct TofSensorModel {
  std::string name = "kinect_v2";
  CameraIntrinsics depth = kinectV2DepthIntrinsics();
  CameraIntrinsics color = kinectV2ColorIntrinsics();
  Eigen::Isometry3d T_color_depth = kinectV2T_color_depth();
  double min_depth = 0.5, max_depth = 4.5;  // m (libfreenect2 defaults)

  // Axial noise, Fankhauser et al. 2015 (indoor): σ_z [mm] = a0 + a1 z + a2 z² + a3 z^1.5 θ² / (π/2 − θ)².
  std::array<double, 4> axial_noise{1.5, -0.5, 0.3, 0.1};
  double noise_scale = 1.0;           // multiplies σ_z (1x, 2x noise)
  double lateral_noise_px = 1.6;      // σ of the edge position, pixels (applied at depth edges)
  double quantisation = 0.001;        // m (depth PNGs hold millimetres)

  // IR amplitude = gain · reflectivity · cos θ / r² (r in m); libfreenect2 invalidates weak
  // pixels: below `min_amplitude` always, below `soft_amplitude` with rising probability.
  double amplitude_gain = 1500;
  double min_amplitude = 3, soft_amplitude = 8;
  double max_incidence_deg = 80;      // grazing limit: pixels beyond it drop

  // Flying pixels: each pixel mixes 5 rays (4 corners, centre) weighted by amplitude.
  bool mixed_pixels = true;
  double edge_depth_spread = 0.01;    // m: centre this far off the corners' plane = edge (lateral noise)

  // Optical crosstalk: each pixel adds this share of each 4-neighbour's signal (lens and sensor
  // scattering, Mure-Dubois & Hügli 2007); it trails flying pixels behind near, bright edges.
  double crosstalk = 0.0;             // 0 = off

  // Multipath: a positive bias where the surface sees other surfaces close by (concave parts).
  double multipath_bias = 0.0;        // m at full exposure; 0 = off
  double multipath_range = 0.25;      // m

  // Ambient light (docs/sensor-model.md). A ToF pixel integrates the ambient infrared of the
  // surface it sees with its own signal; the phase (depth) and amplitude estimates carry the
  // shot noise of both (Lange & Seitz 2001, IEEE JQE 37(3): σ_range ∝ √B / A when the
  // background B dominates). Indoors B ≈ 0 and the Fankhauser model holds alone; in daylight:
  //  - B = ambient · reflectivity · (1 + n_z)/2: diffuse daylight from above, falling on a
  //    surface as the share of the sky it sees (floor 1, walls ½, undersides 0);
  //  - σ² = σ_Fankhauser² + (ambient_noise · √B / A)²;
  //  - the pixel is dropped when its measured signal-to-noise ratio A/√(A + B) + snr_spread·N(0, 1)
  //    is below min_snr: libfreenect2's amplitude and phase-confidence tests drop weak pixels at
  //    random, the speckle of real daylight frames;
  //  - dark returns read farther: + intensity_bias · (1 − A / amplitude_gain) for A below the
  //    amplitude of a white wall at 1 m (intensity-related distance error, Lachat et al. 2015,
  //    Sarbolandi et al. 2015).
  double ambient = 0;                 // amplitude units per unit reflectivity; 0 = indoor (off)
  double ambient_noise = 0;           // m · √(amplitude units)
  double min_snr = 0;                 // 0 = no confidence dropout
  double snr_spread = 1;              // σ of the confidence estimate (SNR units)
  double intensity_bias = 0;          // m at zero amplitude

  // The ambient block of a named preset: "indoor" (all off, the model as above) or "daylight"
  // (fitted to a real greenhouse recording, docs/sensor-model.md). Throws std::invalid_argument.
  void setAmbientPreset(const std::string& name);

  // σ_z in metres at depth z (m) and incidence θ (rad), noise_scale applied.
  double axialSigma(double z, double theta) const;
  // The same from cos θ, with the angle term θ²/(π/2 − θ)² from a table (the hot path).
  double axialSigmaFromCos(double z, double cos_theta) const;
  // m: how much farther a return of amplitude A reads (the intensity-related bias above).
  double intensityBias(double amplitude) const;
  // Throws std::invalid_argument("<what>: ...") naming the impossible value.
  void validate(const std::string& what) const;
};

// A preset file; keys missing from it keep the Kinect v2 defaults. Throws std::runtime_error
// naming the file for malformed JSON or impossible values.
TofSensorModel readSensorPreset(const std::filesystem::path& path);
void writeSensorPreset(const std::filesystem::path& path, const TofSensorModel& model);

}  // namespace plantrec
