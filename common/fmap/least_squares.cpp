#include "fmap/least_squares.hpp"

#include <Eigen/Cholesky>

#include "util/error.hpp"

namespace rfcorr::fmap {

Eigen::MatrixXd regularized_fmap(const Eigen::MatrixXd& C_pred, const Eigen::MatrixXd& D_p, const Eigen::MatrixXd& D_q,
                                 const Eigen::VectorXd& w, double mu) {
  const Eigen::Index kR = C_pred.rows(), kM = C_pred.cols(), P = D_p.cols();
  if (D_p.rows() != kM || D_q.rows() != kR || D_q.cols() != P || w.size() != P)
    throw Error(ExitCode::kInternal, "regularized_fmap: sizes do not fit");
  if ((w.array() < 0).any() || mu < 0) throw InputError("regularized_fmap: negative weights");
  Eigen::MatrixXd DpW = D_p * (mu * w).asDiagonal();
  Eigen::MatrixXd lhs = Eigen::MatrixXd::Identity(kM, kM) + DpW * D_p.transpose();  // SPD: I + PSD
  Eigen::MatrixXd rhs = C_pred + D_q * DpW.transpose();
  // C lhs = rhs  <=>  lhs C^T = rhs^T (lhs symmetric)
  Eigen::LLT<Eigen::MatrixXd> llt(lhs);
  if (llt.info() != Eigen::Success) throw NumericalError("regularized_fmap: the normal equations are not positive definite");
  Eigen::MatrixXd C = llt.solve(rhs.transpose()).transpose();
  if (!C.allFinite()) throw NumericalError("regularized_fmap: non-finite solution");
  return C;
}

double regularized_fmap_energy(const Eigen::MatrixXd& C, const Eigen::MatrixXd& C_pred, const Eigen::MatrixXd& D_p,
                               const Eigen::MatrixXd& D_q, const Eigen::VectorXd& w, double mu) {
  double e = (C_pred - C).squaredNorm();
  Eigen::MatrixXd residual = C * D_p - D_q;
  for (Eigen::Index j = 0; j < w.size(); ++j) e += mu * w[j] * residual.col(j).squaredNorm();
  return e;
}

}  // namespace rfcorr::fmap
