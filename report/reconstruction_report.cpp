#include "report/reconstruction_report.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "capture/atomic_file.hpp"
#include "capture/input_error.hpp"
#include "capture/ply_io.hpp"
#include "capture/trajectory.hpp"
#include "report/camera_plot.hpp"
#include "report/html_text.hpp"
#include "report/model_pictures.hpp"
#include "report/report_json.hpp"

namespace plantrec {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr double kFlagRotationDeg = 1.0, kFlagTranslationMm = 5.0;  // the real-capture issue's "view off" bounds

struct ReportSources {
  json report, traits, truth_traits;  // null when absent
  std::vector<Eigen::Isometry3d> T_world_cam;
  const TriangleMesh* given = nullptr;      // the caller's mesh, or
  std::optional<TriangleMesh> read;          // the folder's mesh.ply
  const TriangleMesh* mesh() const { return given ? given : read ? &*read : nullptr; }
};

ReportSources readSources(const fs::path& folder, const TriangleMesh* mesh) {
  ReportSources s;
  s.report = readJsonFile(folder / "report.json");
  if (!s.report.is_object() || !s.report.contains("views"))
    throw InputError((folder / "report.json").string() + ": not the report of a reconstruction (no \"views\")");
  if (fs::exists(folder / "traits.json")) s.traits = readJsonFile(folder / "traits.json");
  const fs::path truth = fs::path(s.report.value("scan", "")) / "groundtruth" / "traits.json";
  if (!s.report.value("scan", "").empty() && fs::exists(truth)) s.truth_traits = readJsonFile(truth);
  if (fs::exists(folder / "trajectory.log")) s.T_world_cam = readRedwoodLog(folder / "trajectory.log");
  s.given = mesh;
  if (!mesh && fs::exists(folder / "mesh.ply")) s.read = readPlyMesh(folder / "mesh.ply");
  return s;
}

std::string headline(const json& r) {
  const int views = r.value("views", 0);
  const int registered = registeredViewCount(r);
  std::ostringstream s;
  s << "<h1>Reconstruction of " << html::escape(r.value("scan", "?")) << "</h1>\n<p>"
    << "<b data-key=\"registered_views\">" << registered << "</b> of <b data-key=\"views\">" << views << "</b> views registered ("
    << html::escape(r.value("layout", "")) << (r.value("turntable_detected", false) ? ", turntable" : "") << "); model: "
    << "<span data-key=\"cloud_points\">" << r.value("cloud_points", 0) << "</span> cloud points, "
    << "<span data-key=\"mesh_triangles\">" << r.value("mesh_triangles", 0) << "</span> mesh triangles";
  if (r.contains("green_share") && r["green_share"].is_number())
    s << ", <span data-key=\"green_share\">" << html::number(100 * r["green_share"].get<double>(), 0) << "</span> % of its points plant-green";
  s << ". Frame: "
    << html::escape(member(r, "frame").value("description", "")) << ".</p>\n";
  for (const auto& w : r.value("warnings", json::array())) s << "<p class=\"warn\">warning: " << html::escape(w.get<std::string>()) << "</p>\n";
  for (const auto& a : r.value("advice", json::array())) s << "<p>advice: " << html::escape(a.get<std::string>()) << "</p>\n";
  return s.str();
}

std::string picturesSection(const std::vector<ModelPicture>& pictures) {
  std::ostringstream s;
  s << "<h2>The fused model</h2>\n";
  if (pictures.empty()) return s.str() + "<p>No mesh was fused: nothing to picture.</p>\n";
  for (const auto& p : pictures)
    s << "<figure><img alt=\"the model " << html::escape(p.view) << "\" width=\"420\" height=\"420\" src=\"data:image/png;base64,"
      << html::base64(p.png) << "\"><figcaption>" << html::escape(p.view) << "</figcaption></figure>\n";
  s << "<p>Orthographic, all at one scale: each picture spans " << html::number(100 * pictures[0].metres_across, 1) << " cm.</p>\n";
  return s.str();
}

std::vector<bool> registeredViews(const json& r) {
  std::vector<bool> ok(size_t(std::max(0, r.value("views", 0))), true);
  for (const auto& v : r.value("unregistered_views", json::array()))
    if (v.is_number_integer() && v.get<int>() >= 0 && size_t(v.get<int>()) < ok.size()) ok[size_t(v.get<int>())] = false;
  return ok;
}

std::string cameraSection(const ReportSources& src) {
  CameraPlot plot;
  plot.T_world_cam = src.T_world_cam;
  plot.registered = registeredViews(src.report);
  for (const auto& e : src.report.value("edges", json::array()))
    plot.edges.push_back({e.value("source", -1), e.value("target", -1), e.value("kept", false) ? EdgeFate::Kept : EdgeFate::RejectedByPoseGraph});
  for (const auto& e : src.report.value("rejected_pairs", json::array()))
    plot.edges.push_back({e.value("source", -1), e.value("target", -1), EdgeFate::RejectedBeforeIt});
  if (src.mesh() && !src.mesh()->triangles.empty()) {
    const auto b = src.mesh()->bounds();
    plot.model_footprint = Eigen::AlignedBox2d(b.min().head<2>().cast<double>(), b.max().head<2>().cast<double>());
  }
  return "<h2>Cameras and pose-graph edges, from above</h2>\n" + cameraPlotSvg(plot) +
         "\n<p>Blue: a registered view, red: not registered (its pose is a guess). Edges: <span class=\"good\">solid green</span> "
         "kept by the pose graph, <span class=\"bad\">dashed red</span> switched off by it, grey dotted: a pair rejected before it.</p>\n";
}

// Why each view is out of the model, from the report's lists.
std::vector<std::string> viewReasons(const json& r) {
  std::vector<std::string> why(size_t(std::max(0, r.value("views", 0))));
  auto put = [&](int v, const std::string& text) {
    if (v >= 0 && size_t(v) < why.size() && why[size_t(v)].empty()) why[size_t(v)] = text;
  };
  for (const auto& d : r.value("left_out_after_pose_graph", json::array()))
    put(d.value("view", -1), "left out after the pose graph: the views overlapping it saw through it (" +
                                 html::number(100 * d.value("free_space_violation", 0.0), 0) + " % free-space violation)");
  for (const auto& d : r.value("dropped_views", json::array())) put(d.value("view", -1), d.value("reason", ""));
  return why;
}

std::string viewTable(const json& r) {
  const auto ok = registeredViews(r);
  const auto why = viewReasons(r);
  std::vector<std::optional<std::pair<double, double>>> error(ok.size());
  const json per = member(member(r, "evaluation"), "trajectory").value("per_view", json::array());
  for (size_t k = 0, next = 0; k < per.size(); ++k) {
    while (next < ok.size() && !ok[next]) ++next;  // reports without "view" list the registered views in order
    const size_t v = per[k].contains("view") ? size_t(per[k]["view"].get<int>()) : next++;
    if (v < error.size()) error[v] = std::make_pair(per[k].value("rotation_deg", NAN), per[k].value("translation_mm", NAN));
  }
  std::ostringstream s;
  s << "<h2>Views</h2>\n<table id=\"views\">\n<tr><th>view</th><th class=\"text\">registered</th>"
    << (per.empty() ? "" : "<th>rotation error, &deg;</th><th>translation error, mm</th>") << "<th class=\"text\">why not</th></tr>\n";
  for (size_t v = 0; v < ok.size(); ++v) {
    s << "<tr><td>" << v << "</td><td class=\"text " << (ok[v] ? "good\">yes" : "bad\">no") << "</td>";
    if (!per.empty()) {
      const bool off = error[v] && (error[v]->first > kFlagRotationDeg || error[v]->second > kFlagTranslationMm);
      s << "<td" << (off ? " class=\"bad\"" : "") << ">" << (error[v] ? html::number(error[v]->first, 3) : "") << "</td><td"
        << (off ? " class=\"bad\"" : "") << ">" << (error[v] ? html::number(error[v]->second, 2) : "") << "</td>";
    }
    s << "<td class=\"text\">" << html::escape(why[v]) << "</td></tr>\n";
  }
  return s.str() + "</table>\n";
}

std::string edgeTable(const json& r) {
  std::ostringstream s;
  s << "<details><summary>Pairwise registrations (" << r.value("edges", json::array()).size() << " in the pose graph, "
    << r.value("rejected_pairs", json::array()).size() << " rejected before it)</summary>\n<table>\n"
    << "<tr><th>source</th><th>target</th><th class=\"text\">kind</th><th class=\"text\">verdict</th><th class=\"text\">pose graph</th>"
       "<th>inliers</th><th>RMSE, mm</th><th>overlap</th><th>free-space violation</th><th class=\"text\">reason</th></tr>\n";
  auto rows = [&](const json& edges, bool in_graph) {
    for (const auto& e : edges)
      s << "<tr><td>" << e.value("source", -1) << "</td><td>" << e.value("target", -1) << "</td><td class=\"text\">"
        << (e.value("loop_closure", false) ? "loop closure" : "odometry") << "</td><td class=\"text\">" << html::escape(e.value("verdict", ""))
        << "</td><td class=\"text\">" << (in_graph ? (e.value("kept", false) ? "kept" : "switched off") : "rejected before")
        << "</td><td>" << html::number(e.value("inlier_ratio", NAN), 2) << "</td><td>" << html::number(e.value("inlier_rmse_mm", NAN), 2)
        << "</td><td>" << html::number(e.value("overlap", NAN), 2) << "</td><td>" << html::number(e.value("free_space_violation", NAN), 3)
        << "</td><td class=\"text\">" << html::escape(e.value("reason", "")) << "</td></tr>\n";
  };
  rows(r.value("edges", json::array()), true);
  rows(r.value("rejected_pairs", json::array()), false);
  return s.str() + "</table>\n</details>\n";
}


std::string modelRow(const char* name, const json& m, const json& ceiling) {
  auto f = [](const json& x) { return x.is_object() && x.contains("tau_5mm") ? x["tau_5mm"].value("f_score", NAN) : NAN; };
  auto chamfer = [](const json& x) { return x.is_object() ? x.value("chamfer_mm", NAN) : NAN; };
  return std::string("<tr><td class=\"text\">") + name + "</td><td data-key=\"" + name + "_f5\">" + html::number(f(m), 3) + "</td><td>" +
         html::number(f(ceiling), 3) + "</td><td>" + html::number(chamfer(m), 2) + "</td><td>" + html::number(chamfer(ceiling), 2) +
         "</td></tr>\n";
}

std::string evaluationSection(const json& r) {
  if (!r.contains("evaluation")) return "<h2>Against ground truth</h2>\n<p>The scan has no ground truth.</p>\n";
  const json& e = member(r, "evaluation");
  const json& t = member(e, "trajectory");
  std::ostringstream s;
  s << "<h2>Against ground truth</h2>\n<p>Trajectory: ATE <b data-key=\"ate_rmse_mm\">" << html::number(t.value("ate_rmse_mm", NAN), 2)
    << "</b> mm over the registered views; worst view " << html::number(t.value("max_rotation_error_deg", NAN), 3) << "&deg; / "
    << html::number(t.value("max_translation_error_mm", NAN), 2) << " mm";
  if (t.contains("max_surface_displacement_mm"))
    s << "; it moves the true surface by " << html::number(t.value("max_surface_displacement_mm", NAN), 2) << " mm (RMS)";
  s << ".</p>\n";
  if (!e.contains("mesh") && !e.contains("cloud")) return s.str() + "<p>No true surface: the trajectory only.</p>\n";
  s << "<table><tr><th class=\"text\">model</th><th>F@5mm</th><th>ceiling F@5mm</th><th>Chamfer, mm</th><th>ceiling Chamfer, mm</th></tr>\n"
    << modelRow("mesh", e.value("mesh", json()), e.value("ceiling_mesh", json()))
    << modelRow("cloud", e.value("cloud", json()), e.value("ceiling_cloud", json())) << "</table>\n"
    << "<p>The ceiling is the same fusion on the true poses: what the sensor allows.</p>\n";
  return s.str();
}

std::string traitRow(const char* name, const char* key, double value, double scale, int decimals, double truth = NAN) {
  return std::string("<tr><td class=\"text\">") + name + "</td><td data-key=\"" + key + "\">" + html::number(value * scale, decimals) +
         "</td><td>" + html::number(truth * scale, decimals) + "</td></tr>\n";
}

std::string leafTable(const json& leaves) {
  std::ostringstream s;
  s << "<table><tr><th>leaf</th><th>length, cm</th><th>max width, cm</th><th>area, cm&sup2;</th><th>inclination, &deg;</th>"
       "<th>azimuth, &deg;</th><th>insertion height, cm</th></tr>\n";
  int i = 0;
  for (const auto& l : leaves)
    s << "<tr><td>" << i++ << "</td><td>" << html::number(100 * numberAt(l, {"length_m"}), 1) << "</td><td>"
      << html::number(100 * numberAt(l, {"max_width_m"}), 1) << "</td><td>" << html::number(1e4 * numberAt(l, {"area_m2"}), 1) << "</td><td>"
      << html::number(numberAt(l, {"inclination_deg"}), 0) << "</td><td>" << html::number(numberAt(l, {"azimuth_deg"}), 0) << "</td><td>"
      << html::number(100 * numberAt(l, {"insertion_height_m"}), 1) << "</td></tr>\n";
  return s.str() + "</table>\n";
}

std::string traitsSection(const json& t, const json& truth) {
  if (t.is_null()) return "<h2>Traits</h2>\n<p>Not measured (no traits.json: the model had no floor to stand it upright on, or nothing stood above its soil; the run's summary says which).</p>\n";
  const json g = truth.is_object() ? truth : json::object();
  std::ostringstream s;
  s << "<h2>Traits</h2>\n<table><tr><th class=\"text\">trait</th><th>measured</th><th>true</th></tr>\n"
    << traitRow("height, cm", "height_m", numberAt(t, {"height_m"}), 100, 1, numberAt(g, {"height"}))
    << traitRow("height (mean of the top 10 %), cm", "height_top10_m", numberAt(t, {"height_top10_m"}), 100, 1)
    << traitRow("stem diameter 5 cm up, mm", "stem_diameter_m", numberAt(t, {"stem_diameter_m"}), 1000, 1, numberAt(g, {"stalk_diameter"}))
    << traitRow("stem height, cm", "stem_height_m", numberAt(t, {"stem_height_m"}), 100, 1)
    << traitRow("leaf count", "leaf_count", numberAt(t, {"leaf_count"}), 1, 0, numberAt(g, {"leaf_count"}))
    << traitRow("leaf area, cm²", "leaf_area_m2", numberAt(t, {"leaf_area_m2"}), 1e4, 1, numberAt(g, {"total_leaf_area"}))
    << traitRow("projected area (top view), cm²", "projected_area_m2", numberAt(t, {"projected_area_m2"}), 1e4, 1, numberAt(g, {"projected_area"}))
    << traitRow("convex hull volume, dm³", "convex_hull_volume_m3", numberAt(t, {"convex_hull_volume_m3"}), 1e3, 2) << "</table>\n";
  if (t.contains("leaves") && !t["leaves"].empty()) s << "<h3>Leaves</h3>\n" << leafTable(t["leaves"]);
  return s.str();
}

std::string runSection(const json& r) {
  std::ostringstream s;
  s << "<h2>Run</h2>\n<table><tr><th class=\"text\">stage</th><th>seconds</th></tr>\n";
  const json times = r.value("times", json::object());  // kept: items() of a temporary would dangle
  for (const auto& [stage, seconds] : times.items())
    s << "<tr><td class=\"text\">" << html::escape(stage) << "</td><td>" << html::number(seconds.is_number() ? seconds.get<double>() : NAN, 2)
      << "</td></tr>\n";
  s << "</table>\n";
  if (r.contains("plantrec")) {
    std::string line;
    for (const auto& a : member(r, "plantrec").value("command_line", json::array())) line += (line.empty() ? "" : " ") + a.get<std::string>();
    s << "<p>plantrec " << html::escape(member(r, "plantrec").value("version", "")) << ": <code>" << html::escape(line) << "</code></p>\n";
  }
  return s.str();
}

}  // namespace

namespace {

std::string reportPage(const ReportSources& src, const std::vector<ModelPicture>& pictures, const fs::path& folder) {
  const json& r = src.report;
  std::string page = html::pageStart("plantrec: " + r.value("scan", folder.string()));
  page += headline(r);
  page += picturesSection(pictures);
  page += cameraSection(src);
  page += viewTable(r);
  page += edgeTable(r);
  page += evaluationSection(r);
  page += traitsSection(src.traits, src.truth_traits);
  page += runSection(r);
  page += html::kPageEnd;
  return page;
}

// The page from the folder's files, with the `rendered` pictures, or (null) pictures rendered of the mesh.
void writeReportHtml(const fs::path& folder, const TriangleMesh* mesh, const std::vector<ModelPicture>* rendered) {
  std::string page;
  try {
    const ReportSources src = readSources(folder, mesh);
    const std::vector<ModelPicture> pictures =
        rendered ? *rendered : src.mesh() ? renderModelPictures(*src.mesh()) : std::vector<ModelPicture>{};
    if (!pictures.empty()) writeFileAtomic(folder / "model.png", std::string(pictures[0].png.begin(), pictures[0].png.end()));
    page = reportPage(src, pictures, folder);
  } catch (const json::exception& e) {  // a field of the wrong type: the files were edited or are not ours
    throw InputError((folder / "report.json").string() + " or traits.json: " + e.what());
  }
  writeFileAtomic(folder / "report.html", page);
}

}  // namespace

void writeReconstructionReportHtml(const fs::path& folder, const TriangleMesh* mesh) { writeReportHtml(folder, mesh, nullptr); }

void writeReconstructionReportHtml(const fs::path& folder, const TriangleMesh& mesh, const std::vector<ModelPicture>& pictures) {
  writeReportHtml(folder, &mesh, &pictures);
}

}  // namespace plantrec
