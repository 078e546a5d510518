#include <catch2/catch.hpp>

#include <Eigen/QR>
#include <random>

#include "fmap/functional_map.hpp"
#include "fmap/least_squares.hpp"
#include "fmap/nearest.hpp"
#include "fmap/regularize.hpp"

using namespace rfcorr::fmap;

namespace {
// A basis orthonormal under the mass diag(1/n) (so Phi^T A Phi = I), with distinct rows.
Basis random_basis(int n, int k, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd R(n, k);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) R(i, j) = g(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(R);
  return Eigen::MatrixXd(qr.householderQ() * Eigen::MatrixXd::Identity(n, k)) * std::sqrt(double(n));
}

std::vector<int> brute_nearest(const RowMatrixXf& q, const RowMatrixXf& t) {
  std::vector<int> r(size_t(q.rows()));
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    Eigen::Index best;
    (t.rowwise() - q.row(i)).rowwise().squaredNorm().minCoeff(&best);
    r[size_t(i)] = int(best);
  }
  return r;
}
}  // namespace

TEST_CASE("both nearest-neighbour backends agree with a naive search", "[fmap]") {
  std::mt19937 rng(2);
  std::normal_distribution<float> g;
  for (int d : {3, 16, 60}) {
    RowMatrixXf t(3000, d), q(500, d);
    for (Eigen::Index i = 0; i < t.size(); ++i) t.data()[i] = g(rng);
    for (Eigen::Index i = 0; i < q.size(); ++i) q.data()[i] = g(rng);
    auto expected = brute_nearest(q, t);
    INFO("dimension " << d);
    CHECK(nearest_rows(q, t, NearestMethod::kKdTree) == expected);
    CHECK(nearest_rows(q, t, NearestMethod::kBruteForce) == expected);
    CHECK(nearest_rows(q, t, NearestMethod::kPrefixKdTree) == expected);
  }
}

TEST_CASE("a shape against a permuted copy of itself: C is a signed identity and the map is the permutation",
          "[fmap]") {
  const int n = 2000, k = 30;
  Basis phi_M = random_basis(n, k, 7);
  Eigen::VectorXd mass = Eigen::VectorXd::Constant(n, 1.0 / n);
  std::vector<int> perm(n);  // vertex m of M is vertex perm[m] of R
  for (int m = 0; m < n; ++m) perm[m] = int((uint64_t(m) * 7919 + 13) % n);
  Eigen::VectorXd signs(k);
  for (int j = 0; j < k; ++j) signs[j] = (j * 5 % 3 == 0) ? -1 : 1;
  Basis phi_R(n, k);
  for (int m = 0; m < n; ++m) phi_R.row(perm[m]) = phi_M.row(m).cwiseProduct(signs.transpose());
  SparseColumnMatrix X(n, n);
  std::vector<Eigen::Triplet<double>> entries;
  for (int m = 0; m < n; ++m) entries.emplace_back(perm[m], m, 1.0);
  X.setFromTriplets(entries.begin(), entries.end());

  Eigen::MatrixXd C = fmap_from_soft_map(X, phi_R, phi_M, mass);
  CHECK(C.isApprox(Eigen::MatrixXd(signs.asDiagonal()), 1e-9));
  CHECK(p2p_from_fmap(C, phi_M, phi_R, NearestMethod::kBruteForce) == perm);
  CHECK(p2p_from_fmap(C, phi_M, phi_R, NearestMethod::kPrefixKdTree) == perm);
  CHECK(p2p_from_fmap(C.topLeftCorner(12, 12), phi_M, phi_R, NearestMethod::kKdTree) == perm);

  Eigen::MatrixXd C_RM = pullback_fmap_from_p2p(perm, phi_M, mass, phi_R, k, k);
  CHECK(C_RM.isApprox(Eigen::MatrixXd(signs.asDiagonal()), 1e-9));
  CHECK(p2p_from_pullback_fmap(C_RM, phi_M, phi_R) == perm);
}

TEST_CASE("the closed-form regularised map zeroes the gradient of Eq. 16", "[fmap]") {
  std::mt19937 rng(4);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0, 1);
  const int kM = 12, kR = 10, P = 25;
  auto random = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = g(rng);
    return m;
  };
  Eigen::MatrixXd C_pred = random(kR, kM), D_p = random(kM, P), D_q = random(kR, P);
  Eigen::VectorXd w(P);
  for (int j = 0; j < P; ++j) w[j] = u(rng);
  const double mu = 0.7;
  Eigen::MatrixXd C = regularized_fmap(C_pred, D_p, D_q, w, mu);
  // grad = -2 (C_pred - C) + 2 mu sum_j w_j (C d_p - d_q) d_p^T
  Eigen::MatrixXd grad = -2 * (C_pred - C);
  for (int j = 0; j < P; ++j) grad += 2 * mu * w[j] * (C * D_p.col(j) - D_q.col(j)) * D_p.col(j).transpose();
  CHECK(grad.norm() < 1e-9 * (1 + C.norm()));
  // and it is the minimum: any perturbation raises the energy
  const double e0 = regularized_fmap_energy(C, C_pred, D_p, D_q, w, mu);
  for (int t = 0; t < 5; ++t) CHECK(regularized_fmap_energy(C + 1e-3 * random(kR, kM), C_pred, D_p, D_q, w, mu) > e0);
  // with no matches the prediction is returned unchanged
  CHECK(regularized_fmap(C_pred, D_p, D_q, Eigen::VectorXd::Zero(P), mu).isApprox(C_pred));
}

TEST_CASE("k nearest neighbours agree between backends and with a sort of all distances", "[fmap]") {
  std::mt19937 rng(9);
  std::normal_distribution<float> g;
  const int k = 7;
  for (int d : {4, 40}) {
    RowMatrixXf t(1500, d), q(200, d);
    for (Eigen::Index i = 0; i < t.size(); ++i) t.data()[i] = g(rng);
    for (Eigen::Index i = 0; i < q.size(); ++i) q.data()[i] = g(rng);
    for (auto method : {NearestMethod::kKdTree, NearestMethod::kBruteForce, NearestMethod::kAuto, NearestMethod::kPrefixKdTree}) {
      Eigen::MatrixXi idx;
      Eigen::MatrixXf dist;
      NearestNeighbors(t, method).query_knn(q, k, idx, dist);
      for (Eigen::Index i = 0; i < q.rows(); ++i) {
        Eigen::VectorXf all = (t.rowwise() - q.row(i)).rowwise().squaredNorm();
        std::vector<int> order(size_t(t.rows()));
        for (size_t j = 0; j < order.size(); ++j) order[j] = int(j);
        std::sort(order.begin(), order.end(), [&](int a, int b) { return all[a] < all[b]; });
        for (int j = 0; j < k; ++j) {
          INFO("dimension " << d << " query " << i << " rank " << j);
          CHECK(idx(i, j) == order[size_t(j)]);
          CHECK(dist(i, j) == Approx(all[order[size_t(j)]]).epsilon(1e-3));
        }
      }
    }
  }
}

TEST_CASE("fmap.num_eigenpairs takes the bases' first k, fewer when they hold fewer", "[fmap]") {
  const int n = 300;
  const Basis phi_M = random_basis(n, 40, 11), phi_R = random_basis(n, 40, 12);
  const Eigen::VectorXd mass = Eigen::VectorXd::Constant(n, 1.0 / n);
  Eigen::MatrixXd C_pred = Eigen::MatrixXd::Identity(40, 40);
  C_pred(1, 2) = C_pred(2, 1) = 0.3;
  RegularizeOptions o;
  o.pred_map = true;
  o.num_eigenpairs = 20;
  // Bases of 40 and their first 20 columns give the same map: the eigenpairs past k play no part.
  const RegularizedMap wide = regularize(C_pred, phi_M, mass, phi_R, mass, {}, {}, {}, nullptr, nullptr, o);
  const RegularizedMap narrow = regularize(C_pred.topLeftCorner(20, 20), phi_M.leftCols(20), mass,
                                           phi_R.leftCols(20), mass, {}, {}, {}, nullptr, nullptr, o);
  CHECK(wide.C_reg.rows() == 20);
  CHECK(wide.map_reg == narrow.map_reg);
  CHECK(wide.map_pred == narrow.map_pred);
  // Asked for more than the bases hold: all of them (the default 100 on spectra of 40 eigenpairs).
  o.num_eigenpairs = 100;
  CHECK(regularize(C_pred, phi_M, mass, phi_R, mass, {}, {}, {}, nullptr, nullptr, o).C_reg.rows() == 40);
}
