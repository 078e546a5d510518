#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <set>

#include "mesh/stretch.hpp"
#include "geodesic/shapes.hpp"
#include "util/error.hpp"

using namespace rfcorr;

TEST_CASE("stretching along the principal axes scales an ellipsoid's axes by the factors, wherever it lies",
          "[mesh]") {
  // An ellipsoid with semi-axes 3, 2, 1, turned and moved: its principal axes are the turned x, y, z.
  mesh::TriMesh e = test::icosphere(3);
  const Eigen::Matrix3d turn = (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  const Eigen::RowVector3d shift(5, -2, 1);
  for (Eigen::Index i = 0; i < e.V.rows(); ++i)
    e.V.row(i) = (turn * Eigen::Vector3d(3 * e.V(i, 0), 2 * e.V(i, 1), e.V(i, 2))).transpose() + shift;
  const mesh::Vertices before = e.V;
  const Eigen::Matrix3d axes = mesh::principal_axes(e.V);
  for (int i = 0; i < 3; ++i) CHECK(std::abs(axes.col(i).dot(turn.col(i))) == Approx(1).epsilon(1e-3));
  CHECK(axes.determinant() == Approx(1));

  mesh::stretch_along_principal_axes(e.V, {1.2, 0.9, 1.1});
  // Brute force: each vertex's coordinates along the axes, about the centroid, times the factors.
  const Eigen::RowVector3d c = before.colwise().mean();
  for (Eigen::Index i = 0; i < e.V.rows(); i += 37) {
    const Eigen::Vector3d local = turn.transpose() * (before.row(i) - c).transpose();
    const Eigen::Vector3d expected = turn * Eigen::Vector3d(1.2 * local[0], 0.9 * local[1], 1.1 * local[2]) + c.transpose();
    CHECK((e.V.row(i).transpose() - expected).norm() < 1e-6);
  }
  CHECK((e.V.colwise().mean() - c).norm() < 1e-9);  // about the centroid
  mesh::TriMesh same = test::icosphere(2);
  const mesh::Vertices V0 = same.V;
  mesh::stretch_along_principal_axes(same.V, {1, 1, 1});
  CHECK((same.V - V0).norm() < 1e-12);
}

TEST_CASE("stretch factors are drawn from the seed, the name and the copy alone: a length and a girth", "[mesh]") {
  std::set<std::string> seen;
  for (const std::string name : {"tr_reg_000", "tr_reg_001", "cat0"})
    for (int copy = 1; copy <= 4; ++copy) {
      const auto f = mesh::stretch_factors(1, name, copy, 1.2, 1.08);
      CHECK(f == mesh::stretch_factors(1, name, copy, 1.2, 1.08));  // reproducible
      CHECK(f[0] >= 0.925);  // the length within [1 / 1.08, 1.08]
      CHECK(f[0] <= 1.08);
      for (int axis : {1, 2}) {  // the girth within [1 / 1.2, 1.2], times up to 5% per axis
        CHECK(f[axis] >= 0.79);
        CHECK(f[axis] <= 1.261);
      }
      CHECK(std::max(f[1], f[2]) / std::min(f[1], f[2]) <= 1.05 * 1.05 + 0.003);  // the two girth axes agree
      seen.insert(mesh::format_stretch(f));
      CHECK(mesh::parse_stretch(mesh::format_stretch(f), "t") == f);  // what the plans pass, read back exactly
    }
  CHECK(seen.size() == 12);  // every copy its own
  CHECK(mesh::stretch_factors(2, "cat0", 1, 1.2, 1.08) != mesh::stretch_factors(1, "cat0", 1, 1.2, 1.08));
  const auto none = mesh::stretch_factors(1, "cat0", 1, 1.0, 1.0);
  CHECK(none[0] == 1.0);
  CHECK(std::abs(none[1] - 1) <= 0.05);  // only the per-axis variation is left
  CHECK_THROWS_AS(mesh::parse_stretch("1.1,0.9", "--stretch"), UsageError);
  CHECK_THROWS_AS(mesh::parse_stretch("1.1,0.9,-1", "--stretch"), UsageError);
  CHECK_THROWS_AS(mesh::parse_stretch("1.1,x,1", "--stretch"), UsageError);
  CHECK_THROWS_AS(mesh::parse_stretch("1,1,1,1", "--stretch"), UsageError);
}
