#include "api/chain.hpp"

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
  return match::sparse_matching(std::move(candidates), samples, *solvers.M, *solvers.R, options);
}

fmap::RegularizedMap regularized_map(const match::MatchingProblem& problem, const Eigen::MatrixXd& C_pred,
                                     const match::SparseMatches& matches, const fmap::RegularizeOptions& options,
                                     const ShapeSolvers& solvers) {
  const bool any = !matches.p.empty();
  // Both meshes: the orientation term (fmap.orientation_weight > 0) needs them.
  return fmap::regularize(C_pred, problem.M.eigenvectors, problem.M.mass, problem.R.eigenvectors, problem.R.mass,
                          matches.p, matches.q, matches.weight, any ? solvers.M.get() : nullptr,
                          any ? solvers.R.get() : nullptr, options, &problem.R.mesh.F, &problem.M.mesh,
                          &problem.R.mesh);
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
  z.map = fmap::zoomout(start, M.eigenvectors, M.mass, R.eigenvectors, options, &z.C, &R.mesh);
  if (sym && options.orientation_at != fmap::OrientationAt::kBefore)
    z.after = decide_side(z.map, M, R, *sym, options.orientation, "after ZoomOut");
  return z;
}

}  // namespace rfcorr::api
