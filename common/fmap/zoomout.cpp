#include "fmap/zoomout.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <numeric>
#include <random>

#include "fmap/surface_nearest.hpp"
#include "geodesic/coverage.hpp"
#include "mesh/geometry.hpp"
#include "util/error.hpp"
#include "util/log.hpp"
#include "util/random.hpp"

namespace rfcorr::fmap {

void ZoomOutOptions::declare(config::OptionSet& s) {
  s.add("k_start", &k_start, "first spectral size of ZoomOut").at_least(1);
  s.add("k_end", &k_end, "last spectral size of ZoomOut (at most the number of eigenpairs)").at_least(1);
  s.add("step", &step, "increase of the spectral size per ZoomOut iteration").at_least(1);
  s.relation("k_start <= k_end", [this]() -> std::string {
    if (k_start <= k_end) return "";
    return "k_start = " + std::to_string(k_start) + " must be at most k_end = " + std::to_string(k_end);
  });
  s.add_enum("nearest", &nearest, nearest_method_names(),
             "nearest-neighbour backend: auto (exact: kd-tree up to 24 dimensions, brute force above), kdtree, "
             "brute, surface (approximate, fast, can stop in local minima)");
  s.add_enum("final_nearest", &final_nearest, final_nearest_names(),
        "the last step's search of every vertex of M among every vertex of R: surface (brute force over a seeded "
        "sixteenth of R, at least 2,048 vertices, then steepest descent along R's edges from the 8 best; at 52K "
        "vertices 3x less work than exact, and the targets differ on ~3% of the vertices, by about one edge) or "
        "exact (the backend of `nearest`)");
  s.add("num_samples", &num_samples,
        "vertices of each shape the intermediate steps use (seeded uniform samples; 0 = all); the last step maps every vertex of M among every vertex of R")
      .at_least(0);
  s.add("partial_below", &partial_below,
        "a test shape whose input map covers less than this share of R's area is taken for a part of it: ZoomOut "
        "then matches M's first ceil(share x k) eigenpairs to R's first k (a part's spectrum is denser); 0 = always "
        "square")
      .at_least(0.0)
      .at_most(1.0);
  s.add("seed", &seed, "seed of the vertex sample");
  s.add("keep_input_within", &keep_input_within,
        "where ZoomOut moved a vertex's target by at most this distance (Euclidean, in units of sqrt(Area(R)) as the "
        "errors are), keep the input map's target, then take one more step at k_end from the merged map: ZoomOut from a "
        "small spectral size mends whole regions (a flipped limb) but drifts where the input was already precise "
        "(docs/regularisation.md); 0 = plain ZoomOut")
      .at_least(0.0);
  orientation.declare(s, "");
  s.add("orientation_retry", &orientation_retry,
        "with orientation = global and a symmetry map: when the refined map's confidence is below 1, refine again "
        "with orientation = local and keep the map of higher confidence");
  s.add_enum("orientation_at", &orientation_at, orientation_at_names(),
             "where rfcorr-refine decides the side (with --sym): before ZoomOut, after it, or both");
  confidence.declare(s);
}

namespace {
// Exact unless the surface search is asked for explicitly and the targets are the vertices of faces_R.
std::vector<int> nearest_targets(const RowMatrixXf& queries, RowMatrixXf targets, NearestMethod method,
                                 const mesh::Faces* faces_R) {
  if (method == NearestMethod::kSurface && faces_R) return SurfaceNearest(std::move(targets), *faces_R).query(queries);
  if (method == NearestMethod::kSurface) method = NearestMethod::kAuto;
  if (method == NearestMethod::kAuto)
    method = targets.cols() <= NearestNeighbors::kKdTreeMaxDimension ? NearestMethod::kKdTree : NearestMethod::kBruteForce;
  return NearestNeighbors(std::move(targets), method).query(queries);
}

std::vector<int> seeded_sample(int n, int count, uint64_t seed) {
  std::mt19937_64 generator(seed);
  return util::seeded_sorted_subset(n, count, generator);
}
}  // namespace

double image_share(const std::vector<int>& T, const mesh::TriMesh* mesh_R) {
  // A point cloud has no area to measure a share of: it is taken for whole (square ZoomOut).
  const double share = mesh_R ? geodesic::covered_fraction(*mesh_R, T) : 1.0;
  return share < 0 ? 1.0 : share;
}

std::vector<int> zoomout(const std::vector<int>& T0, const Basis& phi_M, const Eigen::VectorXd& mass_M,
                         const Basis& phi_R, const ZoomOutOptions& o, Eigen::MatrixXd* C_RM,
                         const mesh::TriMesh* mesh_R) {
  const mesh::Faces* faces_R = mesh_R ? &mesh_R->F : nullptr;
  const int K = int(std::min(phi_M.cols(), phi_R.cols()));
  if (o.k_start < 1 || o.step < 1 || o.k_end < o.k_start)
    throw UsageError("zoomout: need 1 <= k_start <= k_end and step >= 1");
  if (o.k_end > K)
    throw InputError("zoomout: k_end = " + std::to_string(o.k_end) + " but the spectra have only " + std::to_string(K) +
                     " eigenpairs");
  if (Eigen::Index(T0.size()) != phi_M.rows() || mass_M.size() != phi_M.rows())
    throw Error(ExitCode::kInternal, "zoomout: the map, basis and mass of M differ in size");
  if (o.keep_input_within > 0 && (!mesh_R || mesh_R->V.rows() != phi_R.rows()))
    throw UsageError("zoomout: refine.keep_input_within needs R's mesh (set it to 0 for plain ZoomOut)");
  const NearestMethod method = o.nearest;
  // Both shapes sampled for the intermediate steps (as ZoomOut's authors do): a functional map needs well-spread
  // points, not all of them. The last conversion maps every vertex of M among every vertex of R.
  const std::vector<int> sample = seeded_sample(int(phi_M.rows()), o.num_samples, o.seed);
  const std::vector<int> sample_R = seeded_sample(int(phi_R.rows()), o.num_samples, o.seed + 1);
  const Eigen::Index S = Eigen::Index(sample.size());
  Basis phi_S(S, phi_M.cols()), phi_SR(Eigen::Index(sample_R.size()), phi_R.cols());
  for (size_t j = 0; j < sample_R.size(); ++j) phi_SR.row(Eigen::Index(j)) = phi_R.row(sample_R[j]);
  Eigen::VectorXd mass_S(S);
  std::vector<int> T_S(sample.size());  // vertices of R
  for (Eigen::Index i = 0; i < S; ++i) {
    const int v = sample[size_t(i)], r = T0[size_t(v)];
    if (r < 0 || r >= phi_R.rows())
      throw InputError("point map", "entry " + std::to_string(v), "target " + std::to_string(r) + " out of range");
    phi_S.row(i) = phi_M.row(v);
    mass_S[i] = mass_M[v];
    T_S[size_t(i)] = r;
  }
  // A part of R: its spectrum is denser by 1 / share, so M's first share x k eigenpairs span what R's first k
  // do on the part. Whole shapes stay square.
  const double share = o.partial_below > 0 ? image_share(T0, mesh_R) : 1.0;
  const bool partial = share < o.partial_below;
  auto k_of_M = [&](int k) { return partial ? std::clamp(int(std::ceil(share * k)), std::min(k, 5), k) : k; };
  if (partial)
    log::info("zoomout: the input map covers " + std::to_string(int(std::lround(100 * share))) +
              "% of R's area: partial ZoomOut, M's first " + std::to_string(k_of_M(o.k_end)) + " eigenpairs against R's " +
              std::to_string(o.k_end));
  // C_RM = argmin_C sum_s a_s |Phi_M(s, :k_M) C - Phi_R(T(s), :k)|^2, the pull-back of the map on the sample
  // (with every vertex, Phi_M^T A Phi_M = I and this is exactly Phi_M^T A Pi Phi_R).
  auto pullback_on_sample = [&](int k) {
    Eigen::MatrixXd pulled(S, k);
    for (Eigen::Index i = 0; i < S; ++i) pulled.row(i) = phi_R.row(T_S[size_t(i)]).head(k);
    const auto B = phi_S.leftCols(k_of_M(k));
    const Eigen::MatrixXd weighted = mass_S.asDiagonal() * B;
    Eigen::MatrixXd fitted = (weighted.transpose() * B).ldlt().solve(weighted.transpose() * pulled);
    if (!fitted.allFinite())
      throw NumericalError("zoomout: the sampled basis is singular at k = " + std::to_string(k) + " (raise refine.num_samples)");
    return fitted;
  };
  Eigen::MatrixXd C;
  log::Progress progress("zoomout", (o.k_end - o.k_start) / o.step + 2 + (o.keep_input_within > 0));
  for (int k = o.k_start;; k = std::min(k + o.step, o.k_end)) {
    C = pullback_on_sample(k);
    const Eigen::MatrixXd B = phi_S.leftCols(k_of_M(k));
    progress.advance();
    if (k == o.k_end) break;
    RowMatrixXf targets = (phi_SR.leftCols(k) * C.transpose()).cast<float>();
    std::vector<int> nearest = nearest_targets(B.cast<float>(), std::move(targets), method,
                                               sample_R.size() == size_t(phi_R.rows()) ? faces_R : nullptr);
    for (size_t i = 0; i < nearest.size(); ++i) T_S[i] = sample_R[size_t(nearest[i])];
  }
  // The last conversion maps every vertex of M among every vertex of R.
  auto convert_all = [&](const Eigen::MatrixXd& C_k) {
    RowMatrixXf targets = (phi_R.leftCols(o.k_end) * C_k.transpose()).cast<float>();
    if (o.final_nearest == FinalNearest::kSurface && faces_R) {
      // The embedding is smooth at the scale of R's edges (the k_end-th eigenfunction's wavelength is tens of
      // edges), so a descent from the best points of a fine subset lands on the nearest vertex or beside it.
      SurfaceNearestOptions surface;
      surface.coarse_points = std::max(2048, int(phi_R.rows() / 16));
      surface.seeds = 8;
      return SurfaceNearest(std::move(targets), *faces_R, surface).query(phi_M.leftCols(k_of_M(o.k_end)).cast<float>());
    }
    return nearest_targets(phi_M.leftCols(k_of_M(o.k_end)).cast<float>(), std::move(targets), method, faces_R);
  };
  std::vector<int> T = convert_all(C);
  if (o.keep_input_within > 0) {
    // ZoomOut rebuilds the map from its first k_start eigenpairs up: that mends whole regions the input had
    // wrong, and loses some of the detail of an input that was right. Where the two are close, the input's
    // target stands; the step at k_end then makes the merged map smooth across the seams.
    const double limit = o.keep_input_within / mesh::unit_area_scale(*mesh_R);
    for (size_t i = 0; i < T.size(); ++i)
      if ((mesh_R->V.row(T0[i]) - mesh_R->V.row(T[i])).norm() <= limit) T[i] = T0[i];
    for (Eigen::Index i = 0; i < S; ++i) T_S[size_t(i)] = T[size_t(sample[size_t(i)])];
    progress.advance();
    T = convert_all(pullback_on_sample(o.k_end));
  }
  progress.advance();
  if (C_RM) {  // the pull-back of the final map (the loop's last C saw only R's sample)
    for (Eigen::Index i = 0; i < S; ++i) T_S[size_t(i)] = T[size_t(sample[size_t(i)])];
    *C_RM = pullback_on_sample(o.k_end);
  }
  return T;
}

}  // namespace rfcorr::fmap
