#pragma once
// The regularised functional map of paper Eq. 16:
//   min_C ||C_pred - C||_F^2 + mu * sum_j w_j ||C d_p(j) - d_q(j)||^2,
// with d_p = Phi_M^+ dist_M(p, .) and d_q = Phi_R^+ dist_R(q, .) the distance maps of the matches (Eq. 13-14).
// Setting the gradient to zero gives C (I + mu D_p W D_p^T) = C_pred + mu D_q W D_p^T: one k_M x k_M SPD solve.
#include <Eigen/Core>

namespace rfcorr::fmap {

/// Closed-form solution of Eq. 16.
/// @param[in] C_pred  k_R x k_M functional map from the prediction
/// @param[in] D_p     k_M x P coefficients of the distance maps on M (one column per match)
/// @param[in] D_q     k_R x P coefficients of the distance maps on R
/// @param[in] w       P match weights (>= 0)
/// @param[in] mu      weight of the match term against the prediction term (the paper: 1)
/// @return k_R x k_M
Eigen::MatrixXd regularized_fmap(const Eigen::MatrixXd& C_pred, const Eigen::MatrixXd& D_p, const Eigen::MatrixXd& D_q,
                                 const Eigen::VectorXd& w, double mu = 1.0);

/// The objective of Eq. 16 at C, for tests and reports.
double regularized_fmap_energy(const Eigen::MatrixXd& C, const Eigen::MatrixXd& C_pred, const Eigen::MatrixXd& D_p,
                               const Eigen::MatrixXd& D_q, const Eigen::VectorXd& w, double mu = 1.0);

}  // namespace rfcorr::fmap
