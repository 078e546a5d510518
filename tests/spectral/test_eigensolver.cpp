#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>

#include "mesh/geometry.hpp"
#include "spectral/eigensolver.hpp"
#include "spectral/laplacian.hpp"
#include "spectral_test_util.hpp"
#include "util/error.hpp"

using namespace rfcorr;
using spectral::Factorization;

namespace {

struct Operators {
  spectral::SparseMatrix W;
  Eigen::VectorXd mass;
};

Operators unit_area_operators(mesh::TriMesh m) {
  mesh::scale_to_unit_area(m);
  return {spectral::cotangent_stiffness(m), spectral::lumped_mass(m)};
}

double residual(const Operators& op, const spectral::EigenDecomposition& d) {
  return (op.W * d.vectors - op.mass.asDiagonal() * d.vectors * d.values.asDiagonal()).norm();
}

double orthonormality_error(const Operators& op, const spectral::EigenDecomposition& d) {
  const Eigen::MatrixXd G = d.vectors.transpose() * op.mass.asDiagonal() * d.vectors;
  return (G - Eigen::MatrixXd::Identity(G.rows(), G.cols())).cwiseAbs().maxCoeff();
}

}  // namespace

TEST_CASE("eigenpairs satisfy W Phi = A Phi Lambda, are A-orthonormal, and match a dense solver", "[spectral]") {
  const Operators op = unit_area_operators(test::perturbed(test::icosphere(3), 0.05, 1));  // 642 vertices
  const int k = 40;
  const auto d = spectral::smallest_eigenpairs(op.W, op.mass, k, -0.01);
  REQUIRE(d.values.size() == k);
  REQUIRE(d.vectors.cols() == k);
  CHECK(residual(op, d) < 1e-8 * d.values(k - 1));
  CHECK(orthonormality_error(op, d) < 1e-10);
  CHECK(std::abs(d.values(0)) < 1e-9);
  // lambda_0's eigenvector is constant: 1 / sqrt(total mass) = 1 at unit area.
  CHECK((d.vectors.col(0).array() - 1).abs().maxCoeff() < 1e-8);
  CHECK(d.stats.max_residual < 1e-9);
  const auto dense = test::dense_eigenpairs(op.W, op.mass);
  for (int i = 1; i < k; ++i) {
    INFO("eigenvalue " << i);
    CHECK(d.values(i) == Approx(dense.eigenvalues()(i)).epsilon(1e-9));
  }
  // Eigenvalues are distinct on the perturbed sphere, so eigenvectors agree up to sign (normalised here).
  for (int i = 1; i < 10; ++i) {
    const Eigen::VectorXd ref = dense.eigenvectors().col(i);
    const double sign = d.vectors.col(i).dot(op.mass.asDiagonal() * ref) > 0 ? 1 : -1;
    CHECK((d.vectors.col(i) - sign * ref).cwiseAbs().maxCoeff() < 1e-6);
  }
}

TEST_CASE("on a sphere the spectrum is 4 pi l (l + 1) with multiplicity 2l + 1", "[spectral]") {
  // Unit area: radius^2 = 1 / (4 pi), so the eigenvalues l(l+1) / r^2 become 4 pi l(l+1). The cotangent
  // Laplacian converges at O(h^2); on the 2,562-vertex icosphere the measured error is 0.12% (l = 1), 0.26%
  // (l = 2), 0.55% (l = 3) and 0.77% (l = 4), all below the stated tolerance of 1%. Multiplicities: the
  // icosahedral symmetry keeps l = 1, 2 exactly multiple and splits l = 3 into 3 + 4 copies 0.12% apart,
  // so within a cluster eigenvalues agree to 0.2%, while clusters are 25% or more apart.
  // The icosphere's symmetry makes these multiplicities exact, and a single-vector Krylov method sees an
  // exactly multiple eigenvalue only through rounding: asked for exactly 16 pairs, Spectra's stock solver
  // and ours both return the l = 4 value in place of the 4th copy of an l = 3 value. k = 20 (past the
  // cluster) finds every copy; real shapes have no exact multiplicity (bench/spectrum/README.md).
  const Operators op = unit_area_operators(test::icosphere(4));
  const auto d = spectral::smallest_eigenpairs(op.W, op.mass, 20, -0.01);
  CHECK(std::abs(d.values(0)) < 1e-9);
  int first = 1;
  for (int l = 1; l <= 3; ++l) {
    const double exact = 4 * M_PI * l * (l + 1);
    for (int i = first; i < first + 2 * l + 1; ++i) {
      INFO("l = " << l << ", eigenvalue " << i << " = " << d.values(i) << ", exact " << exact);
      CHECK(std::abs(d.values(i) - exact) < 1e-2 * exact);
      CHECK(std::abs(d.values(i) - d.values(first)) < 2e-3 * exact);
    }
    first += 2 * l + 1;
  }
  // The next cluster (l = 4, 4 pi 20) is well separated from l = 3.
  CHECK(d.values(16) > 1.25 * d.values(15));
  CHECK(std::abs(d.values(16) - 4 * M_PI * 20) < 1e-2 * 4 * M_PI * 20);
}

TEST_CASE("two components give two zero eigenvalues with piecewise constant eigenvectors", "[spectral]") {
  const mesh::TriMesh one = test::perturbed(test::icosphere(2), 0.05, 2);
  const Operators op = unit_area_operators(test::two_copies(one, 3));
  const auto d = spectral::smallest_eigenpairs(op.W, op.mass, 6, -0.01);
  CHECK(std::abs(d.values(0)) < 1e-9);
  CHECK(std::abs(d.values(1)) < 1e-9);
  CHECK(d.values(2) > 1);
  const int n = one.num_vertices();
  for (int i = 0; i < 2; ++i) {
    const Eigen::VectorXd v = d.vectors.col(i);
    CHECK(v.head(n).maxCoeff() - v.head(n).minCoeff() < 1e-7);
    CHECK(v.tail(n).maxCoeff() - v.tail(n).minCoeff() < 1e-7);
  }
}

TEST_CASE("all factorisations give the same eigenpairs", "[spectral]") {
  const Operators op = unit_area_operators(test::perturbed(test::icosphere(3), 0.05, 3));
  const auto a = spectral::smallest_eigenpairs(op.W, op.mass, 30, -0.01, Factorization::kCholmodSimplicial);
  for (auto f : {Factorization::kCholmodSupernodal, Factorization::kEigenLdlt}) {
    INFO(spectral::to_string(f));
    const auto b = spectral::smallest_eigenpairs(op.W, op.mass, 30, -0.01, f);
    CHECK(((b.values - a.values).cwiseAbs().array() <= 1e-10 * a.values.cwiseAbs().array().max(1.0)).all());
    // Signs are normalised, and the perturbed sphere has no multiple eigenvalue: the vectors agree.
    CHECK((b.vectors - a.vectors).cwiseAbs().maxCoeff() < 1e-6);
    CHECK(b.stats.factor_nonzeros > op.W.rows());
  }
  CHECK(config::parse_enum(spectral::factorization_names(), "eigen-ldlt") == Factorization::kEigenLdlt);
  CHECK_THROWS_AS(config::parse_enum(spectral::factorization_names(), "lu"), std::invalid_argument);
}

TEST_CASE("the eigenpairs are bit-identical for one and two threads", "[spectral]") {
  // Large enough for several row blocks of the threaded basis products.
  const Operators op = unit_area_operators(test::perturbed(test::icosphere(5), 0.02, 4));  // 10,242 vertices
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = spectral::smallest_eigenpairs(op.W, op.mass, 20, -0.01);
  omp_set_num_threads(2);
  const auto two = spectral::smallest_eigenpairs(op.W, op.mass, 20, -0.01);
  omp_set_num_threads(threads);
  CHECK(one.values == two.values);
  CHECK(one.vectors == two.vectors);
}

TEST_CASE("the solver object factorises once and serves several requests", "[spectral]") {
  const Operators op = unit_area_operators(test::perturbed(test::icosphere(3), 0.05, 6));
  spectral::ShiftInvertEigenSolver solver(op.W, op.mass, -0.01);
  CHECK(solver.shift() == -0.01);
  CHECK(solver.factor_nonzeros() > op.W.rows());
  const auto few = solver.solve(10);
  const auto more = solver.solve(30);
  CHECK((more.values.head(10) - few.values).cwiseAbs().maxCoeff() < 1e-9 * few.values(9));
}

TEST_CASE("bad requests to the eigensolver are reported", "[spectral]") {
  const Operators op = unit_area_operators(test::icosphere(1));  // 42 vertices
  CHECK_THROWS_AS(spectral::ShiftInvertEigenSolver(op.W, op.mass, 0.0), UsageError);
  CHECK_THROWS_AS(spectral::ShiftInvertEigenSolver(op.W, op.mass, 1.0), UsageError);
  spectral::ShiftInvertEigenSolver solver(op.W, op.mass, -0.01);
  CHECK_THROWS_AS(solver.solve(42), InputError);
  CHECK_THROWS_AS(solver.solve(0), InputError);
  spectral::EigenSolverOptions o;
  o.ncv = 10;
  CHECK_THROWS_AS(solver.solve(10, o), UsageError);
  o.ncv = 0;
  o.max_restarts = 1;
  o.tolerance = 1e-300;  // unreachable
  CHECK_THROWS_AS(solver.solve(20, o), NumericalError);
  const Eigen::VectorXd zero_mass = Eigen::VectorXd::Zero(op.mass.size());
  CHECK_THROWS_AS(spectral::ShiftInvertEigenSolver(op.W, zero_mass, -0.01), NumericalError);
}
