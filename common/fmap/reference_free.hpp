#pragma once
// Matching without a reference (paper Sec. 3.2): two shapes M and N, both predicted by the forest into the
// label set L, are related through the labels: X_MN = Pn_N^T X_M (Eq. 17), where Pn_N(l, n) is the
// probability of the point n of N given the label l, X_N(l, n) A_N(n) normalised over n (a uniform prior on
// N's surface). The |N| x |M| matrix is never formed; its functional map, as fmap_from_soft_map writes Eq. 8
// (an integral over M), is (Eq. 18)
//   C_MN = Phi_N^T X_MN A_M Phi_M = (Pn_N Phi_N)^T (X_M A_M Phi_M),
// two sparse x dense products of size |L| x k. Both factors are integrals over the surfaces, so refining
// either mesh does not change C (the paper's sums over vertices grow with their number).
#include <Eigen/SparseCore>
#include <vector>

#include "fmap/functional_map.hpp"

namespace rfcorr::fmap {

using SparseRowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

/// C_MN of Eq. 18.
/// @param[in] X_M     |L| x |M| forest prediction for M (columns sum to 1)
/// @param[in] X_N     |L| x |N| forest prediction for N
/// @param[in] phi_M   |M| x k basis
/// @param[in] mass_M  |M| lumped mass
/// @param[in] phi_N   |N| x k basis
/// @param[in] mass_N  |N| lumped mass
/// @return k_N x k_M
Eigen::MatrixXd reference_free_fmap(const SparseRowMatrix& X_M, const SparseRowMatrix& X_N, const Basis& phi_M,
                                    const Eigen::VectorXd& mass_M, const Basis& phi_N,
                                    const Eigen::VectorXd& mass_N);

/// The `count` most likely vertices of N for each vertex m in `samples`, from the columns of
/// Phi_N C_MN Phi_M^T (the functional approximation of X_MN), most likely first.
/// @return samples.size() x count vertex indices of N, with their scores in `scores` if not null
Eigen::MatrixXi reference_free_candidates(const Eigen::MatrixXd& C_MN, const Basis& phi_M, const Basis& phi_N,
                                          const std::vector<int>& samples, int count,
                                          Eigen::MatrixXd* scores = nullptr);

}  // namespace rfcorr::fmap
