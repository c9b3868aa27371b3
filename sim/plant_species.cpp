#include <stdexcept>

#include "sim/plant_generator.hpp"

namespace plantrec {

std::vector<std::string> plantSpeciesNames() { return {"sugarcane", "maize", "sorghum"}; }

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
  throw std::invalid_argument("unknown species '" + name + "' (known: sugarcane, maize, sorghum)");
}

}  // namespace plantrec
