// The summary of a batch: one row per reconstruction folder (a plant on a date) — whether it
// finished, how its registration went, the model's figures and the traits — as CSV for scripts
// and HTML for people (with a link to each folder's report.html).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace plantrec {

// What a reconstruction folder says of its run (complete.json, written last by reconstruct).
enum class RunOutcome { Model, NoModel, Failed };

struct BatchSummaryOptions {
  std::filesystem::path logs;  // each scan's log, <logs>/<name>.log: a failed run's error comes from it
};

// `folders` are reconstruction folders (existing or not: a run that failed leaves none); each
// row is named by its folder's path relative to the HTML page's folder. Writes both files
// atomically. Returns how many folders held a model.
int writeBatchSummary(const std::vector<std::filesystem::path>& folders, const std::filesystem::path& csv,
                      const std::filesystem::path& html, const BatchSummaryOptions& o = {});

const char* runOutcomeName(RunOutcome outcome);  // "model", "no_model", "failed"

}  // namespace plantrec
