// rfcorr-predict: the forest's prediction for a test shape, X_M (paper Eqs. 1-2).
#include "forest/forest.hpp"
#include "forest/forest_io.hpp"
#include "io/artifact.hpp"
#include "match/prediction_file.hpp"
#include "stage/cli.hpp"
#include "util/log.hpp"
#include "wks/wks_io.hpp"

using namespace rfcorr;

namespace {
struct PredictSection {
  double min_probability = 0;
  int max_support = 0;
  void declare(config::OptionSet& s) {
    s.add("min_probability", &min_probability, "pruning: drop support entries below this probability (0 = off)");
    s.add("max_support", &max_support, "pruning: keep at most this many labels per vertex (0 = off)");
  }
  forest::PredictOptions options() const { return {float(min_probability), max_support}; }
};
}  // namespace

int main(int argc, char** argv) {
  PredictSection options;
  std::string forest_file, wks_file, out;
  stage::Cli cli("rfcorr-predict",
                 "Sends every vertex of a test shape down every tree of a forest and averages the leaves' label "
                 "distributions (Eq. 1): the left-stochastic matrix X_M (labels x vertices, CSR /X), the most "
                 "likely label per vertex (/label) and its probability (/probability). Pruning of the support is "
                 "off by default (then X_M is exactly Eq. 1; pruned columns are renormalised).");
  cli.add_path("--forest", &forest_file, "forest artifact (rfcorr-train)");
  cli.add_path("--wks", &wks_file, "WKS artifact of the test shape, on the forest's grid");
  cli.add_path("--out", &out, "output prediction artifact (.h5)");
  cli.add_section("predict", &options);
  return stage::run(cli, argc, argv, [&] {
    const forest::PredictOptions predict_options = options.options();
    forest::validate(predict_options);
    forest::Forest f = forest::load_forest(forest_file);
    wks::WksTable table = wks::read_wks_table(wks_file);
    log::Timer timer;
    forest::Prediction p = forest::predict(f, table, predict_options, wks_file);
    const double seconds = timer.seconds();
    io::ArtifactWriter w(out, cli.provenance("prediction", {forest_file, wks_file}));
    match::write_prediction(w.root(), p.X);
    io::write_attr(w.root(), "source", std::string("forest"));
    io::write_attr(w.root(), "num_trees", int64_t(f.trees.size()));
    io::write_attr(w.root(), "seconds_predict", seconds);
    w.commit();
    log::info(std::to_string(table.num_vertices()) + " vertices through " + std::to_string(f.trees.size()) +
              " trees in " + std::to_string(seconds) + " s, " + std::to_string(p.X.nonZeros()) + " entries");
  });
}
