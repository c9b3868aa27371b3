// Procedural crops: grass-like (sugarcane, maize, sorghum: a stalk of internodes with node
// rings, alternating leaves, sheath + arching, tapering, V-folded, twisted blade) and
// broadleaf (pepper: a short stem that forks into branches, petiolate ovate leaves in a
// spiral), each in a pot.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "capture/surface_model.hpp"
#include "sim/plant_traits.hpp"

namespace plantrec {

enum class PlantForm { Grass, Broadleaf };

// Broadleaf plants (sweet pepper, Capsicum annuum, young potted plants: a main stem of
// 15–25 cm that forks into 2–3 branches, ovate leaves 5–12 cm long on 2–4 cm petioles).
struct BroadleafShape {
  int branches_min = 2, branches_max = 3;  // at the fork above the last main-stem internode
  int branch_internodes = 3;
  double branch_internode_length = 0.03;   // m
  double branch_angle_deg = 40;            // from vertical
  double petiole_fraction = 0.35;          // petiole length / blade length
  double leaf_elevation_deg = 25;          // petiole above horizontal
};

struct PlantSpecies {
  std::string name;
  PlantForm form = PlantForm::Grass;
  BroadleafShape broadleaf;                // form == Broadleaf only
  // Stalk
  int internodes_min = 9, internodes_max = 12;
  double internode_length = 0.075;      // m, the longest (middle) internodes
  double stalk_diameter_base = 0.028, stalk_diameter_top = 0.016;  // m
  double node_swelling = 1.12;          // node ring diameter / internode diameter
  double node_ring_length = 0.008;      // m
  double lean_max_deg = 6, curvature_max = 0.25;  // lean at the base; bend in rad per metre
  // Leaves, one per node from `first_leaf_node` up
  int first_leaf_node = 2;
  double leaf_length_min = 0.5, leaf_length_max = 1.0;  // m
  double leaf_width_min = 0.025, leaf_width_max = 0.045;  // m
  double widest_at = 0.35;              // fraction of the length
  double insertion_deg_low = 55, insertion_deg_high = 20;  // from vertical, lowest and top leaf
  double tip_droop_deg = 45;            // tip direction below horizontal for the longest leaf
  double fold_deg = 12, twist_deg = 60; // V-fold half angle; total twist base to tip
  double phyllotaxy_deg = 180, phyllotaxy_jitter_deg = 15;
  double sheath_fraction = 0.8;         // of the internode above its node
  // Colours (linear RGB) and 850 nm reflectivities
  Eigen::Vector3f leaf_color{0.09f, 0.30f, 0.05f}, stalk_color{0.35f, 0.42f, 0.12f};
  float leaf_ir = 0.55f, stalk_ir = 0.45f;
  // Pot (terracotta by default; 850 nm reflectivities in docs/sensor-model.md)
  bool pot = true;
  double pot_radius_top = 0.13, pot_radius_bottom = 0.10, pot_height = 0.22;
  Eigen::Vector3f pot_color{0.45f, 0.18f, 0.08f};
  float pot_ir = 0.5f;
};

// The presets: "sugarcane", "maize", "sorghum", "pepper". Throws std::invalid_argument for others.
PlantSpecies plantSpecies(const std::string& name);
std::vector<std::string> plantSpeciesNames();

struct GeneratedPlant {
  SurfaceModel model;  // parts: stalk, sheath_NN, leaf_NN, pot, soil; z up, soil surface at z = 0
  PlantTraits traits;
};

// `detail` scales the mesh resolution (1: about 20k triangles; 5: over 200k).
constexpr double kDefaultPlantDetail = 1.0;  // ~20k triangles
GeneratedPlant generatePlant(const PlantSpecies& species, uint64_t seed, double detail = kDefaultPlantDetail);
// The broadleaf form (generatePlant calls it for PlantForm::Broadleaf).
GeneratedPlant generateBroadleafPlant(const PlantSpecies& species, uint64_t seed, double detail);
// The pot and its soil disc (soil surface at z = 0), as both forms add them.
void addPot(const PlantSpecies& species, double detail, SurfaceModel& model);

}  // namespace plantrec
