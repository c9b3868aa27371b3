#include "sim/plant_traits.hpp"
#include "capture/input_error.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "capture/atomic_file.hpp"

namespace plantrec {

double PlantTraits::totalLeafArea() const {
  double a = 0;
  for (const auto& l : leaves) a += l.area;
  return a;
}

void writeTraitsJson(const std::filesystem::path& path, const PlantTraits& t) {
  nlohmann::json j;
  j["species"] = t.species;
  j["seed"] = t.seed;
  j["units"] = "metres, square metres";
  j["height"] = t.height;
  j["stalk_diameter"] = t.stalk_diameter;
  j["internode_length"] = t.internode_length;
  j["leaf_count"] = t.leaves.size();
  j["total_leaf_area"] = t.totalLeafArea();
  auto& leaves = j["leaves"] = nlohmann::json::array();
  for (const auto& l : t.leaves)
    leaves.push_back({{"length", l.length},
                      {"width", l.width},
                      {"area", l.area},
                      {"insertion_height", l.insertion_height},
                      {"azimuth_deg", l.azimuth_deg},
                      {"inclination_deg", l.inclination_deg}});
  writeFileAtomic(path, j.dump(2) + "\n");
}

PlantTraits readTraitsJson(const std::filesystem::path& path) {
  PlantTraits t;
  try {
    const auto j = nlohmann::json::parse(readFileBytes(path));
    t.species = j.at("species").get<std::string>();
    t.seed = j.value("seed", uint64_t(0));
    t.height = j.at("height").get<double>();
    t.stalk_diameter = j.at("stalk_diameter").get<std::vector<double>>();
    t.internode_length = j.at("internode_length").get<std::vector<double>>();
    for (const auto& l : j.at("leaves"))
      t.leaves.push_back({l.at("length").get<double>(), l.at("width").get<double>(), l.at("area").get<double>(),
                          l.value("insertion_height", 0.0), l.value("azimuth_deg", 0.0), l.value("inclination_deg", 0.0)});
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": " + e.what());
  }
  return t;
}

}  // namespace plantrec
