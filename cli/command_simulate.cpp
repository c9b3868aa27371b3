// plantrec simulate: a simulated Kinect v2 recording of a plant, in the native scan layout.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "capture/atomic_file.hpp"
#include "cli/commands.hpp"
#include "sim/plant_generator.hpp"
#include "sim/scan_simulation.hpp"

namespace plantrec::cli {
namespace {

struct SimulateArgs {
  std::string plant, species = "sugarcane", sensor, scene = "floor", output, rings = "0.6,1.2";
  // Defaults from the library: one source of truth.
  uint64_t seed = ScanSimulationOptions{}.seed, plant_seed = 1;
  int views = OrbitPlan{}.views_per_ring, turntable = 0;
  double radius = OrbitPlan{}.radius, look_at = OrbitPlan{}.look_at.z(), camera_height = TurntablePlan{}.height,
         jitter_position = OrbitPlan{}.jitter_position, jitter_aim = OrbitPlan{}.jitter_aim_deg;
  double noise_scale = -1, multipath = -1;
  std::string ambient, up, units;
  bool registered = false, known_poses = false, no_mixed = false;
};

void runSimulate(const SimulateArgs& a) {
  if (!a.plant.empty()) refuseOutputOverInput(a.output, a.plant);
  if (!a.sensor.empty()) refuseOutputOverInput(a.output, a.sensor);
  OutputFolder out(a.output, "scan.json");
  SurfaceModel plant;
  std::optional<PlantTraits> traits;
  if (!a.plant.empty()) {
    plant = loadSurfaceModel(a.plant);
    const std::string ext = std::filesystem::path(a.plant).extension().string();
    const bool gltf = ext == ".glb" || ext == ".gltf" || ext == ".GLB" || ext == ".GLTF";
    if (gltf && (!a.up.empty() || !a.units.empty()))
      throw CLI::ValidationError("--up/--units", "glTF files are +Y up and in metres by their specification: give these for PLY/OBJ only");
    if (!a.up.empty() || !a.units.empty()) transformModel(plant, toMetresZUp(a.up.empty() ? "z" : a.up, a.units.empty() ? "m" : a.units));
  } else {
    GeneratedPlant g = generatePlant(plantSpecies(a.species), a.plant_seed);
    plant = std::move(g.model);
    traits = g.traits;
  }
  ScanSimulationOptions o;
  if (!a.sensor.empty()) o.sensor = readSensorPreset(a.sensor);
  if (!a.ambient.empty()) o.sensor.setAmbientPreset(a.ambient);
  if (a.noise_scale >= 0) o.sensor.noise_scale = a.noise_scale;
  if (a.multipath >= 0) o.sensor.multipath_bias = a.multipath;
  if (a.no_mixed) o.sensor.mixed_pixels = false;
  o.surroundings = surroundingsFromName(a.scene);
  o.seed = a.seed;
  o.registered_color = a.registered;
  o.write_known_poses = a.known_poses;
  if (a.turntable > 0) {
    TurntablePlan t;
    t.steps = a.turntable;
    t.radius = a.radius;
    t.height = a.camera_height;
    t.look_at.z() = a.look_at;
    o.turntable = t;
  } else {
    OrbitPlan p;
    p.views_per_ring = a.views;
    p.ring_heights = parseNumberList(a.rings, 0, "--rings");
    p.radius = a.radius;
    p.look_at.z() = a.look_at;
    p.jitter_position = a.jitter_position;
    p.jitter_aim_deg = a.jitter_aim;
    o.orbit = p;
  }
  const auto start = std::chrono::steady_clock::now();
  const bool terminal = isatty(fileno(stderr));
  o.progress = [&](int done, int total) {
    if (quiet()) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (terminal) std::fprintf(stderr, "\r  rendering frame %d/%d (%.1f s)", done, total, s);
    else if (done == total || done % 10 == 0) std::fprintf(stderr, "  rendering frame %d/%d (%.1f s)\n", done, total, s);
    if (terminal && done == total) std::fprintf(stderr, "\n");
  };
  const Scan scan = simulateScan(plant, traits ? &*traits : nullptr, o, out.path());
  out.commit();
  std::cout << "wrote " << a.output << ": " << scan.frames.size() << " frames (" << (a.turntable > 0 ? "turntable" : "orbit")
            << ", scene " << a.scene << ", seed " << a.seed << "), ground truth in " << a.output << "/groundtruth\n";
}

}  // namespace

void addSimulateCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate", "simulate a Kinect v2 scan of a plant (native scan folder + ground truth)");
  static SimulateArgs a;
  cmd->add_option("--plant", a.plant, "plant mesh (.glb, .gltf, .ply, .obj); default: generate one");
  cmd->add_option("--up", a.up, "--plant PLY/OBJ: the file's up axis (x, y, z, -x, -y, -z; default z)")
      ->check(CLI::IsMember({"x", "y", "z", "-x", "-y", "-z"}));
  cmd->add_option("--units", a.units, "--plant PLY/OBJ: the file's length unit (m, cm, mm; default m)")
      ->check(CLI::IsMember({"m", "cm", "mm"}));
  cmd->add_option("--species", a.species, "species to generate when no --plant is given")->capture_default_str();
  cmd->add_option("--plant-seed", a.plant_seed, "seed of the generated plant")->capture_default_str();
  cmd->add_option("--sensor", a.sensor, "sensor preset JSON (default: built-in Kinect v2, see assets/sensors)");
  cmd->add_option("--views", a.views, "orbit: views per ring")->capture_default_str()->check(CLI::Range(1, 1000));
  cmd->add_option("--rings", a.rings, "orbit: camera heights of the rings, m, comma-separated")->capture_default_str();
  cmd->add_option("--radius", a.radius, "camera distance from the plant axis, m")->capture_default_str()->check(finiteIn(0.2, 10));
  cmd->add_option("--look-at", a.look_at, "height of the point the camera aims at, m")->capture_default_str()->check(finiteIn(-5, 5));
  cmd->add_option("--turntable", a.turntable, "turntable scan with this many steps per turn (camera fixed)")->check(CLI::Range(1, 3600));
  cmd->add_option("--camera-height", a.camera_height, "turntable: camera height, m")->capture_default_str()->check(finiteIn(-5, 5));
  cmd->add_option("--jitter-position", a.jitter_position, "hand-held: sigma of the camera position, m")->check(finiteIn(0, 0.5));
  cmd->add_option("--jitter-aim", a.jitter_aim, "hand-held: sigma of the aim, degrees")->check(finiteIn(0, 30));
  cmd->add_option("--scene", a.scene, "surroundings: none, floor, room, clutter, greenhouse")->capture_default_str()->check(CLI::IsMember({"none", "floor", "room", "clutter", "greenhouse"}));
  cmd->add_option("--ambient", a.ambient, "ambient light: indoor (the default) or daylight (greenhouse; overrides the preset's)")
      ->check(CLI::IsMember({"indoor", "daylight"}));
  cmd->add_option("--noise-scale", a.noise_scale, "multiply the axial noise (1 = Kinect v2)")->check(finiteIn(0, 100));
  cmd->add_option("--multipath", a.multipath, "multipath bias at full exposure, m (0 = off)")->check(finiteIn(0, 0.5));
  cmd->add_flag("--no-flying-pixels", a.no_mixed, "one ray per pixel: no mixed pixels at edges");
  cmd->add_flag("--registered-color", a.registered, "write colour registered to the depth image (512x424)");
  cmd->add_flag("--known-poses", a.known_poses, "write poses.txt (camera-to-plant poses a turntable or tracker knows)");
  cmd->add_option("--seed", a.seed, "seed of the sensor noise and view jitter")->capture_default_str();
  cmd->add_option("-o,--output", a.output, "output scan folder")->required();
  cmd->callback([] { runSimulate(a); });
}

}  // namespace plantrec::cli
