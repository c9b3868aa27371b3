// The traits of a plant model, measured in the plant frame (z up, metres): heights above the soil
// reference (traits/soil_reference.hpp), the stem, the leaves one by one
// (traits/leaf_measurement.hpp), and the whole plant's projected area, convex hull and box.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "capture/point_cloud.hpp"
#include "capture/triangle_mesh.hpp"
#include "traits/leaf_measurement.hpp"
#include "traits/organ_segmentation.hpp"
#include "traits/soil_reference.hpp"

namespace plantrec {

struct PlantMeasurementOptions {
  OrganOptions organs;
  double stem_diameter_height = 0.05;  // m above the soil reference (the definition)
  double stem_diameter_band = 0.01;    // m: the stem points within ± half of this of that height
  double top_share = 0.1;              // PlantEye's height: the mean of the top 10 % of plant points
  double projection_cell = 0.005;      // m: top-view raster of the projected area
};

struct PlantMeasurement {
  SoilReference reference;
  OrganLabels organs;                      // per point of the measured cloud
  size_t plant_points = 0;                 // above the soil reference (stem, leaves, other)
  double height_m = 0;                     // highest plant point above the reference
  double height_top10_m = 0;
  std::optional<double> stem_diameter_m;   // none when too few stem points lie at that height
  double stem_height_m = 0;                // where the traced stem ends, above the reference
  std::vector<LeafMeasurement> leaves;     // OrganLabels::leaves: in the order of OrganLabels::leaf
  double leaf_area_m2 = 0;
  double projected_area_m2 = 0;            // top view
  double convex_hull_volume_m3 = 0;
  Eigen::Vector3d bounding_box_m = Eigen::Vector3d::Zero();  // x, y, z extents of the plant points
};

// Throws std::invalid_argument for an empty cloud, and for a model with nothing above its soil
// reference (no plant to measure).
PlantMeasurement measurePlant(const PointCloud& cloud_z_up, const PlantMeasurementOptions& options = {});

// A mesh as points for measurePlant: about one per `spacing`² of its area (seeded, with the
// triangles' normals).
PointCloud surfaceSamples(const TriangleMesh& mesh, double spacing = 0.002, uint64_t seed = 1);

// What a reconstruction is measured on: its mesh's surface samples, where it has a mesh — the
// mesh holds only what two views saw, where the cloud keeps single-view noise (in daylight,
// sheets of it above the plant: the bench's greenhouse sugarcane, cloud height +200 mm, mesh
// +5 mm) — else its cloud.
PointCloud measurementPoints(const TriangleMesh& mesh, const PointCloud& cloud);

// The circle through points (x, y) in the least-squares sense of Kåsa (1976): x² + y² + D x + E y
// + F = 0 solved linearly; its diameter, or none for fewer than 3 points or a degenerate fit.
std::optional<double> circleDiameter(const std::vector<Eigen::Vector2d>& points);

}  // namespace plantrec
