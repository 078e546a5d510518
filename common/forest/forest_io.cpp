#include "forest/forest_io.hpp"

#include <cmath>

#include "config/json_file.hpp"
#include "util/error.hpp"

namespace rfcorr::forest {
namespace {

template <class T>
std::vector<T> read_all(const io::Group& g, const std::string& name) {
  std::vector<T> v;
  io::read_array<T>(g, name, v);
  return v;
}

template <class T>
void write_all(const io::Group& g, const std::string& name, const std::vector<T>& v) {
  io::write_array<T>(g, name, v.data(), {hsize_t(v.size())}, v.size() > 4096);
}

void check_tree(const Tree& tree, int num_labels, int num_features, const std::string& where) {
  const std::int64_t n = std::int64_t(tree.nodes.size());
  auto fail = [&](const std::string& problem) { throw InputError(where, "", problem); };
  if (n == 0) fail("the tree has no nodes");
  if (tree.leaf_begin.empty() || tree.leaf_begin.front() != 0 ||
      tree.leaf_begin.back() != std::int64_t(tree.leaf_labels.size()) ||
      tree.leaf_labels.size() != tree.leaf_probabilities.size())
    fail("leaf_begin does not span leaf_labels/leaf_probabilities");
  for (std::size_t l = 0; l + 1 < tree.leaf_begin.size(); ++l)
    if (tree.leaf_begin[l + 1] <= tree.leaf_begin[l]) fail("leaf " + std::to_string(l) + " is empty");
  for (std::int64_t i = 0; i < n; ++i) {
    const Node& node = tree.nodes[std::size_t(i)];
    if (node.is_leaf()) {
      if (node.feature != -1 || node.child < 0 || node.child >= tree.num_leaves())
        fail("node " + std::to_string(i) + ": leaf index " + std::to_string(node.child) + " out of range");
    } else {
      // Breadth-first order puts children after their parent, which also rules out cycles.
      if (!std::isfinite(node.threshold))
        fail("node " + std::to_string(i) + ": threshold is not finite (" + std::to_string(node.threshold) + ")");
      if (node.feature >= num_features)
        fail("node " + std::to_string(i) + ": feature " + std::to_string(node.feature) + " out of range 0.." +
             std::to_string(num_features - 1));
      if (node.child <= i || std::int64_t(node.child) + 1 >= n)  // in 64 bits: child may be INT_MAX (fuzz)
        fail("node " + std::to_string(i) + ": children " + std::to_string(node.child) + ", " +
             std::to_string(std::int64_t(node.child) + 1) + " out of range " + std::to_string(i + 1) + ".." + std::to_string(n - 1));
    }
  }
  for (std::size_t e = 0; e < tree.leaf_labels.size(); ++e)
    if (tree.leaf_labels[e] < 0 || tree.leaf_labels[e] >= num_labels || !(tree.leaf_probabilities[e] > 0) ||
        !(tree.leaf_probabilities[e] <= 1))
      fail("leaf entry " + std::to_string(e) + ": label " + std::to_string(tree.leaf_labels[e]) +
           " or probability out of range");
}

}  // namespace

nlohmann::json to_json(const TrainOptions& o) {
  TrainOptions copy = o;
  return config::bind("train", &copy).to_json();
}

TrainOptions options_from_json(const nlohmann::json& j, const std::string& origin) {
  TrainOptions o;
  config::OptionSet set = config::bind("train", &o);
  if (!j.is_object()) throw InputError(origin, "training options", "not a JSON object: " + j.dump());
  for (const auto& key : set.keys())
    if (!j.contains(key)) throw InputError(origin, "training options", "no '" + key + "'");
  try {
    set.apply_json(j, "the stored options");
    validate(o);
  } catch (const UsageError& e) {
    throw InputError(origin, "training options", e.what());
  }
  return o;
}

void write_forest(const io::Group& root, const Forest& forest) {
  io::write_attr(root, "num_labels", std::int64_t(forest.num_labels));
  io::write_attr(root, "num_trees", std::int64_t(forest.trees.size()));
  io::write_attr(root, "first_tree", std::int64_t(forest.first_tree));
  io::write_attr(root, "options", to_json(forest.options).dump());
  {
    auto [h, grid] = root.create_group("grid");
    io::write_vector(grid, "energies", forest.grid.energies);
    io::write_vector(grid, "k_values", forest.grid.k_values);
    io::write_attr(grid, "sigma", forest.grid.sigma);
    io::write_attr(grid, "normalisation", wks::to_string(forest.grid.normalisation));
    if (forest.grid.orientation_pairs.rows() > 0) {
      io::write_matrix(grid, "orientation_pairs", forest.grid.orientation_pairs);
      io::write_attr(grid, "orientation_smoothing", std::int64_t(forest.grid.orientation_smoothing));
    }
  }
  {
    nlohmann::json shapes = nlohmann::json::array();
    for (std::size_t i = 0; i < forest.training_shapes.size(); ++i)
      shapes.push_back({{"name", forest.training_shapes[i]},
                        {"labelling", i < forest.training_labellings.size() ? forest.training_labellings[i] : ""},
                        {"vertices", i < forest.training_vertices.size() ? forest.training_vertices[i] : -1}});
    io::write_attr(root, "training_shapes", shapes.dump());
  }
  auto [th, trees] = root.create_group("trees");
  for (std::size_t t = 0; t < forest.trees.size(); ++t) {
    const Tree& tree = forest.trees[t];
    auto [h, g] = trees.create_group(std::to_string(t));
    std::vector<std::int32_t> feature, child;
    std::vector<float> threshold;
    for (const Node& n : tree.nodes) {
      feature.push_back(n.feature);
      threshold.push_back(n.threshold);
      child.push_back(n.child);
    }
    write_all(g, "feature", feature);
    write_all(g, "threshold", threshold);
    write_all(g, "child", child);
    write_all(g, "leaf_begin", tree.leaf_begin);
    write_all(g, "leaf_labels", tree.leaf_labels);
    write_all(g, "leaf_probabilities", tree.leaf_probabilities);
    if (t < forest.stats.size()) {
      const TreeStats& s = forest.stats[t];
      io::write_attr(g, "depth", std::int64_t(s.depth));
      io::write_attr(g, "num_samples", s.num_samples);
      io::write_attr(g, "train_seconds", s.seconds);
    }
  }
}

Forest read_forest(const io::Group& root) {
  Forest forest;
  const std::string& file = root.file();
  forest.num_labels = int(io::read_attr_int(root, "num_labels"));
  if (forest.num_labels <= 0) throw InputError(file, "num_labels", "must be positive");
  // A damaged attribute must be bad input (exit 2), not an escaped JSON exception (found by fuzz/artifacts).
  auto json_attr = [&](const char* name) {
    try {
      return config::parse_json(io::read_attr_string(root, name), "its JSON");
    } catch (const UsageError& e) {
      throw InputError(file, std::string("attribute ") + name, e.what());
    }
  };
  forest.options = options_from_json(json_attr("options"), file);
  {
    auto [h, grid] = root.open_group("grid");
    forest.grid.energies = io::read_vector<double>(grid, "energies");
    forest.grid.k_values = io::read_vector<std::int32_t>(grid, "k_values");
    forest.grid.sigma = io::read_attr_double(grid, "sigma");
    if (io::has_attr(grid, "normalisation")) {  // forests written before the option: per_energy
      try {
        forest.grid.normalisation = wks::parse_normalisation(io::read_attr_string(grid, "normalisation"));
      } catch (const std::invalid_argument& e) {
        throw InputError(file, "grid/normalisation", e.what());
      }
    }
    if (grid.has("orientation_pairs")) {  // forests trained before orientation rows have none
      forest.grid.orientation_pairs = io::read_matrix<std::int32_t>(grid, "orientation_pairs", -1, 2);
      forest.grid.orientation_smoothing = int(io::read_attr_int(grid, "orientation_smoothing"));
      const Eigen::Index ne = forest.grid.energies.size();
      if ((forest.grid.orientation_pairs.array() < 0).any() || (forest.grid.orientation_pairs.array() >= ne).any())
        throw InputError(file, "grid/orientation_pairs", "names an energy index outside 0.." + std::to_string(ne - 1));
    }
  }
  try {
    for (const auto& s : json_attr("training_shapes")) {
      forest.training_shapes.push_back(s.at("name").get<std::string>());
      forest.training_labellings.push_back(s.at("labelling").get<std::string>());
      forest.training_vertices.push_back(s.at("vertices").get<int>());
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, "attribute training_shapes", std::string("not the expected list: ") + e.what());
  }
  const std::int64_t num_trees = io::read_attr_int(root, "num_trees");
  // Forests written before pieces existed are whole forests.
  const std::int64_t first_tree = io::has_attr(root, "first_tree") ? io::read_attr_int(root, "first_tree") : 0;
  const std::int64_t all_trees = forest.options.num_trees;
  if (num_trees < 1) throw InputError(file, "trees", "the forest has no trees");
  if (num_trees > all_trees || first_tree < 0 || first_tree > all_trees - num_trees)
    throw InputError(file, "first_tree", "a piece of " + std::to_string(num_trees) + " trees from tree " +
                                             std::to_string(first_tree) + " is not within the forest's " +
                                             std::to_string(all_trees) + " trees");
  forest.first_tree = int(first_tree);
  auto [th, trees] = root.open_group("trees");
  for (std::int64_t t = 0; t < num_trees; ++t) {
    auto [h, g] = trees.open_group(std::to_string(t));
    const auto feature = read_all<std::int32_t>(g, "feature");
    const auto threshold = read_all<float>(g, "threshold");
    const auto child = read_all<std::int32_t>(g, "child");
    if (feature.size() != threshold.size() || feature.size() != child.size())
      throw InputError(file, "tree " + std::to_string(t), "feature, threshold and child differ in length");
    Tree tree;
    tree.nodes.resize(feature.size());
    for (std::size_t i = 0; i < feature.size(); ++i) tree.nodes[i] = {feature[i], threshold[i], child[i]};
    tree.leaf_begin = read_all<std::int64_t>(g, "leaf_begin");
    tree.leaf_labels = read_all<std::int32_t>(g, "leaf_labels");
    tree.leaf_probabilities = read_all<float>(g, "leaf_probabilities");
    check_tree(tree, forest.num_labels, forest.num_features(), file + ": tree " + std::to_string(t));
    TreeStats stats;
    stats.num_nodes = int(tree.nodes.size());
    stats.num_leaves = tree.num_leaves();
    stats.depth = io::has_attr(g, "depth") ? int(io::read_attr_int(g, "depth")) : tree.depth();
    if (io::has_attr(g, "num_samples")) stats.num_samples = io::read_attr_int(g, "num_samples");
    if (io::has_attr(g, "train_seconds")) stats.seconds = io::read_attr_double(g, "train_seconds");
    forest.trees.push_back(std::move(tree));
    forest.stats.push_back(stats);
  }
  if (forest.trees.empty()) throw InputError(file, "trees", "the forest has no trees");
  return forest;
}

void save_forest(const std::string& path, const Forest& forest, io::Provenance provenance) {
  provenance.kind = "forest";
  io::ArtifactWriter writer(path, provenance);
  write_forest(writer.root(), forest);
  writer.commit();
}

Forest load_forest(const std::string& path) {
  io::ArtifactReader reader(path, "forest");
  return read_forest(reader.root());
}

}  // namespace rfcorr::forest
