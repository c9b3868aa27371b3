#include "fuse/mesh_decimation.hpp"

#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkQuadricClustering.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "register/voxel_hash_map.hpp"

namespace plantrec {
namespace {

// VTK bins the mesh's bounding box: its time grows with the cells per side (demo mesh, 1.3 m
// box: 4 mm cells 2.4 s, 3 mm 25 s).
constexpr double kMaxCellsPerSide = 400;

vtkSmartPointer<vtkPolyData> toVtk(const TriangleMesh& m) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetNumberOfPoints(vtkIdType(m.vertices.size()));
  for (size_t i = 0; i < m.vertices.size(); ++i) points->SetPoint(vtkIdType(i), m.vertices[i].x(), m.vertices[i].y(), m.vertices[i].z());
  auto triangles = vtkSmartPointer<vtkCellArray>::New();
  for (const auto& t : m.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    triangles->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(triangles);
  return poly;
}

TriangleMesh fromVtk(vtkPolyData* poly) {
  TriangleMesh m;
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double p[3];
    poly->GetPoint(i, p);
    m.vertices.emplace_back(float(p[0]), float(p[1]), float(p[2]));
  }
  vtkCellArray* cells = poly->GetPolys();
  const vtkIdType* ids = nullptr;
  vtkIdType n = 0;
  for (cells->InitTraversal(); cells->GetNextCell(n, ids);)
    if (n == 3) m.triangles.emplace_back(int(ids[0]), int(ids[1]), int(ids[2]));
  return m;
}

// Colours and normals of the clustered vertices from the nearest input vertex (within a cell
// diagonal: a cell's representative lies in its cell; grey, or the face normal, past it).
void carryAttributes(const TriangleMesh& in, double cell, TriangleMesh& out) {
  const bool colours = in.colors.size() == in.vertices.size(), normals = in.normals.size() == in.vertices.size();
  if (!colours && !normals) return;
  const VoxelHashMap map(in.vertices, std::sqrt(3.0) * cell);
  for (const auto& v : out.vertices) {
    const int j = map.nearest(v);
    if (colours) out.colors.push_back(j >= 0 ? in.colors[size_t(j)] : Rgb{128, 128, 128});
    if (normals) out.normals.push_back(j >= 0 ? in.normals[size_t(j)] : Eigen::Vector3f::UnitZ());
  }
}

}  // namespace

TriangleMesh decimateMesh(const TriangleMesh& mesh, double cell) {
  if (!(cell > 0) || !std::isfinite(cell))
    throw std::invalid_argument("mesh decimation: the cell must be a positive length, got " + std::to_string(cell));
  if (mesh.triangles.empty()) return mesh;
  const double extent = mesh.bounds().sizes().maxCoeff();
  if (extent / cell > kMaxCellsPerSide)
    throw std::invalid_argument("mesh decimation: cells of " + std::to_string(cell) + " m are too fine for a mesh " +
                                std::to_string(extent) + " m across (at most " + std::to_string(int(kMaxCellsPerSide)) +
                                " per side: use " + std::to_string(extent / kMaxCellsPerSide) + " m or more)");
  vtkNew<vtkQuadricClustering> clustering;
  clustering->SetInputData(toVtk(mesh));
  clustering->SetAutoAdjustNumberOfDivisions(0);
  clustering->SetDivisionSpacing(cell, cell, cell);
  clustering->Update();
  TriangleMesh out = fromVtk(clustering->GetOutput());
  carryAttributes(mesh, cell, out);
  return out;
}

}  // namespace plantrec
