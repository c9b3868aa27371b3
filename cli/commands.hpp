// Sub-commands of `plantrec`. Each file registers one command; no algorithm lives in cli/.
#pragma once

#include <CLI/CLI.hpp>
#include <limits>
#include <string>
#include <vector>

#include "capture/scan.hpp"
#include "cli/exit_codes.hpp"
#include "sim/plant_traits.hpp"
#include "traits/plant_measurement.hpp"

namespace plantrec::cli {

void addInfoCommand(CLI::App& app);
void addCloudCommand(CLI::App& app);
void addPlantCommand(CLI::App& app);
void addSimulateCommand(CLI::App& app);
void addRegisterCommand(CLI::App& app);
void addReconstructCommand(CLI::App& app);
void addStatsCommand(CLI::App& app);
void addInitScanCommand(CLI::App& app);
void addTraitsCommand(CLI::App& app);
void addReportCommand(CLI::App& app);
void addSummaryCommand(CLI::App& app);

// --quiet (set by main): no progress, no summaries.
void setQuiet();
bool quiet();

// The measured traits, for people.
void printTraits(const PlantMeasurement& measured);
// The measured traits against a simulated plant's (plantrec traits --truth, reconstruct).
void printTraitErrors(const PlantMeasurement& measured, const PlantTraits& truth);

// The command line of this run (set by main), for the reports that record it.
const std::vector<std::string>& commandLine();
void setCommandLine(int argc, char** argv);
constexpr const char* kVersion = "0.1.0";

// Throws std::runtime_error naming both when `output` is `input`, lies inside it, or contains
// it: no run writes over what it reads.
void refuseOutputOverInput(const std::string& output, const std::string& input);

// CLI11 checks for numeric flags (CLI::Range lets NaN through): a finite number in [lo, hi];
// or 0 (a switch-off value) or a finite number in [lo, hi]. The error names the range.
CLI::Validator finiteIn(double lo, double hi);
CLI::Validator zeroOrFiniteIn(double lo, double hi);

// Sane bounds shared by several commands' flags, metres.
struct FlagBounds {
  static constexpr double kMinVoxel = 0.0005, kMaxVoxel = 0.1;   // registration and TSDF grids
  static constexpr double kMaxDepth = 20;                        // beyond any ToF camera's range
};

// The --depth-smoothing flag's help (cloud, reconstruct): which frames it smooths, from the
// preprocessing's threshold, and `what_else` after it.
std::string depthSmoothingHelp(const std::string& what_else);

// Parses "a,b,c" into exactly n finite numbers; throws CLI::ValidationError naming the flag.
std::vector<double> parseNumberList(const std::string& text, size_t n, const std::string& flag);

// Adds --intrinsics (for TUM folders, which carry none) and --range-offset, and opens the scan with them.
struct ScanArgument {
  std::string folder;
  std::string intrinsics;  // "fx,fy,cx,cy,width,height"
  double range_offset_mm = std::numeric_limits<double>::quiet_NaN();  // NaN: the folder's (scan.json)
  void addTo(CLI::App* cmd);
  Scan open() const;
};
// --range-offset MM (Scan::range_offset), for commands that open a scan their own way.
void addRangeOffsetOption(CLI::App* cmd, double& range_offset_mm);

}  // namespace plantrec::cli
