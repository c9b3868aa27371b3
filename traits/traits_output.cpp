#include "traits/traits_output.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "capture/atomic_file.hpp"
#include "capture/ply_io.hpp"

namespace plantrec {
namespace {

// Leaf hues spread by the golden angle: neighbouring indices far apart on the colour wheel.
Rgb leafColour(int k) {
  const double h = std::fmod(k * 137.508, 360.0) / 60.0;
  const double x = 1 - std::abs(std::fmod(h, 2.0) - 1);
  double r = 0, g = 0, b = 0;
  switch (int(h)) {
    case 0: r = 1, g = x; break;
    case 1: r = x, g = 1; break;
    case 2: g = 1, b = x; break;
    case 3: g = x, b = 1; break;
    case 4: r = x, b = 1; break;
    default: r = 1, b = x; break;
  }
  return {uint8_t(40 + 215 * r), uint8_t(40 + 215 * g), uint8_t(40 + 215 * b)};
}

}  // namespace

nlohmann::json traitsJson(const PlantMeasurement& m, const std::string& source) {
  nlohmann::json j;
  j["source"] = source;
  j["units"] = "metres, square metres, cubic metres, degrees; z up, heights above the soil reference";
  j["soil_reference"] = {{"kind", soilReferenceName(m.reference.kind)}, {"z_m", m.reference.z}};
  if (m.reference.pot_radius) j["soil_reference"]["pot_radius_m"] = *m.reference.pot_radius;
  if (m.reference.pot_rim_z) j["soil_reference"]["pot_rim_z_m"] = *m.reference.pot_rim_z;
  j["height_m"] = m.height_m;
  j["height_top10_m"] = m.height_top10_m;
  j["stem_diameter_m"] = m.stem_diameter_m ? nlohmann::json(*m.stem_diameter_m) : nlohmann::json(nullptr);
  j["stem_height_m"] = m.stem_height_m;
  j["leaf_count"] = m.leaves.size();
  auto& leaves = j["leaves"] = nlohmann::json::array();
  for (const auto& l : m.leaves)
    leaves.push_back({{"length_m", l.length},
                      {"petiole_length_m", l.petiole_length},
                      {"max_width_m", l.max_width},
                      {"area_m2", l.area},
                      {"inclination_deg", l.inclination_deg},
                      {"azimuth_deg", l.azimuth_deg},
                      {"insertion_height_m", l.insertion_height}});
  j["leaf_area_m2"] = m.leaf_area_m2;
  j["projected_area_m2"] = m.projected_area_m2;
  j["convex_hull_volume_m3"] = m.convex_hull_volume_m3;
  j["bounding_box_m"] = {m.bounding_box_m.x(), m.bounding_box_m.y(), m.bounding_box_m.z()};
  j["plant_points"] = m.plant_points;
  return j;
}

void writeTraitsJson(const std::filesystem::path& path, const PlantMeasurement& m, const std::string& source) {
  writeFileAtomic(path, traitsJson(m, source).dump(2) + "\n");
}

void writeOrgansPly(const std::filesystem::path& path, const PointCloud& cloud, const OrganLabels& organs) {
  PointCloud c = cloud;
  c.colors.resize(c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    switch (organs.organ[i]) {
      case Organ::Pot: c.colors[i] = {140, 90, 50}; break;
      case Organ::Stem: c.colors[i] = {230, 200, 40}; break;
      case Organ::Leaf: c.colors[i] = leafColour(organs.leaf[i]); break;
      case Organ::Other: c.colors[i] = {150, 150, 150}; break;
    }
  }
  writePlyCloud(path, c, "plant (z up, metres); colour per organ: pot brown, stem yellow, leaves one hue each, other grey");
}

}  // namespace plantrec
