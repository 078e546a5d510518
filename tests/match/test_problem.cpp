#include <catch2/catch.hpp>

#include <random>

#include "fmap/functional_map.hpp"
#include "match/problem.hpp"

using namespace rfcorr;

namespace {
spectral::Spectrum random_spectrum(int n, int k, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  spectral::Spectrum s;
  s.mesh.V = mesh::Vertices::Zero(n, 3);
  s.eigenvalues = Eigen::VectorXd::LinSpaced(k, 0, 1);
  s.eigenvectors.resize(n, k);
  for (Eigen::Index i = 0; i < s.eigenvectors.size(); ++i) s.eigenvectors.data()[i] = g(rng);
  s.mass = Eigen::VectorXd::Constant(n, 1.0 / n);
  return s;
}

match::Prediction one_hot(const std::vector<int>& label_of_vertex, int num_labels) {
  match::Prediction p;
  p.X.resize(num_labels, int(label_of_vertex.size()));
  std::vector<Eigen::Triplet<float>> t;
  for (size_t v = 0; v < label_of_vertex.size(); ++v)
    if (label_of_vertex[v] >= 0) t.emplace_back(label_of_vertex[v], int(v), 1.0f);
  p.X.setFromTriplets(t.begin(), t.end());
  match::most_likely_labels(p.X, p.label, p.probability);
  return p;
}

// The vertex of R whose row of Phi_R C is nearest to Phi_M(m, :), by brute force.
int nearest_by_fmap(const match::MatchingProblem& p, int m) {
  const Eigen::MatrixXd C = match::predicted_fmap(p);
  const Eigen::MatrixXd targets = p.R.eigenvectors.leftCols(C.rows()) * C;
  int best = 0;
  double best_d = 1e300;
  for (int r = 0; r < p.R.num_vertices(); ++r) {
    const double d = (targets.row(r) - p.M.eigenvectors.row(m).head(C.cols())).squaredNorm();
    if (d < best_d) best_d = d, best = r;
  }
  return best;
}
}  // namespace

TEST_CASE("a label the reference does not carry still gives a vertex of the reference, by the functional map",
          "[match]") {
  match::MatchingProblem p;
  p.M = random_spectrum(5, 3, 1);
  p.R = random_spectrum(6, 3, 2);
  // Labels 0..5; R's vertex r carries label r except vertex 5, which carries none: label 5 has no vertex of R.
  p.label_of_R = {0, 1, 2, 3, 4, -1};
  // M's vertex 4 is predicted to label 5 only.
  p.prediction_M = one_hot({2, 0, 3, 1, 5}, 6);
  const std::vector<int> labels = match::forest_label_map(p);
  CHECK(labels == std::vector<int>{2, 0, 3, 1, -1});
  const std::vector<int> map = match::forest_point_map(p);
  CHECK(std::vector<int>(map.begin(), map.begin() + 4) == std::vector<int>{2, 0, 3, 1});
  CHECK(map[4] == nearest_by_fmap(p, 4));
}

TEST_CASE("without a reference, a vertex whose labels N never gets still gives a vertex of N", "[match]") {
  match::MatchingProblem p;
  p.M = random_spectrum(4, 3, 3);
  p.R = random_spectrum(4, 3, 4);
  p.prediction_M = one_hot({0, 1, 2, 3}, 5);
  p.prediction_M.X.coeffRef(3, 3) = 0;  // M's vertex 3 moves to label 4, which no vertex of N has
  p.prediction_M.X.coeffRef(4, 3) = 1;
  p.prediction_M.X.prune(0.0f);
  match::most_likely_labels(p.prediction_M.X, p.prediction_M.label, p.prediction_M.probability);
  p.prediction_R = one_hot({1, 0, 3, 2}, 5);
  const std::vector<int> labels = match::forest_label_map(p);
  CHECK(labels == std::vector<int>{1, 0, 3, -1});
  const std::vector<int> map = match::forest_point_map(p);
  CHECK(std::vector<int>(map.begin(), map.begin() + 3) == std::vector<int>{1, 0, 3});
  CHECK(map[3] == nearest_by_fmap(p, 3));
}
