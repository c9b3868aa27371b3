#include "report/batch_summary.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "capture/atomic_file.hpp"
#include "report/html_text.hpp"
#include "report/report_json.hpp"

namespace plantrec {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

struct Row {
  std::string name;
  RunOutcome outcome = RunOutcome::Failed;
  std::string why;         // a failed run's error, from its log
  json report, traits;     // null when absent
  bool picture = false;    // the folder has model.png
};

// The last line the run printed as its error ("plantrec: error: ..."), or a note that there is none.
std::string errorFromLog(const fs::path& log) {
  std::ifstream in(log);
  if (!in) return "no output folder and no log (" + log.string() + ")";
  std::string line, last, any;
  while (std::getline(in, line)) {
    if (line.rfind("plantrec: ", 0) == 0) last = line.substr(10);
    if (!line.empty()) any = line;
  }
  return !last.empty() ? last : !any.empty() ? any : "the log is empty";
}

Row readRow(const fs::path& folder, const fs::path& page_dir, const BatchSummaryOptions& o) {
  Row row;
  row.name = fs::relative(fs::absolute(folder), fs::absolute(page_dir)).generic_string();
  const fs::path marker = folder / "complete.json";
  if (!fs::exists(marker)) {
    row.why = errorFromLog(o.logs / (row.name + ".log"));
    return row;
  }
  try {
    const json m = readJsonFile(marker);
    row.outcome = m.value("status", "") == runOutcomeName(RunOutcome::Model) ? RunOutcome::Model : RunOutcome::NoModel;
    row.why = m.value("reason", "");
    row.report = readJsonFile(folder / "report.json");
    if (!row.report.is_object() || !row.report.contains("views") || !row.report["views"].is_number())
      throw std::runtime_error((folder / "report.json").string() + ": not the report of a reconstruction");
    if (fs::exists(folder / "traits.json")) row.traits = readJsonFile(folder / "traits.json");
    row.picture = fs::exists(folder / "model.png");
  } catch (const std::exception& e) {
    row.outcome = RunOutcome::Failed;
    row.why = e.what();
  }
  return row;
}

struct Column {
  const char* header;  // the CSV's
  const char* label;   // the page's
  int decimals;
  double (*value)(const Row&);
};

const Column kColumns[] = {
    {"views", "views", 0, [](const Row& r) { return numberAt(r.report, {"views"}); }},
    {"registered_views", "registered", 0, [](const Row& r) { return r.report.is_object() ? double(registeredViewCount(r.report)) : NAN; }},
    {"green_share", "plant-green share", 2, [](const Row& r) { return numberAt(r.report, {"green_share"}); }},
    {"neighbour_angle_deg", "neighbours, &deg; apart", 0, [](const Row& r) { return numberAt(r.report, {"neighbours", "angle_deg"}); }},
    {"ate_mm", "ATE, mm", 2, [](const Row& r) { return numberAt(r.report, {"evaluation", "trajectory", "ate_rmse_mm"}); }},
    {"worst_view_deg", "worst view, &deg;", 3, [](const Row& r) { return numberAt(r.report, {"evaluation", "trajectory", "max_rotation_error_deg"}); }},
    {"worst_view_mm", "worst view, mm", 2, [](const Row& r) { return numberAt(r.report, {"evaluation", "trajectory", "max_translation_error_mm"}); }},
    {"mesh_f5", "mesh F@5mm", 3, [](const Row& r) { return numberAt(r.report, {"evaluation", "mesh", "tau_5mm", "f_score"}); }},
    {"ceiling_mesh_f5", "ceiling F@5mm", 3, [](const Row& r) { return numberAt(r.report, {"evaluation", "ceiling_mesh", "tau_5mm", "f_score"}); }},
    {"height_m", "height, m", 3, [](const Row& r) { return numberAt(r.traits, {"height_m"}); }},
    {"height_top10_m", "top 10 %, m", 3, [](const Row& r) { return numberAt(r.traits, {"height_top10_m"}); }},
    {"stem_diameter_m", "stem &empty;, m", 4, [](const Row& r) { return numberAt(r.traits, {"stem_diameter_m"}); }},
    {"leaf_count", "leaves", 0, [](const Row& r) { return numberAt(r.traits, {"leaf_count"}); }},
    {"leaf_area_m2", "leaf area, m&sup2;", 4, [](const Row& r) { return numberAt(r.traits, {"leaf_area_m2"}); }},
    {"projected_area_m2", "projected, m&sup2;", 4, [](const Row& r) { return numberAt(r.traits, {"projected_area_m2"}); }},
    {"convex_hull_volume_m3", "hull, m&sup3;", 5, [](const Row& r) { return numberAt(r.traits, {"convex_hull_volume_m3"}); }},
    {"seconds", "time, s", 1, [](const Row& r) {
       double s = r.report.is_object() ? 0 : NAN;
       const json times = r.report.is_object() ? r.report.value("times", json::object()) : json::object();
       for (const auto& [stage, v] : times.items()) s += v.is_number() ? v.get<double>() : 0;
       return s;
     }},
};

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csvNumber(double v, int decimals) { return std::isfinite(v) ? html::number(v, decimals) : ""; }

std::string summaryCsv(const std::vector<Row>& rows) {
  std::ostringstream s;
  s << "scan,outcome";
  for (const auto& c : kColumns) s << "," << c.header;
  s << ",why\n";
  for (const auto& r : rows) {
    s << csvField(r.name) << "," << runOutcomeName(r.outcome);
    for (const auto& c : kColumns) s << "," << csvNumber(c.value(r), c.decimals);
    s << "," << csvField(r.why) << "\n";
  }
  return s.str();
}

std::string summaryHtml(const std::vector<Row>& rows, int models) {
  std::ostringstream s;
  s << html::pageStart("plantrec: batch summary") << "<h1>Batch summary</h1>\n<p><b data-key=\"models\">" << models << "</b> of <b data-key=\"scans\">"
    << rows.size() << "</b> scans gave a model.</p>\n<div style=\"overflow-x:auto\">\n<table id=\"summary\">\n"
    << "<tr><th class=\"text\">scan</th><th>model</th><th class=\"text\">outcome</th>";
  for (const auto& c : kColumns) s << "<th>" << c.label << "</th>";
  s << "<th class=\"text\">why</th></tr>\n";
  for (const auto& r : rows) {
    const bool has_report = r.outcome != RunOutcome::Failed;
    s << "<tr><td class=\"text\">" << (has_report ? "<a href=\"" + html::escape(r.name) + "/report.html\">" : "") << html::escape(r.name)
      << (has_report ? "</a>" : "") << "</td><td>"
      << (r.picture ? "<img alt=\"\" width=\"96\" height=\"96\" src=\"" + html::escape(r.name) + "/model.png\">" : "")
      << "</td><td class=\"text " << (r.outcome == RunOutcome::Model ? "good" : "bad") << "\">"
      << runOutcomeName(r.outcome) << "</td>";
    for (const auto& c : kColumns) s << "<td>" << (std::isfinite(c.value(r)) ? html::number(c.value(r), c.decimals) : "") << "</td>";
    s << "<td class=\"text\">" << html::escape(r.why) << "</td></tr>\n";
  }
  s << "</table>\n</div>\n" << html::kPageEnd;
  return s.str();
}

}  // namespace

const char* runOutcomeName(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::Model: return "model";
    case RunOutcome::NoModel: return "no_model";
    case RunOutcome::Failed: return "failed";
  }
  return "failed";
}

int writeBatchSummary(const std::vector<fs::path>& folders, const fs::path& csv, const fs::path& html_path, const BatchSummaryOptions& o) {
  std::vector<Row> rows;
  int models = 0;
  const fs::path page_dir = html_path.has_parent_path() ? html_path.parent_path() : fs::path(".");
  for (const auto& f : folders) {
    rows.push_back(readRow(f, page_dir, o));
    models += rows.back().outcome == RunOutcome::Model;
  }
  writeFileAtomic(csv, summaryCsv(rows));
  writeFileAtomic(html_path, summaryHtml(rows, models));
  return models;
}

}  // namespace plantrec
