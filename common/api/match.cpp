#include "api/match.hpp"

#include <cmath>
#include <sstream>

#include "api/steps.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

namespace rfcorr::api {

MatchMethod parse_match_method(const std::string& name, const std::string& origin) {
  if (name == "forest") return MatchMethod::kForest;
  if (name == "regularized" || name == "regularised") return MatchMethod::kRegularized;
  if (name == "zoomout") return MatchMethod::kZoomOut;
  throw UsageError(origin + " = '" + name + "': expected forest, regularized or zoomout");
}

std::string method_name(MatchMethod method) {
  switch (method) {
    case MatchMethod::kForest: return "forest";
    case MatchMethod::kRegularized: return "regularized";
    case MatchMethod::kZoomOut: return "zoomout";
  }
  return "?";
}

match::MatchingProblem make_problem(spectral::Spectrum M, spectral::Spectrum R, match::PredictionFile X_M,
                                    std::vector<int> label_of_R, const std::string& test_name,
                                    const std::string& reference_name) {
  match::MatchingProblem p;
  p.M = std::move(M);
  p.R = std::move(R);
  p.prediction_M = std::move(X_M);
  p.label_of_R = std::move(label_of_R);
  match::check_problem(p, {test_name, reference_name, "prediction", ""});
  return p;
}

namespace {
std::string seconds_text(double s) {
  std::ostringstream o;
  o.precision(s < 10 ? 2 : 3);
  o << s << " s";
  return o.str();
}
}  // namespace

MatchResult match_to_reference(const match::MatchingProblem& problem, MatchMethod method, const MatchOptions& o) {
  MatchResult r;
  r.method = method;
  r.map_forest = match::forest_point_map(problem);
  if (method == MatchMethod::kForest) {
    r.map = r.map_forest;
    return r;
  }
  log::Timer total;
  // rfcorr-fps samples the spectrum artifact's (unit-area) mesh in the pipelines; so does this.
  r.samples = farthest_points(problem.M.mesh, o.fps).samples;
  Eigen::MatrixXd C;
  if (problem.reference_free()) C = match::predicted_fmap(problem);
  auto candidates = match::predicted_candidates(problem, C, r.samples, o.gtmatch.max_candidates_per_sample,
                                                o.gtmatch.min_probability);
  log::Timer setup;
  auto solver_M = geodesic::make_solver(problem.M.mesh, o.geodesics.method, o.geodesics.heat);
  auto solver_R = geodesic::make_solver(problem.R.mesh, o.geodesics.method, o.geodesics.heat);
  const double seconds_setup = setup.seconds();
  r.matches = match::sparse_matching(candidates, r.samples, *solver_M, *solver_R, o.gtmatch);
  r.seconds_matching = total.seconds();
  // The rest costs mostly the landmark functions: one distance map per match on each shape, at the rate the
  // game's distances just took (samples on M, candidate targets on R).
  const double sources_done = double(r.samples.size() + size_t(r.matches.num_targets));
  const double per_source = sources_done > 0 ? r.matches.seconds_distances / sources_done : 0;
  const double left = 2.0 * double(r.matches.p.size()) * per_source + 0.5 * seconds_setup;
  log::info("regularisation: " + std::to_string(r.matches.p.size()) + " matches at " + std::to_string(r.samples.size()) +
            " samples in " + seconds_text(r.seconds_matching) + "; about " + seconds_text(left) +
            " left (functional map and point map)");

  log::Timer reg;
  Eigen::MatrixXd C_pred = match::predicted_fmap(problem);
  auto result = fmap::regularize(C_pred, problem.M.eigenvectors, problem.M.mass, problem.R.eigenvectors,
                                 problem.R.mass, r.matches.p, r.matches.q, r.matches.weight,
                                 r.matches.p.empty() ? nullptr : solver_M.get(),
                                 r.matches.p.empty() ? nullptr : solver_R.get(), o.fmap, &problem.R.mesh.F);
  r.seconds_regularization = reg.seconds();
  r.C_pred = std::move(result.C_pred);
  r.C = std::move(result.C_reg);
  r.map_pred = std::move(result.map_pred);
  r.map_regularized = std::move(result.map_reg);
  log::info("regularised in " + seconds_text(r.seconds_matching + r.seconds_regularization) + " (estimate was " +
            seconds_text(r.seconds_matching + left) + ")");
  if (method == MatchMethod::kRegularized) {
    r.map = r.map_regularized;
    return r;
  }
  log::Timer zoom;
  r.map_zoomout = fmap::zoomout(r.map_regularized, problem.M.eigenvectors, problem.M.mass, problem.R.eigenvectors,
                                o.refine, &r.C_zoomout, &problem.R.mesh.F);
  r.seconds_zoomout = zoom.seconds();
  log::info("ZoomOut " + std::to_string(o.refine.k_start) + " -> " + std::to_string(o.refine.k_end) + " in " +
            seconds_text(r.seconds_zoomout));
  r.map = r.map_zoomout;
  return r;
}

}  // namespace rfcorr::api
