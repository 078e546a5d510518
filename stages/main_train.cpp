// rfcorr-train: WKS tables of reference shapes (and their labellings) -> forest artifact (paper Sec. 2).
// docs/artifacts.md describes the output.
#include <filesystem>
#include <sstream>

#include "api/steps.hpp"
#include "forest/forest.hpp"
#include "forest/forest_io.hpp"
#include "forest/labelling.hpp"
#include "stage/cli.hpp"
#include "util/error.hpp"
#include "util/log.hpp"
#include "wks/wks_io.hpp"

using namespace rfcorr;

namespace {

/// "cat3.wks.h5" -> "cat3".
std::string shape_name(const std::string& path) {
  std::string stem = std::filesystem::path(path).stem().string();
  const std::string suffix = ".wks";
  if (stem.size() > suffix.size() && stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0)
    stem.resize(stem.size() - suffix.size());
  return stem;
}

}  // namespace

int main(int argc, char** argv) {
  stage::tune_process(argv);
  std::vector<std::string> wks_paths, label_paths, merge_paths;
  std::string out_path, tree_range;
  api::TrainSection section;
  stage::Cli cli(stage::stage_info("train"),
                 "Trains a random forest that maps vertices to canonical labels from the WKS tables of reference "
                 "shapes (paper Sec. 2): every labelled vertex of every shape is a sample. Labels are the vertex "
                 "indices (shapes sharing connectivity) unless --labels gives a labelling file per shape.");
  cli.add_paths("--wks", &wks_paths, "WKS artifacts of the reference shapes (from rfcorr-wks); not with --merge",
                false);
  cli.add_paths("--labels", &label_paths,
                "one labelling per --wks file, in the same order: 'identity', or a text file with one label per "
                "vertex, or 'vertex label' pairs (vertices left out are not trained on)",
                false);
  cli.add_value("--trees", &tree_range,
                "FIRST:COUNT: train only trees FIRST..FIRST+COUNT-1 of the train.num_trees (a piece, for several "
                "machines; join the pieces with --merge)");
  cli.add_paths("--merge", &merge_paths,
                "forest pieces (from --trees) to join into the whole forest instead of training; they must share "
                "shapes, labellings and options and hold every tree once",
                false);
  cli.add_path("--out", &out_path, "output forest artifact (.h5)");
  cli.add_section("train", &section);
  return stage::run(cli, argc, argv, [&] {
    if (!merge_paths.empty()) {
      if (!wks_paths.empty() || !label_paths.empty() || !tree_range.empty())
        throw UsageError("--merge joins trained pieces: give it without --wks, --labels or --trees");
      std::vector<forest::Forest> pieces;
      for (const auto& p : merge_paths) pieces.push_back(forest::load_forest(p));
      const forest::Forest forest = forest::merge_pieces(std::move(pieces), merge_paths);
      log::info("merged " + std::to_string(merge_paths.size()) + " pieces into " + std::to_string(forest.trees.size()) +
                " trees");
      forest::save_forest(out_path, forest, cli.provenance("forest", merge_paths));
      return;
    }
    if (wks_paths.empty()) throw UsageError("missing --wks (the WKS tables to train on), or --merge PIECES");
    forest::validate(section.forest);
    const forest::TreeRange trees = tree_range.empty() ? forest::TreeRange{} : forest::parse_tree_range(tree_range, "--trees");
    if (!label_paths.empty() && label_paths.size() != wks_paths.size())
      throw UsageError("--labels names " + std::to_string(label_paths.size()) + " labellings for " +
                       std::to_string(wks_paths.size()) + " --wks tables (give one per table, 'identity' for none)");
    std::vector<wks::WksTable> tables;
    tables.reserve(wks_paths.size());
    for (const auto& p : wks_paths) tables.push_back(wks::read_wks_table(p));
    const int num_labels = section.num_labels > 0 ? section.num_labels : tables.front().num_vertices();

    std::vector<forest::TrainingShape> shapes;
    std::vector<std::string> inputs = wks_paths;
    for (std::size_t i = 0; i < tables.size(); ++i) {
      forest::TrainingShape shape{shape_name(wks_paths[i]), &tables[i], {}, "identity"};
      if (!label_paths.empty() && label_paths[i] != "identity") {
        shape.labels = api::labelling_from(label_paths[i], tables[i].num_vertices(), num_labels, section,
                                           "label the shape from it with rfcorr-labels --points FILE --reference-points "
                                           "REFERENCE.vts, and give its output to --labels");
        shape.labelling = label_paths[i];
        inputs.push_back(label_paths[i]);
      }
      shapes.push_back(std::move(shape));
    }
    log::Timer timer;
    const forest::Forest forest = forest::train(shapes, num_labels, section.forest, trees);
    std::ostringstream m;
    m << forest.trees.size() << " trees in " << timer.seconds() << " s:";
    for (const auto& s : forest.stats) m << " " << s.num_leaves << " leaves/depth " << s.depth << "/" << s.seconds << " s;";
    log::info(m.str());
    forest::save_forest(out_path, forest, cli.provenance("forest", inputs));
  });
}
