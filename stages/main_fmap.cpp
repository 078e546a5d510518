// rfcorr-fmap: the functional map induced by the prediction and its least-squares regularisation by the
// sparse matches (paper Eqs. 8, 13-16), with the point maps before and after. rfcorr-fmap unsupervised: the
// map without training that the learned ones are measured against and fall back to.
#include "api/chain.hpp"
#include "api/steps.hpp"
#include "eval/inputs.hpp"
#include "fmap/fmap_io.hpp"
#include "fmap/map_io.hpp"
#include "fmap/orientation.hpp"
#include "fmap/regularize.hpp"
#include "geodesic/solver.hpp"
#include "io/artifact.hpp"
#include "match/matches_io.hpp"
#include "match/problem.hpp"
#include "spectral/spectrum.hpp"
#include "stage/cli.hpp"
#include "util/error.hpp"
#include "util/log.hpp"
#include "wks/wks_io.hpp"

using namespace rfcorr;

namespace {

int unsupervised(int argc, char** argv) {
  fmap::UnsupervisedOptions options;
  std::string test, reference, test_wks, reference_wks, out;
  stage::Cli cli(stage::stage_info("fmap"), "unsupervised",
                 "Maps M to R without training: the functional map of the two shapes' WKS descriptors (descriptor\n"
                 "preservation, commutativity with the Laplacians and with the descriptors, and the orientation term\n"
                 "that keeps left and right; one exact k^2 solve), converted to a point map. Writes /map (int32 [|M|])\n"
                 "and /C (float64 [k, k]) with the map's confidence; rfcorr-refine refines it.");
  cli.add_path("--test", &test, "spectrum artifact of the test shape M");
  cli.add_path("--reference", &reference, "spectrum artifact of the reference R (or of N)");
  cli.add_path("--test-wks", &test_wks, "WKS artifact of M (rfcorr-wks)");
  cli.add_path("--reference-wks", &reference_wks, "WKS artifact of R, on the same grid");
  cli.add_path("--out", &out, "output map artifact (.h5)");
  cli.add_section("unsupervised", &options);
  return stage::run(cli, argc, argv, [&] {
    log::Timer total;
    const auto M = spectral::read_spectrum(test);
    const auto R = spectral::read_spectrum(reference);
    const auto wM = wks::read_wks_table(test_wks), wR = wks::read_wks_table(reference_wks);
    api::UnsupervisedMap u = api::unsupervised_map(M, R, wM, wR, options.map);
    fmap::RefinedMap record;
    record.map = std::move(u.map);
    record.C = std::move(u.C);
    record.confidence = api::point_map_confidence(M, R, record.map, options.confidence, "unsupervised",
                                                  test + " -> " + reference + ": the unsupervised map");
    record.seconds_total = total.seconds();
    io::ArtifactWriter writer(out, cli.provenance("map", {test, reference, test_wks, reference_wks}));
    fmap::write_refined_map(writer.root(), record);
    fmap::write_map_target(writer.root(), R.mesh);
    writer.commit();
  });
}

}  // namespace

int main(int argc, char** argv) {
  stage::tune_process(argv);
  if (argc > 1 && std::string(argv[1]) == "unsupervised") return unsupervised(argc - 1, argv + 1);
  fmap::RegularizeOptions options;
  geodesic::GeodesicsOptions geodesics;
  std::string test, reference, prediction, matches_file, reference_prediction, sym_file, out;
  stage::Cli cli(stage::stage_info("fmap"),
                 "Computes the functional map C_MR the prediction induces (Eq. 8; Eq. 18 without a reference), "
                 "regularises it with the weighted matches of rfcorr-gtmatch (Eq. 16, one k x k solve), and "
                 "converts both to point maps M -> R. Writes /C_pred and /C (float64 [k, k]), /map (the "
                 "regularised point map), /map_pred (C_pred's, unless fmap.pred_map is off) and /map_forest (the most "
                 "likely labels'), "
                 "int32 [|M|] indices of R.");
  cli.add_path("--test", &test, "spectrum artifact of the test shape M");
  cli.add_path("--reference", &reference, "spectrum artifact of the reference R (or of N)");
  cli.add_path("--prediction", &prediction, "prediction artifact of M");
  cli.add_path("--matches", &matches_file, "matches artifact (rfcorr-gtmatch); without it C = C_pred", false);
  cli.add_path("--reference-prediction", &reference_prediction, "prediction of N: match without a reference", false);
  cli.add_path("--sym", &sym_file,
               "symmetry map of the reference (rfcorr-symmetry): the regularised map keeps the side its "
               "orientation says is right (fmap.orientation)", false);
  cli.add_path("--out", &out, "output functional map artifact (.h5)");
  cli.add_section("fmap", &options);
  cli.add_section("geodesics", &geodesics);
  return stage::run(cli, argc, argv, [&] {
    log::Timer total;
    auto problem = match::load_problem(test, reference, prediction, reference_prediction);
    Eigen::MatrixXd C_pred = match::predicted_fmap(problem);
    const match::SparseMatches matches =
        matches_file.empty() ? match::SparseMatches{}
                             : match::read_matches(matches_file, problem.M.num_vertices(), problem.R.num_vertices());
    // The solvers only for the matches' landmark functions (and then the confidence reuses them).
    const api::ShapeSolvers solvers = matches.p.empty() ? api::ShapeSolvers() : api::make_solvers(problem, geodesics);
    auto result = api::regularized_map(problem, C_pred, matches, options, solvers);
    auto forest_map = match::forest_point_map(problem);
    fmap::SideDecision side;
    log::Timer side_timer;
    const auto sym = !sym_file.empty() && options.orientation.mode != fmap::OrientationMode::kNone
                         ? eval::read_trusted_symmetry(sym_file, problem.R.num_vertices(),
                                                       options.orientation.max_symmetry_residual)
                         : eval::VertexMap();
    if (!sym.empty()) side = api::decide_side(result.map_reg, problem.M, problem.R, sym, options.orientation, "");
    // Without a symmetry map the score still says whether the map came out mirrored (negative).
    if (sym.empty())
      side.score_before = side.score_after =
          fmap::orientation_score(problem.M.mesh, problem.M.eigenvectors, problem.M.mass, problem.R.mesh,
                                  result.map_reg, options.orientation.smoothing).global;
    const double seconds_side = side_timer.seconds();
    const fmap::MapConfidence confidence = api::point_map_confidence(
        problem.M, problem.R, result.map_reg, options.confidence, "fmap", test + " -> " + reference + ": the regularised map",
        solvers.M.get(), solvers.R.get());
    log::info("C " + std::to_string(result.C_reg.rows()) + "x" + std::to_string(result.C_reg.cols()) + " from " +
              std::to_string(matches.p.size()) + " matches in " + std::to_string(total.seconds()) + " s");

    std::vector<std::string> inputs = {test, reference, prediction};
    if (!matches_file.empty()) inputs.push_back(matches_file);
    if (!reference_prediction.empty()) inputs.push_back(reference_prediction);
    if (!sym_file.empty()) inputs.push_back(sym_file);
    fmap::FmapRecord record;
    record.map_forest = std::move(forest_map);
    record.num_matches = int(matches.p.size());
    record.reference_free = problem.reference_free();
    record.seconds_solver_setup = solvers.seconds_setup;
    record.orientation_term = options.orientation_weight > 0;
    record.side = side;
    record.side_decided = !sym_file.empty();
    record.seconds_orientation = seconds_side;
    record.confidence = confidence;
    record.seconds_total = total.seconds();
    io::ArtifactWriter writer(out, cli.provenance("fmap", inputs));
    fmap::write_fmap(writer.root(), result, record);
    fmap::write_map_target(writer.root(), problem.R.mesh);
    writer.commit();
  });
}
