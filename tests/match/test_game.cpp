#include <catch2/catch.hpp>

#include <random>
#include <set>

#include "match/game.hpp"

using namespace rfcorr::match;

namespace {
// Adjacency of a sparse random graph on n nodes with a planted clique on the first `clique` nodes, plus I/2
// (the regularised Motzkin-Straus program, whose strict local maxima are exactly the characteristic vectors
// of maximal cliques: x_i = 1/|K| on the clique K).
Eigen::MatrixXd planted_clique_game(int n, int clique, double p, unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution edge(p);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((i < clique && j < clique) || edge(rng)) A(i, j) = A(j, i) = 1;
  return A + 0.5 * Eigen::MatrixXd::Identity(n, n);
}
}  // namespace

TEST_CASE("both dynamics converge to the planted clique's characteristic vector", "[match]") {
  const int n = 40, clique = 7;
  Eigen::MatrixXd pi = planted_clique_game(n, clique, 0.08, 3);
  Eigen::VectorXd x0 = Eigen::VectorXd::Constant(n, 1.0 / n);
  auto rd = replicator_dynamics(pi, x0, {200000, 1e-12});
  auto iid = infection_immunization(pi, x0, {200000, 1e-12});
  REQUIRE(rd.converged);
  REQUIRE(iid.converged);
  for (int i = 0; i < n; ++i) {
    double expected = i < clique ? 1.0 / clique : 0.0;
    CHECK(rd.x[i] == Approx(expected).margin(1e-5));
    CHECK(iid.x[i] == Approx(expected).margin(1e-9));
  }
  // x^T (A + I/2) x at the characteristic vector = 1 - 1/(2|K|)
  CHECK(iid.payoff == Approx(1 - 0.5 / clique).epsilon(1e-9));
  CHECK(iid.iterations < rd.iterations);  // IID needs few O(n) steps, RD many O(n^2) ones
}

TEST_CASE("the equilibrium satisfies the Nash conditions on a random payoff", "[match]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 30;
  Eigen::MatrixXd pi(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) pi(i, j) = pi(j, i) = u(rng);
  Eigen::VectorXd x0 = Eigen::VectorXd::Constant(n, 1.0 / n);
  auto iid = infection_immunization(pi, x0, {100000, 1e-12});
  REQUIRE(iid.converged);
  Eigen::VectorXd g = pi * iid.x;
  const double value = iid.x.dot(g);
  for (int i = 0; i < n; ++i) {
    CHECK(g[i] <= value + 1e-9);                                      // no pure strategy does better
    if (iid.x[i] > 1e-12) CHECK(g[i] == Approx(value).margin(1e-9));  // the support is indifferent
  }
}

TEST_CASE("matching selects the consistent candidates of an isometric point set", "[match]") {
  // M: 25 points in the plane; R: the same points rotated and relabelled. Candidates: each true match plus
  // four wrong ones per sample.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const int S = 25;
  Eigen::MatrixXd P(S, 2);
  for (int i = 0; i < S; ++i) P.row(i) << u(rng), u(rng);
  std::vector<int> perm(S);
  for (int i = 0; i < S; ++i) perm[i] = (i * 7 + 3) % S;  // sample i of M is point perm[i] of R
  Eigen::MatrixXd Q(S, 2);
  const double c = std::cos(0.7), s = std::sin(0.7);
  for (int i = 0; i < S; ++i) Q.row(perm[i]) << c * P(i, 0) - s * P(i, 1), s * P(i, 0) + c * P(i, 1);
  Eigen::MatrixXd dM(S, S), dR(S, S);
  for (int i = 0; i < S; ++i)
    for (int j = 0; j < S; ++j) {
      dM(i, j) = (P.row(i) - P.row(j)).norm();
      dR(i, j) = (Q.row(i) - Q.row(j)).norm();
    }
  std::vector<Candidate> cand;
  for (int i = 0; i < S; ++i) {
    cand.push_back({i, perm[i], 0.5});
    for (int w = 1; w <= 4; ++w) cand.push_back({i, (perm[i] + w * 5) % S, 0.5});
  }
  Eigen::MatrixXd pi = distortion_payoff(cand, dM, dR, 0.02, false);
  CHECK(pi.isApprox(pi.transpose()));
  CHECK(pi.diagonal().isZero());
  for (Dynamics dynamics : {Dynamics::kIid, Dynamics::kReplicator}) {
    // The rounds of the game alone, with a looser support than the stage's (what this test was written for
    // when GameOptions had defaults of its own).
    GameOptions options;
    options.dynamics = dynamics;
    options.support_threshold = 1e-5;
    options.min_consistency = 0;
    options.extend = false;
    auto matches = select_matches(cand, pi, options);
    INFO(rfcorr::config::enum_name(dynamics_names(), dynamics));
    REQUIRE(matches.size() >= 20);
    std::set<int> ps, qs;
    for (const auto& m : matches) {
      const auto& a = cand[size_t(m.candidate)];
      CHECK(a.q == perm[size_t(a.p)]);  // only true matches
      CHECK(ps.insert(a.p).second);     // one-to-one
      CHECK(qs.insert(a.q).second);
      CHECK(m.weight > 0);
      CHECK(m.weight <= 1);
    }
  }
}

TEST_CASE("later rounds and the extension stay with one of two symmetric solutions", "[match]") {
  // 20 points in the plane, mirror-symmetric about x = 0 (point i + 10 is the mirror of point i). M = R = the
  // points; each sample has two candidates, itself and its mirror, which are equally consistent solutions.
  // The priors favour the identity on half the samples and the mirror on the other half, tempting a mix.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.1, 1);
  const int H = 10, S = 2 * H;
  Eigen::MatrixXd P(S, 2);
  for (int i = 0; i < H; ++i) {
    P.row(i) << u(rng), u(rng);
    P.row(i + H) << -P(i, 0), P(i, 1);
  }
  auto mirror = [&](int i) { return i < H ? i + H : i - H; };
  Eigen::MatrixXd d(S, S);
  for (int i = 0; i < S; ++i)
    for (int j = 0; j < S; ++j) d(i, j) = (P.row(i) - P.row(j)).norm();
  std::vector<Candidate> cand;
  for (int i = 0; i < S; ++i) {
    const bool favour_identity = i % 2 == 0;
    cand.push_back({i, i, favour_identity ? 0.6 : 0.4});
    cand.push_back({i, mirror(i), favour_identity ? 0.4 : 0.6});
  }
  Eigen::MatrixXd compat = distortion_compatibility(cand, d, d, 0.05);
  Eigen::MatrixXd pi = distortion_payoff(cand, d, d, 0.05, true);
  GameOptions options;
  options.rounds = 4;
  options.min_consistency = 0.5;
  options.extend = true;
  options.support_threshold = 1e-5;
  auto matches = select_matches(cand, pi, options, &compat);
  int identity = 0, mirrored = 0;
  for (const auto& m : matches) {
    const auto& a = cand[size_t(m.candidate)];
    (a.q == a.p ? identity : mirrored) += 1;
    CHECK(m.weight > 0);
    CHECK(m.weight <= 1);
  }
  INFO("identity " << identity << ", mirrored " << mirrored);
  CHECK(std::min(identity, mirrored) == 0);  // one solution, never a mix
  CHECK(identity + mirrored == S);           // the extension covers every sample
}
