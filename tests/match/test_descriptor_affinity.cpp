#include <catch2/catch.hpp>

#include <random>

#include "match/descriptor_affinity.hpp"

using namespace rfcorr;

TEST_CASE("descriptor affinity: columns are distributions peaked at the nearest descriptor", "[match]") {
  std::mt19937 rng(8);
  std::normal_distribution<float> g;
  const int n = 400, d = 12, k = 6;
  fmap::RowMatrixXf R(n, d), M(n, d);
  for (Eigen::Index i = 0; i < R.size(); ++i) R.data()[i] = g(rng);
  std::vector<int> perm(n);
  for (int m = 0; m < n; ++m) perm[size_t(m)] = (m * 37 + 11) % n;
  for (int m = 0; m < n; ++m) {
    M.row(m) = R.row(perm[size_t(m)]);
    for (int j = 0; j < d; ++j) M(m, j) += 0.01f * g(rng);
  }
  auto X = match::descriptor_affinity(M, R, k);
  REQUIRE(X.rows() == n);
  REQUIRE(X.cols() == n);
  Eigen::MatrixXf dense = X;
  for (int m = 0; m < n; ++m) {
    CHECK(dense.col(m).sum() == Approx(1.0f).epsilon(1e-5));
    CHECK((dense.col(m).array() > 0).count() <= k);
    Eigen::Index best;
    dense.col(m).maxCoeff(&best);
    CHECK(best == perm[size_t(m)]);
  }
}
