// rfcorr-predict: forest + WKS table of a test shape -> X_M, the sparse left-stochastic labels x vertices
// matrix of paper Eqs. 1-2, with the most likely label of each vertex. docs/artifacts.md describes the output.
#include <sstream>

#include "forest/forest.hpp"
#include "forest/forest_io.hpp"
#include "io/artifact.hpp"
#include "match/prediction_file.hpp"
#include "stage/cli.hpp"
#include "util/log.hpp"
#include "wks/wks_io.hpp"

using namespace rfcorr;

int main(int argc, char** argv) {
  stage::tune_process(argv);
  std::string forest_path, wks_path, out_path;
  forest::PredictOptions options;
  stage::Cli cli(stage::stage_info("predict"),
                 "Classifies every vertex of a test shape with a trained forest: X_M (labels x vertices, CSR) "
                 "averages the leaf distributions of the trees (paper Eqs. 1-2); the MAP label and its "
                 "probability per vertex come with it. Pruning of the support is optional and off by default.");
  cli.add_path("--forest", &forest_path, "forest artifact (from rfcorr-train)");
  cli.add_path("--wks", &wks_path, "WKS artifact of the test shape (from rfcorr-wks)");
  cli.add_output("--out", &out_path, "output prediction artifact (.h5)");
  cli.add_section("predict", &options);
  return stage::run(cli, argc, argv, [&] {
    forest::validate(options);
    const forest::Forest forest = forest::load_forest(forest_path);
    if (!forest.complete())
      log::warn(forest_path + " is a piece (trees " + std::to_string(forest.first_tree) + ".." +
                std::to_string(forest.first_tree + int(forest.trees.size()) - 1) + " of " +
                std::to_string(forest.options.num_trees) + "); join the pieces with rfcorr-train --merge");
    const wks::WksTable table = wks::read_wks_table(wks_path);
    log::Timer timer;
    const forest::Prediction p = forest::predict(forest, table, options, wks_path);
    const double seconds = timer.seconds();
    std::ostringstream m;
    m << table.num_vertices() << " vertices through " << forest.trees.size() << " trees in " << seconds << " s: "
      << p.X.nonZeros() << " entries (" << double(p.X.nonZeros()) / table.num_vertices() << " labels per vertex)";
    log::info(m.str());
    io::ArtifactWriter out(out_path, cli.provenance("prediction", {forest_path, wks_path}));
    match::write_prediction(out.root(), p.X);  // the layout every reader of predictions shares
    io::write_attr(out.root(), "source", std::string("forest"));
    io::write_attr(out.root(), "num_trees", std::int64_t(forest.trees.size()));
    io::write_attr(out.root(), "seconds_predict", seconds);
    out.commit();
  });
}
