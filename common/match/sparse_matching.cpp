#include "match/sparse_matching.hpp"

#include <cmath>
#include <cstdio>

#include "io/output.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

namespace rfcorr::match {

void SparseMatchingOptions::declare(config::OptionSet& s) {
  s.add("max_candidates_per_sample", &max_candidates_per_sample,
        "most probable targets of the prediction kept per farthest point sample (0 = all)")
      .at_least(0);
  s.add("min_probability", &min_probability, "targets with a smaller predicted probability are no candidates")
      .at_least(0)
      .at_most(1);
  s.add("distortion_scale", &distortion_scale,
        "payoff exp(-|d_M - d_R| / scale); distances of unit-area shapes")
      .above(0);
  s.add("use_prior", &use_prior, "weight the payoff by the square root of both candidates' probabilities");
  s.add("scale_search_min", &scale_search_min,
        "smallest factor tried on M's distances, in steps of 0.05 from 1 (a part is enlarged by 1 / sqrt(its share) "
        "at unit area); 1 = no search")
      .above(0)
      .at_most(1);
  s.add("scale_search_margin", &scale_search_margin,
        "how much more agreement (a fraction of scale 1's) a smaller scale needs to be kept")
      .at_least(0);
  s.add("scale_search_boundary", &scale_search_boundary,
        "search the scale only when the test shape's boundary is longer than the reference's by this (unit-area "
        "lengths): a part has a rim a whole shape lacks")
      .at_least(0);
  game.declare(s);
}

ScaledSelection select_at_best_scale(const std::vector<Candidate>& candidates, const Eigen::MatrixXd& dist_M,
                                     const Eigen::MatrixXd& dist_R, const SparseMatchingOptions& options) {
  // Agreement of a selection: the sum of its pairs' compatibilities (a larger group of consistent matches,
  // or the same group more consistent).
  const auto agreement = [](const std::vector<Match>& sel, const Eigen::MatrixXd& compat) {
    double sum = 0;
    for (const auto& a : sel)
      for (const auto& b : sel) sum += compat(a.candidate, b.candidate);
    return sum;
  };
  ScaledSelection best;
  const int num_scales = 1 + int(std::floor((1.0 - options.scale_search_min) / 0.05 + 1e-9));
  for (int i = 0; i < num_scales; ++i) {
    const double scale = 1.0 - 0.05 * i;
    const Eigen::MatrixXd compat = distortion_compatibility(candidates, scale * dist_M, dist_R, options.distortion_scale);
    Eigen::MatrixXd payoff = compat;
    if (options.use_prior)
      for (Eigen::Index a = 0; a < payoff.rows(); ++a)
        for (Eigen::Index b = 0; b < payoff.cols(); ++b)
          payoff(a, b) *= std::sqrt(candidates[size_t(a)].prior * candidates[size_t(b)].prior);
    std::vector<Match> selected = select_matches(candidates, payoff, options.game, &compat);
    const double value = agreement(selected, compat);
    if (i == 0) best.agreement_at_1 = value;
    if (i == 0 || (value > best.agreement && value > (1 + options.scale_search_margin) * best.agreement_at_1)) {
      best.agreement = value;
      best.matches = std::move(selected);
      best.scale = scale;
    }
  }
  return best;
}

SparseMatches sparse_matching(std::vector<Candidate> candidates, const std::vector<int>& samples,
                              const geodesic::DistanceSolver& solver_M, const geodesic::DistanceSolver& solver_R,
                              const SparseMatchingOptions& options) {
  config::validate("gtmatch", options, "sparse matching");
  SparseMatches out;
  out.num_candidates = int(candidates.size());
  if (candidates.empty()) return out;
  log::Timer timer;
  std::vector<int> targets = compact_targets(candidates);
  out.num_targets = int(targets.size());
  {
    // The game is dense in the candidates: compatibility, payoff and each round's sub-game (n x n, double);
    // the distances among the targets and among the samples, each with its symmetrised copy.
    const double n = double(candidates.size()), t = double(targets.size()), s = double(samples.size());
    io::check_output_size(8.0 * (3 * n * n + 2 * t * t + 2 * s * s),
                          "the matching game (" + std::to_string(candidates.size()) + " candidates at " +
                              std::to_string(samples.size()) + " samples: payoff matrices of candidates x candidates)",
                          "gtmatch.max_candidates_per_sample or fps.num_samples (or raise gtmatch.min_probability)");
  }
  Eigen::MatrixXd dist_M = geodesic::pairwise_distances(solver_M, samples, true);
  Eigen::MatrixXd dist_R = geodesic::pairwise_distances(solver_R, targets, true);
  out.seconds_distances = timer.seconds();
  // Unreachable pairs (a sample or a candidate on a stray component: marching cubes' islands, scan debris) get
  // no payoff rather than failing the stage: no distance can confirm them. The two shapes' stand-ins differ
  // by far more than any distance, so that a pair unreachable on both is not taken for a kept distance.
  for (auto [d, unreachable] : {std::pair{&dist_M, 1e30}, std::pair{&dist_R, 3e30}})
    for (Eigen::Index i = 0; i < d->size(); ++i)
      if (!std::isfinite(d->data()[i])) d->data()[i] = unreachable;
  timer.reset();
  const ScaledSelection selection = select_at_best_scale(candidates, dist_M, dist_R, options);
  const std::vector<Match>& matches = selection.matches;
  out.distance_scale = selection.scale;
  if (options.scale_search_min < 1) {
    char line[160];
    std::snprintf(line, sizeof line, "distance scale of M %.2f (agreement of the matches %.1f, at scale 1 %.1f)",
                  selection.scale, selection.agreement, selection.agreement_at_1);
    log::info(line);
  }
  out.seconds_game = timer.seconds();
  for (const auto& m : matches) {
    const auto& c = candidates[size_t(m.candidate)];
    out.p.push_back(samples[size_t(c.p)]);
    out.q.push_back(targets[size_t(c.q)]);
    out.weight.push_back(m.weight);
    out.round.push_back(m.round);
  }
  return out;
}

}  // namespace rfcorr::match
