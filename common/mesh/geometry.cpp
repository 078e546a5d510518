#include "mesh/geometry.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>
#include <sstream>

#include "util/error.hpp"

namespace rfcorr::mesh {

Eigen::VectorXd face_areas(const TriMesh& mesh) {
  Eigen::VectorXd area(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::RowVector3d a = mesh.V.row(mesh.F(f, 0));
    const Eigen::RowVector3d ab = mesh.V.row(mesh.F(f, 1)) - a;
    const Eigen::RowVector3d ac = mesh.V.row(mesh.F(f, 2)) - a;
    area(f) = 0.5 * ab.cross(ac).norm();
  }
  return area;
}

double surface_area(const TriMesh& mesh) { return face_areas(mesh).sum(); }

double boundary_length(const TriMesh& mesh) {
  // Undirected edges as sorted keys (min << 32 | max): an edge of one face appears once.
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * size_t(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    if (a == b || b == c || a == c) continue;
    for (auto [i, j] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}})
      edges.push_back((std::uint64_t(std::min(i, j)) << 32) | std::uint64_t(std::max(i, j)));
  }
  std::sort(edges.begin(), edges.end());
  double length = 0;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) length += (mesh.V.row(int(edges[i] >> 32)) - mesh.V.row(int(edges[i] & 0xffffffffu))).norm();
    i = j;
  }
  return length;
}

double extra_boundary_length(const TriMesh& M, const TriMesh& R) { return boundary_length(M) - boundary_length(R); }

double unit_area_scale(const TriMesh& mesh) {
  const double area = surface_area(mesh);
  if (!(area > 0) || !std::isfinite(area)) {
    std::ostringstream m;
    m << "cannot normalise to unit area: the surface area is " << area << " (" << mesh.num_faces() << " faces)";
    throw NumericalError(m.str());
  }
  return 1.0 / std::sqrt(area);
}

double scale_to_unit_area(TriMesh& mesh) {
  const double s = unit_area_scale(mesh);
  mesh.V *= s;
  return s;
}

}  // namespace rfcorr::mesh
