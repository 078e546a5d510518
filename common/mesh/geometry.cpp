#include "mesh/geometry.hpp"

#include <Eigen/Geometry>

#include <cmath>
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
