#pragma once
// A sparse Cholesky factorisation (CHOLMOD, supernodal LL^T with its default fill-reducing ordering) that can
// be solved from several threads at once: the factor is only read by a solve, and every solve uses its own
// CHOLMOD workspace. (Eigen's CholmodSupernodalLLT keeps one workspace per object, so concurrent solves on it
// are a data race.)
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

namespace rfcorr::geodesic {

class CholmodFactor {
 public:
  /// Factorises a symmetric positive definite matrix (only its lower triangle is read).
  /// @throws NumericalError naming `what` when the matrix is not positive definite
  CholmodFactor(const Eigen::SparseMatrix<double>& matrix, const char* what);
  ~CholmodFactor();
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;

  /// Solves A X = B for a dense block of right-hand sides. Safe to call concurrently.
  /// @param[in] rhs  n x k
  /// @param[out] solution  n x k
  void solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const;

  int rows() const { return rows_; }
  /// Non-zeros of the factor (for reports).
  long factor_nonzeros() const { return factor_nnz_; }

 private:
  struct State;
  std::unique_ptr<State> state_;
  int rows_ = 0;
  long factor_nnz_ = 0;
};

}  // namespace rfcorr::geodesic
