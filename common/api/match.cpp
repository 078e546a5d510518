#include "api/match.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "api/chain.hpp"
#include "api/steps.hpp"
#include "eval/inputs.hpp"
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

match::MatchingProblem make_problem(spectral::Spectrum M, spectral::Spectrum R, match::Prediction X_M,
                                    std::vector<int> label_of_R, const std::string& test_name,
                                    const std::string& reference_name, std::optional<match::Prediction> X_R) {
  if (X_R && !label_of_R.empty())
    throw UsageError("a labelling of " + reference_name +
                     " was given for matching without a reference: there the labels relate the two predictions, and "
                     "no vertex of " + reference_name + " carries one");
  match::MatchingProblem p;
  p.M = std::move(M);
  p.R = std::move(R);
  p.prediction_M = std::move(X_M);
  p.prediction_R = std::move(X_R);
  p.label_of_R = std::move(label_of_R);
  match::check_problem(p, {test_name, reference_name, "prediction", "prediction of " + reference_name});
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

namespace {
// The symmetry map when a section's side decision uses it, as rfcorr-fmap and rfcorr-refine read their --sym:
// not at orientation mode none, and not when its quality check is above the section's limit (a warning).
const std::vector<int>* usable_symmetry(const ReferenceSymmetry& s, const fmap::OrientationOptions& o,
                                        MatchResult& r) {
  if (s.map.empty() || o.mode == fmap::OrientationMode::kNone) return nullptr;
  if (s.mean_residual && !(*s.mean_residual <= o.max_symmetry_residual)) {
    const std::string message = eval::untrusted_symmetry_message(s.source, *s.mean_residual, o.max_symmetry_residual);
    if (std::find(r.warnings.begin(), r.warnings.end(), message) == r.warnings.end()) {
      log::warn(message);
      r.warnings.push_back(message);
    }
    return nullptr;
  }
  return &s.map;
}

}  // namespace

MatchResult match_to_reference(const match::MatchingProblem& problem, MatchMethod method, const MatchOptions& o,
                               const std::string& what, const ReferenceSymmetry& symmetry) {
  if (!symmetry.map.empty() && int(symmetry.map.size()) != problem.R.num_vertices())
    throw InputError(symmetry.source, "", "the symmetry map has " + std::to_string(symmetry.map.size()) +
                                              " entries, but the reference has " +
                                              std::to_string(problem.R.num_vertices()) + " vertices");
  MatchResult r;
  r.method = method;
  r.map_forest = match::forest_point_map(problem);
  ShapeSolvers solvers;  // set up for the game, reused by the regularisation and the confidence
  auto confident = [&](const fmap::ConfidenceOptions& c, const char* section) {
    r.confidence = point_map_confidence(problem.M, problem.R, r.map, c, section, what, solvers.M.get(), solvers.R.get());
    return r;
  };
  if (method == MatchMethod::kForest) {
    r.map = r.map_forest;
    return confident(o.fmap.confidence, "fmap");
  }
  log::Timer total;
  // rfcorr-fps samples the spectrum artifact's (unit-area) mesh in the pipelines; so does this.
  r.samples = farthest_points(problem.M.mesh, o.fps).samples;
  // Without a reference the candidates come from C_pred (Eq. 18), which the regularisation starts from too.
  Eigen::MatrixXd C_pred;
  if (problem.reference_free()) C_pred = match::predicted_fmap(problem);
  solvers = make_solvers(problem, o.geodesics);
  r.matches = game_matches(problem, r.samples, C_pred, o.gtmatch, solvers);
  r.seconds_matching = total.seconds();
  // The rest costs mostly the landmark functions: one distance map per match on each shape, at the rate the
  // game's distances just took (samples on M, candidate targets on R).
  const double sources_done = double(r.samples.size() + size_t(r.matches.num_targets));
  const double per_source = sources_done > 0 ? r.matches.seconds_distances / sources_done : 0;
  const double left = 2.0 * double(r.matches.p.size()) * per_source + 0.5 * solvers.seconds_setup;
  log::info("regularisation: " + std::to_string(r.matches.p.size()) + " matches at " + std::to_string(r.samples.size()) +
            " samples in " + seconds_text(r.seconds_matching) + "; about " + seconds_text(left) +
            " left (functional map and point map)");

  log::Timer reg;
  if (!problem.reference_free()) C_pred = match::predicted_fmap(problem);
  auto result = regularized_map(problem, C_pred, r.matches, o.fmap, solvers);
  r.seconds_regularization = reg.seconds();
  r.C_pred = std::move(result.C_pred);
  r.C = std::move(result.C_reg);
  r.map_pred = std::move(result.map_pred);
  r.map_regularized = std::move(result.map_reg);
  // rfcorr-fmap --sym: the side of the regularised map, before its confidence and before ZoomOut starts from it.
  if (const std::vector<int>* sym = usable_symmetry(symmetry, o.fmap.orientation, r)) {
    r.side = decide_side(r.map_regularized, problem.M, problem.R, *sym, o.fmap.orientation, "");
    r.side_decided = true;
  }
  log::info("regularised in " + seconds_text(r.seconds_matching + r.seconds_regularization) + " (estimate was " +
            seconds_text(r.seconds_matching + left) + ")");
  if (method == MatchMethod::kRegularized) {
    r.map = r.map_regularized;
    return confident(o.fmap.confidence, "fmap");
  }
  log::Timer zoom;
  // rfcorr-refine --sym: the side before and/or after ZoomOut, as refine.orientation_at says.
  const std::vector<int>* sym = usable_symmetry(symmetry, o.refine.orientation, r);
  r.side_decided_zoomout = sym != nullptr;
  RefinedZoomOut refined =
      refine_map(problem.M, problem.R, r.map_regularized, o.refine, sym, solvers.M.get(), solvers.R.get());
  ZoomOutMap& zoomed = refined.zoomed;
  r.side_retried_zoomout = refined.retried;
  r.side_local_zoomout = refined.took_local;
  r.map_zoomout = std::move(zoomed.map);
  r.C_zoomout = std::move(zoomed.C);
  r.side_before_zoomout = zoomed.before;
  r.side_after_zoomout = zoomed.after;
  r.seconds_zoomout = zoom.seconds();
  log::info("ZoomOut " + std::to_string(std::min(o.refine.k_start, zoomed.k_end)) + " -> " +
            std::to_string(zoomed.k_end) + " in " +
            seconds_text(r.seconds_zoomout));
  r.map = r.map_zoomout;
  r.confidence = refined.confidence;
  report_confidence(r.confidence, o.refine.confidence, "refine", what);
  return r;
}

std::vector<std::string> map_output_names(const std::vector<std::string>& test_paths) {
  namespace fs = std::filesystem;
  std::vector<std::string> names;
  std::map<std::string, std::vector<size_t>> by_stem;
  for (size_t i = 0; i < test_paths.size(); ++i) {
    names.push_back(fs::path(test_paths[i]).stem().string());
    by_stem[names.back()].push_back(i);
  }
  // Resolved paths, so that the same file under two names is seen as one.
  auto resolved = [&](size_t i) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(test_paths[i]), ec);
    return ec ? fs::absolute(test_paths[i]).lexically_normal() : p;
  };
  for (const auto& [stem, tests] : by_stem) {
    if (tests.size() < 2) continue;
    std::vector<fs::path> paths;
    for (size_t i : tests) paths.push_back(resolved(i));
    fs::path common = paths.front().parent_path();
    for (const auto& p : paths)
      while (!common.empty() && std::mismatch(common.begin(), common.end(), p.begin(), p.end()).first != common.end())
        common = common.parent_path() == common ? fs::path() : common.parent_path();
    for (size_t k = 0; k < tests.size(); ++k) {
      const fs::path relative = paths[k].lexically_relative(common);
      names[tests[k]] = (relative.parent_path() / relative.stem()).generic_string();
    }
  }
  std::map<std::string, size_t> first;
  for (size_t i = 0; i < names.size(); ++i) {
    const auto [at, fresh] = first.emplace(names[i], i);
    if (fresh) continue;
    const std::string& other = test_paths[at->second];
    if (resolved(at->second) == resolved(i))
      throw UsageError("--test names one mesh twice: " + other + " and " + test_paths[i] + " (give each test once)");
    throw UsageError("--test " + other + " and --test " + test_paths[i] + " would both write their maps to " + names[i] +
                     ".map.txt: rename one of them (the maps are named by the test's stem, and by its folders when "
                     "stems coincide)");
  }
  return names;
}

}  // namespace rfcorr::api
