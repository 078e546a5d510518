#include "fmap/functional_map.hpp"

#include "fmap/surface_nearest.hpp"
#include "util/error.hpp"

namespace rfcorr::fmap {

Eigen::MatrixXd fmap_from_soft_map(const SparseColumnMatrix& X, const Basis& phi_R, const Basis& phi_M,
                                   const Eigen::VectorXd& mass_M) {
  if (X.rows() != phi_R.rows() || X.cols() != phi_M.rows() || mass_M.size() != phi_M.rows())
    throw Error(ExitCode::kInternal, "fmap_from_soft_map: sizes do not fit");
  // The brackets matter: (|R| x |M| sparse) * (|M| x k) first, never a dense |R| x |M|.
  Eigen::MatrixXd X_phi = X * (mass_M.asDiagonal() * phi_M);
  return phi_R.transpose() * X_phi;
}

std::vector<int> nearest_on_surface(const RowMatrixXf& queries, RowMatrixXf targets, NearestMethod method,
                                    const mesh::Faces* faces) {
  const bool surface = faces && (method == NearestMethod::kSurface ||
                                 (method == NearestMethod::kAuto && targets.cols() > NearestNeighbors::kKdTreeMaxDimension));
  if (surface) return SurfaceNearest(std::move(targets), *faces).query(queries);
  return NearestNeighbors(std::move(targets), method).query(queries);
}

std::vector<int> p2p_from_fmap(const Eigen::MatrixXd& C_MR, const Basis& phi_M, const Basis& phi_R,
                               NearestMethod method, const mesh::Faces* faces_R) {
  const Eigen::Index kR = C_MR.rows(), kM = C_MR.cols();
  if (phi_M.cols() < kM || phi_R.cols() < kR) throw Error(ExitCode::kInternal, "p2p_from_fmap: basis too small");
  RowMatrixXf targets = (phi_R.leftCols(kR) * C_MR).cast<float>();
  RowMatrixXf queries = phi_M.leftCols(kM).cast<float>();
  return nearest_on_surface(queries, std::move(targets), method, faces_R);
}

Eigen::MatrixXd pullback_fmap_from_p2p(const std::vector<int>& T, const Basis& phi_M, const Eigen::VectorXd& mass_M,
                                       const Basis& phi_R, int k_M, int k_R) {
  if (Eigen::Index(T.size()) != phi_M.rows() || mass_M.size() != phi_M.rows() || phi_M.cols() < k_M ||
      phi_R.cols() < k_R)
    throw Error(ExitCode::kInternal, "pullback_fmap_from_p2p: sizes do not fit");
  Eigen::MatrixXd pulled(phi_M.rows(), k_R);  // (Pi Phi_R)(m, :) = Phi_R(T(m), :)
  for (Eigen::Index m = 0; m < phi_M.rows(); ++m) {
    const int r = T[size_t(m)];
    if (r < 0 || r >= phi_R.rows()) throw InputError("point map", "entry " + std::to_string(m), "target " + std::to_string(r) + " out of range");
    pulled.row(m) = phi_R.row(r).head(k_R);
  }
  return phi_M.leftCols(k_M).transpose() * (mass_M.asDiagonal() * pulled);
}

std::vector<int> p2p_from_pullback_fmap(const Eigen::MatrixXd& C_RM, const Basis& phi_M, const Basis& phi_R,
                                        NearestMethod method, const mesh::Faces* faces_R) {
  const Eigen::Index kM = C_RM.rows(), kR = C_RM.cols();
  if (phi_M.cols() < kM || phi_R.cols() < kR) throw Error(ExitCode::kInternal, "p2p_from_pullback_fmap: basis too small");
  // As in ZoomOut: the image under C_RM of R's delta functions against M's, so that a C that is not
  // orthogonal (every C estimated from a map is somewhat shrunk) is not inverted through its transpose.
  RowMatrixXf targets = (phi_R.leftCols(kR) * C_RM.transpose()).cast<float>();
  RowMatrixXf queries = phi_M.leftCols(kM).cast<float>();
  return nearest_on_surface(queries, std::move(targets), method, faces_R);
}

}  // namespace rfcorr::fmap
