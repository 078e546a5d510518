#pragma once
// Random forest over wave kernel signatures that maps the vertices of a shape to a canonical label set
// (paper Sec. 2, Eqs. 1-3, split functions of Sec. 2.1). Designed for tens of thousands of classes with a
// handful of samples each (docs/forest.md): the cost of a node depends on its number of samples, never
// on the number of classes, and leaves keep sparse label distributions.
//
// A split function psi(x; e, k, tau) sends x left when p(x; e, k) > tau (paper Sec. 2.1). The WKS table
// holds p(.; e, k) for a grid of (k, e) pairs, one row per pair, so drawing (e, k) is drawing a row f of
// the table, and a split is (f, tau).
//
// Nothing here reads or writes files; forest_io.hpp stores a Forest in HDF5.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <string>
#include <vector>

#include "config/options.hpp"
#include "match/prediction.hpp"
#include "wks/wks_table.hpp"

namespace rfcorr::forest {

/// How the thresholds tau of a node's split functions are drawn (train.threshold_sampling).
enum class ThresholdSampling {
  kUniformRange,  ///< tau uniform between the smallest and largest value of the row at the node (the paper's)
  kSampleValue,   ///< tau = the row's value at a random sample of the node (data quantiles)
};
inline const config::EnumNames<ThresholdSampling>& threshold_sampling_names() {
  static const config::EnumNames<ThresholdSampling> names = {{"uniform_range", ThresholdSampling::kUniformRange},
                                                             {"sample_value", ThresholdSampling::kSampleValue}};
  return names;
}

/// Training parameters (config section "train" of rfcorr-train). The pool of random split functions of a
/// node (paper Sec. 2) holds features_per_node x thresholds_per_feature functions psi(.; e, k, tau). Defaults
/// were chosen by measurement on TOSCA cats (bench/forest/README.md).
struct TrainOptions {
  int num_trees = 15;                ///< trees of the forest (paper: 15)
  int max_depth = 64;                ///< a node at this depth becomes a leaf (root: depth 0)
  int min_samples_split = 4;         ///< a node with fewer samples becomes a leaf
  double min_entropy = 0.0;          ///< a node whose label entropy (nats) is <= this becomes a leaf
  int features_per_node = 30;        ///< distinct rows (e, k) of the WKS table drawn at each node
  int thresholds_per_feature = 16;   ///< thresholds tau drawn for each of those rows
  ThresholdSampling threshold_sampling = ThresholdSampling::kUniformRange;
  double sample_fraction = 1.0;      ///< fraction of the training samples each tree sees (1 = all, no bagging)
  std::uint64_t seed = 1;            ///< every random draw derives from (seed, tree, node, candidate)

  void declare(config::OptionSet& s);
};

/// The checks declare() declares, on these values (config::validate). Throws UsageError naming the option.
void validate(const TrainOptions& options);

/// One reference shape R_i with its canonical labelling T_i (paper Sec. 2, "Learning").
struct TrainingShape {
  std::string name;                      ///< shown in messages and recorded in the artifact
  const wks::WksTable* table = nullptr;  ///< its WKS table (not owned; must outlive the training)
  /// Label of each vertex in 0..(num_labels-1), or -1 to leave the vertex out of the training set.
  /// Empty means the identity (vertex i has label i), the case of shapes that share connectivity.
  std::vector<int> labels;
  std::string labelling = "identity";    ///< where the labels came from (e.g. a file), for provenance
};

/// The WKS parametrisation a forest was trained on; a table must match it to be classified.
struct FeatureGrid {
  Eigen::VectorXd energies;  ///< as in wks::WksTable
  Eigen::VectorXi k_values;  ///< as in wks::WksTable
  double sigma = 0;          ///< as in wks::WksTable
  wks::Normalisation normalisation = wks::Normalisation::kPerEnergy;  ///< as in wks::WksTable
  Eigen::Matrix<int, Eigen::Dynamic, 2> orientation_pairs;  ///< as in wks::WksTable
  int orientation_smoothing = 0;                            ///< as in wks::WksTable
  int num_features() const { return int(energies.size() * k_values.size() + orientation_pairs.rows()); }
};

/// Extracts the grid of a table.
FeatureGrid grid_of(const wks::WksTable& table);

/// Checks that `table` can be read as `grid`: the same k values and number of energies, the same filter width
/// relative to the energy spacing, the same normalisation, as many rows as the grid has pairs, and finite
/// values. Energies themselves may differ: with wks.log_energy_range empty the WKS stage follows each shape's
/// own eigenvalues (Aubry's recipe), and row f then means "energy index ie of the shape's spectrum" (the
/// default is one grid for all shapes, identical energies); a warning is printed when the energy ranges
/// differ by more than a factor e (a shape that was not scaled to unit area). Throws InputError naming
/// `table_name`.
void check_table(const wks::WksTable& table, const FeatureGrid& grid, const std::string& table_name);

/// A tree node. Internal nodes send a vertex with feature vector x to `child` when x[feature] > threshold
/// and to `child + 1` otherwise (paper Sec. 2.1, psi = L if p > tau); leaves have feature = -1 and `child`
/// is the index of their label distribution.
struct Node {
  std::int32_t feature = -1;
  float threshold = 0;
  std::int32_t child = 0;
  bool is_leaf() const { return feature < 0; }
};

/// One decision tree: nodes in breadth-first order (root first) and the leaves' sparse label distributions
/// (Eq. 3) in compressed rows: the distribution of leaf l is labels/probabilities[leaf_begin[l],
/// leaf_begin[l+1]), labels ascending, probabilities summing to 1.
struct Tree {
  std::vector<Node> nodes;
  std::vector<std::int64_t> leaf_begin{0};
  std::vector<std::int32_t> leaf_labels;
  std::vector<float> leaf_probabilities;

  int num_leaves() const { return int(leaf_begin.size()) - 1; }
  /// Leaf reached by a vertex whose feature f has value x[f].
  int leaf_of(const float* x) const {
    std::int32_t i = 0;
    while (!nodes[i].is_leaf()) i = nodes[i].child + (x[nodes[i].feature] > nodes[i].threshold ? 0 : 1);
    return nodes[i].child;
  }
  /// Largest depth of a leaf (root alone: 0).
  int depth() const;
};

/// Statistics of the training of one tree, for reports.
struct TreeStats {
  int num_nodes = 0, num_leaves = 0, depth = 0;
  std::int64_t num_samples = 0;  ///< samples the tree was grown on
  double seconds = 0;            ///< wall time of its training
};

/// A trained forest with what is needed to reproduce it.
struct Forest {
  int num_labels = 0;                       ///< |L|; labels are 0..num_labels-1
  FeatureGrid grid;                         ///< the WKS parametrisation of its features
  TrainOptions options;                     ///< the options it was trained with (seed included)
  std::vector<std::string> training_shapes; ///< names of the reference shapes, in training order
  std::vector<std::string> training_labellings;  ///< their TrainingShape::labelling
  std::vector<int> training_vertices;       ///< their numbers of vertices
  std::vector<Tree> trees;
  std::vector<TreeStats> stats;             ///< per tree; empty for a forest read from disk without them
  /// Index of trees[0] among the options.num_trees trees of the whole forest: a piece trained by one
  /// machine holds trees [first_tree, first_tree + trees.size()) (merge_pieces joins them).
  int first_tree = 0;
  int num_features() const { return grid.num_features(); }
  /// Whether this is the whole forest its options describe rather than a piece of it.
  bool complete() const { return first_tree == 0 && int(trees.size()) == options.num_trees; }
};

/// The trees [first, first + count) of a forest of TrainOptions::num_trees trees. Tree t depends only on
/// (seed, t), so pieces trained apart (on several machines) and joined by merge_pieces are the forest
/// trained in one call.
struct TreeRange {
  int first = 0;
  int count = -1;  ///< -1: every tree from `first` on
};

/// Parses "FIRST:COUNT" (e.g. "5:5", trees 5..9). Throws UsageError naming `flag` for anything else.
TreeRange parse_tree_range(const std::string& text, const std::string& flag);

/// Trains a forest on the union of the graphs of the labellings T_i (paper Sec. 2): every labelled vertex
/// of every shape is one sample. Uses every OpenMP thread; the result does not depend on their number.
/// @param[in] shapes      the reference shapes, at least one, all with the same WKS grid
/// @param[in] num_labels  |L| > 0; every label must be below it
/// @param[in] options     see TrainOptions
/// @return the forest (with per-tree statistics)
/// Throws InputError for tables of different grids, labels of the wrong size or out of range, non-finite
/// values or an empty training set; UsageError for options out of range.
/// @param[in] trees       the piece to train (default: the whole forest); checked against options.num_trees
Forest train(const std::vector<TrainingShape>& shapes, int num_labels, const TrainOptions& options,
             TreeRange trees = {});

/// An upper bound on the memory train() needs beyond its input tables, in bytes: the trees (at most
/// min(N, 2^max_depth) leaves, 2 x that - 1 nodes, N leaf entries each) and the working arrays (the samples,
/// per thread a dense counter per label and a row per sample). train() refuses a bound above the output size
/// limit (io::check_output_size).
/// @param[in] num_samples  N, the labelled vertices of all shapes
/// @param[in] num_trees    the trees of this call
double training_memory_bound(std::int64_t num_samples, int num_labels, int num_trees, int max_depth, int num_threads);

/// Joins pieces of one forest (trained with the same shapes, labellings, grid and options, each on a range
/// of trees) into the forest in tree order; the trees are those train() grows in one call.
/// @param[in] pieces  the pieces, in any order; together exactly the trees 0..num_trees-1, each once
/// @param[in] names   the pieces' names (files) for messages, one per piece
/// Throws InputError naming the piece that differs from the first, overlaps another or leaves a gap.
Forest merge_pieces(std::vector<Forest> pieces, const std::vector<std::string>& names);

/// Optional pruning of the predicted support. Off by default: the prediction is then exactly Eq. 1. When
/// on, entries are dropped from each column (the most likely label is always kept) and the column is
/// renormalised to sum 1, which shrinks X_M for later stages at the price of hit ratio.
struct PredictOptions {
  double min_probability = 0;  ///< drop entries below this probability (0 = keep all)
  int max_support = 0;         ///< keep at most this many most likely labels per vertex (0 = all)
  /// Use only the first num_trees trees (0 = all). Tree t depends only on (seed, t), so the first n trees of a
  /// forest are the forest of n trees trained with the same seed: one forest serves a sweep over forest sizes.
  int num_trees = 0;

  void declare(config::OptionSet& s);
};

/// The checks declare() declares, on these values (config::validate). Throws UsageError naming the option.
void validate(const PredictOptions& options);

/// X_M as a sparse labels x vertices matrix in compressed rows (CSR); column m is P(. | m, F).
using LabelMatrix = match::PredictionMatrix;

/// The forest's prediction for a test shape M (Eqs. 1-2): the type the regularisation reads.
using Prediction = match::Prediction;

/// Classifies every vertex of a shape. Uses every OpenMP thread; the result does not depend on their number.
/// @param[in] forest      a trained forest
/// @param[in] table       the WKS table of the test shape, on the forest's grid
/// @param[in] options     optional pruning
/// @param[in] table_name  name of the table for error messages
/// Throws InputError when the table's grid differs from the forest's.
Prediction predict(const Forest& forest, const wks::WksTable& table, const PredictOptions& options = {},
                   const std::string& table_name = "test table");

/// Leaf reached by every vertex in every tree: leaves(v, t) for vertex v and tree t (vertices x trees).
using LeafMatrix = Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// @param[in] forest     a trained forest
/// @param[in] values     feature-major table (num_features x #V) on the forest's grid (not checked here)
/// @param[in] num_trees  the first num_trees trees (0 = all)
LeafMatrix leaves(const Forest& forest, const wks::FeatureMatrix& values, int num_trees = 0);

/// An upper bound on the entries of the prediction: for each vertex the sizes of the leaf distributions it
/// reaches, summed over the trees (labels two trees share count twice), at most |L| and at most
/// options.max_support when set. Shallow trees (train.max_depth) have large leaves: a forest of depth 0
/// predicts every label at every vertex. predict() refuses a prediction whose bound (24 B an entry while it
/// is built) is above the output size limit.
/// @param[in] leaf  leaves(forest, table, T): the trees used are its columns
std::int64_t prediction_entries_bound(const Forest& forest, const LeafMatrix& leaf, const PredictOptions& options = {});

}  // namespace rfcorr::forest
