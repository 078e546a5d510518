// rfcorr-symmetry: the left/right symmetry map of a class, computed once on its null pose, with its own
// quality check and, optionally, its agreement with a shipped symmetry map.
#include <algorithm>

#include "eval/evaluate.hpp"
#include "eval/inputs.hpp"
#include "spectral/mesh_input.hpp"
#include "io/artifact.hpp"
#include "spectral/spectrum.hpp"
#include "stage/cli.hpp"
#include "symmetry/symmetry.hpp"
#include "symmetry/symmetry_io.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

using namespace rfcorr;

int main(int argc, char** argv) {
  stage::tune_process(argv);
  stage::Cli cli(stage::stage_info("symmetry"),
                 "Left/right symmetry map of a shape (the null pose of a class; it serves every pose of the class):\n"
                 "reflect across the best symmetry plane, refine it by trimmed ICP, match each vertex to the vertex\n"
                 "nearest to its reflection. Writes a 'symmetry' artifact: /symmetry int32 [#V] (0-based),\n"
                 "/residual float32 [#V], /plane float64 [4]. With --compare, measures the geodesic agreement with\n"
                 "another symmetry map (e.g. the shipped kid00_sym.txt), exactly, on every vertex.");
  std::string mesh_path, out_path, compare_path;
  symmetry::SymmetryOptions options;
  int compare_base = 1;
  std::string compare_base_text;
  cli.add_path("--mesh", &mesh_path, "the null pose (mesh file or spectrum artifact)");
  cli.add_output("--out", &out_path, "output artifact (.h5)");
  cli.add_path("--compare", &compare_path, "a symmetry map to compare with (.h5 or text, 1-based, 0 = none)", false);
  cli.add_value("--compare-base", &compare_base_text, "index base of a text --compare file (default 1)");
  cli.add_section("symmetry", &options);
  return stage::run(cli, argc, argv, [&] {
    if (!compare_base_text.empty()) {
      if (compare_base_text != "0" && compare_base_text != "1")
        throw UsageError("--compare-base " + compare_base_text + ": expected 0 or 1");
      compare_base = compare_base_text == "1";
    }
    if (!compare_path.empty())
      spectral::refuse_point_cloud(mesh_path, "--compare (exact geodesic agreement, CGAL)",
                                   "compute the symmetry without --compare, or compare on a mesh of the shape");
    mesh::TriMesh mesh = spectral::load_mesh(mesh_path);
    log::Timer timer;
    symmetry::SymmetryResult sym = symmetry::compute_symmetry(mesh, options);
    log::info("plane n = (" + std::to_string(sym.normal.x()) + ", " + std::to_string(sym.normal.y()) + ", " +
              std::to_string(sym.normal.z()) + "), principal axis " + std::to_string(sym.chosen_axis) + ", " +
              std::to_string(timer.seconds()) + " s");
    log::info("quality: mean distance of the reflected surface " + std::to_string(sym.mean_residual) +
              " sqrt(area) (max " + std::to_string(sym.max_residual) + "); sym(sym(v)) = v for " +
              std::to_string(100 * sym.involution) + "% of the vertices");
    if (sym.mean_residual > 0.01)
      log::warn(mesh_path + ": the reflected surface lies " + std::to_string(sym.mean_residual) +
                " sqrt(area) from the surface on average: the pose is not mirror-symmetric, the map is unreliable");

    io::ArtifactWriter writer(out_path, cli.provenance("symmetry", compare_path.empty()
                                                                      ? std::vector<std::string>{mesh_path}
                                                                      : std::vector<std::string>{mesh_path, compare_path}));
    symmetry::write_symmetry(writer.root(), sym, mesh.num_vertices());
    if (!compare_path.empty()) {
      eval::VertexMap shipped = eval::read_symmetry(compare_path, mesh.num_vertices(), compare_base);
      eval::EvalOptions eo;
      eo.num_samples = 0;
      eval::EvalResult agreement = eval::evaluate(mesh, sym.map, shipped, {}, eo);
      long equal = 0;
      for (size_t k = 0; k < agreement.vertices.size(); ++k) equal += agreement.mapped[k] == agreement.truth[k];
      const double n = double(std::max<size_t>(1, agreement.vertices.size()));
      std::vector<double> sorted = agreement.error;
      std::sort(sorted.begin(), sorted.end());
      const double median = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
      log::info("agreement with " + compare_path + " on " + std::to_string(agreement.vertices.size()) +
                " vertices: identical " + std::to_string(100.0 * double(equal) / n) + "%, geodesic distance mean " +
                std::to_string(agreement.summary.mean) + ", median " + std::to_string(median) + ", max " +
                std::to_string(sorted.empty() ? 0.0 : sorted.back()) + " sqrt(area); within 0.05: " +
                std::to_string(100 * agreement.summary.within_005) + "%");
      symmetry::write_comparison(writer.root(), {compare_path, long(agreement.vertices.size()), double(equal) / n,
                                                 agreement.summary.mean, median, sorted.empty() ? 0.0 : sorted.back(),
                                                 agreement.summary.within_005, agreement.summary.within_010});
    }
    writer.commit();
  });
}
