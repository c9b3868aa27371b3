#include "sim/plant_traits.hpp"
#include "capture/input_error.hpp"

#include <nlohmann/json.hpp>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "capture/atomic_file.hpp"

namespace plantrec {

double PlantTraits::totalLeafArea() const {
  double a = 0;
  for (const auto& l : leaves) a += l.area;
  return a;
}

namespace {

bool isPlantPart(const SurfaceModel& model, size_t t) {
  const int id = model.mesh.object_ids.empty() ? -1 : model.mesh.object_ids[t];
  if (id < 0 || size_t(id) >= model.part_names.size()) return true;
  const std::string& name = model.part_names[size_t(id)];
  return name.rfind("pot", 0) != 0 && name.rfind("soil", 0) != 0;
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Marks the cells of `covered` (row-major over `box`, `cell` apart) whose centres lie in the
// triangle's projection: the signs of the three edge functions agree (either winding).
void rasteriseTriangle(const Eigen::Vector2d p[3], const Eigen::AlignedBox2d& box, double cell, int columns,
                       std::vector<unsigned char>& covered) {
  const double area2 = cross2(p[1] - p[0], p[2] - p[0]);
  if (area2 == 0) return;
  const double sign = area2 > 0 ? 1 : -1;
  const Eigen::Vector2d lo = p[0].cwiseMin(p[1]).cwiseMin(p[2]), hi = p[0].cwiseMax(p[1]).cwiseMax(p[2]);
  const int x0 = int(std::floor((lo.x() - box.min().x()) / cell)), x1 = int(std::floor((hi.x() - box.min().x()) / cell));
  const int y0 = int(std::floor((lo.y() - box.min().y()) / cell)), y1 = int(std::floor((hi.y() - box.min().y()) / cell));
  for (int y = std::max(0, y0); y <= y1; ++y)
    for (int x = std::max(0, x0); x <= std::min(columns - 1, x1); ++x) {
      const Eigen::Vector2d c = box.min() + cell * Eigen::Vector2d(x + 0.5, y + 0.5);
      bool inside = true;
      for (int k = 0; k < 3 && inside; ++k) inside = sign * cross2(p[(k + 1) % 3] - p[k], c - p[k]) >= 0;
      if (inside) covered[size_t(y) * size_t(columns) + size_t(x)] = 1;
    }
}

}  // namespace

double topViewArea(const SurfaceModel& model, double cell) {
  if (!(cell > 0)) throw std::invalid_argument("topViewArea: the cell must be positive");
  Eigen::AlignedBox2d box;
  for (size_t t = 0; t < model.mesh.triangles.size(); ++t)
    if (isPlantPart(model, t))
      for (int k = 0; k < 3; ++k) box.extend(model.mesh.vertices[size_t(model.mesh.triangles[t][k])].head<2>().cast<double>());
  if (box.isEmpty()) return 0;
  const int columns = int(std::ceil(box.sizes().x() / cell)) + 1, rows = int(std::ceil(box.sizes().y() / cell)) + 1;
  std::vector<unsigned char> covered(size_t(columns) * size_t(rows), 0);
  for (size_t t = 0; t < model.mesh.triangles.size(); ++t) {
    if (!isPlantPart(model, t)) continue;
    Eigen::Vector2d p[3];
    for (int k = 0; k < 3; ++k) p[k] = model.mesh.vertices[size_t(model.mesh.triangles[t][k])].head<2>().cast<double>();
    rasteriseTriangle(p, box, cell, columns, covered);
  }
  return double(std::count(covered.begin(), covered.end(), 1)) * cell * cell;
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
  j["projected_area"] = t.projected_area;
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
    t.projected_area = j.value("projected_area", 0.0);  // 0: not known (files written before it was)
    for (const auto& l : j.at("leaves"))
      t.leaves.push_back({l.at("length").get<double>(), l.at("width").get<double>(), l.at("area").get<double>(),
                          l.value("insertion_height", 0.0), l.value("azimuth_deg", 0.0), l.value("inclination_deg", 0.0)});
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": " + e.what());
  }
  return t;
}

}  // namespace plantrec
