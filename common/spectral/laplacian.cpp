#include "spectral/laplacian.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <sstream>
#include <vector>

#include "mesh/validate.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

namespace rfcorr::spectral {

const config::EnumNames<MassType>& mass_type_names() {
  static const config::EnumNames<MassType> names = {{"barycentric", MassType::kBarycentric}, {"voronoi", MassType::kVoronoi}};
  return names;
}

const std::string& to_string(MassType type) { return config::enum_name(mass_type_names(), type); }

namespace {

/// Corner c of face f: the vertex index and the two edge vectors leaving it.
struct Corner {
  Eigen::Vector3d to_next, to_prev;
};

Corner corner(const mesh::TriMesh& m, int f, int c) {
  const Eigen::Vector3d p = m.V.row(m.F(f, c)).transpose();
  return {m.V.row(m.F(f, (c + 1) % 3)).transpose() - p, m.V.row(m.F(f, (c + 2) % 3)).transpose() - p};
}

}  // namespace

SparseMatrix cotangent_stiffness(const mesh::TriMesh& mesh) {
  const int n = mesh.num_vertices();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(12 * size_t(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      // The angle at corner c is opposite the edge (next, prev); cot = cos/sin = (u.v) / |u x v|.
      const Corner k = corner(mesh, f, c);
      const double half_cot = 0.5 * k.to_next.dot(k.to_prev) / k.to_next.cross(k.to_prev).norm();
      const int i = mesh.F(f, (c + 1) % 3), j = mesh.F(f, (c + 2) % 3);
      entries.emplace_back(i, j, -half_cot);
      entries.emplace_back(j, i, -half_cot);
      entries.emplace_back(i, i, half_cot);
      entries.emplace_back(j, j, half_cot);
    }
  }
  SparseMatrix W(n, n);
  W.setFromTriplets(entries.begin(), entries.end());
  W.makeCompressed();
  return W;
}

Eigen::VectorXd lumped_mass(const mesh::TriMesh& mesh, MassType type) {
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(mesh.num_vertices());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Corner k0 = corner(mesh, f, 0);
    const double area = 0.5 * k0.to_next.cross(k0.to_prev).norm();
    if (type == MassType::kBarycentric) {
      for (int c = 0; c < 3; ++c) mass(mesh.F(f, c)) += area / 3;
      continue;
    }
    // Mixed Voronoi area (Meyer, Desbrun, Schröder, Barr 2003, Fig. 4): the Voronoi region of each corner on
    // a non-obtuse triangle; on an obtuse one, half the area to the obtuse corner and a quarter to the others.
    int obtuse = -1;
    for (int c = 0; c < 3; ++c) {
      const Corner k = corner(mesh, f, c);
      if (k.to_next.dot(k.to_prev) < 0) obtuse = c;
    }
    for (int c = 0; c < 3; ++c) {
      double share;
      if (obtuse >= 0) {
        share = (c == obtuse) ? area / 2 : area / 4;
      } else {
        // Corner c's region: (|e_next|^2 cot(angle at prev) + |e_prev|^2 cot(angle at next)) / 8.
        const Corner k = corner(mesh, f, c), kn = corner(mesh, f, (c + 1) % 3), kp = corner(mesh, f, (c + 2) % 3);
        const double cot_next = kn.to_next.dot(kn.to_prev) / kn.to_next.cross(kn.to_prev).norm();
        const double cot_prev = kp.to_next.dot(kp.to_prev) / kp.to_next.cross(kp.to_prev).norm();
        share = (k.to_next.squaredNorm() * cot_prev + k.to_prev.squaredNorm() * cot_next) / 8;
      }
      mass(mesh.F(f, c)) += share;
    }
  }
  return mass;
}

namespace {

std::string first_list(const mesh::ElementList& list) {
  std::ostringstream out;
  for (size_t i = 0; i < list.first.size(); ++i) out << (i ? ", " : "") << list.first[i];
  if (list.count > static_cast<long long>(list.first.size())) out << ", ...";
  return out.str();
}

}  // namespace

int check_spectral_mesh(const mesh::TriMesh& mesh, const std::string& name) {
  const mesh::MeshReport report = mesh::check_mesh(mesh, name);
  if (report.repeated_index_faces.count > 0)
    throw InputError(name, "face " + std::to_string(report.repeated_index_faces.first[0]),
                     "names a vertex twice; its cotangent weights are undefined (spectrum.laplacian = robust accepts it; " +
                         std::to_string(report.repeated_index_faces.count) + " such faces: " +
                         first_list(report.repeated_index_faces) + ")");
  if (report.zero_area_faces.count > 0)
    throw InputError(name, "face " + std::to_string(report.zero_area_faces.first[0]),
                     "has zero area; its cotangent weights are infinite (spectrum.laplacian = robust accepts it; " +
                         std::to_string(report.zero_area_faces.count) + " such faces: " +
                         first_list(report.zero_area_faces) + ")");
  if (report.unreferenced_vertices.count > 0)
    throw InputError(name, "vertex " + std::to_string(report.unreferenced_vertices.first[0]),
                     "is in no face, so its mass is zero and the Laplacian is singular (" +
                         std::to_string(report.unreferenced_vertices.count) + " such vertices: " +
                         first_list(report.unreferenced_vertices) + ")");
  return report.num_components;
}

}  // namespace rfcorr::spectral
