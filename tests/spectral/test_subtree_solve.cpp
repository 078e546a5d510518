#include <catch2/catch.hpp>

#include <Eigen/SparseCholesky>
#include <omp.h>

#include "mesh/geometry.hpp"
#include "spectral/laplacian.hpp"
#include "spectral/subtree_solve.hpp"
#include "spectral_test_util.hpp"

using namespace rfcorr;

namespace {

/// K = W + 0.01 A of a unit-area mesh, its lower triangle.
spectral::SparseMatrix shifted_laplacian(mesh::TriMesh m) {
  mesh::scale_to_unit_area(m);
  spectral::SparseMatrix A(m.num_vertices(), m.num_vertices());
  A.setIdentity();
  A.diagonal() = 0.01 * spectral::lumped_mass(m);
  return spectral::SparseMatrix(spectral::cotangent_stiffness(m) + A);
}

/// The subtree solver built from Eigen's LDL^T of K (P K P^T = L D L^T).
spectral::SubtreeLdlSolver subtree_solver(const Eigen::SimplicialLDLT<spectral::SparseMatrix>& ldlt) {
  const spectral::SparseMatrix& L = ldlt.matrixL().nestedExpression();  // strictly lower, rows ascending
  const int n = int(L.rows());
  std::vector<int> col_ptr(L.outerIndexPtr(), L.outerIndexPtr() + n + 1);
  std::vector<int> rows(L.innerIndexPtr(), L.innerIndexPtr() + L.nonZeros());
  std::vector<double> values(L.valuePtr(), L.valuePtr() + L.nonZeros());
  // Eigen's P maps x(i) to (P x)(indices(i)); row k of P K P^T is row inverse-index k of K.
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse_p = ldlt.permutationP().inverse();
  const Eigen::VectorXi inverse = inverse_p.indices();
  return spectral::SubtreeLdlSolver(n, col_ptr, rows, values, ldlt.vectorD(),
                                    std::vector<int>(inverse.data(), inverse.data() + n));
}

}  // namespace

TEST_CASE("the subtree LDL^T solve equals a direct solve and does not depend on the thread count", "[spectral]") {
  // 40,962 vertices: a factor large enough for the threaded path.
  const spectral::SparseMatrix K = shifted_laplacian(test::perturbed(test::icosphere(6), 0.02, 31));
  const Eigen::SimplicialLDLT<spectral::SparseMatrix> ldlt(K);
  REQUIRE(ldlt.info() == Eigen::Success);
  const spectral::SubtreeLdlSolver solver = subtree_solver(ldlt);
  REQUIRE(solver.nonzeros() > (1 << 18));
  CHECK(solver.top_size() < K.rows() / 10);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(K.rows());
  Eigen::VectorXd one(K.rows()), two(K.rows());
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  solver.solve(b.data(), one.data());
  omp_set_num_threads(2);
  solver.solve(b.data(), two.data());
  omp_set_num_threads(threads);
  CHECK(one == two);
  const Eigen::VectorXd reference = ldlt.solve(b);
  CHECK((one - reference).cwiseAbs().maxCoeff() < 1e-10 * reference.cwiseAbs().maxCoeff());
  CHECK((K.selfadjointView<Eigen::Lower>() * one - b).norm() < 1e-9 * b.norm());
}

TEST_CASE("the subtree LDL^T solve handles an elimination forest (two components) and tiny systems", "[spectral]") {
  const mesh::TriMesh one = test::perturbed(test::icosphere(3), 0.05, 32);
  for (const mesh::TriMesh& m : {test::two_copies(one, 3), test::icosphere(0)}) {
    const spectral::SparseMatrix K = shifted_laplacian(m);
    const Eigen::SimplicialLDLT<spectral::SparseMatrix> ldlt(K);
    const spectral::SubtreeLdlSolver solver = subtree_solver(ldlt);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(K.rows());
    Eigen::VectorXd x(K.rows());
    solver.solve(b.data(), x.data());
    CHECK((x - ldlt.solve(b)).cwiseAbs().maxCoeff() < 1e-10 * x.cwiseAbs().maxCoeff());
  }
  CHECK_THROWS_AS(spectral::SubtreeLdlSolver(3, {0, 0}, {}, {}, Eigen::VectorXd::Ones(3), {0, 1, 2}),
                  std::invalid_argument);
}
