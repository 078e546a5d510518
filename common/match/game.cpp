#include "match/game.hpp"

#include <algorithm>
#include <cmath>

#include "util/error.hpp"
#include "util/parallel.hpp"

namespace rfcorr::match {

Eigen::MatrixXd distortion_payoff(const std::vector<Candidate>& c, const Eigen::MatrixXd& dist_M,
                                  const Eigen::MatrixXd& dist_R, double scale, bool use_prior) {
  Eigen::MatrixXd pi = distortion_compatibility(c, dist_M, dist_R, scale);
  if (use_prior)
    for (Eigen::Index a = 0; a < pi.rows(); ++a)
      for (Eigen::Index b = 0; b < pi.cols(); ++b) pi(a, b) *= std::sqrt(c[size_t(a)].prior * c[size_t(b)].prior);
  return pi;
}

Eigen::MatrixXd distortion_compatibility(const std::vector<Candidate>& c, const Eigen::MatrixXd& dist_M,
                                         const Eigen::MatrixXd& dist_R, double scale) {
  if (!(scale > 0)) throw InputError("distortion_payoff: the scale must be positive");
  const Eigen::Index n = Eigen::Index(c.size());
  for (const auto& a : c)
    if (a.p < 0 || a.p >= dist_M.rows() || a.q < 0 || a.q >= dist_R.rows())
      throw Error(ExitCode::kInternal, "distortion_payoff: candidate index out of range");
  Eigen::MatrixXd pi = Eigen::MatrixXd::Zero(n, n);
  util::ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 16)
  for (Eigen::Index a = 0; a < n; ++a)
    errors.run([&] {
      for (Eigen::Index b = a + 1; b < n; ++b) {
        if (c[a].p == c[b].p || c[a].q == c[b].q) continue;
        double distortion = std::abs(dist_M(c[a].p, c[b].p) - dist_R(c[a].q, c[b].q));
        double v = std::exp(-distortion / scale);
        pi(a, b) = v;
        pi(b, a) = v;
      }
    });
  errors.rethrow();
  return pi;
}

namespace {
void check_game(const Eigen::MatrixXd& payoff, const Eigen::VectorXd& x0) {
  if (payoff.rows() != payoff.cols() || x0.size() != payoff.rows())
    throw Error(ExitCode::kInternal, "game dynamics: payoff and state sizes do not fit");
  if ((x0.array() < 0).any() || std::abs(x0.sum() - 1) > 1e-9)
    throw Error(ExitCode::kInternal, "game dynamics: the start is not on the simplex");
}
}  // namespace

DynamicsResult replicator_dynamics(const Eigen::MatrixXd& payoff, const Eigen::VectorXd& x0,
                                   const DynamicsOptions& options) {
  check_game(payoff, x0);
  if ((payoff.array() < 0).any()) throw InputError("replicator dynamics need a non-negative payoff");
  DynamicsResult r;
  r.x = x0;
  for (r.iterations = 0; r.iterations < options.max_iterations; ++r.iterations) {
    Eigen::VectorXd g = payoff * r.x;
    double pi = r.x.dot(g);
    if (pi <= 0) break;  // nothing pays: the state stays where it is
    // Nash gap: the best pure strategy's advantage over the population.
    double gap = 0;
    for (Eigen::Index i = 0; i < g.size(); ++i) gap = std::max(gap, g[i] - pi);
    if (gap < options.tolerance) {
      r.converged = true;
      break;
    }
    r.x = r.x.cwiseProduct(g) / pi;
  }
  r.payoff = r.x.dot(payoff * r.x);
  return r;
}

DynamicsResult infection_immunization(const Eigen::MatrixXd& payoff, const Eigen::VectorXd& x0,
                                      const DynamicsOptions& options) {
  check_game(payoff, x0);
  DynamicsResult r;
  r.x = x0;
  Eigen::VectorXd g = payoff * r.x;  // kept up to date in O(n) per step
  const Eigen::Index n = g.size();
  for (r.iterations = 0; r.iterations < options.max_iterations; ++r.iterations) {
    const double pi = r.x.dot(g);
    // The most infective pure strategy (largest g_i - pi) and the strategy in the support that does worst
    // (smallest g_i - pi with x_i > 0), whose co-strategy is infective.
    Eigen::Index up = 0, down = -1;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (g[i] > g[up]) up = i;
      if (r.x[i] > 0 && (down < 0 || g[i] < g[down])) down = i;
    }
    const double gain_up = g[up] - pi;
    const double gain_down = down >= 0 ? pi - g[down] : 0;
    if (std::max(gain_up, gain_down) < options.tolerance) {
      r.converged = true;
      break;
    }
    // Direction d = y - x; for the co-strategy of e_j, y - x = x_j/(1-x_j) (x - e_j).
    double delta, tau, eps_max = 1;
    Eigen::VectorXd dg;  // Pi d
    bool pure = gain_up >= gain_down;
    if (pure) {
      delta = gain_up;                                   // (e_i - x)^T Pi x
      tau = payoff(up, up) - 2 * g[up] + pi;             // (e_i - x)^T Pi (e_i - x)
      dg = payoff.col(up) - g;
    } else {
      const double xj = r.x[down];
      if (xj >= 1) {  // the population is the pure strategy j and it is beaten by nothing better
        r.converged = true;
        break;
      }
      const double c = xj / (1 - xj);
      delta = c * gain_down;
      tau = c * c * (pi - 2 * g[down] + payoff(down, down));
      dg = c * (g - payoff.col(down));
      eps_max = 1;  // y lies on the simplex's face without j: eps = 1 removes j exactly
    }
    double eps = tau < 0 ? std::min(eps_max, -delta / tau) : eps_max;
    if (pure) {
      r.x *= (1 - eps);
      r.x[up] += eps;
    } else {
      const double xj = r.x[down];
      const double c = xj / (1 - xj);
      r.x += eps * c * (r.x - Eigen::VectorXd::Unit(n, down));
      if (eps >= eps_max) r.x[down] = 0;  // exact extinction, not a rounding residue
      r.x = r.x.cwiseMax(0.0);
    }
    g += eps * dg;
  }
  r.x /= r.x.sum();
  r.payoff = r.x.dot(payoff * r.x);
  return r;
}

void GameOptions::declare(config::OptionSet& s) {
  s.add_enum("dynamics", &dynamics, dynamics_names(), "iid (infection-immunization) or replicator");
  s.add("rounds", &rounds, "peel rounds: solve, keep the support, drop conflicting candidates, repeat")
      .at_least(1);
  s.add("min_consistency", &min_consistency,
        "later rounds and the extension keep candidates whose mean compatibility exp(-distortion / scale) with "
        "the selection is at least this (0 = off)")
      .at_least(0)
      .at_most(1);
  s.add("extend", &extend, "after the rounds, add the most consistent candidate of each unmatched sample greedily");
  s.add("support_threshold", &support_threshold, "a candidate is selected when x > threshold * max x")
      .at_least(0)
      .below(1);
  s.add("max_iterations", &dynamics_options.max_iterations, "iterations of the dynamics at most").at_least(1);
  s.add("tolerance", &dynamics_options.tolerance, "the dynamics stop when no strategy improves by more than this")
      .at_least(0);
}

std::vector<Match> select_matches(const std::vector<Candidate>& candidates, const Eigen::MatrixXd& payoff,
                                  const GameOptions& options, const Eigen::MatrixXd* compatibility) {
  const Eigen::MatrixXd& compat = compatibility ? *compatibility : payoff;
  if (compat.rows() != payoff.rows() || compat.cols() != payoff.cols())
    throw Error(ExitCode::kInternal, "select_matches: compatibility and payoff sizes differ");
  std::vector<Match> matches;
  auto conflicts = [&](int a) {
    for (const auto& m : matches)
      if (candidates[size_t(a)].p == candidates[size_t(m.candidate)].p ||
          candidates[size_t(a)].q == candidates[size_t(m.candidate)].q)
        return true;
    return false;
  };
  auto consistency = [&](int a) {
    double sum = 0;
    for (const auto& m : matches) sum += compat(a, m.candidate);
    return matches.empty() ? 1.0 : sum / double(matches.size());
  };
  std::vector<int> alive(candidates.size());
  for (size_t i = 0; i < alive.size(); ++i) alive[i] = int(i);
  for (int round = 0; round < options.rounds && alive.size() > 1; ++round) {
    const Eigen::Index n = Eigen::Index(alive.size());
    Eigen::MatrixXd sub(n, n);
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index b = 0; b < n; ++b) sub(a, b) = payoff(alive[size_t(a)], alive[size_t(b)]);
    Eigen::VectorXd x0 = Eigen::VectorXd::Constant(n, 1.0 / double(n));
    DynamicsResult eq = options.dynamics == Dynamics::kIid ? infection_immunization(sub, x0, options.dynamics_options)
                                                           : replicator_dynamics(sub, x0, options.dynamics_options);
    const double xmax = eq.x.maxCoeff();
    if (!(xmax > 0) || eq.payoff <= 0) break;
    std::vector<Match> group;
    for (Eigen::Index a = 0; a < n; ++a)
      if (eq.x[a] > options.support_threshold * xmax) group.push_back({alive[size_t(a)], eq.x[a] / xmax, round});
    // Keep the support one-to-one: among conflicting members keep the heavier (the zero mutual payoff makes
    // conflicts rare at equilibrium, but ties at the barycentre can leave some).
    std::sort(group.begin(), group.end(), [](const Match& l, const Match& r) {
      return l.weight != r.weight ? l.weight > r.weight : l.candidate < r.candidate;
    });
    std::vector<Match> kept;
    for (const auto& m : group) {
      bool conflict = false;
      for (const auto& k : kept)
        conflict |= candidates[size_t(k.candidate)].p == candidates[size_t(m.candidate)].p ||
                    candidates[size_t(k.candidate)].q == candidates[size_t(m.candidate)].q;
      for (const auto& k : matches)
        conflict |= candidates[size_t(k.candidate)].p == candidates[size_t(m.candidate)].p ||
                    candidates[size_t(k.candidate)].q == candidates[size_t(m.candidate)].q;
      if (!conflict) kept.push_back(m);
    }
    if (int(kept.size()) < options.min_group && round > 0) break;
    matches.insert(matches.end(), kept.begin(), kept.end());
    std::vector<int> next;
    for (int a : alive)
      if (!conflicts(a) && (options.min_consistency <= 0 || consistency(a) >= options.min_consistency))
        next.push_back(a);
    alive.swap(next);
  }
  if (options.extend && !matches.empty() && options.min_consistency > 0) {
    // Greedy extension; the running sums make each addition O(n).
    const Eigen::Index n = Eigen::Index(candidates.size());
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(n);
    for (const auto& m : matches) sum += compat.col(m.candidate);
    std::vector<char> open(size_t(n), 1);
    for (Eigen::Index a = 0; a < n; ++a) open[size_t(a)] = !conflicts(int(a));
    for (;;) {
      Eigen::Index best = -1;
      double best_score = options.min_consistency;
      for (Eigen::Index a = 0; a < n; ++a) {
        if (!open[size_t(a)]) continue;
        double score = sum[a] / double(matches.size());
        if (score >= best_score && (best < 0 || score > best_score)) best = a, best_score = score;
      }
      if (best < 0) break;
      matches.push_back({int(best), best_score, options.rounds});
      sum += compat.col(best);
      for (Eigen::Index a = 0; a < n; ++a)
        if (open[size_t(a)] && (candidates[size_t(a)].p == candidates[size_t(best)].p ||
                                candidates[size_t(a)].q == candidates[size_t(best)].q))
          open[size_t(a)] = 0;
    }
  }
  return matches;
}

}  // namespace rfcorr::match
