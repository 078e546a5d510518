#include "fmap/zoomout.hpp"

#include "fmap/surface_nearest.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

namespace rfcorr::fmap {

void ZoomOutOptions::declare(config::OptionSet& s) {
  s.add("k_start", &k_start, "first spectral size of ZoomOut");
  s.add("k_end", &k_end, "last spectral size of ZoomOut (at most the number of eigenpairs)");
  s.add("step", &step, "increase of the spectral size per ZoomOut iteration");
  s.add("nearest", &nearest,
        "nearest-neighbour backend: auto (exact kd-tree up to 24 dimensions, surface search above), kdtree, brute "
        "(exact), surface");
}

std::vector<int> zoomout(const std::vector<int>& T0, const Basis& phi_M, const Eigen::VectorXd& mass_M,
                         const Basis& phi_R, const ZoomOutOptions& o, Eigen::MatrixXd* C_RM,
                         const mesh::Faces* faces_R) {
  const int K = int(std::min(phi_M.cols(), phi_R.cols()));
  if (o.k_start < 1 || o.step < 1 || o.k_end < o.k_start)
    throw UsageError("zoomout: need 1 <= k_start <= k_end and step >= 1");
  if (o.k_end > K)
    throw InputError("zoomout: k_end = " + std::to_string(o.k_end) + " but the spectra have only " + std::to_string(K) +
                     " eigenpairs");
  const NearestMethod method = parse_nearest_method(o.nearest);
  std::vector<int> T = T0;
  Eigen::MatrixXd C;
  log::Progress progress("zoomout", (o.k_end - o.k_start) / o.step + 1);
  for (int k = o.k_start;; k = std::min(k + o.step, o.k_end)) {
    C = pullback_fmap_from_p2p(T, phi_M, mass_M, phi_R, k, k);
    if (faces_R && (method == NearestMethod::kAuto || method == NearestMethod::kSurface)) {
      // The map changes little from one size to the next: descend from the previous map as well.
      RowMatrixXf queries = (phi_M.leftCols(k) * C).cast<float>();
      // With the warm start, a small coarse search suffices to catch what moved far (measured on TOSCA cats).
      T = SurfaceNearest(phi_R.leftCols(k).cast<float>(), *faces_R, {512, 2, 1}).query(queries, &T);
    } else {
      T = p2p_from_pullback_fmap(C, phi_M, phi_R, method, faces_R);
    }
    progress.advance();
    if (k == o.k_end) break;
  }
  if (C_RM) *C_RM = C;
  return T;
}

}  // namespace rfcorr::fmap
