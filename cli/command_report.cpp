// plantrec report OUT: OUT/report.html again from the folder's files; plantrec summary: one
// table over many reconstruction folders (a batch), as CSV and HTML.
#include <iostream>

#include "capture/input_error.hpp"
#include "cli/commands.hpp"
#include "report/batch_summary.hpp"
#include "report/reconstruction_report.hpp"

namespace plantrec::cli {
namespace {

struct ReportArgs {
  std::string folder;
};

void runReport(const ReportArgs& a) {
  writeReconstructionReportHtml(a.folder);
  std::cout << "wrote " << (std::filesystem::path(a.folder) / "report.html").string() << "\n";
}

struct SummaryArgs {
  std::vector<std::string> folders;
  std::string csv, html, logs;
};

void runSummary(const SummaryArgs& a) {
  std::vector<std::filesystem::path> folders(a.folders.begin(), a.folders.end());
  BatchSummaryOptions o;
  o.logs = a.logs;
  const int models = writeBatchSummary(folders, a.csv, a.html, o);
  std::cout << "wrote " << a.csv << " and " << a.html << ": " << models << " of " << folders.size() << " scans gave a model\n";
}

}  // namespace

void addReportCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("report", "write OUT/report.html again from a reconstruction folder's files");
  static ReportArgs a;
  cmd->add_option("OUT", a.folder, "the output folder of plantrec reconstruct")->required()->check(CLI::ExistingDirectory);
  cmd->callback([] { runReport(a); });
}

void addSummaryCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("summary",
                                 "one table over many reconstruction folders (a batch): a row per folder, as CSV and HTML; "
                                 "a folder that is missing or has no complete.json is a failed run");
  static SummaryArgs a;
  cmd->add_option("FOLDERS", a.folders, "reconstruction folders (rows are named by their path relative to the HTML's folder)")->required();
  cmd->add_option("--csv", a.csv, "the CSV to write")->required();
  cmd->add_option("--html", a.html, "the HTML page to write (links to each folder's report.html)")->required();
  cmd->add_option("--logs", a.logs, "the folder of the runs' logs, <name>.log: a failed run's error is taken from it");
  cmd->callback([] { runSummary(a); });
}

}  // namespace plantrec::cli
