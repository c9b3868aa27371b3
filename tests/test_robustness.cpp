// Hostile input, one case (or more) per class of the hardening issue: no crash, no hang, no
// exit 0 on garbage, no input overwritten, no output folder half old and half new, messages
// that name the file or flag.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "capture/atomic_file.hpp"
#include "capture/ply_io.hpp"
#include "capture/scan.hpp"
#include "capture/surface_model.hpp"
#include "test_support.hpp"

using namespace plantrec;
namespace fs = std::filesystem;

namespace {

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// A small simulated scan (2 views) and its two preprocessed clouds, made once for all cases.
struct Fixture {
  test::TempDir dir{"robust"};
  fs::path scan = dir / "scan", a = dir / "a.ply", b = dir / "b.ply";
  Fixture() {
    EXPECT_EQ(test::runPlantrec("simulate --views 2 --rings 0.8 -o " + q(scan)).exit_code, 0);
    EXPECT_EQ(test::runPlantrec("cloud " + q(scan) + " --frame 0 --remove-plane --max-depth 2.5 -o " + q(a)).exit_code, 0);
    EXPECT_EQ(test::runPlantrec("cloud " + q(scan) + " --frame 1 --remove-plane --max-depth 2.5 -o " + q(b)).exit_code, 0);
  }
};
Fixture& fixture() {
  static Fixture f;
  return f;
}

void expectRefused(const std::string& args, const std::string& message) {
  const auto r = test::runPlantrec(args);
  EXPECT_NE(r.exit_code, 0) << args << "\n" << r.output;
  EXPECT_LT(r.exit_code, 128) << "killed by a signal: " << args << "\n" << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
  EXPECT_EQ(r.output.find("terminate called"), std::string::npos) << r.output;
}

std::string gltfWithAccessor(const std::string& count, const std::string& byte_offset) {
  // 3 floats of buffer (one vertex) and an accessor that claims more.
  return R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":12,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAA"}],
"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":12}],
"accessors":[{"bufferView":0,"componentType":5126,"count":)" + count + R"(,"type":"VEC3","byteOffset":)" + byte_offset + R"(}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0})";
}

}  // namespace

TEST(Robustness, InvalidFlagValuesAreRefusedNamingTheFlag) {
  Fixture& f = fixture();
  for (const char* v : {"0", "-1", "nan", "inf", "100", "1e-9"})
    expectRefused("register " + q(f.a) + " " + q(f.b) + " --voxel " + v, "--voxel");
  expectRefused("register " + q(f.a) + " " + q(f.b) + " --fine-voxel nan", "--fine-voxel");
  expectRefused("register " + q(f.scan) + " --pair 1 0 --voxel 0", "--voxel");
  expectRefused("reconstruct " + q(f.scan) + " -o " + q(f.dir / "r") + " --voxel -1", "--voxel");
  expectRefused("reconstruct " + q(f.scan) + " -o " + q(f.dir / "r") + " --tsdf-voxel 0", "--tsdf-voxel");
  expectRefused("reconstruct " + q(f.scan) + " -o " + q(f.dir / "r") + " --truncation nan", "--truncation");
  expectRefused("reconstruct " + q(f.scan) + " -o " + q(f.dir / "r") + " --truncation 0.003", "twice --tsdf-voxel");
  for (const char* v : {"nan", "-1", "0.001", "1"})
    expectRefused("reconstruct " + q(f.scan) + " -o " + q(f.dir / "r") + " --decimate " + v, "--decimate");
  for (const char* v : {"nan", "-1", "inf", "1e-9"})
    expectRefused("cloud " + q(f.scan) + " --voxel " + v + " -o " + q(f.dir / "c.ply"), "--voxel");
  expectRefused("--threads 100000 info " + q(f.scan), "--threads");
  expectRefused("simulate --turntable -1 -o " + q(f.dir / "t"), "--turntable");
  expectRefused("simulate --radius nan -o " + q(f.dir / "t"), "--radius");
  expectRefused("simulate --rings 0.6,nan -o " + q(f.dir / "t"), "--rings");
  expectRefused("register " + q(f.scan) + " --pair 0 0", "two different views");
  EXPECT_FALSE(fs::exists(f.dir / "r"));
  EXPECT_FALSE(fs::exists(f.dir / "t"));
}

TEST(Robustness, NoRunWritesOverItsInputs) {
  Fixture& f = fixture();
  const std::string truth = test::runPlantrec("info " + q(f.scan)).output;
  const auto before = fs::last_write_time(f.scan / "groundtruth" / "trajectory.log");
  expectRefused("reconstruct " + q(f.scan) + " -o " + q(f.scan), "inside the input");
  expectRefused("reconstruct " + q(f.scan) + " -o " + q(f.scan / "groundtruth"), "inside the input");
  expectRefused("reconstruct " + q(f.scan) + " -o " + q(f.dir.path()), "inside the input");  // the output would hold the scan
  expectRefused("cloud " + q(f.scan) + " -o " + q(f.scan / "scan.json"), "inside the input");
  fs::create_directories(f.dir / "o");
  fs::copy_file(f.b, f.dir / "o" / "target.ply", fs::copy_options::overwrite_existing);
  expectRefused("register " + q(f.dir / "o" / "target.ply") + " " + q(f.b) + " -o " + q(f.dir / "o"), "inside the input");
  expectRefused("simulate --plant " + q(f.scan / "groundtruth" / "mesh.glb") + " -o " + q(f.scan), "inside the input");
  EXPECT_EQ(fs::last_write_time(f.scan / "groundtruth" / "trajectory.log"), before);
  EXPECT_EQ(test::runPlantrec("info " + q(f.scan)).output, truth);
}

TEST(Robustness, OutputFoldersAreReplacedWholeOrNotAtAll) {
  test::TempDir dir("robust-folder");
  const fs::path out = dir / "out";
  {
    OutputFolder o(out, "report.json");
    writeFileAtomic(o.path() / "report.json", "{}");
    writeFileAtomic(o.path() / "mesh.ply", "old mesh");
    o.commit();
  }
  {  // a run that fails before it commits: the old folder stays as it was, no staging folder left
    OutputFolder o(out, "report.json");
    writeFileAtomic(o.path() / "report.json", "{\"new\": true}");
  }
  EXPECT_EQ(readFileBytes(out / "mesh.ply"), "old mesh");
  {  // a run without a mesh: the old mesh does not survive beside the new report
    OutputFolder o(out, "report.json");
    writeFileAtomic(o.path() / "report.json", "{\"new\": true}");
    o.commit();
  }
  EXPECT_FALSE(fs::exists(out / "mesh.ply"));
  EXPECT_EQ(readFileBytes(out / "report.json"), "{\"new\": true}");
  size_t entries = 0;
  for (auto it = fs::directory_iterator(dir.path()); it != fs::directory_iterator(); ++it) ++entries;
  EXPECT_EQ(entries, 1u) << "staging folders left behind";
  // A folder that is not ours is never replaced.
  fs::create_directories(dir / "mine");
  writeFileAtomic(dir / "mine" / "thesis.tex", "years of work");
  EXPECT_THROW(OutputFolder(dir / "mine", "report.json"), std::runtime_error);
  EXPECT_EQ(readFileBytes(dir / "mine" / "thesis.tex"), "years of work");
}

TEST(Robustness, SimulatingIntoAnExistingScanLeavesNoStaleFrames) {
  test::TempDir dir("robust-sim");
  ASSERT_EQ(test::runPlantrec("simulate --views 3 --rings 0.8 -o " + q(dir / "s")).exit_code, 0);
  ASSERT_EQ(test::runPlantrec("simulate --views 2 --rings 0.8 -o " + q(dir / "s")).exit_code, 0);
  size_t frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "s" / "depth")) frames += e.is_regular_file();
  EXPECT_EQ(frames, 2u);
  EXPECT_EQ(openScan(dir / "s").frames.size(), 2u);
}

TEST(Robustness, AnInterruptedRunLeavesNeitherAHalfFolderNorTemporaries) {
  test::TempDir dir("robust-kill");
  const std::string cmd = std::string(PLANTREC_BINARY_FOR_TESTS) + " simulate --views 120 --rings 0.8 -o " + q(dir / "s") +
                          " >/dev/null 2>&1 & pid=$!; sleep 1.5; kill -TERM $pid; wait $pid; echo $?";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[64] = {0};
  ASSERT_NE(fgets(buf, sizeof buf, p), nullptr);
  pclose(p);
  const int status = std::atoi(buf);
  if (status == 0) GTEST_SKIP() << "the simulation finished before the signal";
  EXPECT_EQ(status, 128 + 15) << "ended by SIGTERM";
  EXPECT_FALSE(fs::exists(dir / "s")) << "a half-written scan";
  for (const auto& e : fs::directory_iterator(dir.path())) ADD_FAILURE() << "left behind: " << e.path();
}

TEST(Robustness, MalformedFilesAreRefusedWithTheirNameAndNeverHang) {
  test::TempDir dir("robust-files");
  // PLY: an element without properties but a huge count (was an endless loop); a count the file cannot hold.
  test::writeBytes(dir / "empty_element.ply", std::string("ply\nformat binary_little_endian 1.0\nelement junk 18446744073709551615\n"
                                              "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n" +
                                              std::string(12, '\0')));
  EXPECT_EQ(readPlyCloud(dir / "empty_element.ply").size(), 1u);
  test::writeBytes(dir / "huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4611686018427387904\n"
                                     "property float x\nproperty float y\nproperty float z\nend_header\n");
  try {
    readPlyCloud(dir / "huge.ply");
    ADD_FAILURE() << "a PLY claiming 2^62 vertices was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("huge.ply"), std::string::npos) << e.what();
  }
  // glTF: an accessor count of 2^62, an offset of 2^64 - 12, a node graph that is a DAG.
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"count.gltf", gltfWithAccessor("4611686018427387904", "0")},
                                   {"offset.gltf", gltfWithAccessor("1", "18446744073709551604")}}) {
    test::writeBytes(dir / name, text);
    try {
      loadSurfaceModel(dir / name);
      ADD_FAILURE() << name << " was read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  std::string nodes = "[";
  for (int i = 0; i < 40; ++i) nodes += "{\"children\":[" + std::to_string(i + 1) + "," + std::to_string(i + 1) + "]},";
  nodes += "{\"mesh\":0}]";
  std::string dag = gltfWithAccessor("1", "0");
  dag.replace(dag.find("\"nodes\":[{\"mesh\":0}]"), std::string("\"nodes\":[{\"mesh\":0}]").size(), "\"nodes\":" + nodes);
  test::writeBytes(dir / "dag.gltf", dag);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(loadSurfaceModel(dir / "dag.gltf"), std::runtime_error);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  // A folder where a file belongs.
  fs::create_directories(dir / "plant.glb");
  expectRefused("simulate --plant " + q(dir / "plant.glb") + " -o " + q(dir / "s"), "is a folder");
}

TEST(Robustness, ImpossibleScanMetadataIsRefusedWithTheFile) {
  Fixture& f = fixture();
  const std::string original = readFileBytes(f.scan / "scan.json");
  auto withJson = [&](const std::string& from, const std::string& to) {
    test::TempDir d("robust-meta");
    fs::copy(f.scan, d / "scan", fs::copy_options::recursive);
    std::string text = original;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    test::writeBytes(d / "scan" / "scan.json", text);
    return test::runPlantrec("info " + q(d / "scan"));
  };
  for (const auto& [from, to, message] :
       {std::tuple<std::string, std::string, std::string>{"\"fx\": 366.7", "\"fx\": 1e308", "focal length"},
        {"\"width\": 512", "\"width\": 512.9", "whole number of pixels"},
        {"\"min_depth\": 0.5", "\"min_depth\": -1", "min_depth"},
        {"\"fx\": 366.7", "\"fx\": 1e309", "scan.json"}}) {
    const auto r = withJson(from, to);
    EXPECT_NE(r.exit_code, 0) << to;
    EXPECT_NE(r.output.find(message), std::string::npos) << to << "\n" << r.output;
    EXPECT_NE(r.output.find("scan.json"), std::string::npos) << r.output;
  }
}

TEST(Robustness, EvaluateRefusesEditedOrEmptyOutputs) {
  Fixture& f = fixture();
  test::TempDir dir("robust-eval");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  fs::copy_file(f.scan / "groundtruth" / "trajectory.log", out / "trajectory.log");
  test::writeBytes(out / "report.json", "{\"unregistered_views\": [99]}");
  expectRefused("evaluate " + q(out) + " --truth " + q(f.scan / "groundtruth"), "report.json");
  test::writeBytes(out / "report.json", "{\"unregistered_views\": [");
  expectRefused("evaluate " + q(out) + " --truth " + q(f.scan / "groundtruth"), "report.json");
  test::writeBytes(out / "trajectory.log", "");
  test::writeBytes(out / "report.json", "{}");
  const auto r = test::runPlantrec("evaluate " + q(out) + " --truth " + q(out));
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("ATE 0.00"), std::string::npos) << r.output;
}

TEST(Robustness, TraitsOfNothingOrOfNoPlantAreRefusedNamingTheReason) {
  Fixture& f = fixture();
  expectRefused("traits " + q(f.dir / "missing.ply") + " -o " + q(f.dir / "t.json"), "missing.ply");
  expectRefused("traits " + q(f.a), "-o");  // a single file needs -o
  expectRefused("traits " + q(f.scan) + " -o " + q(f.dir / "t.json"), "no mesh.ply or cloud.ply");
  // A floor alone: nothing stands above the soil reference.
  PointCloud floor;
  for (float x = -0.3f; x <= 0.3f; x += 0.005f)
    for (float y = -0.3f; y <= 0.3f; y += 0.005f) floor.points.emplace_back(x, y, 0.0f);
  writePlyCloud(f.dir / "floor.ply", floor);
  expectRefused("traits " + q(f.dir / "floor.ply") + " -o " + q(f.dir / "t.json"), "no plant to measure");
  EXPECT_FALSE(fs::exists(f.dir / "t.json"));
  expectRefused("traits " + q(f.a) + " -o " + q(f.a), "");  // never over its input
}
