// Options, grids and prediction (paper Eqs. 1-2).
#include "forest/forest.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "io/output.hpp"
#include "util/error.hpp"
#include "util/log.hpp"
#include "util/parallel.hpp"

namespace rfcorr::forest {
namespace {

constexpr double kGridTolerance = 1e-6;
/// Per-shape energy grids of one class differ by a fraction of this (TOSCA cats: 0.05, slim and corpulent KIDS:
/// 0.5 in log e); a larger difference usually means a shape that was not scaled to unit area.
constexpr double kLogEnergyWarning = 1.0;

bool close(double a, double b) { return std::abs(a - b) <= kGridTolerance * std::max(std::abs(a), std::abs(b)); }

/// sigma in units of the grid's log-energy spacing (the WKS variance option): what per-shape energy grids,
/// Aubry's recipe on each shape's own eigenvalues, leave unchanged.
double relative_width(const FeatureGrid& g) {
  const Eigen::Index n = g.energies.size();
  if (n < 2) return g.sigma;
  const double spacing = std::log(g.energies(n - 1) / g.energies(0)) / double(n - 1);
  return spacing > 0 ? g.sigma / spacing : g.sigma;
}

std::string describe(const FeatureGrid& g) {
  std::ostringstream s;
  s << g.k_values.size() << " k values";
  if (g.k_values.size() > 0) s << " (" << g.k_values(0) << ".." << g.k_values(g.k_values.size() - 1) << ")";
  s << " x " << g.energies.size() << " energies";
  if (g.energies.size() > 0) s << " (" << g.energies(0) << ".." << g.energies(g.energies.size() - 1) << ")";
  s << ", sigma " << g.sigma << ", normalisation " << wks::to_string(g.normalisation);
  s << ", " << g.orientation_pairs.rows() << " orientation rows";
  if (g.orientation_pairs.rows() > 0) s << " (smoothed on " << g.orientation_smoothing << " eigenpairs)";
  return s.str();
}

/// Vertices per block in prediction: the block's features, transposed to vertex-major, stay in L2 cache.
constexpr int kBlock = 64;

}  // namespace

void validate(const TrainOptions& o) { config::validate("train", o, "forest training"); }

void validate(const PredictOptions& o) { config::validate("predict", o, "forest prediction"); }

void TrainOptions::declare(config::OptionSet& s) {
  s.add("num_trees", &num_trees, "trees of the forest (paper: 15)").at_least(1);
  s.add("max_depth", &max_depth, "a node at this depth becomes a leaf (root: 0)").at_least(0);
  s.add("min_samples_split", &min_samples_split,
        "a node with fewer samples becomes a leaf (2: grow until pure; larger: larger leaves, larger supports)")
      .at_least(2);
  s.add("min_entropy", &min_entropy, "a node whose label entropy (nats) is at most this becomes a leaf").at_least(0);
  s.add("features_per_node", &features_per_node, "WKS rows (e, k) drawn at each node").at_least(1);
  s.add("thresholds_per_feature", &thresholds_per_feature, "thresholds tau drawn for each of those rows").at_least(1);
  s.add_enum("threshold_sampling", &threshold_sampling, threshold_sampling_names(),
             "uniform_range (tau uniform in the row's range at the node) or sample_value (tau = a sample's value)");
  s.add("sample_fraction", &sample_fraction, "fraction of the samples each tree is grown on (1 = no bagging)").above(0).at_most(1);
  s.add("seed", &seed, "seed of every random draw (the forest does not depend on the number of threads)");
}

void PredictOptions::declare(config::OptionSet& s) {
  s.add("min_probability", &min_probability,
        "prune: drop labels below this probability from each vertex's distribution and renormalise (0 = off)")
      .at_least(0)
      .at_most(1);
  s.add("max_support", &max_support,
        "prune: keep at most this many most likely labels per vertex and renormalise (0 = off)").at_least(0);
  s.add("num_trees", &num_trees,
        "use the first num_trees trees only (0 = all): the forest of that many trees with the same seed")
      .at_least(0);
}

FeatureGrid grid_of(const wks::WksTable& table) {
  return {table.energies, table.k_values, table.sigma, table.normalisation, table.orientation_pairs,
          table.orientation_smoothing};
}

void check_table(const wks::WksTable& table, const FeatureGrid& grid, const std::string& table_name) {
  const FeatureGrid own = grid_of(table);
  bool same = own.k_values.size() == grid.k_values.size() && own.energies.size() == grid.energies.size() &&
              close(relative_width(own), relative_width(grid)) && own.normalisation == grid.normalisation;
  for (Eigen::Index i = 0; same && i < own.k_values.size(); ++i) same = own.k_values(i) == grid.k_values(i);
  same = same && own.orientation_pairs.rows() == grid.orientation_pairs.rows() &&
         own.orientation_smoothing == grid.orientation_smoothing &&
         (own.orientation_pairs.rows() == 0 || own.orientation_pairs == grid.orientation_pairs);
  if (!same)
    throw InputError(table_name, "WKS grid",
                     "the table's grid (" + describe(own) + ") differs from the forest's (" + describe(grid) + ")");
  const Eigen::Index n = own.energies.size();
  if (n > 0 && (std::abs(std::log(own.energies(0) / grid.energies(0))) > kLogEnergyWarning ||
                std::abs(std::log(own.energies(n - 1) / grid.energies(n - 1))) > kLogEnergyWarning))
    log::warn(table_name + ": its energies (" + describe(own) + ") are far from the forest's (" + describe(grid) +
              "): was every shape scaled to unit area?");
  if (table.num_features() != grid.num_features())
    throw InputError(table_name, "WKS values",
                     "the table has " + std::to_string(table.num_features()) + " feature rows, its grid " +
                         std::to_string(grid.num_features()) + " (k values x energies + orientation rows)");
  if (table.num_features() == 0) throw InputError(table_name, "WKS values", "the table has no features");
  std::int64_t bad = 0;
  const float* v = table.values.data();
  const std::int64_t size = std::int64_t(table.values.size());
  util::ParallelErrors errors;
#pragma omp parallel for reduction(+ : bad)
  for (std::int64_t i = 0; i < size; ++i) errors.run([&] { bad += !std::isfinite(v[i]); });
  errors.rethrow();
  if (bad > 0) {
    std::int64_t first = 0;
    while (std::isfinite(v[first])) ++first;
    throw InputError(table_name,
                     "feature " + std::to_string(first / table.num_vertices()) + ", vertex " +
                         std::to_string(first % table.num_vertices()),
                     "non-finite WKS value (" + std::to_string(bad) + " in the table)");
  }
}

int Tree::depth() const {
  std::vector<int> depth_of(nodes.size(), 0);
  int deepest = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {  // breadth-first order: parents come before children
    deepest = std::max(deepest, depth_of[i]);
    if (!nodes[i].is_leaf()) depth_of[std::size_t(nodes[i].child)] = depth_of[std::size_t(nodes[i].child) + 1] = depth_of[i] + 1;
  }
  return deepest;
}

Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> leaves(
    const Forest& forest, const wks::FeatureMatrix& values, int num_trees) {
  const int n = int(values.cols()), F = int(values.rows());
  const int T = num_trees > 0 ? std::min(num_trees, int(forest.trees.size())) : int(forest.trees.size());
  Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> out(n, T);
  const int num_blocks = (n + kBlock - 1) / kBlock;
  util::ParallelErrors errors;
#pragma omp parallel
  {
    std::vector<float> block;
    errors.run([&] { block.resize(std::size_t(kBlock) * std::size_t(F)); });
#pragma omp for schedule(dynamic, 4)
    for (int b = 0; b < num_blocks; ++b)
      errors.run([&] {
        const int v0 = b * kBlock, nb = std::min(kBlock, n - v0);
        // Transposing a block makes each vertex's descent read one contiguous feature vector.
        for (int f = 0; f < F; ++f) {
          const float* row = values.data() + std::int64_t(f) * n + v0;
          for (int j = 0; j < nb; ++j) block[std::size_t(j) * F + f] = row[j];
        }
        // The block's vertices descend a tree in lockstep, one level per pass: a descent is a chain of
        // dependent cache misses, and interleaving independent chains lets the loads overlap.
        for (int t = 0; t < T; ++t) {
          const Node* nodes = forest.trees[std::size_t(t)].nodes.data();
          std::int32_t at[kBlock] = {0};
          for (bool moving = true; moving;) {
            moving = false;
            for (int j = 0; j < nb; ++j) {
              const Node node = nodes[at[j]];
              if (node.is_leaf()) continue;
              at[j] = node.child + (block[std::size_t(j) * F + std::size_t(node.feature)] > node.threshold ? 0 : 1);
              moving = true;
            }
          }
          for (int j = 0; j < nb; ++j) out(v0 + j, t) = nodes[at[j]].child;
        }
      });
  }
  errors.rethrow();
  return out;
}

std::int64_t prediction_entries_bound(const Forest& forest, const LeafMatrix& leaf, const PredictOptions& options) {
  std::int64_t entries = 0;
  for (Eigen::Index v = 0; v < leaf.rows(); ++v) {
    std::int64_t column = 0;
    for (Eigen::Index t = 0; t < leaf.cols(); ++t) {
      const Tree& tree = forest.trees[std::size_t(t)];
      const std::int32_t l = leaf(v, t);
      column += tree.leaf_begin[std::size_t(l) + 1] - tree.leaf_begin[std::size_t(l)];
    }
    column = std::min<std::int64_t>(column, forest.num_labels);
    if (options.max_support > 0) column = std::min<std::int64_t>(column, options.max_support);
    entries += column;
  }
  return entries;
}

Prediction predict(const Forest& forest, const wks::WksTable& table, const PredictOptions& options,
                   const std::string& table_name) {
  validate(options);
  check_table(table, forest.grid, table_name);
  // More trees than the forest holds would silently be all of them: the prediction the user asked for is not
  // the one that would be made.
  if (options.num_trees > int(forest.trees.size()))
    throw UsageError("predict.num_trees = " + std::to_string(options.num_trees) + ", but the forest has " +
                     std::to_string(forest.trees.size()) + " trees (0 uses them all)");
  const int n = table.num_vertices();
  const int T = options.num_trees > 0 ? std::min(options.num_trees, int(forest.trees.size())) : int(forest.trees.size());
  const auto leaf = leaves(forest, table.values, T);
  {
    // Entries (label + value) are held three times at the end: per block, by column, by row; and a dense
    // accumulator per thread.
    const std::int64_t entries = prediction_entries_bound(forest, leaf, options);
    const double bytes = 24.0 * double(entries) + 8.0 * double(forest.num_labels) * omp_get_max_threads();
    std::ostringstream what;
    what << "the prediction (at most " << entries << " entries for " << n << " vertices: the sizes of the " << T
         << " leaves each vertex reaches)";
    io::check_output_size(bytes, what.str(),
                          "predict.max_support or predict.num_trees (a deeper forest has smaller leaves: "
                          "train.max_depth, train.min_samples_split)");
  }

  // Each column of X_M averages the leaf distributions of the vertex's trees (Eq. 1). Columns are built in
  // blocks (dense accumulator + touched list per thread) and concatenated in vertex order.
  const int num_blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::vector<std::int32_t>> block_labels(static_cast<std::size_t>(num_blocks));
  std::vector<std::vector<float>> block_values(static_cast<std::size_t>(num_blocks));
  std::vector<std::int64_t> column_size(std::size_t(n) + 1, 0);
  Prediction p;
  p.label.resize(n);
  p.probability.resize(n);
  util::ParallelErrors errors;
#pragma omp parallel
  {
    std::vector<double> acc;
    std::vector<std::int32_t> touched;
    std::vector<std::pair<double, std::int32_t>> ranked;
    errors.run([&] { acc.assign(std::size_t(forest.num_labels), 0.0); });
#pragma omp for schedule(dynamic, 4)
    for (int b = 0; b < num_blocks; ++b)
      errors.run([&] {
        const int v0 = b * kBlock, nb = std::min(kBlock, n - v0);
        for (int v = v0; v < v0 + nb; ++v) {
          touched.clear();
          for (int t = 0; t < T; ++t) {
            const Tree& tree = forest.trees[std::size_t(t)];
            const std::int32_t l = leaf(v, t);
            for (std::int64_t e = tree.leaf_begin[l]; e < tree.leaf_begin[l + 1]; ++e) {
              const std::int32_t c = tree.leaf_labels[e];
              if (acc[c] == 0.0) touched.push_back(c);
              acc[c] += tree.leaf_probabilities[e];
            }
          }
          ranked.clear();
          for (std::int32_t c : touched) {
            ranked.push_back({acc[c], c});
            acc[c] = 0.0;
          }
          // Most likely first, ties by label: the MAP label is ranked[0] and pruning keeps a prefix.
          std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
            return a.first != b.first ? a.first > b.first : a.second < b.second;
          });
          // Pruning compares the probabilities the unpruned column would hold.
          double total = 0;
          for (const auto& r : ranked) total += r.first;
          std::size_t keep = ranked.size();
          if (options.max_support > 0) keep = std::min(keep, std::size_t(options.max_support));
          if (options.min_probability > 0) {
            std::size_t k = 1;
            while (k < keep && float(ranked[k].first / total) >= float(options.min_probability)) ++k;
            keep = k;
          }
          if (keep < ranked.size()) {
            ranked.resize(keep);
            total = 0;
            for (const auto& r : ranked) total += r.first;
          }
          std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
          p.label(v) = -1;
          p.probability(v) = -1;
          for (const auto& r : ranked) {
            const float prob = float(r.first / total);
            block_labels[b].push_back(r.second);
            block_values[b].push_back(prob);
            if (prob > p.probability(v)) p.probability(v) = prob, p.label(v) = r.second;
          }
          column_size[std::size_t(v) + 1] = std::int64_t(ranked.size());
        }
      });
  }
  errors.rethrow();
  for (int v = 0; v < n; ++v) column_size[std::size_t(v) + 1] += column_size[std::size_t(v)];
  Eigen::SparseMatrix<float, Eigen::ColMajor, int> by_column(forest.num_labels, n);
  by_column.resizeNonZeros(Eigen::Index(column_size[std::size_t(n)]));
  for (int v = 0; v <= n; ++v) by_column.outerIndexPtr()[v] = int(column_size[std::size_t(v)]);
  for (int b = 0; b < num_blocks; ++b) {
    const std::int64_t at = column_size[std::size_t(b) * kBlock];
    std::copy(block_labels[b].begin(), block_labels[b].end(), by_column.innerIndexPtr() + at);
    std::copy(block_values[b].begin(), block_values[b].end(), by_column.valuePtr() + at);
  }
  p.X = by_column;  // storage-order conversion: compressed rows, indices ascending
  return p;
}

}  // namespace rfcorr::forest
