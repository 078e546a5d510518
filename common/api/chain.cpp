#include "api/chain.hpp"

#include <algorithm>
#include <cstdio>

#include "api/steps.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

namespace rfcorr::api {

ShapeSolvers make_solvers(const match::MatchingProblem& problem, const geodesic::GeodesicsOptions& options) {
  log::Timer setup;
  ShapeSolvers s;
  s.M = geodesic::make_solver(problem.M.mesh, options.method, options.heat);
  s.R = geodesic::make_solver(problem.R.mesh, options.method, options.heat);
  s.seconds_setup = setup.seconds();
  return s;
}

match::SparseMatches game_matches(const match::MatchingProblem& problem, const std::vector<int>& samples,
                                  const Eigen::MatrixXd& C_pred, const match::SparseMatchingOptions& options,
                                  const ShapeSolvers& solvers) {
  auto candidates = match::predicted_candidates(problem, C_pred, samples, options.max_candidates_per_sample,
                                                options.min_probability);
  match::SparseMatchingOptions used = options;
  if (used.scale_search_min < 1) {
    double extra = 0;
    const bool part = may_be_part(problem.M, problem.R, options.scale_search_boundary, &extra);
    if (problem.M.point_cloud() || problem.R.point_cloud())
      log::info("a point cloud is taken as whole (distance scale 1)");
    else
      log::info("boundary of M longer than R's by " + std::to_string(extra) +
                (part ? ": M may be a part, its distance scale is searched" : ": M is taken as whole (distance scale 1)"));
    if (!part) used.scale_search_min = 1;
  }
  return match::sparse_matching(std::move(candidates), samples, *solvers.M, *solvers.R, used);
}

fmap::RegularizedMap regularized_map(const match::MatchingProblem& problem, const Eigen::MatrixXd& C_pred,
                                     const match::SparseMatches& matches, const fmap::RegularizeOptions& options,
                                     const ShapeSolvers& solvers) {
  const bool any = !matches.p.empty();
  // Both meshes: the orientation term (fmap.orientation_weight > 0) needs them.
  return fmap::regularize(C_pred, problem.M.eigenvectors, problem.M.mass, problem.R.eigenvectors, problem.R.mass,
                          matches.p, matches.q, matches.weight, any ? solvers.M.get() : nullptr,
                          any ? solvers.R.get() : nullptr, options, &problem.R.mesh.F, &problem.M.mesh,
                          &problem.R.mesh, matches.distance_scale);
}

fmap::SideDecision decide_side(std::vector<int>& map, const spectral::Spectrum& M, const spectral::Spectrum& R,
                               const std::vector<int>& sym, const fmap::OrientationOptions& options,
                               const std::string& when) {
  fmap::SideDecision d = fmap::choose_side(map, M.mesh, M.eigenvectors, M.mass, R.mesh, sym, options);
  log::info("orientation " + (when.empty() ? std::string() : when + " ") + std::to_string(d.score_before) + " -> " +
            std::to_string(d.score_after) + (d.mirrored_whole ? " (mirrored whole)" : "") + ", " +
            std::to_string(100 * d.mirrored_area) + "% of the area on the mirror side");
  return d;
}

ZoomOutMap zoomout_map(const spectral::Spectrum& M, const spectral::Spectrum& R, std::vector<int> start,
                       const fmap::ZoomOutOptions& options, const std::vector<int>* sym) {
  ZoomOutMap z;
  if (sym && options.orientation_at != fmap::OrientationAt::kAfter)
    z.before = decide_side(start, M, R, *sym, options.orientation, "before ZoomOut");
  fmap::ZoomOutOptions used = options;
  // The share a map's image covers of a point cloud's local triangles (or of a surface, from a cloud) says
  // nothing of parts: 75% on FAUST_r's pairs of clouds, whose maps are whole.
  if (M.point_cloud() || R.point_cloud()) used.partial_below = 0;
  z.k_end = std::min({used.k_end, M.num_eigenpairs(), R.num_eigenpairs()});
  z.map = fmap::zoomout(start, M.eigenvectors, M.mass, R.eigenvectors, used, &z.C, &R.mesh);
  if (sym && options.orientation_at != fmap::OrientationAt::kBefore)
    z.after = decide_side(z.map, M, R, *sym, options.orientation, "after ZoomOut");
  return z;
}

RefinedZoomOut refine_map(const spectral::Spectrum& M, const spectral::Spectrum& R, const std::vector<int>& start,
                          const fmap::ZoomOutOptions& options, const std::vector<int>* sym,
                          const geodesic::DistanceSolver* heat_M, const geodesic::DistanceSolver* heat_R) {
  // One pair of solvers for both candidates' confidences.
  std::unique_ptr<geodesic::DistanceSolver> own_M, own_R;
  const geodesic::DistanceSolver* solver_M = &confidence_solver(heat_M, M.mesh, own_M);
  const geodesic::DistanceSolver* solver_R = &confidence_solver(heat_R, R.mesh, own_R);
  RefinedZoomOut r;
  r.zoomed = zoomout_map(M, R, start, options, sym);
  r.confidence = measure_point_map_confidence(M, R, r.zoomed.map, options.confidence, solver_M, solver_R);
  if (!sym || !options.orientation_retry || options.orientation.mode != fmap::OrientationMode::kGlobal ||
      r.confidence.value >= 1)
    return r;
  fmap::ZoomOutOptions local = options;
  local.orientation.mode = fmap::OrientationMode::kLocal;
  ZoomOutMap other = zoomout_map(M, R, start, local, sym);
  const fmap::MapConfidence c = measure_point_map_confidence(M, R, other.map, options.confidence, solver_M, solver_R);
  r.retried = true;
  r.took_local = c.value > r.confidence.value;
  char text[160];
  std::snprintf(text, sizeof text,
                "ZoomOut with the side decided vertex by vertex (refine.orientation_retry): confidence %.3f "
                "against %.3f, %s",
                c.value, r.confidence.value, r.took_local ? "kept" : "not kept");
  log::info(text);
  if (r.took_local) {
    r.zoomed = std::move(other);
    r.confidence = c;
  }
  return r;
}

UnsupervisedMap unsupervised_map(const spectral::Spectrum& M, const spectral::Spectrum& R, const wks::WksTable& wks_M,
                                 const wks::WksTable& wks_R, const fmap::DescriptorMapOptions& options) {
  if (wks_M.num_vertices() != M.num_vertices() || wks_R.num_vertices() != R.num_vertices())
    throw InputError("unsupervised map: a WKS table has " + std::to_string(wks_M.num_vertices()) + " / " +
                     std::to_string(wks_R.num_vertices()) + " vertices, its spectrum " +
                     std::to_string(M.num_vertices()) + " / " + std::to_string(R.num_vertices()));
  if (wks_M.num_energies() != wks_R.num_energies() || wks_M.num_k() != wks_R.num_k())
    throw InputError("unsupervised map: the two WKS tables have different grids (" +
                     std::to_string(wks_M.num_energies()) + " and " + std::to_string(wks_R.num_energies()) +
                     " energies): compute both with the same wks section");
  log::Timer timer;
  const fmap::DescriptorShape sM{&M.mesh, &M.eigenvectors, &M.mass, &M.eigenvalues,
                                 fmap::wks_descriptors(wks_M, options.num_descriptors)};
  const fmap::DescriptorShape sR{&R.mesh, &R.eigenvectors, &R.mass, &R.eigenvalues,
                                 fmap::wks_descriptors(wks_R, options.num_descriptors)};
  UnsupervisedMap u;
  u.C = fmap::descriptor_fmap(sM, sR, options);
  u.map = fmap::p2p_from_fmap(u.C, M.eigenvectors, R.eigenvectors, fmap::NearestMethod::kAuto, &R.mesh.F);
  log::info("descriptor map " + std::to_string(u.C.rows()) + "x" + std::to_string(u.C.cols()) + " in " +
            std::to_string(timer.seconds()) + " s");
  return u;
}

}  // namespace rfcorr::api
