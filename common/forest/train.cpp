// Training (paper Sec. 2 "Learning"). Trees are grown breadth first, one level at a time: the samples of a
// level's nodes occupy disjoint ranges of one array, so the nodes of a level can be processed in parallel,
// and node ids (their breadth-first position) do not depend on scheduling. Near the root, where a level has
// fewer nodes than threads, the candidate features of a node are evaluated in parallel instead. Every random
// draw of a node derives from (seed, tree, node id, candidate), so both paths give the same tree.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "forest/forest.hpp"
#include "forest/split.hpp"
#include "io/output.hpp"
#include "util/error.hpp"
#include "util/log.hpp"
#include "util/parallel.hpp"
#include "util/random.hpp"

namespace rfcorr::forest {
namespace {

/// A gain at or below this is no split: it guards against splits that only rounding makes positive.
constexpr double kMinGain = 1e-12;
/// A node is searched with all threads when it holds at least this many samples and a large share of its
/// level (below, per-node parallelism balances better).
constexpr std::int64_t kParallelNodeSize = 20000;

struct Sample {
  std::int32_t shape, vertex, label;
};

/// The training set, shared read-only by every thread.
struct TrainingSet {
  std::vector<const float*> values;  ///< per shape: its feature-major table
  std::vector<std::int64_t> stride;  ///< per shape: its number of vertices (length of a table row)
  std::vector<Sample> samples;       ///< shape-major, vertices ascending
  int num_labels = 0, num_features = 0;
  std::int64_t max_class_count = 0;
};

/// Scratch memory of one thread; the dense counters are all zero between nodes.
struct Workspace {
  Workspace(int num_labels, int num_features, int num_shapes)
      : node_counts(std::size_t(num_labels), 0), feature_drawn(std::size_t(num_features), 0),
        rows(std::size_t(num_shapes)), sweep(num_labels) {}
  std::vector<std::int32_t> node_counts, touched;
  std::vector<std::uint8_t> feature_drawn;
  std::vector<const float*> rows;
  SweepScratch sweep;
  std::vector<std::int32_t> labels, features;
  std::vector<float> values, thresholds, midpoints;
  std::vector<double> gains;
};

struct Candidate {
  double gain = -std::numeric_limits<double>::infinity();
  std::int32_t feature = -1;
  float threshold = 0;
};

struct NodeTask {
  std::int32_t id;
  std::int64_t begin, end;
  int depth;
};

struct NodeResult {
  Candidate split;  ///< feature -1: the node is a leaf
  std::int64_t split_point = 0;
  std::vector<std::int32_t> leaf_labels;
  std::vector<float> leaf_probabilities;
};

/// Feature f of the node's samples, into `out`.
void gather(const TrainingSet& set, const Sample* samples, std::int64_t n, int feature, Workspace& ws,
            float* out) {
  for (std::size_t i = 0; i < set.values.size(); ++i) ws.rows[i] = set.values[i] + feature * set.stride[i];
  const float* const* rows = ws.rows.data();
  // The reads are scattered over the whole table (DRAM latency bound): prefetch a few samples ahead.
  constexpr std::int64_t kAhead = 16;
  const std::int64_t head = std::max<std::int64_t>(0, n - kAhead);
  for (std::int64_t i = 0; i < head; ++i) {
    __builtin_prefetch(rows[samples[i + kAhead].shape] + samples[i + kAhead].vertex);
    out[i] = rows[samples[i].shape][samples[i].vertex];
  }
  for (std::int64_t i = head; i < n; ++i) out[i] = rows[samples[i].shape][samples[i].vertex];
}

/// `count` distinct features out of `num_features` (Floyd's algorithm), in draw order.
void draw_features(util::SplitMix64& rng, int num_features, int count, Workspace& ws) {
  ws.features.clear();
  for (int j = num_features - count; j < num_features; ++j) {
    const int t = int(rng.below(std::uint64_t(j) + 1));
    const int pick = ws.feature_drawn[t] ? j : t;
    ws.feature_drawn[pick] = 1;
    ws.features.push_back(pick);
  }
  for (int f : ws.features) ws.feature_drawn[f] = 0;
}

/// Best split among the thresholds drawn for one feature (the candidate's own random stream).
Candidate evaluate_feature(const TrainingSet& set, const Sample* samples, const std::int32_t* labels,
                           std::int64_t n, int feature, std::uint64_t seed, const TrainOptions& options,
                           const std::int32_t* node_counts, double node_sum_nlogn, const XLogX& xlogx_counts,
                           Workspace& ws) {
  ws.values.resize(std::size_t(n));
  gather(set, samples, n, feature, ws, ws.values.data());
  const float* v = ws.values.data();
  util::SplitMix64 rng(seed);
  ws.thresholds.clear();
  if (options.threshold_sampling == ThresholdSampling::kSampleValue) {
    if (n <= options.thresholds_per_feature)  // small node: every value is a threshold, no draw needed
      ws.thresholds.assign(v, v + n);
    else
      for (int j = 0; j < options.thresholds_per_feature; ++j) ws.thresholds.push_back(v[rng.below(std::uint64_t(n))]);
  } else {
    const auto [lo, hi] = std::minmax_element(v, v + n);
    if (!(*hi > *lo)) return {};
    for (int j = 0; j < options.thresholds_per_feature; ++j)
      ws.thresholds.push_back(float(double(*lo) + rng.uniform01() * (double(*hi) - double(*lo))));
  }
  std::sort(ws.thresholds.begin(), ws.thresholds.end());
  ws.thresholds.erase(std::unique(ws.thresholds.begin(), ws.thresholds.end()), ws.thresholds.end());
  const int T = int(ws.thresholds.size());
  ws.gains.resize(std::size_t(T));
  ws.midpoints.resize(std::size_t(T));
  threshold_gains(v, labels, n, ws.thresholds.data(), T, node_counts, node_sum_nlogn, xlogx_counts, ws.sweep,
                  ws.gains.data(), ws.midpoints.data());
  Candidate best;  // stored at the midpoint of the gap it splits: same partition, better margin
  for (int j = 0; j < T; ++j)
    if (ws.gains[j] > best.gain) best = {ws.gains[j], feature, ws.midpoints[j]};
  return best;
}

/// Stable partition of the node's samples: those with value > threshold first. Returns the split point.
std::int64_t partition(const TrainingSet& set, std::vector<Sample>& samples, std::vector<Sample>& spare,
                       const NodeTask& task, const Candidate& split, Workspace& ws) {
  const std::int64_t n = task.end - task.begin;
  Sample* s = samples.data() + task.begin;
  ws.values.resize(std::size_t(n));
  gather(set, s, n, split.feature, ws, ws.values.data());
  std::int64_t num_left = 0;
  for (std::int64_t i = 0; i < n; ++i) num_left += ws.values[i] > split.threshold;
  Sample* out = spare.data() + task.begin;
  std::int64_t left = 0, right = num_left;
  for (std::int64_t i = 0; i < n; ++i) out[ws.values[i] > split.threshold ? left++ : right++] = s[i];
  std::copy(out, out + n, s);
  return task.begin + num_left;
}

/// Decides whether a node is a leaf; if not, finds its split and partitions its samples.
NodeResult process_node(const TrainingSet& set, std::vector<Sample>& samples, std::vector<Sample>& spare,
                        const NodeTask& task, const TrainOptions& options, std::uint64_t tree_seed,
                        const XLogX& xlogx_counts, std::vector<Workspace>& workspaces, bool parallel_inside) {
  Workspace& own = workspaces[parallel_inside ? 0 : omp_get_thread_num()];
  const std::int64_t n = task.end - task.begin;
  const Sample* s = samples.data() + task.begin;
  own.labels.resize(std::size_t(n));
  own.touched.clear();
  for (std::int64_t i = 0; i < n; ++i) {
    const std::int32_t c = s[i].label;
    own.labels[i] = c;
    if (own.node_counts[c]++ == 0) own.touched.push_back(c);
  }
  double sum_nlogn = 0;
  for (std::int32_t c : own.touched) sum_nlogn += xlogx_counts(own.node_counts[c]);

  NodeResult result;
  const bool stop = task.depth >= options.max_depth || n < options.min_samples_split ||
                    own.touched.size() == 1 || entropy_from_sums(double(n), sum_nlogn) <= options.min_entropy;
  if (!stop) {
    const std::uint64_t node_seed = util::derive_seed(tree_seed, std::uint64_t(task.id));
    util::SplitMix64 rng(node_seed);
    const int count = std::min(options.features_per_node, set.num_features);
    draw_features(rng, set.num_features, count, own);
    const std::vector<std::int32_t> features = own.features;
    std::vector<Candidate> candidates(features.size());
    auto evaluate = [&](std::size_t k, Workspace& ws) {
      candidates[k] = evaluate_feature(set, s, own.labels.data(), n, features[k], util::derive_seed(node_seed, k),
                                       options, own.node_counts.data(), sum_nlogn, xlogx_counts, ws);
    };
    if (parallel_inside) {
      util::ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 1)
      for (std::int64_t k = 0; k < std::int64_t(features.size()); ++k)
        errors.run([&] { evaluate(std::size_t(k), workspaces[omp_get_thread_num()]); });
      errors.rethrow();
    } else {
      for (std::size_t k = 0; k < features.size(); ++k) evaluate(k, own);
    }
    Candidate best;  // first of the largest gains: independent of evaluation order
    for (const Candidate& c : candidates)
      if (c.gain > best.gain) best = c;
    if (best.gain > kMinGain) {
      result.split = best;
      result.split_point = partition(set, samples, spare, task, best, own);
    }
  }
  if (result.split.feature < 0) {  // leaf: the label distribution of its samples (Eq. 3)
    std::sort(own.touched.begin(), own.touched.end());
    result.leaf_labels = own.touched;
    result.leaf_probabilities.reserve(own.touched.size());
    for (std::int32_t c : own.touched) result.leaf_probabilities.push_back(float(double(own.node_counts[c]) / double(n)));
  }
  for (std::int32_t c : own.touched) own.node_counts[c] = 0;
  return result;
}

/// The samples one tree is grown on: all of them, or a Bernoulli subsample (bagging without replacement).
std::vector<Sample> tree_samples(const TrainingSet& set, const TrainOptions& options, std::uint64_t tree_seed) {
  if (options.sample_fraction >= 1.0) return set.samples;
  util::SplitMix64 rng(util::derive_seed(tree_seed, ~std::uint64_t(0)));  // node ids never reach this index
  std::vector<Sample> kept;
  kept.reserve(std::size_t(double(set.samples.size()) * options.sample_fraction * 1.05) + 16);
  for (const Sample& s : set.samples)
    if (rng.uniform01() < options.sample_fraction) kept.push_back(s);
  return kept;
}

Tree grow_tree(const TrainingSet& set, const TrainOptions& options, int tree_index,
               std::vector<Workspace>& workspaces, TreeStats& stats) {
  log::Timer timer;
  const std::uint64_t tree_seed = util::derive_seed(options.seed, std::uint64_t(tree_index));
  std::vector<Sample> samples = tree_samples(set, options, tree_seed);
  if (samples.empty())
    throw InputError("training set", "tree " + std::to_string(tree_index),
                     "no sample left after subsampling (raise sample_fraction)");
  std::vector<Sample> spare(samples.size());
  const XLogX xlogx_counts(std::int64_t(samples.size()));  // class counts and node sides alike
  const int num_threads = omp_get_max_threads();

  Tree tree;
  tree.nodes.emplace_back();
  std::vector<NodeTask> level{{0, 0, std::int64_t(samples.size()), 0}};
  log::Progress progress("tree " + std::to_string(tree_index + 1) + "/" + std::to_string(options.num_trees),
                         std::int64_t(samples.size()));
  int depth = 0;
  while (!level.empty()) {
    std::int64_t level_samples = 0;
    for (const NodeTask& t : level) level_samples += t.end - t.begin;
    std::vector<NodeResult> results(level.size());
    std::vector<std::int64_t> small;
    for (std::size_t i = 0; i < level.size(); ++i) {
      const std::int64_t n = level[i].end - level[i].begin;
      if (num_threads > 1 && n >= kParallelNodeSize && n * 2 * num_threads > level_samples)
        results[i] = process_node(set, samples, spare, level[i], options, tree_seed, xlogx_counts, workspaces, true);
      else
        small.push_back(std::int64_t(i));
    }
    util::ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 1)
    for (std::int64_t j = 0; j < std::int64_t(small.size()); ++j)
      errors.run([&] {
        const std::size_t i = std::size_t(small[j]);
        results[i] = process_node(set, samples, spare, level[i], options, tree_seed, xlogx_counts, workspaces, false);
      });
    errors.rethrow();
    // Children and leaves are numbered in level order, which makes the tree independent of scheduling.
    std::vector<NodeTask> next;
    for (std::size_t i = 0; i < level.size(); ++i) {
      NodeResult& r = results[i];
      Node& node = tree.nodes[level[i].id];
      if (r.split.feature >= 0) {
        const std::int32_t child = std::int32_t(tree.nodes.size());
        node = {r.split.feature, r.split.threshold, child};
        tree.nodes.emplace_back();
        tree.nodes.emplace_back();
        next.push_back({child, level[i].begin, r.split_point, level[i].depth + 1});
        next.push_back({child + 1, r.split_point, level[i].end, level[i].depth + 1});
      } else {
        node = {-1, 0.0f, std::int32_t(tree.num_leaves())};
        tree.leaf_labels.insert(tree.leaf_labels.end(), r.leaf_labels.begin(), r.leaf_labels.end());
        tree.leaf_probabilities.insert(tree.leaf_probabilities.end(), r.leaf_probabilities.begin(),
                                       r.leaf_probabilities.end());
        tree.leaf_begin.push_back(std::int64_t(tree.leaf_labels.size()));
        progress.advance(level[i].end - level[i].begin);
      }
    }
    level.swap(next);
    ++depth;
  }
  progress.finish();
  stats.num_nodes = int(tree.nodes.size());
  stats.num_leaves = tree.num_leaves();
  stats.depth = depth - 1;
  stats.num_samples = std::int64_t(samples.size());
  stats.seconds = timer.seconds();
  return tree;
}

/// Validates the shapes and gathers their samples.
TrainingSet make_training_set(const std::vector<TrainingShape>& shapes, int num_labels) {
  if (shapes.empty()) throw InputError("training set", "", "no reference shapes given");
  if (num_labels <= 0)
    throw InputError("training set", "", "the label set is empty (num_labels = " + std::to_string(num_labels) + ")");
  for (std::size_t i = 0; i < shapes.size(); ++i)
    if (shapes[i].table == nullptr)
      throw InputError(shapes[i].name, "", "no WKS table given for this training shape");
  const FeatureGrid grid = grid_of(*shapes[0].table);
  TrainingSet set;
  set.num_labels = num_labels;
  set.num_features = grid.num_features();
  std::vector<std::int64_t> class_count(std::size_t(num_labels), 0);
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const TrainingShape& shape = shapes[i];
    check_table(*shape.table, grid, shape.name);
    const int n = shape.table->num_vertices();
    if (!shape.labels.empty() && int(shape.labels.size()) != n)
      throw InputError(shape.name, "labels",
                       "the labelling has " + std::to_string(shape.labels.size()) + " entries for " +
                           std::to_string(n) + " vertices");
    // The identity says "vertex v of every shape is the same point": only shapes of one connectivity.
    if (shape.labels.empty()) {
      for (std::size_t j = 0; j < i; ++j)
        if (shapes[j].labels.empty() && shapes[j].table->num_vertices() != n)
          throw InputError(shape.name, "labels",
                           "identity labelling of " + std::to_string(n) + " vertices, but " + shapes[j].name +
                               " (also identity) has " + std::to_string(shapes[j].table->num_vertices()) +
                               ": the identity needs shapes of one connectivity; give --labels files");
    }
    if (shape.labels.empty() && n > num_labels)
      throw InputError(shape.name, "labels",
                       "identity labelling of " + std::to_string(n) + " vertices needs at least " +
                           std::to_string(n) + " labels, but the label set has " + std::to_string(num_labels));
    set.values.push_back(shape.table->values.data());
    set.stride.push_back(n);
    for (int v = 0; v < n; ++v) {
      const int label = shape.labels.empty() ? v : shape.labels[std::size_t(v)];
      if (label == -1) continue;
      if (label < -1 || label >= num_labels)
        throw InputError(shape.name, "vertex " + std::to_string(v),
                         "label " + std::to_string(label) + " is outside 0.." + std::to_string(num_labels - 1) +
                             " (or -1 for an unlabelled vertex)");
      set.samples.push_back({std::int32_t(i), v, label});
      set.max_class_count = std::max(set.max_class_count, ++class_count[std::size_t(label)]);
    }
  }
  if (set.samples.empty()) throw InputError("training set", "", "empty: no vertex of any shape has a label");
  if (set.samples.size() >= std::size_t(std::numeric_limits<std::int32_t>::max()))
    throw InputError("training set", "", "more than 2^31 samples");
  return set;
}

}  // namespace

double training_memory_bound(std::int64_t num_samples, int num_labels, int num_trees, int max_depth, int num_threads) {
  const double N = double(num_samples), L = double(num_labels);
  // A split leaves at least one sample on each side, so a tree has at most N leaves and 2N - 1 nodes; a tree
  // of depth d at most 2^d leaves. Each sample's label is one entry of one leaf's distribution.
  const double leaves = std::min(N, std::pow(2.0, double(std::min(max_depth, 1000))));
  const double nodes = 2 * leaves - 1;
  const double tree = double(sizeof(Node)) * nodes + 8.0 * N + 8.0 * leaves;  // nodes, leaf entries, leaf_begin
  // The samples and their partition buffer (12 B each); per thread the dense label counters of a node and of
  // the sweep (int32) and, at the root, a row of the node's values and labels; the class counts of the set.
  const double working = 24.0 * N + double(num_threads) * (8.0 * L + 8.0 * N) + 8.0 * L;
  return double(num_trees) * tree + working;
}

Forest train(const std::vector<TrainingShape>& shapes, int num_labels, const TrainOptions& options,
             TreeRange trees) {
  validate(options);
  if (trees.count < 0) trees.count = options.num_trees - trees.first;
  if (trees.first < 0 || trees.count < 1 || trees.first + trees.count > options.num_trees)
    throw UsageError("trees " + std::to_string(trees.first) + ":" + std::to_string(trees.count) +
                     " are not within the forest's " + std::to_string(options.num_trees) +
                     " trees (train.num_trees); give FIRST:COUNT with FIRST + COUNT <= num_trees");
  const TrainingSet set = make_training_set(shapes, num_labels);
  std::ostringstream what;
  what << "training (at most: " << trees.count << " trees of up to min(" << set.samples.size()
       << " samples, 2^max_depth = 2^" << options.max_depth << ") leaves each, and label counters of " << num_labels
       << " labels x " << omp_get_max_threads() << " threads; the WKS tables, inputs, are not counted)";
  io::check_output_size(
      training_memory_bound(std::int64_t(set.samples.size()), num_labels, trees.count, options.max_depth,
                            omp_get_max_threads()),
      what.str(),
      "train.num_trees, train.max_depth or train.num_labels (or train fewer trees per call: --trees, train.pieces)");
  Forest forest;
  forest.num_labels = num_labels;
  forest.grid = grid_of(*shapes[0].table);
  forest.options = options;
  forest.first_tree = trees.first;
  for (const TrainingShape& s : shapes) {
    forest.training_shapes.push_back(s.name);
    forest.training_labellings.push_back(s.labelling);
    forest.training_vertices.push_back(s.table->num_vertices());
  }
  {
    std::ostringstream msg;
    msg << "training " << trees.count << " trees";
    if (trees.count != options.num_trees)
      msg << " (" << trees.first << ".." << trees.first + trees.count - 1 << " of " << options.num_trees << ")";
    msg << " on " << set.samples.size() << " samples of " << shapes.size() << " shapes, " << num_labels
        << " labels, " << set.num_features << " features, " << omp_get_max_threads() << " threads";
    log::info(msg.str());
  }
  std::vector<Workspace> workspaces;
  for (int t = 0; t < omp_get_max_threads(); ++t)
    workspaces.emplace_back(num_labels, set.num_features, int(shapes.size()));
  forest.stats.resize(std::size_t(trees.count));
  log::Progress progress("trees", trees.count, 0.0);  // a line per tree, with the time left
  for (int t = 0; t < trees.count; ++t) {
    forest.trees.push_back(grow_tree(set, options, trees.first + t, workspaces, forest.stats[std::size_t(t)]));
    progress.advance();
  }
  return forest;
}

}  // namespace rfcorr::forest
