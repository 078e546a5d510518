#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "match/sparse_matching.hpp"

using namespace rfcorr::match;

namespace {
// R: 60 points in the unit square. M: the 36 of them in the left 60% of the square, enlarged by `enlarge` (a
// part scaled to unit area is enlarged by 1 / sqrt(its share)). Candidates: each sample's true target and
// four wrong ones; the true one is no more probable than the others, so only the distances can tell.
struct PartProblem {
  std::vector<Candidate> candidates;
  std::vector<int> truth;  // truth[sample] = its point of R
  Eigen::MatrixXd dist_M, dist_R;
};
PartProblem part_problem(double enlarge) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 60;
  Eigen::MatrixXd R(n, 2);
  for (int i = 0; i < n; ++i) R.row(i) << u(rng), u(rng);
  PartProblem p;
  for (int i = 0; i < n; ++i)
    if (R(i, 0) < 0.6) p.truth.push_back(i);
  const int S = int(p.truth.size());
  p.dist_R.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) p.dist_R(i, j) = (R.row(i) - R.row(j)).norm();
  p.dist_M.resize(S, S);
  for (int a = 0; a < S; ++a)
    for (int b = 0; b < S; ++b) p.dist_M(a, b) = enlarge * p.dist_R(p.truth[size_t(a)], p.truth[size_t(b)]);
  for (int a = 0; a < S; ++a) {
    p.candidates.push_back({a, p.truth[size_t(a)], 0.2});
    for (int w = 1; w <= 4; ++w) p.candidates.push_back({a, (p.truth[size_t(a)] + 11 * w) % n, 0.2});
  }
  return p;
}
int count_true(const PartProblem& p, const std::vector<Match>& matches) {
  int right = 0;
  for (const auto& m : matches) {
    const Candidate& c = p.candidates[size_t(m.candidate)];
    right += c.q == p.truth[size_t(c.p)];
  }
  return right;
}
}  // namespace

TEST_CASE("the scale search finds a part's enlargement and the matches that only that scale confirms", "[match]") {
  const double share = 0.6;
  const PartProblem p = part_problem(1 / std::sqrt(share));
  SparseMatchingOptions options;
  options.scale_search_min = 1;  // no search: the distances of M disagree with R's by a quarter
  const ScaledSelection fixed = select_at_best_scale(p.candidates, p.dist_M, p.dist_R, options);
  options.scale_search_min = 0.6;
  const ScaledSelection searched = select_at_best_scale(p.candidates, p.dist_M, p.dist_R, options);
  CHECK(fixed.scale == 1);
  // sqrt(0.6) = 0.775: the search steps by 0.05
  CHECK(std::abs(searched.scale - std::sqrt(share)) <= 0.025 + 1e-12);
  CHECK(searched.agreement > (1 + options.scale_search_margin) * searched.agreement_at_1);
  CHECK(searched.agreement_at_1 == Approx(fixed.agreement));
  const int right = count_true(p, searched.matches);
  INFO("at scale 1: " << count_true(p, fixed.matches) << " of " << fixed.matches.size() << " true; searched: " << right
                      << " of " << searched.matches.size());
  CHECK(right >= int(0.9 * double(p.truth.size())));
  CHECK(right == int(searched.matches.size()));
  CHECK(count_true(p, fixed.matches) < right / 2);
}

TEST_CASE("a whole shape keeps scale 1 and the very matches of no search", "[match]") {
  const PartProblem p = part_problem(1.0);
  SparseMatchingOptions options;
  const ScaledSelection searched = select_at_best_scale(p.candidates, p.dist_M, p.dist_R, options);
  options.scale_search_min = 1;
  const ScaledSelection fixed = select_at_best_scale(p.candidates, p.dist_M, p.dist_R, options);
  CHECK(searched.scale == 1);
  REQUIRE(searched.matches.size() == fixed.matches.size());
  for (size_t i = 0; i < fixed.matches.size(); ++i) {
    CHECK(searched.matches[i].candidate == fixed.matches[i].candidate);
    CHECK(searched.matches[i].weight == fixed.matches[i].weight);
  }
  CHECK(count_true(p, searched.matches) == int(searched.matches.size()));
}
