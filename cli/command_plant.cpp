// plantrec plant --species S --seed N -o x.glb: a procedural plant and its true traits.
#include <iostream>

#include "capture/ply_io.hpp"
#include "cli/commands.hpp"
#include "sim/plant_generator.hpp"

namespace plantrec::cli {
namespace {

struct PlantArgs {
  std::string species = "sugarcane";
  uint64_t seed = 1;
  double detail = kDefaultPlantDetail;  // the library's default
  std::string output;
};

void runPlant(const PlantArgs& a) {
  const GeneratedPlant plant = generatePlant(plantSpecies(a.species), a.seed, a.detail);
  std::filesystem::path out = a.output;
  const std::string ext = out.extension().string();
  if (ext == ".glb") writeGlb(out, plant.model);
  else if (ext == ".ply") writePlyMesh(out, plant.model.mesh);
  else throw InputError(a.output + ": the plant is written as .glb or .ply");
  const auto traits = std::filesystem::path(out).replace_extension(".traits.json");
  writeTraitsJson(traits, plant.traits);
  std::cout << "wrote " << out.string() << ": " << a.species << " seed " << a.seed << ", "
            << plant.model.mesh.triangles.size() << " triangles, height " << plant.traits.height << " m, "
            << plant.traits.leaves.size() << " leaves, leaf area " << plant.traits.totalLeafArea() << " m²\n"
            << "wrote " << traits.string() << "\n";
}

}  // namespace

void addPlantCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("plant", "generate a procedural plant mesh (.glb) and its true traits");
  static PlantArgs a;
  cmd->add_option("--species", a.species, "sugarcane, maize, sorghum or pepper")->capture_default_str();
  cmd->add_option("--seed", a.seed, "random seed")->capture_default_str();
  cmd->add_option("--detail", a.detail, "mesh resolution (1: ~20k triangles, 5: >200k)")
      ->capture_default_str()->check(finiteIn(0.1, 50.0));
  cmd->add_option("-o,--output", a.output, "output .glb (or .ply); traits go to <name>.traits.json")->required();
  cmd->callback([] { runPlant(a); });
}

}  // namespace plantrec::cli
