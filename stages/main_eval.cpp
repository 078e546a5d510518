// rfcorr-eval: the per-vertex geodesic error of a map against the ground truth (paper Eq. 19), its
// cumulative curve and summary figures. rfcorr-eval combine: many evaluations pooled into one curve per
// method, its table and plot.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "geodesic/coverage.hpp"
#include "eval/evaluate.hpp"
#include "eval/inputs.hpp"
#include "eval/output.hpp"
#include "fmap/map_io.hpp"
#include "spectral/mesh_input.hpp"
#include "spectral/spectrum.hpp"
#include "stage/cli.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

using namespace rfcorr;

namespace {

std::string percent(double x) { return std::to_string(100 * x).substr(0, 5) + "%"; }

// The figures are the call's result, not its progress: on stdout, which --quiet (stderr only) leaves alone.
void report(const std::string& what, const eval::Summary& s) {
  std::cout << what << ": mean " << std::to_string(s.mean) << ", within 0.05: " << percent(s.within_005)
            << ", within 0.1: " << percent(s.within_010) << ", AUC " << std::to_string(s.auc)
            << (s.unreachable ? ", unreachable " + std::to_string(s.unreachable) : "") << std::endl;
}

int combine(int argc, char** argv) {
  stage::Cli cli(stage::stage_info("eval"), "combine",
                 "Pools evaluations (rfcorr-eval's artifacts) per label into one cumulative curve each, plain and\n"
                 "symmetry-aware, with its mean, fractions within 0.05 and 0.1, area under the curve and flip counts\n"
                 "('eval-combined' artifact; CSV of the curves with --csv, summary table with --table, PNG with --plot).");
  std::vector<std::string> eval_paths;
  std::string list_path, out_path, csv_path, table_path, plot_path, title;
  eval::EvalOptions options;
  cli.add_positional_paths("EVAL.h5", &eval_paths, "the evaluations to pool (rfcorr-eval --out)", false);
  cli.add_path("--list", &list_path, "a text file naming more evaluations, one per line (the plans' list)", false);
  cli.add_path("--out", &out_path, "output artifact (.h5)");
  cli.add_output("--csv", &csv_path, "the curves as CSV (one column per curve and error kind)", false);
  cli.add_output("--table", &table_path, "summary table (CSV: one row per curve and error kind)", false);
  cli.add_output("--plot", &plot_path, "the curves as a PNG (gnuplot)", false);
  cli.add_value("--title", &title, "plot title");
  cli.add_section("eval", &options);
  return stage::run(cli, argc, argv, [&] {
    if (!list_path.empty()) {
      std::ifstream in(list_path);
      if (!in) throw IoError(list_path + ": cannot read the list of evaluations");
      std::string path;
      while (in >> path) eval_paths.push_back(path);
    }
    if (eval_paths.empty()) throw UsageError("no evaluations to pool: name them, or a --list file that names them");
    std::vector<eval::StoredEval> evals;
    for (const auto& p : eval_paths) evals.push_back(eval::read_eval(p));
    auto curves = eval::combine(evals, options.curve_max, options.curve_points);
    for (const auto& c : curves) {
      report(c.label + " (" + std::to_string(c.evaluations) + " evaluations, " + std::to_string(c.summary.count) +
                 " vertices), plain",
             c.summary);
      if (c.has_sym) report(c.label + ", symmetry-aware", c.summary_sym);
    }
    eval::write_combined(out_path, cli.provenance("eval-combined", eval_paths), curves);
    if (!csv_path.empty()) eval::write_combined_csv(csv_path, curves);
    if (!table_path.empty()) eval::write_combined_table(table_path, curves);
    if (!plot_path.empty()) eval::plot_curves(plot_path, curves, title.empty() ? "cumulative geodesic error" : title);
  });
}

}  // namespace

int main(int argc, char** argv) {
  stage::tune_process(argv);
  if (argc > 1 && std::string(argv[1]) == "combine") return combine(argc - 1, argv + 1);
  stage::Cli cli(
      stage::stage_info("eval"),
      "Evaluates a map M -> N against the ground truth: per-vertex error d_N(f(m), g(m)) / sqrt(Area(N)),\n"
      "plain and symmetry-aware, its cumulative curve on [0, curve_max], mean, fractions within 0.05 and 0.1,\n"
      "area under the curve ('eval' artifact, and CSV with --csv PREFIX).");
  std::string target_path, truth_path, sym_path, csv_path;
  std::vector<std::string> map_paths, map_datasets, labels, out_paths, point_paths;
  std::string sym_points_path, truth_pairs_path;
  eval::EvalOptions options;
  cli.add_paths("--map", &map_paths,
                "the map M -> N: .h5 with dataset 'map' or text, one index per line; several maps of one test are "
                "evaluated together (same vertices, shared geodesic solves), one --out each",
                true);
  cli.add_path("--target", &target_path, "the mesh N (mesh file or spectrum artifact)");
  cli.add_path("--truth", &truth_path, "ground truth M -> N (text: 'm n' per line or one index per line; .h5 'map'); default identity", false);
  cli.add_path("--sym", &sym_path, "symmetry map of N (symmetry artifact or text, e.g. kid00_sym.txt, sym.txt)", false);
  cli.add_paths("--points", &point_paths,
                "ground truth at common points (shapes that do not share a mesh): M's and N's common-point files, "
                "line k of each naming its vertex at point k (FAUST_r NAME.vts; eval.truth_base); every line is "
                "an evaluation point (docs/correspondence.md)",
                false);
  cli.add_path("--sym-points", &sym_points_path,
               "with --points: N's mirrored common points (line k: N's vertex at the mirror of point k; NAME.sym.vts)", false);
  cli.add_path("--truth-pairs", &truth_pairs_path,
               "ground truth as point pairs 'm n' per line, m may repeat (every line is an evaluation point; "
               "eval.truth_base); --sym gives the mirrors",
               false);
  cli.add_paths("--out", &out_paths, "output artifact (.h5), one per --map");
  cli.add_path("--csv", &csv_path, "CSV output prefix: the evaluation's curve and per-vertex errors", false);
  cli.add_values("--map-dataset", &map_datasets,
                 "dataset of an HDF5 --map holding the map (default map): one for all maps, or one per map", false);
  cli.add_values("--label", &labels,
                 "name of each map's method in the curves, one per --map (default: eval.label, or the map's name)",
                 false);
  cli.add_section("eval", &options);
  return stage::run(cli, argc, argv, [&] {
    const size_t K = map_paths.size();
    if (out_paths.size() != K)
      throw UsageError("give one --out per --map (" + std::to_string(K) + " maps, " + std::to_string(out_paths.size()) + " outputs)");
    if (map_datasets.size() > 1 && map_datasets.size() != K)
      throw UsageError("--map-dataset: give one dataset for all maps or one per map (" + std::to_string(K) + ")");
    if (!labels.empty() && labels.size() != K) throw UsageError("--label: give one label per map (" + std::to_string(K) + ")");
    if (K > 1 && !csv_path.empty()) throw UsageError("--csv takes one map; evaluate the maps one by one for their CSV");
    // The CSV names derive from the prefix: each is checked like a declared output before anything runs.
    if (!csv_path.empty())
      for (const auto& path : eval::eval_csv_paths(csv_path)) cli.check_output(path, "--csv");
    if (options.method == eval::DistanceMethod::kExact)
      spectral::refuse_point_cloud(target_path, "eval.method = exact (CGAL shortest paths)", "use eval.method = heat");
    mesh::TriMesh target = spectral::load_mesh(target_path);
    const int n = target.num_vertices();
    for (const std::string& m : map_paths) fmap::check_map_target(m, target, "--target " + target_path);
    std::vector<eval::VertexMap> maps;
    for (size_t i = 0; i < K; ++i) {
      const std::string dataset = map_datasets.empty() ? "map" : map_datasets[map_datasets.size() == 1 ? 0 : i];
      maps.push_back(eval::read_map(map_paths[i], n, options.map_base, dataset));
      if (maps[i].size() != maps[0].size())
        throw InputError(map_paths[i], "", "has " + std::to_string(maps[i].size()) + " entries but " + map_paths[0] +
                                               " has " + std::to_string(maps[0].size()) + ": the maps are not of one shape");
    }
    const int num_source = int(maps[0].size());
    if (!point_paths.empty() && point_paths.size() != 2)
      throw UsageError("--points takes two files: the common points of M, then those of N");
    if (int(!point_paths.empty()) + int(!truth_pairs_path.empty()) + int(!truth_path.empty()) > 1)
      throw UsageError("give one ground truth: --truth, --truth-pairs or --points");
    if (!sym_points_path.empty() && point_paths.empty()) throw UsageError("--sym-points belongs to --points");
    if (!sym_points_path.empty() && !sym_path.empty()) throw UsageError("give --sym or --sym-points, not both");
    std::vector<eval::EvalResult> results;
    std::vector<int> truth_image;  // every point's true image, sampled or not: the extent the maps should cover
    bool with_sym = !sym_path.empty() || !sym_points_path.empty();
    std::string truth_name = truth_path.empty() ? "identity" : truth_path;
    if (!point_paths.empty() || !truth_pairs_path.empty()) {
      eval::TruthPoints points =
          !point_paths.empty()
              ? eval::read_common_point_truth(point_paths[0], point_paths[1], sym_points_path, num_source, n, options.truth_base)
              : eval::read_truth_pairs(truth_pairs_path, num_source, n, options.truth_base);
      truth_name = !point_paths.empty() ? "common points " + point_paths[0] + " " + point_paths[1] : "pairs " + truth_pairs_path;
      if (!sym_path.empty()) eval::mirror_by_symmetry(points, eval::read_symmetry(sym_path, n, options.sym_base), n);
      truth_image = points.target;
      results = eval::evaluate_points(target, maps, points, options);
    } else {
      eval::VertexMap truth = truth_path.empty() ? eval::identity_truth(num_source, n)
                                                 : eval::read_truth(truth_path, num_source, n, options.truth_base);
      eval::VertexMap sym = sym_path.empty() ? eval::VertexMap() : eval::read_symmetry(sym_path, n, options.sym_base);
      truth_image = truth;
      results = eval::evaluate_many(target, maps, truth, sym, options);
    }
    log::info(std::to_string(results[0].vertices.size()) + " of " + std::to_string(results[0].candidates) +
              " vertices evaluated (" + (results[0].sampled ? "seeded sample" : "all") + ") for " + std::to_string(K) +
              (K > 1 ? " maps" : " map") + " in " + std::to_string(results[0].seconds) + " s; geodesics: " +
              eval::geodesics_description(options));
    const double covered_truth = geodesic::covered_fraction(target, truth_image);
    // Everything is computed before anything is written, and each artifact is written under a temporary name.
    for (size_t i = 0; i < K; ++i) {
      eval::EvalInfo info;
      // Without a label, the map's file stem, and the dataset when it is not /map: one file's maps under
      // --map-dataset (map_forest, map_regularized, ...) are then separate curves, not one pooled.
      const std::string map_dataset = map_datasets.empty() ? "map" : map_datasets[map_datasets.size() == 1 ? 0 : i];
      info.label = !labels.empty() ? labels[i]
                   : !options.label.empty() ? options.label
                   : std::filesystem::path(map_paths[i]).stem().string() + (map_dataset == "map" ? "" : "/" + map_dataset);
      info.truth = truth_name;
      info.symmetry = sym_path.empty() ? sym_points_path : sym_path;
      info.method = config::enum_name(eval::distance_method_names(), options.method);
      fmap::MapConfidence confidence;
      if (fmap::read_map_confidence(map_paths[i], map_dataset, confidence)) {
        info.has_map_confidence = true;
        info.map_confidence = confidence.value;
        info.map_flagged = confidence.flagged;
      }
      info.covered = geodesic::covered_fraction(target, maps[i]);
      info.covered_truth = covered_truth;
      const std::string prefix = info.label + ": ";
      report(prefix + "plain", results[i].summary);
      if (info.covered >= 0)  // not on a point cloud, which has no area
        log::info(prefix + "the map's image covers " + percent(info.covered) + " of the target's area, the truth's " +
                  percent(covered_truth));
      if (with_sym) report(prefix + "symmetry-aware", results[i].summary_sym);
      std::vector<std::string> inputs = {map_paths[i], target_path};
      for (const std::string& p : {truth_path, truth_pairs_path, sym_path, sym_points_path})
        if (!p.empty()) inputs.push_back(p);
      inputs.insert(inputs.end(), point_paths.begin(), point_paths.end());
      eval::EvalOptions recorded = options;
      recorded.label = info.label;
      eval::write_eval(out_paths[i], cli.provenance("eval", inputs), results[i], recorded, info);
    }
    if (!csv_path.empty()) eval::write_eval_csv(csv_path, results[0]);
  });
}
