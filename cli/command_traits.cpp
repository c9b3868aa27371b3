// plantrec traits MODEL: the plant's traits (traits.json) and organs (organs.ply) from a
// reconstruction folder (its mesh, else its cloud) or a PLY/glTF/OBJ cloud or mesh in the plant
// frame (z up, metres).
#include <cstdio>
#include <fstream>
#include <iostream>

#include "capture/ply_io.hpp"
#include "capture/surface_model.hpp"
#include "cli/commands.hpp"
#include "eval/trait_error.hpp"
#include "traits/traits_output.hpp"

namespace plantrec::cli {
namespace {

struct TraitsArgs {
  std::string input, output, organs, truth;
};

// A PLY whose header declares faces (a mesh), read from its header only.
bool plyHasFaces(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::string line;
  while (std::getline(f, line) && line.rfind("end_header", 0) != 0)
    if (line.rfind("element face ", 0) == 0) return std::strtoll(line.c_str() + 13, nullptr, 10) > 0;
  return false;
}

// The model to measure: a reconstruction folder's cloud.ply, a mesh (sampled), or a cloud.
PointCloud modelPoints(const std::filesystem::path& in) {
  if (std::filesystem::is_directory(in)) {  // as reconstruct measures: the mesh, else the cloud
    const bool mesh = std::filesystem::exists(in / "mesh.ply"), cloud = std::filesystem::exists(in / "cloud.ply");
    if (!mesh && !cloud)
      throw InputError(in.string() + ": no mesh.ply or cloud.ply (a folder written by plantrec reconstruct, or give a PLY file)");
    return measurementPoints(mesh ? readPlyMesh(in / "mesh.ply") : TriangleMesh{}, cloud ? readPlyCloud(in / "cloud.ply") : PointCloud{});
  }
  if (!std::filesystem::exists(in)) throw InputError(in.string() + ": no such file or folder");
  const std::string ext = in.extension().string();
  if (ext != ".ply") return surfaceSamples(loadSurfaceModel(in).mesh);
  if (!plyHasFaces(in)) return readPlyCloud(in);
  const TriangleMesh mesh = readPlyMesh(in);
  return mesh.triangles.empty() ? readPlyCloud(in) : surfaceSamples(mesh);
}

}  // namespace

void printTraits(const PlantMeasurement& m) {
  std::printf("traits (heights above the %s)\n", soilReferenceName(m.reference.kind));
  std::printf("  height          %.3f m (top 10 %%: %.3f m)\n", m.height_m, m.height_top10_m);
  if (m.stem_diameter_m) std::printf("  stem diameter   %.1f mm at 5 cm\n", 1000 * *m.stem_diameter_m);
  else std::printf("  stem diameter   - (too few stem points at 5 cm)\n");
  std::printf("  stem height     %.3f m\n", m.stem_height_m);
  std::printf("  leaves          %zu, %.1f cm² in all\n", m.leaves.size(), 1e4 * m.leaf_area_m2);
  for (size_t k = 0; k < m.leaves.size(); ++k) {
    const LeafMeasurement& l = m.leaves[k];
    std::printf("    leaf %-3zu      at %.3f m: length %.3f m, width %.1f mm, %.1f cm², inclination %.0f deg, azimuth %.0f deg", k,
                l.insertion_height, l.length, 1000 * l.max_width, 1e4 * l.area, l.inclination_deg, l.azimuth_deg);
    if (l.petiole_length > 0) std::printf(", on a %.0f mm petiole", 1000 * l.petiole_length);
    std::printf("\n");
  }
  std::printf("  projected area  %.1f cm² (top view)\n", 1e4 * m.projected_area_m2);
  std::printf("  convex hull     %.2f litres\n", 1e3 * m.convex_hull_volume_m3);
  std::printf("  bounding box    %.3f x %.3f x %.3f m\n", m.bounding_box_m.x(), m.bounding_box_m.y(), m.bounding_box_m.z());
}

namespace {

void runTraits(const TraitsArgs& a) {
  const std::filesystem::path in = a.input;
  const bool folder = std::filesystem::is_directory(in);
  const std::filesystem::path out = !a.output.empty() ? std::filesystem::path(a.output) : folder ? in / "traits.json" : "";
  if (out.empty()) throw CLI::ValidationError("-o", "a single model file needs -o for its traits.json");
  if (!folder) refuseOutputOverInput(out.string(), in.string());
  const PointCloud cloud = modelPoints(in);
  PlantMeasurement m;
  try {
    m = measurePlant(cloud);
  } catch (const std::invalid_argument& e) {  // read fine, but no plant to measure in it
    throw NoResultError(in.string() + ": " + e.what());
  }
  writeTraitsJson(out, m, in.string());
  const std::filesystem::path organs = !a.organs.empty() ? std::filesystem::path(a.organs) : out.parent_path() / "organs.ply";
  writeOrgansPly(organs, cloud, m.organs);
  printTraits(m);
  if (!a.truth.empty()) printTraitErrors(m, readTraitsJson(a.truth));
  std::printf("wrote %s, %s\n", out.string().c_str(), organs.string().c_str());
}

}  // namespace

void printTraitErrors(const PlantMeasurement& m, const PlantTraits& t) {
  const TraitError e = compareTraits(m, t);
  std::printf("against the truth\n");
  std::printf("  height          %+.1f mm (true %.3f m)\n", 1000 * e.height_error, t.height);
  if (e.stem_diameter_error) std::printf("  stem diameter   %+.1f mm\n", 1000 * *e.stem_diameter_error);
  std::printf("  leaves          %d of %d true (%zu matched by insertion height)\n", e.leaf_count, e.true_leaf_count, e.leaves.size());
  for (const auto& l : e.leaves)
    std::printf("    leaf %-3d      true leaf %d: length %+.1f mm (%+.0f %%), width %+.1f mm, area %+.1f cm², insertion %+.1f mm\n",
                l.measured, l.truth, 1000 * l.length_error, 100 * l.length_error / t.leaves[size_t(l.truth)].length, 1000 * l.width_error,
                1e4 * l.area_error, 1000 * l.insertion_error);
  std::printf("  leaf area       %+.1f cm² (%+.0f %% of %.1f cm²)\n", 1e4 * e.leaf_area_error, 100 * e.leaf_area_error / std::max(1e-12, t.totalLeafArea()),
              1e4 * t.totalLeafArea());
  if (e.projected_area_error)
    std::printf("  projected area  %+.1f cm² (%+.0f %% of %.1f cm²)\n", 1e4 * *e.projected_area_error,
                100 * *e.projected_area_error / t.projected_area, 1e4 * t.projected_area);
}

void addTraitsCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("traits", "measure the plant: height, stem, leaves, projected area, hull (traits.json, organs.ply)");
  static TraitsArgs a;
  cmd->add_option("model", a.input,
                  "a folder written by plantrec reconstruct (its cloud.ply), or a cloud or mesh (.ply, .glb, .gltf, .obj) "
                  "with z up, in metres")
      ->required();
  cmd->add_option("-o,--output", a.output, "traits JSON (default: MODEL/traits.json for a folder)");
  cmd->add_option("--organs", a.organs, "organ-coloured cloud (default: organs.ply beside the traits)");
  cmd->add_option("--truth", a.truth, "a simulated plant's traits.json (SCAN/groundtruth/traits.json): print the errors")
      ->check(CLI::ExistingFile);
  cmd->callback([&] { runTraits(a); });
}

}  // namespace plantrec::cli
