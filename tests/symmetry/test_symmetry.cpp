#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "eval/inputs.hpp"
#include "spectral/mesh_input.hpp"
#include "geodesic/shapes.hpp"
#include "symmetry/symmetry.hpp"
#include "test_support.hpp"

using namespace rfcorr;

namespace {

// A bumpy, elongated shape with exactly one mirror symmetry (x -> -x of the icosphere, whose vertex set is
// symmetric under it), moved by a rigid motion so that the plane is not a coordinate plane. `truth` gets the
// mirror partner of every vertex.
mesh::TriMesh mirrored_shape(std::vector<int>& truth) {
  auto m = test::icosphere(3);
  const int n = m.num_vertices();
  truth.assign(size_t(n), -1);
  for (int v = 0; v < n; ++v)
    for (int w = 0; w < n; ++w)
      if ((m.V.row(w) - Eigen::RowVector3d(-m.V(v, 0), m.V(v, 1), m.V(v, 2))).norm() < 1e-9) truth[size_t(v)] = w;
  for (int v = 0; v < n; ++v) {
    double x = m.V(v, 0), y = m.V(v, 1), z = m.V(v, 2);
    m.V.row(v) << 0.8 * x * (1 + 0.3 * z), 1.6 * y + 0.4 * x * x + 0.2 * z, 1.1 * z + 0.3 * y * y;
  }
  Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  m.V = ((m.V * R.transpose()).rowwise() + Eigen::RowVector3d(3, -1, 2)).eval();
  return m;
}

}  // namespace

TEST_CASE("the symmetry map of a mirror-symmetric shape is its mirror", "[symmetry]") {
  std::vector<int> truth;
  auto m = mirrored_shape(truth);
  for (int t : truth) REQUIRE(t >= 0);
  auto sym = symmetry::compute_symmetry(m);
  CHECK(sym.map == truth);
  CHECK(sym.mean_residual < 1e-9);
  CHECK(sym.involution == 1.0);
  // The plane is the image of x = 0 under the rigid motion: its normal is R e_x.
  Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  CHECK(std::abs(sym.normal.dot(R.col(0))) == Approx(1.0).epsilon(1e-9));
}

TEST_CASE("the symmetry quality check sees an asymmetric shape", "[symmetry]") {
  std::vector<int> truth;
  auto m = mirrored_shape(truth);
  for (int v = 0; v < m.num_vertices(); ++v)
    if (m.V(v, 0) > 3.2) m.V.row(v) += Eigen::RowVector3d(0.3, 0.2, 0.1);  // bend one side
  auto sym = symmetry::compute_symmetry(m);
  CHECK(sym.mean_residual > 0.01);
}

TEST_CASE("the symmetry map of TOPKIDS kid00 is the shipped one", "[symmetry][data]") {
  RFCORR_REQUIRE_DATA("topkids_lowres/kid00.off");
  RFCORR_REQUIRE_DATA("topkids_lowres/kid00_sym.txt");
  auto kid = spectral::load_mesh(test::data_file("topkids_lowres/kid00.off").string());
  auto shipped = eval::read_symmetry(test::data_file("topkids_lowres/kid00_sym.txt").string(), kid.num_vertices(), 1);
  auto sym = symmetry::compute_symmetry(kid);
  long equal = 0;
  for (size_t v = 0; v < shipped.size(); ++v) equal += sym.map[v] == shipped[v];
  // Measured: all 12,000 agree; a mirror plane off by a fraction of an edge would change hundreds.
  CHECK(equal == long(shipped.size()));
  CHECK(sym.mean_residual < 1e-3);
}
