#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "capture/view_preprocessing.hpp"
#include "cli/commands.hpp"

namespace plantrec::cli {

namespace {
std::optional<double> parseFinite(const std::string& text) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v)) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string rangeText(double lo, double hi) {
  std::ostringstream ss;
  ss << "[" << lo << ", " << hi << "]";
  return ss.str();
}
}  // namespace

CLI::Validator finiteIn(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        const auto v = parseFinite(text);
        if (!v || *v < lo || *v > hi) return "'" + text + "' is not a finite number in " + rangeText(lo, hi);
        return "";
      },
      "in " + rangeText(lo, hi));
}

CLI::Validator zeroOrFiniteIn(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        const auto v = parseFinite(text);
        if (!v || (*v != 0 && (*v < lo || *v > hi)))
          return "'" + text + "' is neither 0 nor a finite number in " + rangeText(lo, hi);
        return "";
      },
      "0 or in " + rangeText(lo, hi));
}

std::string depthSmoothingHelp(const std::string& what_else) {
  const long mm = std::lround(1000 * ViewPreprocessingOptions{}.depth_smoothing_min_noise);
  return "edge-preserving smoothing of frames noisier than " + std::to_string(mm) + " mm" + what_else;
}

std::vector<double> parseNumberList(const std::string& text, size_t n, const std::string& flag) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size() || !std::isfinite(out.back())) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw CLI::ValidationError(flag, "'" + item + "' is not a finite number");
    }
  }
  if (n && out.size() != n)
    throw CLI::ValidationError(flag, "expected " + std::to_string(n) + " comma-separated numbers, got " +
                                         std::to_string(out.size()));
  return out;
}

void ScanArgument::addTo(CLI::App* cmd) {
  cmd->add_option("SCAN", folder, "scan folder (native, Open3D/Redwood or TUM layout)")->required();
  cmd->add_option("--intrinsics", intrinsics, "fx,fy,cx,cy,width,height for TUM folders without camera_intrinsic.json");
  addRangeOffsetOption(cmd, range_offset_mm);
}

void addRangeOffsetOption(CLI::App* cmd, double& range_offset_mm) {
  cmd->add_option("--range-offset", range_offset_mm,
                  "mm added along each depth pixel's ray: the camera's calibrated range offset (replaces scan.json's "
                  "depth.range_offset). A Kinect v2 in daylight reads a plant 2-3 mm too far; calibrate yours (docs/sensor-model.md)")
      ->check(finiteIn(-50, 50));
}

namespace {
// Whether `inner` is `outer` or below it (paths made absolute and normal first).
bool within(const std::filesystem::path& inner, const std::filesystem::path& outer) {
  const auto a = std::filesystem::weakly_canonical(std::filesystem::absolute(inner));
  const auto b = std::filesystem::weakly_canonical(std::filesystem::absolute(outer));
  auto i = a.begin();
  for (auto j = b.begin(); j != b.end(); ++j, ++i) {
    if (j->empty()) continue;  // a trailing separator
    if (i == a.end() || *i != *j) return false;
  }
  return true;
}
}  // namespace

namespace {
std::vector<std::string> g_command_line;
}  // namespace

namespace {
bool g_quiet = false;
}  // namespace

void setQuiet() { g_quiet = true; }
bool quiet() { return g_quiet; }

const std::vector<std::string>& commandLine() { return g_command_line; }
void setCommandLine(int argc, char** argv) { g_command_line.assign(argv, argv + argc); }

void refuseOutputOverInput(const std::string& output, const std::string& input) {
  if (within(output, input) || within(input, output))
    throw InputError("output " + output + " would overwrite or lie inside the input " + input +
                             ": choose an output outside it");
}

Scan ScanArgument::open() const {
  ScanOpenOptions o;
  if (!intrinsics.empty()) {
    const auto v = parseNumberList(intrinsics, 6, "--intrinsics");
    CameraIntrinsics K;
    K.fx = v[0], K.fy = v[1], K.cx = v[2], K.cy = v[3], K.width = int(v[4]), K.height = int(v[5]);
    o.intrinsics = K;
  }
  if (!std::isnan(range_offset_mm)) o.range_offset = range_offset_mm / 1000;
  return openScan(folder, o);
}

}  // namespace plantrec::cli
