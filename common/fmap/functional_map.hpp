#pragma once
// Functional maps between two shapes with A-orthonormal Laplace-Beltrami bases (Phi^T A Phi = I, so the
// projection of a function f is Phi^+ f = Phi^T A f).
//
// Direction conventions, written once (docs/regularisation.md repeats them):
//  * A correspondence M -> R is a left-stochastic matrix X (|R| x |M|, column m = distribution over R for the
//    vertex m), as the forest predicts it (paper Eq. 2, 7).
//  * C_MR (k_R x k_M) maps coefficients of functions on M to coefficients on R: C_MR = Phi_R^T X A_M Phi_M
//    (paper Eq. 6/8 with the integral over M weighted by M's area: the transpose of the pull-back below, so
//    that refining either mesh does not change C; the paper's sum over M's vertices grows with their number).
//  * A point map T: M -> R also induces the pull-back C_RM = Phi_M^+ Pi Phi_R (k_M x k_R), Pi_{m,T(m)} = 1,
//    which maps functions on R to functions on M; ZoomOut iterates in this form because Pi has exactly one
//    entry per row whatever T is. For a near-isometry C_RM ~ C_MR^T.
//  * Point maps are returned as vectors of |M| target indices into R.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "fmap/nearest.hpp"
#include "mesh/mesh.hpp"

namespace rfcorr::fmap {

using Basis = Eigen::MatrixXd;  ///< n x k eigenvectors, A-orthonormal
using SparseColumnMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor>;

/// C_MR = Phi_R^T X A_M Phi_M: the functional map induced by a soft correspondence (paper Eq. 8, as an
/// integral over M). Entry (i, j) is the integral over M of phi_M,j(m) times the expectation of phi_R,i under
/// the distribution X(:, m), so it does not depend on how densely either shape is meshed; for a permutation
/// between meshes of equal vertex areas it equals the paper's Phi_R^T A_R X Phi_M.
/// @param[in] X       |R| x |M| left-stochastic correspondence
/// @param[in] phi_R   |R| x k_R basis of R
/// @param[in] phi_M   |M| x k_M basis of M
/// @param[in] mass_M  |M| lumped mass of M
/// @return k_R x k_M
Eigen::MatrixXd fmap_from_soft_map(const SparseColumnMatrix& X, const Basis& phi_R, const Basis& phi_M,
                                   const Eigen::VectorXd& mass_M);

/// Nearest target row of every query row, where the targets embed the vertices of a mesh: kSurface (and
/// kAuto above NearestNeighbors::kKdTreeMaxDimension dimensions, when `faces` is given) uses the mesh
/// (surface_nearest.hpp); the other methods are exact.
/// @param[in] faces  faces of the targets' mesh, or null
std::vector<int> nearest_on_surface(const RowMatrixXf& queries, RowMatrixXf targets, NearestMethod method,
                                    const mesh::Faces* faces);

/// The point map M -> R encoded by C_MR: T(m) = the r whose row Phi_R(r,:) C_MR is nearest to Phi_M(m,:).
/// @param[in] C_MR   k_R x k_M (uses its full size; pass a block for fewer eigenpairs)
/// @param[in] phi_M  |M| x >= k_M
/// @param[in] phi_R  |R| x >= k_R
/// @param[in] faces_R  R's faces, for the surface search (see nearest_on_surface)
std::vector<int> p2p_from_fmap(const Eigen::MatrixXd& C_MR, const Basis& phi_M, const Basis& phi_R,
                               NearestMethod method = NearestMethod::kAuto, const mesh::Faces* faces_R = nullptr);

/// The pull-back C_RM = Phi_M^T A_M Pi Phi_R of a point map T: M -> R, on the first k_M, k_R eigenpairs.
/// @return k_M x k_R
Eigen::MatrixXd pullback_fmap_from_p2p(const std::vector<int>& T, const Basis& phi_M, const Eigen::VectorXd& mass_M,
                                       const Basis& phi_R, int k_M, int k_R);

/// The point map M -> R encoded by a pull-back C_RM: T(m) = the r whose row Phi_R(r, :k_R) C_RM^T is nearest
/// to Phi_M(m, :k_M) (ZoomOut's conversion).
std::vector<int> p2p_from_pullback_fmap(const Eigen::MatrixXd& C_RM, const Basis& phi_M, const Basis& phi_R,
                                        NearestMethod method = NearestMethod::kAuto,
                                        const mesh::Faces* faces_R = nullptr);

}  // namespace rfcorr::fmap
