#pragma once
// The smallest eigenpairs of the generalised problem W phi = lambda A phi (W sparse symmetric positive
// semi-definite, A diagonal positive), by shift-invert Lanczos: Spectra's implicitly restarted solver on the
// operator (W - sigma A)^{-1} A with a negative shift sigma, so that W - sigma A is positive definite and one
// sparse Cholesky factorisation serves every iteration. bench/spectrum/README.md gives the measured choices
// (factorisation, orthogonalisation, ncv, tolerance, shift) and where the time goes.
#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "spectral/laplacian.hpp"

namespace rfcorr::spectral {

/// The sparse factorisation of W - sigma A.
enum class Factorization {
  kCholmodSimplicial,  ///< CHOLMOD LDL^T, simplicial, AMD ordering (the default: fastest solves measured)
  kCholmodSupernodal,  ///< CHOLMOD LL^T, supernodal (BLAS on dense blocks), AMD ordering
  kEigenLdlt,          ///< Eigen's SimplicialLDLT, AMD ordering
};

/// "cholmod-simplicial", "cholmod-supernodal", "eigen-ldlt".
const config::EnumNames<Factorization>& factorization_names();
const std::string& to_string(Factorization f);

/// Tunables of the Lanczos iteration.
struct EigenSolverOptions {
  int ncv = 0;               ///< Krylov subspace dimension; 0 chooses 2k + 1 (at most #V)
  double tolerance = 1e-10;  ///< Spectra's relative tolerance on the Ritz residual
  int max_restarts = 1000;   ///< implicit restarts before giving up (NumericalError)
};

/// Where the time went, for reports and the benchmark.
struct EigenSolverStats {
  double factorize_seconds = 0;    ///< symbolic + numeric factorisation of W - sigma A
  double solve_seconds = 0;        ///< the triangular solves, one per operator application
  double orthogonalize_seconds = 0;  ///< full re-orthogonalisation of each new Lanczos vector
  double compress_seconds = 0;     ///< basis updates V <- V Q of the implicit restarts
  double eigenvector_seconds = 0;  ///< forming the eigenvectors from the basis, sign normalisation
  double lanczos_seconds = 0;      ///< the whole Lanczos iteration (includes solves, orthogonalisation, restarts)
  long long solves = 0;            ///< operator applications
  long long orthogonalization_passes = 0;  ///< classical Gram-Schmidt passes against the whole basis
  long long restarts = 0;          ///< Spectra's iterations (1 = no restart needed)
  long long factor_nonzeros = 0;   ///< entries of the Cholesky factor L
  int ncv = 0;                     ///< subspace dimension used
  double max_residual = 0;         ///< max_i ||W phi_i - lambda_i A phi_i||_{A^-1} / lambda_max (converged
                                   ///< pairs give 1e-12 to 3e-8; spectral::check_residual judges it)
  nlohmann::json to_json() const;
};

/// Eigenpairs in ascending order of eigenvalue.
struct EigenDecomposition {
  Eigen::VectorXd values;   ///< k eigenvalues, ascending
  Eigen::MatrixXd vectors;  ///< #V x k, A-orthonormal (Phi^T A Phi = I); each column's largest-magnitude entry
                            ///< (the first, on ties) is positive, so that the result does not depend on the solver
  EigenSolverStats stats;
};

/// Factorises W - sigma A once; then computes eigenpairs as often as asked (for example more of them later).
/// One solve() at a time per object (the factorisation keeps its workspace); the threads are used inside.
class ShiftInvertEigenSolver {
 public:
  /// @param[in] W      #V x #V symmetric positive semi-definite (both triangles stored)
  /// @param[in] mass   #V positive diagonal of A
  /// @param[in] shift  sigma < 0, below the smallest eigenvalue 0 (a negative shift keeps W - sigma A definite)
  /// @param[in] factorization  which sparse factorisation
  /// @throws UsageError for a non-negative shift, NumericalError when the factorisation fails
  ShiftInvertEigenSolver(const SparseMatrix& W, const Eigen::VectorXd& mass, double shift,
                         Factorization factorization = Factorization::kCholmodSimplicial);
  ~ShiftInvertEigenSolver();
  ShiftInvertEigenSolver(const ShiftInvertEigenSolver&) = delete;
  ShiftInvertEigenSolver& operator=(const ShiftInvertEigenSolver&) = delete;

  /// The k eigenpairs of smallest eigenvalue (all above the shift).
  /// @param[in] k        number of eigenpairs, 1 <= k < #V
  /// @param[in] options  Lanczos tunables
  /// @throws InputError when k does not fit #V, NumericalError when Lanczos does not converge or a result is
  ///         not finite
  EigenDecomposition solve(int k, const EigenSolverOptions& options = {}) const;

  double shift() const;
  /// Time and size of the factorisation done by the constructor.
  double factorize_seconds() const;
  long long factor_nonzeros() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One call: factorise, solve, return (ShiftInvertEigenSolver(W, mass, shift, factorization).solve(k, options)).
EigenDecomposition smallest_eigenpairs(const SparseMatrix& W, const Eigen::VectorXd& mass, int k, double shift,
                                       Factorization factorization = Factorization::kCholmodSimplicial,
                                       const EigenSolverOptions& options = {});

}  // namespace rfcorr::spectral
