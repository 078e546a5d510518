// rfcorr-fmap: the functional map induced by the prediction and its least-squares regularisation by the
// sparse matches (paper Eqs. 8, 13-16), with the point maps before and after.
#include "eval/inputs.hpp"
#include "fmap/orientation.hpp"
#include "fmap/regularize.hpp"
#include "geodesic/solver.hpp"
#include "io/artifact.hpp"
#include "match/problem.hpp"
#include "stage/cli.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

using namespace rfcorr;

int main(int argc, char** argv) {
  stage::tune_process(argv);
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
    std::vector<int> p, q;
    std::vector<double> w;
    if (!matches_file.empty()) {
      io::ArtifactReader r(matches_file, "matches");
      Eigen::VectorXi pv = io::read_vector<int32_t>(r.root(), "p"), qv = io::read_vector<int32_t>(r.root(), "q", pv.size());
      Eigen::VectorXd wv = io::read_vector<double>(r.root(), "weight", pv.size());
      for (Eigen::Index i = 0; i < pv.size(); ++i) {
        if (pv[i] < 0 || pv[i] >= problem.M.num_vertices() || qv[i] < 0 || qv[i] >= problem.R.num_vertices())
          throw InputError(matches_file, "match " + std::to_string(i), "vertex out of range for these shapes");
        p.push_back(pv[i]);
        q.push_back(qv[i]);
        w.push_back(wv[i]);
      }
    }
    log::Timer setup;
    std::unique_ptr<geodesic::DistanceSolver> solver_M, solver_R;
    if (!p.empty()) {
      solver_M = geodesic::make_solver(problem.M.mesh, geodesics.method, geodesics.heat);
      solver_R = geodesic::make_solver(problem.R.mesh, geodesics.method, geodesics.heat);
    }
    const double seconds_setup = setup.seconds();
    auto result = fmap::regularize(C_pred, problem.M.eigenvectors, problem.M.mass, problem.R.eigenvectors,
                                   problem.R.mass, p, q, w, solver_M.get(), solver_R.get(), options, &problem.R.mesh.F,
                                   &problem.M.mesh, &problem.R.mesh);
    auto forest_map = match::forest_point_map(problem);
    fmap::SideDecision side;
    log::Timer side_timer;
    const bool orient = !sym_file.empty() && options.orientation.mode != fmap::OrientationMode::kNone;
    if (orient) {
      const auto sym = eval::read_symmetry(sym_file, problem.R.num_vertices(), 0);
      side = fmap::choose_side(result.map_reg, problem.M.mesh, problem.M.eigenvectors, problem.M.mass, problem.R.mesh,
                               sym, options.orientation);
      log::info("orientation " + std::to_string(side.score_before) + " -> " + std::to_string(side.score_after) +
                (side.mirrored_whole ? " (mirrored whole)" : "") + ", " + std::to_string(100 * side.mirrored_area) +
                "% of the area on the mirror side");
    }
    // Without a symmetry map the score still says whether the map came out mirrored (negative).
    if (!orient)
      side.score_before = side.score_after =
          fmap::orientation_score(problem.M.mesh, problem.M.eigenvectors, problem.M.mass, problem.R.mesh,
                                  result.map_reg, options.orientation.smoothing).global;
    const double seconds_side = side_timer.seconds();
    log::info("C " + std::to_string(result.C_reg.rows()) + "x" + std::to_string(result.C_reg.cols()) + " from " +
              std::to_string(p.size()) + " matches in " + std::to_string(total.seconds()) + " s");

    std::vector<std::string> inputs = {test, reference, prediction};
    if (!matches_file.empty()) inputs.push_back(matches_file);
    if (!reference_prediction.empty()) inputs.push_back(reference_prediction);
    if (!sym_file.empty()) inputs.push_back(sym_file);
    io::ArtifactWriter writer(out, cli.provenance("fmap", inputs));
    auto root = writer.root();
    auto as_vector = [](const std::vector<int>& v) { return Eigen::Map<const Eigen::VectorXi>(v.data(), Eigen::Index(v.size())); };
    io::write_matrix(root, "C_pred", result.C_pred);
    io::write_matrix(root, "C", result.C_reg);
    io::write_vector(root, "map", as_vector(result.map_reg));
    if (!result.map_pred.empty()) io::write_vector(root, "map_pred", as_vector(result.map_pred));
    io::write_vector(root, "map_forest", as_vector(forest_map));
    io::write_attr(root, "num_matches", int64_t(p.size()));
    io::write_attr(root, "reference_free", int64_t(problem.reference_free()));
    io::write_attr(root, "seconds_solver_setup", seconds_setup);
    io::write_attr(root, "seconds_distance_maps", result.seconds_distance_maps);
    io::write_attr(root, "seconds_solve", result.seconds_solve);
    if (options.orientation_weight > 0) {
      io::write_attr(root, "seconds_orientation_operators", result.seconds_orientation_operators);
      io::write_attr(root, "orientation_iterations", int64_t(result.orientation_iterations));
    }
    io::write_attr(root, "seconds_conversion", result.seconds_conversion);
    io::write_attr(root, "seconds_conversion_pred", result.seconds_conversion_pred);
    io::write_attr(root, "orientation_score", side.score_after);
    if (!sym_file.empty()) {
      io::write_attr(root, "orientation_before", side.score_before);
      io::write_attr(root, "orientation_after", side.score_after);
      io::write_attr(root, "orientation_mirrored_area", side.mirrored_area);
      io::write_attr(root, "orientation_mirrored_whole", int64_t(side.mirrored_whole));
      io::write_attr(root, "seconds_orientation", seconds_side);
    }
    io::write_attr(root, "seconds_total", total.seconds());
    writer.commit();
  });
}
