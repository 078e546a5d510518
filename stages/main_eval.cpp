// rfcorr-eval: the per-vertex geodesic error of a map against the ground truth (paper Eq. 19), its
// cumulative curve and summary figures; or many evaluations combined into one curve per method and plotted.
#include <filesystem>

#include "eval/evaluate.hpp"
#include "eval/inputs.hpp"
#include "eval/output.hpp"
#include "geodesic/mesh_input.hpp"
#include "stage/cli.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

using namespace rfcorr;

namespace {

std::string percent(double x) { return std::to_string(100 * x).substr(0, 5) + "%"; }

void report(const std::string& what, const eval::Summary& s) {
  log::info(what + ": mean " + std::to_string(s.mean) + ", within 0.05: " + percent(s.within_005) +
            ", within 0.1: " + percent(s.within_010) + ", AUC " + std::to_string(s.auc) +
            (s.unreachable ? ", unreachable " + std::to_string(s.unreachable) : ""));
}

}  // namespace

int main(int argc, char** argv) {
  stage::Cli cli(
      "rfcorr-eval",
      "Evaluates a map M -> N against the ground truth: per-vertex error d_N(f(m), g(m)) / sqrt(Area(N)),\n"
      "plain and symmetry-aware, its cumulative curve on [0, curve_max], mean, fractions within 0.05 and 0.1,\n"
      "area under the curve ('eval' artifact, and CSV with --csv PREFIX).\n"
      "With --combine, pools evaluations per label into one curve each (CSV with --csv FILE, PNG with --plot).");
  std::string map_path, target_path, truth_path, sym_path, out_path, csv_path, plot_path, title, table_path;
  std::string map_dataset = "map";
  std::vector<std::string> combine_paths;
  eval::EvalOptions options;
  cli.add_path("--map", &map_path, "the map M -> N: .h5 with dataset 'map' or text, one index per line", false);
  cli.add_path("--target", &target_path, "the mesh N (mesh file or spectrum artifact)", false);
  cli.add_path("--truth", &truth_path, "ground truth M -> N (text: 'm n' per line or one index per line; .h5 'map'); default identity", false);
  cli.add_path("--sym", &sym_path, "symmetry map of N (symmetry artifact or text, e.g. kid00_sym.txt, sym.txt)", false);
  cli.add_paths("--combine", &combine_paths, "eval artifacts to pool into one curve per label", false);
  cli.add_path("--out", &out_path, "output artifact (.h5)");
  cli.add_path("--csv", &csv_path, "CSV output: a prefix (single evaluation) or a file (combined curves)", false);
  cli.add_path("--plot", &plot_path, "combined curves as a PNG (gnuplot)", false);
  cli.add_path("--table", &table_path, "combined curves' summary table (CSV: one row per curve and error kind)", false);
  cli.add_value("--map-dataset", &map_dataset, "dataset of an HDF5 --map holding the map (default map)", false);
  cli.add_value("--title", &title, "plot title");
  cli.add_section("eval", &options);
  return stage::run(cli, argc, argv, [&] {
    if (!combine_paths.empty()) {
      if (!map_path.empty() || !target_path.empty())
        throw UsageError("--combine pools existing evaluations; it takes no --map or --target");
      std::vector<eval::StoredEval> evals;
      for (const auto& p : combine_paths) evals.push_back(eval::read_eval(p));
      auto curves = eval::combine(evals, options.curve_max, options.curve_points);
      for (const auto& c : curves) {
        report(c.label + " (" + std::to_string(c.evaluations) + " evaluations, " + std::to_string(c.summary.count) +
                   " vertices), plain",
               c.summary);
        if (c.has_sym) report(c.label + ", symmetry-aware", c.summary_sym);
      }
      eval::write_combined(out_path, cli.provenance("eval-combined", combine_paths), curves);
      if (!csv_path.empty()) eval::write_combined_csv(csv_path, curves);
      if (!table_path.empty()) eval::write_combined_table(table_path, curves);
      if (!plot_path.empty()) eval::plot_curves(plot_path, curves, title.empty() ? "cumulative geodesic error" : title);
      return;
    }
    if (map_path.empty() || target_path.empty())
      throw UsageError("give --map and --target (or --combine FILES...); see rfcorr-eval --help");
    if (!plot_path.empty()) throw UsageError("--plot belongs to --combine (one evaluation: use its curve CSV)");
    mesh::TriMesh target = geodesic::load_mesh(target_path);
    const int n = target.num_vertices();
    eval::VertexMap map = eval::read_map(map_path, n, options.map_base, map_dataset);
    eval::VertexMap truth = truth_path.empty() ? eval::identity_truth(int(map.size()), n)
                                               : eval::read_truth(truth_path, int(map.size()), n, options.truth_base);
    eval::VertexMap sym = sym_path.empty() ? eval::VertexMap() : eval::read_symmetry(sym_path, n, options.sym_base);

    eval::EvalResult result = eval::evaluate(target, map, truth, sym, options);
    eval::EvalInfo info;
    info.label = options.label.empty() ? std::filesystem::path(map_path).stem().string() : options.label;
    info.truth = truth_path.empty() ? "identity" : truth_path;
    info.symmetry = sym_path;
    info.method = options.method;
    log::info(std::to_string(result.vertices.size()) + " of " + std::to_string(result.candidates) +
              " vertices evaluated (" + (result.sampled ? "seeded sample" : "all") + ") in " +
              std::to_string(result.seconds) + " s; geodesics: " + eval::geodesics_description(options));
    report("plain", result.summary);
    if (!sym.empty()) report("symmetry-aware", result.summary_sym);
    std::vector<std::string> inputs = {map_path, target_path};
    if (!truth_path.empty()) inputs.push_back(truth_path);
    if (!sym_path.empty()) inputs.push_back(sym_path);
    eval::write_eval(out_path, cli.provenance("eval", inputs), result, options, info);
    if (!csv_path.empty()) eval::write_eval_csv(csv_path, result);
  });
}
