#include "report/camera_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace plantrec {
namespace {

constexpr double kViewArrowShare = 0.07;  // a camera's arrow, as a share of the plotted width
constexpr double kMarginShare = 0.12;     // room around the cameras for their labels

// Plot coordinates: x right, world y up (SVG's y runs down, so it is negated).
struct PlotFrame {
  Eigen::Vector2d centre;
  double scale = 1;  // pixels per metre
  int size = 420;
  Eigen::Vector2d toPixels(const Eigen::Vector3d& p) const {
    return {0.5 * size + scale * (p.x() - centre.x()), 0.5 * size - scale * (p.y() - centre.y())};
  }
};

PlotFrame fitFrame(const CameraPlot& plot, int size) {
  Eigen::AlignedBox2d box;
  for (const auto& T : plot.T_world_cam) box.extend(T.translation().head<2>());
  if (plot.model_footprint) box.extend(*plot.model_footprint);
  if (box.isEmpty()) box.extend(Eigen::Vector2d::Zero());
  PlotFrame f;
  f.size = size;
  f.centre = box.center();
  f.scale = (1 - 2 * kMarginShare) * size / std::max(0.05, box.sizes().maxCoeff());
  return f;
}

const char* edgeStyle(EdgeFate fate) {
  switch (fate) {
    case EdgeFate::Kept: return R"(stroke="#2e7d32" stroke-width="1.5")";
    case EdgeFate::RejectedByPoseGraph: return R"(stroke="#c62828" stroke-width="1.5" stroke-dasharray="5,3")";
    case EdgeFate::RejectedBeforeIt: return R"(stroke="#9e9e9e" stroke-width="1" stroke-dasharray="2,3")";
  }
  return "";
}

void drawEdges(std::ostream& s, const CameraPlot& plot, const PlotFrame& f) {
  const int n = int(plot.T_world_cam.size());
  for (const auto& e : plot.edges) {
    if (e.source < 0 || e.target < 0 || e.source >= n || e.target >= n) continue;
    const auto a = f.toPixels(plot.T_world_cam[size_t(e.source)].translation());
    const auto b = f.toPixels(plot.T_world_cam[size_t(e.target)].translation());
    char line[256];
    std::snprintf(line, sizeof line, R"(<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" %s/>)", a.x(), a.y(), b.x(), b.y(),
                  edgeStyle(e.fate));
    s << line << "\n";
  }
}

void drawCameras(std::ostream& s, const CameraPlot& plot, const PlotFrame& f) {
  for (size_t i = 0; i < plot.T_world_cam.size(); ++i) {
    const bool ok = i < plot.registered.size() && plot.registered[i];
    const Eigen::Vector3d c = plot.T_world_cam[i].translation();
    Eigen::Vector3d look = plot.T_world_cam[i].rotation().col(2);  // the camera's optical axis (z forward)
    look.z() = 0;
    const auto p = f.toPixels(c);
    const auto q = look.norm() > 1e-6 ? f.toPixels(c + look.normalized() * kViewArrowShare * f.size / f.scale) : p;
    const char* colour = ok ? "#1565c0" : "#c62828";
    char text[512];
    std::snprintf(text, sizeof text,
                  R"(<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="%s" stroke-width="2"/>)"
                  R"(<circle cx="%.1f" cy="%.1f" r="4" fill="%s"><title>view %zu%s</title></circle>)"
                  R"(<text x="%.1f" y="%.1f" font-size="11" fill="%s">%zu</text>)",
                  p.x(), p.y(), q.x(), q.y(), colour, p.x(), p.y(), colour, i, ok ? "" : " (not registered)",
                  p.x() + 5, p.y() - 5, colour, i);
    s << text << "\n";
  }
}

}  // namespace

std::string cameraPlotSvg(const CameraPlot& plot, int size_px) {
  const PlotFrame f = fitFrame(plot, size_px);
  std::ostringstream s;
  s << R"(<svg xmlns="http://www.w3.org/2000/svg" width=")" << size_px << R"(" height=")" << size_px
    << R"(" viewBox="0 0 )" << size_px << " " << size_px << R"(" role="img" aria-label="cameras and pose-graph edges from above">)"
    << "\n<rect width=\"100%\" height=\"100%\" fill=\"#fafafa\" stroke=\"#ddd\"/>\n";
  if (plot.model_footprint) {
    const auto a = f.toPixels({plot.model_footprint->min().x(), plot.model_footprint->max().y(), 0});
    const auto b = f.toPixels({plot.model_footprint->max().x(), plot.model_footprint->min().y(), 0});
    char rect[256];
    std::snprintf(rect, sizeof rect, R"(<rect x="%.1f" y="%.1f" width="%.1f" height="%.1f" fill="#c8e6c9" stroke="#66bb6a"><title>the model, from above</title></rect>)",
                  a.x(), a.y(), b.x() - a.x(), b.y() - a.y());
    s << rect << "\n";
  }
  drawEdges(s, plot, f);
  drawCameras(s, plot, f);
  // A 10 cm scale bar, bottom left.
  char bar[256];
  std::snprintf(bar, sizeof bar, R"(<line x1="10" y1="%d" x2="%.1f" y2="%d" stroke="#333" stroke-width="2"/><text x="10" y="%d" font-size="11">10 cm</text>)",
                size_px - 10, 10 + 0.1 * f.scale, size_px - 10, size_px - 15);
  s << bar << "\n</svg>";
  return s.str();
}

}  // namespace plantrec
