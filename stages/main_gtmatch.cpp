// rfcorr-gtmatch: sparse, weighted matches between a test shape and a reference by game-theoretic matching
// of the prediction's candidates at the test shape's farthest point samples (paper Sec. 3.1, Eq. 15).
#include "api/chain.hpp"
#include "io/artifact.hpp"
#include "match/matches_io.hpp"
#include "sampling/index_list.hpp"
#include "stage/cli.hpp"
#include "util/log.hpp"

using namespace rfcorr;

int main(int argc, char** argv) {
  stage::tune_process(argv);
  match::SparseMatchingOptions options;
  geodesic::GeodesicsOptions geodesics;
  std::string test, reference, prediction, samples_file, reference_prediction, out;
  stage::Cli cli(stage::stage_info("gtmatch"),
                 "Selects sparse, weighted matches between the test shape M and the reference R: the candidates are "
                 "the predicted targets of M's farthest point samples (Eq. 15), the payoff rewards pairs of matches "
                 "that preserve geodesic distances, and the support of the game's equilibrium are the matches. "
                 "Only the distances among the samples on M and among the candidate targets on R are computed. "
                 "With --reference-prediction, R is a second unseen shape N and the candidates are the 20 most "
                 "likely points of N from the reference-free functional map (Sec. 3.2).");
  cli.add_path("--test", &test, "spectrum artifact of the test shape M");
  cli.add_path("--reference", &reference, "spectrum artifact of the reference R (or of N)");
  cli.add_path("--prediction", &prediction, "prediction artifact of M (rfcorr-predict or rfcorr-affinity)");
  cli.add_path("--samples", &samples_file, "farthest point samples of M (rfcorr-fps artifact or text)");
  cli.add_path("--reference-prediction", &reference_prediction, "prediction of N: match without a reference", false);
  cli.add_output("--out", &out, "output matches artifact (.h5)");
  cli.add_section("gtmatch", &options);
  cli.add_section("geodesics", &geodesics);
  return stage::run(cli, argc, argv, [&] {
    log::Timer total;
    auto problem = match::load_problem(test, reference, prediction, reference_prediction);
    auto samples = sampling::read_samples(samples_file, problem.M.mesh, test);
    const Eigen::MatrixXd C = problem.reference_free() ? match::predicted_fmap(problem) : Eigen::MatrixXd();
    const api::ShapeSolvers solvers = api::make_solvers(problem, geodesics);
    const match::SparseMatches result = api::game_matches(problem, samples, C, options, solvers);
    log::info(std::to_string(result.p.size()) + " matches from " + std::to_string(result.num_candidates) +
              " candidates at " + std::to_string(samples.size()) + " samples (" + std::to_string(result.num_targets) +
              " targets on R) in " + std::to_string(total.seconds()) + " s");

    std::vector<std::string> inputs = {test, reference, prediction, samples_file};
    if (!reference_prediction.empty()) inputs.push_back(reference_prediction);
    io::ArtifactWriter w(out, cli.provenance("matches", inputs));
    match::write_matches(w.root(), result,
                         {int(samples.size()), problem.reference_free(), geodesic::method_name(geodesics.method),
                          solvers.seconds_setup, total.seconds()});
    w.commit();
  });
}
