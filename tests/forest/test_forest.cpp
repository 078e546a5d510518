#include <catch2/catch.hpp>
#include <omp.h>

#include <cmath>
#include <limits>
#include <map>

#include "forest/forest.hpp"
#include "forest/fixtures.hpp"
#include "util/error.hpp"

using namespace rfcorr;
using namespace rfcorr::forest;

/// Checks both the class of the exception and its message.
#define CHECK_THROWS_MESSAGE(expr, Type, matcher) \
  do {                                            \
    CHECK_THROWS_AS(expr, Type);                  \
    CHECK_THROWS_WITH(expr, matcher);             \
  } while (0)

namespace {

constexpr int kNumK = 2, kNumE = 5, kNumF = kNumK * kNumE;

using test::ToyProblem;

/// `num_shapes` noisy copies of one random field over `num_vertices` vertices.
ToyProblem toy(int num_shapes, int num_vertices, double noise, unsigned seed) {
  return test::toy_problem(num_shapes, num_vertices, kNumK, kNumE, noise, seed, seed + 100);
}

/// Column sums, MAP = argmax (ties: smallest label), labels ascending within columns.
void check_prediction_invariants(const Prediction& p, int num_labels, int num_vertices) {
  REQUIRE(p.X.rows() == num_labels);
  REQUIRE(p.X.cols() == num_vertices);
  std::vector<double> sum(num_vertices, 0.0);
  std::vector<float> best(num_vertices, -1.0f);
  std::vector<int> arg(num_vertices, -1);
  for (int l = 0; l < p.X.outerSize(); ++l)
    for (LabelMatrix::InnerIterator it(p.X, l); it; ++it) {
      CHECK(it.value() > 0);
      sum[it.col()] += it.value();
      if (it.value() > best[it.col()]) best[it.col()] = it.value(), arg[it.col()] = l;  // rows ascending
    }
  for (int v = 0; v < num_vertices; ++v) {
    CHECK(sum[v] == Approx(1.0).margin(1e-5));
    CHECK(p.label(v) == arg[v]);
    CHECK(p.probability(v) == best[v]);
  }
}

}  // namespace

TEST_CASE("a separable toy problem is fitted exactly", "[forest]") {
  const ToyProblem p = toy(4, 300, 1e-4, 1);
  TrainOptions o;
  o.num_trees = 3;
  o.min_samples_split = 2;  // grow until pure
  const Forest forest = train(p.shapes(), 300, o);
  REQUIRE(forest.trees.size() == 3);
  for (const auto& table : p.tables) {
    const Prediction pred = predict(forest, table);
    check_prediction_invariants(pred, 300, 300);
    for (int v = 0; v < 300; ++v) {
      REQUIRE(pred.label(v) == v);
      REQUIRE(pred.probability(v) == 1.0f);
    }
  }
  // A fresh noisy copy is classified almost perfectly too: the trees learnt the field, not the noise.
  const auto fresh = test::noisy_table(p.tables[0].values, kNumK, kNumE, 1e-4, 999);
  const Prediction pred = predict(forest, fresh);
  int correct = 0;
  for (int v = 0; v < 300; ++v) correct += pred.label(v) == v;
  CHECK(correct >= 285);
}

TEST_CASE("leaves hold the label distribution of the training samples that reach them (Eq. 3)", "[forest]") {
  const ToyProblem p = toy(5, 400, 0.05, 2);  // noisy: leaves are mixed
  TrainOptions o;
  o.num_trees = 2;
  o.min_samples_split = 8;
  o.max_depth = 12;
  const Forest forest = train(p.shapes(), 400, o);
  for (const Tree& tree : forest.trees) {
    std::vector<std::map<int, int>> counts(tree.num_leaves());
    std::vector<int> totals(tree.num_leaves(), 0);
    for (const auto& table : p.tables) {
      for (int v = 0; v < table.num_vertices(); ++v) {
        std::vector<float> x(kNumF);
        for (int f = 0; f < kNumF; ++f) x[f] = table.values(f, v);
        const int l = tree.leaf_of(x.data());
        ++counts[l][v];
        ++totals[l];
      }
    }
    for (int l = 0; l < tree.num_leaves(); ++l) {
      REQUIRE(totals[l] > 0);
      REQUIRE(std::size_t(tree.leaf_begin[l + 1] - tree.leaf_begin[l]) == counts[l].size());
      std::int64_t e = tree.leaf_begin[l];
      for (const auto& [label, n] : counts[l]) {  // std::map: labels ascending, as stored
        CHECK(tree.leaf_labels[e] == label);
        CHECK(tree.leaf_probabilities[e] == Approx(double(n) / totals[l]).epsilon(1e-6));
        ++e;
      }
    }
    CHECK(tree.depth() <= 12);
  }
}

TEST_CASE("the forest is identical for 1 and 2 threads", "[forest]") {
  // 6 x 5,000 samples (80% per tree): the root is large enough for the parallel split search, deeper levels parallelise
  // over nodes; both must give what one thread gives.
  const ToyProblem p = toy(6, 5000, 0.02, 3);
  TrainOptions o;
  o.num_trees = 2;
  o.sample_fraction = 0.8;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const Forest one = train(p.shapes(), 5000, o);
  const Prediction p1 = predict(one, p.tables[0]);
  omp_set_num_threads(2);
  const Forest two = train(p.shapes(), 5000, o);
  const Prediction p2 = predict(two, p.tables[0]);
  omp_set_num_threads(saved);
  CHECK(test::same_trees(one, two));
  CHECK(p1.X.nonZeros() == p2.X.nonZeros());
  CHECK((p1.label.array() == p2.label.array()).all());
  CHECK(LabelMatrix(p1.X - p2.X).norm() == 0.0f);

  o.seed = 2;
  const Forest other = train(p.shapes(), 5000, o);
  CHECK_FALSE(test::same_trees(one, other));
}

TEST_CASE("the first n trees of a forest are the forest of n trees", "[forest]") {
  const ToyProblem p = toy(3, 400, 0.03, 9);
  TrainOptions o;
  o.num_trees = 4;
  const Forest four = train(p.shapes(), 400, o);
  o.num_trees = 2;
  const Forest two = train(p.shapes(), 400, o);
  Forest prefix = four;
  prefix.trees.resize(2);
  CHECK(test::same_trees(prefix, two));
  PredictOptions first_two;
  first_two.num_trees = 2;
  const Prediction a = predict(four, p.tables[1], first_two), b = predict(two, p.tables[1]);
  CHECK(LabelMatrix(a.X - b.X).norm() == 0.0f);
  CHECK(LabelMatrix(a.X - predict(four, p.tables[1]).X).norm() > 0.0f);
}

TEST_CASE("prediction is left-stochastic, its MAP is the argmax and pruning keeps it so", "[forest]") {
  const ToyProblem p = toy(4, 500, 0.03, 4);
  TrainOptions o;
  o.num_trees = 6;
  o.min_samples_split = 6;
  const Forest forest = train(p.shapes(), 500, o);
  const auto test_table = test::noisy_table(p.tables[0].values, kNumK, kNumE, 0.03, 77);
  const Prediction full = predict(forest, test_table);
  check_prediction_invariants(full, 500, 500);
  REQUIRE(full.X.nonZeros() > 500);  // mixed leaves and disagreeing trees: supports larger than 1

  PredictOptions top1;
  top1.max_support = 1;
  const Prediction map_only = predict(forest, test_table, top1);
  check_prediction_invariants(map_only, 500, 500);
  CHECK(map_only.X.nonZeros() == 500);
  CHECK((map_only.label.array() == full.label.array()).all());
  CHECK((map_only.probability.array() == 1.0f).all());

  PredictOptions cut;
  cut.min_probability = 0.2;
  const Prediction pruned = predict(forest, test_table, cut);
  check_prediction_invariants(pruned, 500, 500);
  CHECK((pruned.label.array() == full.label.array()).all());
  // Every entry of the full prediction at or above the cut survives, every other entry but the MAP goes.
  for (int v = 0; v < 500; ++v) {
    int expected = 0;
    for (int l = 0; l < 500; ++l) expected += l == full.label(v) || full.X.coeff(l, v) >= 0.2f;
    int kept = 0;
    for (int l = 0; l < 500; ++l) kept += pruned.X.coeff(l, v) > 0;
    CHECK(kept == expected);
  }
}

TEST_CASE("bad training inputs are rejected with an InputError naming the problem", "[forest]") {
  ToyProblem p = toy(2, 50, 0.01, 5);
  TrainOptions o;
  o.num_trees = 1;

  SECTION("label out of range") {
    auto shapes = p.shapes();
    shapes[1].labels.assign(50, 0);
    shapes[1].labels[17] = 50;
    CHECK_THROWS_MESSAGE(train(shapes, 50, o), InputError, Catch::Matchers::Contains("vertex 17") &&
                                                                Catch::Matchers::Contains("outside 0..49"));
  }
  SECTION("identity labelling larger than the label set") {
    CHECK_THROWS_MESSAGE(train(p.shapes(), 40, o), InputError, Catch::Matchers::Contains("needs at least 50"));
  }
  SECTION("labelling of the wrong size") {
    auto shapes = p.shapes();
    shapes[0].labels.assign(49, 0);
    CHECK_THROWS_MESSAGE(train(shapes, 50, o), InputError, Catch::Matchers::Contains("49 entries for 50"));
  }
  SECTION("tables of different feature counts") {
    p.tables[1] = test::noisy_table(test::random_field(3 * kNumE, 50, 9), 3, kNumE, 0.0, 1);
    CHECK_THROWS_MESSAGE(train(p.shapes(), 50, o), InputError,
                         Catch::Matchers::Contains("shape1") && Catch::Matchers::Contains("grid"));
  }
  SECTION("tables of different filter widths") {
    p.tables[1].sigma *= 1.1;
    CHECK_THROWS_MESSAGE(train(p.shapes(), 50, o), InputError, Catch::Matchers::Contains("differs"));
  }
  SECTION("tables of different k values") {
    p.tables[1].k_values(0) += 1;
    CHECK_THROWS_MESSAGE(train(p.shapes(), 50, o), InputError, Catch::Matchers::Contains("differs"));
  }
  SECTION("rows that do not match the grid") {
    p.tables[1].values.conservativeResize(kNumF - 1, 50);
    CHECK_THROWS_MESSAGE(train(p.shapes(), 50, o), InputError, Catch::Matchers::Contains("feature rows"));
  }
  SECTION("non-finite values") {
    p.tables[0].values(3, 20) = std::numeric_limits<float>::quiet_NaN();
    CHECK_THROWS_MESSAGE(train(p.shapes(), 50, o), InputError, Catch::Matchers::Contains("feature 3, vertex 20"));
  }
  SECTION("empty training set") {
    CHECK_THROWS_AS(train({}, 50, o), InputError);
    auto shapes = p.shapes();
    for (auto& s : shapes) s.labels.assign(50, -1);
    CHECK_THROWS_MESSAGE(train(shapes, 50, o), InputError, Catch::Matchers::Contains("empty"));
  }
  SECTION("options out of range") {
    o.features_per_node = 0;
    CHECK_THROWS_AS(train(p.shapes(), 50, o), UsageError);
  }
}

TEST_CASE("per-shape energy grids are accepted, other grids rejected", "[forest]") {
  const ToyProblem p = toy(2, 60, 0.01, 6);
  TrainOptions o;
  o.num_trees = 1;
  const Forest forest = train(p.shapes(), 60, o);
  auto own_grid = p.tables[0];  // Aubry's recipe on a slightly different spectrum: energies and sigma scale
  own_grid.energies *= 1.03;
  own_grid.energies = own_grid.energies.array().pow(1.02).matrix();
  own_grid.sigma *= 1.02;
  CHECK_NOTHROW(predict(forest, own_grid));
  auto other = p.tables[0];
  other.k_values(1) += 1;
  CHECK_THROWS_MESSAGE(predict(forest, other, {}, "cat10.h5"), InputError,
                       Catch::Matchers::Contains("cat10.h5") && Catch::Matchers::Contains("grid"));
  auto unnormalised = p.tables[0];  // same grid, the other form of Eq. 5: thresholds would not mean the same
  unnormalised.normalisation = wks::Normalisation::kNone;
  CHECK_THROWS_MESSAGE(predict(forest, unnormalised, {}, "cat11.h5"), InputError,
                       Catch::Matchers::Contains("cat11.h5") && Catch::Matchers::Contains("normalisation none"));
  std::vector<TrainingShape> mixed = p.shapes();
  mixed[1].table = &unnormalised;
  CHECK_THROWS_AS(train(mixed, 60, o), InputError);
  PredictOptions bad;
  bad.max_support = -1;
  CHECK_THROWS_AS(predict(forest, p.tables[0], bad), UsageError);
}

TEST_CASE("unlabelled vertices and many-to-one labellings are learnt as given", "[forest]") {
  // Labels 0..19 on pairs of vertices; vertices 40..49 left out. Each label's two vertices get the same
  // features, so the forest must map both to it.
  const auto field = test::random_field(kNumF, 50, 8);
  wks::FeatureMatrix merged = field;
  for (int v = 0; v < 50; ++v) merged.col(v) = field.col(v / 2);
  std::vector<wks::WksTable> tables;
  for (int i = 0; i < 3; ++i) tables.push_back(test::noisy_table(merged, kNumK, kNumE, 1e-5, 20 + i));
  std::vector<int> labels(50);
  for (int v = 0; v < 50; ++v) labels[v] = v < 40 ? v / 2 : -1;
  std::vector<TrainingShape> shapes;
  for (int i = 0; i < 3; ++i) shapes.push_back({"s" + std::to_string(i), &tables[i], labels});
  TrainOptions o;
  o.num_trees = 2;
  const Forest forest = train(shapes, 20, o);
  const Prediction pred = predict(forest, tables[0]);
  for (int v = 0; v < 40; ++v) CHECK(pred.label(v) == v / 2);
  CHECK(forest.stats[0].num_samples == 120);
}

TEST_CASE("the memory bounds of training and prediction hold the forest and prediction they bound", "[forest]") {
  const ToyProblem p = toy(3, 200, 0.05, 9);
  for (int depth : {0, 3, 64}) {
    INFO("max_depth " << depth);
    TrainOptions o;
    o.num_trees = 4;
    o.max_depth = depth;
    const Forest forest = train(p.shapes(), 200, o);
    const std::int64_t samples = 3 * 200;
    // The trees' arrays against the bound's tree part (the bound less the working arrays, which a bound of
    // zero trees holds).
    double held = 0;
    for (const Tree& t : forest.trees)
      held += double(sizeof(Node) * t.nodes.size() + 8 * t.leaf_labels.size() + 8 * t.leaf_begin.size());
    const double trees = training_memory_bound(samples, 200, 4, depth, 1) - training_memory_bound(samples, 200, 0, depth, 1);
    CHECK(held <= trees + 8.0 * 4);  // leaf_begin holds one entry more than the leaves
    CHECK(training_memory_bound(samples, 200, 8, depth, 1) - training_memory_bound(samples, 200, 4, depth, 1) ==
          Approx(trees));  // linear in the trees
    // Every column of the prediction within the bound; a depth-0 forest reaches every label at every vertex.
    const auto test_table = test::noisy_table(p.tables[0].values, kNumK, kNumE, 0.05, 78);
    const LeafMatrix leaf = leaves(forest, test_table.values);
    const Prediction pr = predict(forest, test_table);
    const std::int64_t bound = prediction_entries_bound(forest, leaf);
    CHECK(pr.X.nonZeros() <= bound);
    CHECK(bound <= 200 * 200);
    if (depth == 0) CHECK(pr.X.nonZeros() == 200 * 200);
    if (depth == 0) CHECK(bound == 200 * 200);
    PredictOptions top;
    top.max_support = 3;
    CHECK(predict(forest, test_table, top).X.nonZeros() <= prediction_entries_bound(forest, leaf, top));
    CHECK(prediction_entries_bound(forest, leaf, top) <= 3 * 200);
  }
  // The depth limits the leaves only when 2^depth < N.
  CHECK(training_memory_bound(1000, 10, 1, 2, 1) < training_memory_bound(1000, 10, 1, 20, 1));
  CHECK(training_memory_bound(1000, 10, 1, 20, 1) == training_memory_bound(1000, 10, 1, 64, 1));
}
