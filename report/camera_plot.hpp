// A top-down plot of a reconstruction's cameras and pose-graph edges, as SVG: where each view
// stood and looked, which pairs held the model together and which were thrown out.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace plantrec {

enum class EdgeFate { Kept, RejectedByPoseGraph, RejectedBeforeIt };

struct PlottedEdge {
  int source = 0, target = 0;
  EdgeFate fate = EdgeFate::Kept;
};

struct CameraPlot {
  std::vector<Eigen::Isometry3d> T_world_cam;  // z up (the plant frame)
  std::vector<bool> registered;                // by view; an unregistered view's pose is a guess
  std::vector<PlottedEdge> edges;
  std::optional<Eigen::AlignedBox2d> model_footprint;  // the model's x-y bounds
};

// An <svg> element (inline in HTML or a file on its own), `size_px` wide.
std::string cameraPlotSvg(const CameraPlot& plot, int size_px = 420);

}  // namespace plantrec
