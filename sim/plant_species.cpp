#include <stdexcept>

#include "sim/plant_generator.hpp"

namespace plantrec {

std::vector<std::string> plantSpeciesNames() { return {"sugarcane", "maize", "sorghum", "pepper"}; }

PlantSpecies plantSpecies(const std::string& name) {
  PlantSpecies s;  // the defaults are a young potted sugarcane
  s.name = name;
  if (name == "sugarcane") return s;
  if (name == "maize") {
    // Fewer, longer internodes, a thicker stalk, wide leaves that spread more and fold less.
    s.internodes_min = 7, s.internodes_max = 9;
    s.internode_length = 0.09;
    s.stalk_diameter_base = 0.032, s.stalk_diameter_top = 0.018;
    s.node_swelling = 1.05;
    s.leaf_length_min = 0.45, s.leaf_length_max = 0.85;
    s.leaf_width_min = 0.06, s.leaf_width_max = 0.09;
    s.widest_at = 0.5;
    s.insertion_deg_low = 60, s.insertion_deg_high = 30;
    s.tip_droop_deg = 55;
    s.fold_deg = 8, s.twist_deg = 40;
    s.first_leaf_node = 1;
    s.leaf_color = {0.12f, 0.36f, 0.06f};
    s.stalk_color = {0.25f, 0.40f, 0.10f};
    return s;
  }
  if (name == "sorghum") {
    s.internodes_min = 8, s.internodes_max = 11;
    s.internode_length = 0.08;
    s.stalk_diameter_base = 0.022, s.stalk_diameter_top = 0.013;
    s.node_swelling = 1.08;
    s.leaf_length_min = 0.45, s.leaf_length_max = 0.8;
    s.leaf_width_min = 0.04, s.leaf_width_max = 0.065;
    s.widest_at = 0.45;
    s.insertion_deg_low = 50, s.insertion_deg_high = 25;
    s.tip_droop_deg = 50;
    s.leaf_color = {0.10f, 0.33f, 0.07f};
    return s;
  }
  if (name == "pepper") {
    // A young sweet pepper in a black plastic pot, about 30 cm tall: stem internodes 2–4 cm,
    // stem 6–9 mm thick, ovate leaves 6–11 cm x 3–5 cm in a 137.5° spiral.
    s.form = PlantForm::Broadleaf;
    s.internodes_min = 5, s.internodes_max = 7;
    s.internode_length = 0.035;
    s.stalk_diameter_base = 0.009, s.stalk_diameter_top = 0.006;
    s.lean_max_deg = 4, s.curvature_max = 0.3;
    s.first_leaf_node = 1;
    s.leaf_length_min = 0.06, s.leaf_length_max = 0.11;
    s.leaf_width_min = 0.03, s.leaf_width_max = 0.05;
    s.widest_at = 0.38;
    s.tip_droop_deg = 30;
    s.fold_deg = 6, s.twist_deg = 10;
    s.phyllotaxy_deg = 137.5, s.phyllotaxy_jitter_deg = 12;
    s.leaf_color = {0.06f, 0.22f, 0.04f};
    s.stalk_color = {0.15f, 0.35f, 0.08f};
    s.leaf_ir = 0.5f, s.stalk_ir = 0.45f;
    s.pot_radius_top = 0.1, s.pot_radius_bottom = 0.08, s.pot_height = 0.24;
    s.pot_color = {0.02f, 0.02f, 0.02f};
    s.pot_ir = 0.05f;  // carbon-black plastic: a few per cent at 850 nm
    return s;
  }
  throw std::invalid_argument("unknown species '" + name + "' (known: sugarcane, maize, sorghum, pepper)");
}

}  // namespace plantrec
