// rfcorr-train: a random forest on the WKS tables of reference shapes, each with its canonical labelling
// (paper Sec. 2, 2.1).
#include "forest/forest.hpp"
#include "forest/forest_io.hpp"
#include "sampling/index_list.hpp"
#include "stage/cli.hpp"
#include "util/error.hpp"
#include "util/log.hpp"
#include "wks/wks_io.hpp"

using namespace rfcorr;

namespace {
/// The "train" section, bound to forest::TrainOptions.
struct TrainSection {
  forest::TrainOptions o;
  std::string threshold_sampling = forest::to_string(o.threshold_sampling);
  int num_labels = 0;
  void declare(config::OptionSet& s) {
    s.add("num_trees", &o.num_trees, "trees of the forest (paper: 15)");
    s.add("max_depth", &o.max_depth, "a node at this depth becomes a leaf");
    s.add("min_samples_split", &o.min_samples_split, "a node with fewer samples becomes a leaf");
    s.add("min_entropy", &o.min_entropy, "a node whose label entropy (nats) is at most this becomes a leaf");
    s.add("features_per_node", &o.features_per_node, "rows (e, k) of the WKS table drawn at each node");
    s.add("thresholds_per_feature", &o.thresholds_per_feature, "thresholds tau drawn per row");
    s.add("threshold_sampling", &threshold_sampling, "sample_value (tau = a node sample's value) or uniform_range");
    s.add("sample_fraction", &o.sample_fraction, "fraction of the samples each tree sees (1 = all, no bagging)");
    s.add("seed", &o.seed, "every random draw derives from (seed, tree, node)");
    s.add("num_labels", &num_labels, "size of the label set (0 = the first shape's vertex count)");
  }
};
}  // namespace

int main(int argc, char** argv) {
  TrainSection options;
  std::vector<std::string> wks_files, label_files;
  std::string out;
  stage::Cli cli("rfcorr-train",
                 "Trains a random forest on the WKS tables of m reference shapes. The training set is every "
                 "vertex of every shape with its canonical label (the union of the graphs of T_i): by default "
                 "vertex i has label i (shapes that share connectivity); --labels gives one labelling file per "
                 "shape (one 0-based label per line, -1 = leave the vertex out), e.g. a ground-truth "
                 "correspondence to a canonical shape. Each node keeps, among features_per_node x "
                 "thresholds_per_feature random split functions psi(x; e, k, tau), the one of largest "
                 "information gain; leaves keep sparse label distributions. Deterministic for a seed, whatever "
                 "the number of threads.");
  cli.add_paths("--wks", &wks_files, "WKS artifacts of the reference shapes (rfcorr-wks)");
  cli.add_paths("--labels", &label_files, "labelling files, one per --wks file, in the same order", false);
  cli.add_path("--out", &out, "output forest artifact (.h5)");
  cli.add_section("train", &options);
  return stage::run(cli, argc, argv, [&] {
    options.o.threshold_sampling = forest::threshold_sampling_from_string(options.threshold_sampling);
    if (!label_files.empty() && label_files.size() != wks_files.size())
      throw UsageError("--labels gives " + std::to_string(label_files.size()) + " files for " +
                       std::to_string(wks_files.size()) + " --wks files (one per shape, same order)");
    std::vector<wks::WksTable> tables;
    tables.reserve(wks_files.size());
    for (const auto& f : wks_files) tables.push_back(wks::read_wks_table(f));
    const int num_labels = options.num_labels > 0 ? options.num_labels : tables.front().num_vertices();
    std::vector<forest::TrainingShape> shapes;
    for (size_t i = 0; i < tables.size(); ++i) {
      forest::TrainingShape s;
      s.name = wks_files[i];
      s.table = &tables[i];
      if (!label_files.empty()) {
        auto labels = sampling::read_vertex_list(label_files[i], 0, num_labels, true);
        if (int(labels.size()) != tables[i].num_vertices())
          throw InputError(label_files[i], "", "has " + std::to_string(labels.size()) + " labels, but " + wks_files[i] +
                                                   " has " + std::to_string(tables[i].num_vertices()) + " vertices");
        s.labels = labels;
      }
      shapes.push_back(s);
    }
    log::Timer timer;
    forest::Forest f = forest::train(shapes, num_labels, options.o);
    double seconds = timer.seconds();
    std::vector<std::string> inputs = wks_files;
    inputs.insert(inputs.end(), label_files.begin(), label_files.end());
    forest::save_forest(out, f, cli.provenance("forest", inputs));
    long nodes = 0;
    for (const auto& s : f.stats) nodes += s.num_nodes;
    log::info(std::to_string(f.trees.size()) + " trees on " + std::to_string(shapes.size()) + " shapes (" +
              std::to_string(num_labels) + " labels) in " + std::to_string(seconds) + " s, " + std::to_string(nodes) +
              " nodes");
  });
}
