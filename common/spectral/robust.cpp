#include "spectral/robust.hpp"

#include <numeric>

#include "mesh/point_cloud.hpp"
#include "mesh/topology.hpp"

namespace rfcorr::spectral {

const config::EnumNames<LaplacianType>& laplacian_type_names() {
  static const config::EnumNames<LaplacianType> names = {{"auto", LaplacianType::kAuto},
                                                         {"cotangent", LaplacianType::kCotangent},
                                                         {"robust", LaplacianType::kRobust}};
  return names;
}

void intrinsic_operators(const mesh::IntrinsicTriangulation& t, double weight, SparseMatrix& W,
                         Eigen::VectorXd& mass) {
  const int n = t.num_vertices;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(4 * t.tail.size());
  mass = Eigen::VectorXd::Zero(n);
  for (int f = 0; f < t.num_faces(); ++f) {
    const double* l = &t.length[size_t(3 * f)];
    const double share = weight * mesh::area_from_lengths(l[0], l[1], l[2]) / 3;
    for (int k = 0; k < 3; ++k) {
      const int s = 3 * f + k, i = t.tail[size_t(s)], j = t.tail[size_t(3 * f + (k + 1) % 3)];
      mass(i) += share;
      if (i == j) continue;
      const double w = 0.5 * weight * mesh::opposite_cotangent(t, s);
      entries.emplace_back(i, j, -w);
      entries.emplace_back(j, i, -w);
      entries.emplace_back(i, i, w);
      entries.emplace_back(j, j, w);
    }
  }
  W.resize(n, n);
  W.setFromTriplets(entries.begin(), entries.end());
  W.makeCompressed();
}

namespace {

// Mollified lengths, the tufted cover, its intrinsic Delaunay flips and its operators times `weight`.
void cover_operators(const mesh::TriMesh& soup, double weight, const RobustOptions& options, RobustOperators& op) {
  std::vector<double> lengths = mesh::side_lengths(soup);
  const double mean = lengths.empty() ? 0.0 : std::accumulate(lengths.begin(), lengths.end(), 0.0) / double(lengths.size());
  op.mollify_epsilon = mesh::mollify_lengths(lengths, options.mollify_factor * mean);
  mesh::IntrinsicTriangulation cover = mesh::tufted_cover(soup, lengths, &op.cover);
  op.flips = mesh::flip_to_delaunay(cover, mesh::default_max_flips(cover));
  intrinsic_operators(cover, weight, op.W, op.mass);
  Eigen::VectorXi component;
  op.num_components = mesh::connected_components(soup, component);
}

// The first input vertex of every welded vertex.
std::vector<int> first_of_groups(const mesh::Welding& welding) {
  std::vector<int> first(size_t(welding.num_welded), -1);
  for (int i = int(welding.welded.size()) - 1; i >= 0; --i) first[size_t(welding.welded[size_t(i)])] = i;
  return first;
}

}  // namespace

RobustOperators robust_laplacian(const mesh::TriMesh& mesh, const RobustOptions& options) {
  RobustOperators op;
  op.welding = mesh::weld_coincident(mesh.V, options.weld_tolerance);
  if (op.welding.num_merged() == 0) {
    cover_operators(mesh, 0.5, options, op);
  } else {
    cover_operators(mesh::apply_welding(mesh, op.welding), 0.5, options, op);
  }
  return op;
}

RobustOperators point_cloud_laplacian(const mesh::TriMesh& cloud, const RobustOptions& options) {
  RobustOperators op;
  op.welding = mesh::weld_coincident(cloud.V, options.weld_tolerance);
  mesh::TriMesh soup;
  soup = mesh::apply_welding(cloud, op.welding);
  const std::vector<int> first = first_of_groups(op.welding);
  mesh::Vertices normals;
  if (cloud.N.rows() == cloud.V.rows()) {
    normals.resize(op.welding.num_welded, 3);
    for (int w = 0; w < op.welding.num_welded; ++w) normals.row(w) = cloud.N.row(first[size_t(w)]);
  }
  const mesh::LocalTriangulation local =
      mesh::local_triangulations(soup.V, normals, options.point_cloud_neighbours);
  op.points_without_triangles = local.points_without_triangles;
  soup.F = local.triangles;
  // A triangle is typically found from each of its three corners: each copy weighs a third, and the cover's
  // two sheets a half.
  cover_operators(soup, 1.0 / 6.0, options, op);
  const mesh::Faces unique = mesh::unique_triangles(local.triangles);
  op.surface.resize(unique.rows(), 3);
  for (Eigen::Index f = 0; f < unique.rows(); ++f)
    for (int c = 0; c < 3; ++c) op.surface(f, c) = first[size_t(unique(f, c))];
  return op;
}

}  // namespace rfcorr::spectral
