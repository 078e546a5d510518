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

TEST_CASE("descriptor affinity in principal components equals the full search on low-rank descriptors", "[match]") {
  // descriptors in a 5-dimensional subspace of R^30: 5 components hold all the variance
  std::mt19937 rng(12);
  std::normal_distribution<float> g;
  const int n = 600, d = 30, r = 5;
  Eigen::MatrixXf basis(r, d), coef_R(n, r), coef_M(n, r);
  for (Eigen::Index i = 0; i < basis.size(); ++i) basis.data()[i] = g(rng);
  for (Eigen::Index i = 0; i < coef_R.size(); ++i) coef_R.data()[i] = g(rng), coef_M.data()[i] = g(rng);
  fmap::RowMatrixXf R = coef_R * basis, M = coef_M * basis;
  double explained = 0;
  Eigen::MatrixXf full = match::descriptor_affinity(M, R, 4, 0);
  Eigen::MatrixXf reduced = match::descriptor_affinity(M, R, 4, r, &explained);
  CHECK(explained == Approx(1.0).margin(1e-6));
  INFO("max difference " << (reduced - full).cwiseAbs().maxCoeff() << ", differing columns " << ((reduced - full).cwiseAbs().colwise().maxCoeff().array() > 1e-3).count());
  CHECK(reduced.isApprox(full, 1e-3));
}
