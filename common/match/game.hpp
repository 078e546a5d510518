#pragma once
// Game-theoretic matching (Rodola, Bronstein, Albarelli, Bergamasco, Torsello, CVPR 2012; the paper's [16]).
// Candidate matches are the strategies of a symmetric evolutionary game whose payoff rewards pairs of
// matches that preserve distances. An evolutionarily stable state concentrates on a large group of mutually
// consistent matches: its support are the selected matches and its values their confidences.
//
// Payoff between candidates a = (p, q) and b = (p', q') (p on M, q on R):
//   Pi_ab = exp(-|d_M(p, p') - d_R(q, q')| / scale)   if p != p' and q != q',
//   Pi_ab = 0                                          otherwise (one-to-one: conflicting matches never help
//                                                      each other), and Pi_aa = 0.
// `scale` is in the units of the distances (unit-area shapes: a fraction of the diameter, default 0.05 x
// the median sample distance ... see GameOptions).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "config/options.hpp"

namespace rfcorr::match {

/// A candidate match: sample p of M (an index into the sample list) with vertex q of R.
struct Candidate {
  int p = 0;          ///< index into the samples of M (row of the M distance matrix)
  int q = 0;          ///< index into the candidate targets of R (row of the R distance matrix)
  double prior = 1;   ///< the prediction's probability of the match (X_qp)
};

/// Payoff matrix of the matching game (symmetric, non-negative, zero diagonal).
/// @param[in] candidates  n candidates
/// @param[in] dist_M      S x S distances among the samples of M
/// @param[in] dist_R      Q x Q distances among the candidate targets on R
/// @param[in] scale       distortion scale of the exponential
/// @param[in] use_prior   multiply Pi_ab by sqrt(prior_a prior_b)
Eigen::MatrixXd distortion_payoff(const std::vector<Candidate>& candidates, const Eigen::MatrixXd& dist_M,
                                  const Eigen::MatrixXd& dist_R, double scale, bool use_prior);

struct DynamicsOptions {
  int max_iterations = 100000;
  double tolerance = 1e-10;  ///< stop when the best improvement (infection) is below this
};

struct DynamicsResult {
  Eigen::VectorXd x;   ///< the state on the simplex
  int iterations = 0;
  double payoff = 0;   ///< x^T Pi x
  bool converged = false;
};

/// Discrete replicator dynamics x_a <- x_a (Pi x)_a / (x^T Pi x) from x0 (O(n^2) per step).
DynamicsResult replicator_dynamics(const Eigen::MatrixXd& payoff, const Eigen::VectorXd& x0,
                                   const DynamicsOptions& options = {});

/// Infection-immunization dynamics (Rota Bulo, Pelillo, Bomze 2011): at each step the strategy (or
/// co-strategy) that most violates the Nash conditions invades, with the step that maximises the payoff along
/// that line. O(n) per step (one column of Pi).
DynamicsResult infection_immunization(const Eigen::MatrixXd& payoff, const Eigen::VectorXd& x0,
                                      const DynamicsOptions& options = {});

/// Which dynamics find the game's equilibrium.
enum class Dynamics {
  kIid,         ///< infection-immunization, O(n) per step
  kReplicator,  ///< replicator dynamics, O(n^2) per step
};
inline const config::EnumNames<Dynamics>& dynamics_names() {
  static const config::EnumNames<Dynamics> names = {{"iid", Dynamics::kIid}, {"replicator", Dynamics::kReplicator}};
  return names;
}

/// The game's options: part of the "gtmatch" config section (declare() binds its keys), with the stage's
/// defaults.
struct GameOptions {
  Dynamics dynamics = Dynamics::kIid;
  int rounds = 3;                  ///< peel rounds: solve, keep the support, drop conflicting candidates, repeat
  /// Rounds after the first, and the extension, consider only candidates whose mean compatibility with the
  /// matches selected so far is at least this (0: off). Without it a later round of a symmetric shape can
  /// pick the mirrored solution and the matches contradict each other.
  double min_consistency = 0.5;
  /// After the rounds, add greedily, one at a time, the candidate of an unmatched sample with the largest mean
  /// compatibility with the selection while that mean is >= min_consistency (weight = that mean). The game's
  /// support is a small dense core (5-10 of 50 samples on TOSCA cats); the extension covers the shape.
  bool extend = true;
  double support_threshold = 1e-3;  ///< a strategy is in the support when x_a > threshold * max(x)
  int min_group = 3;               ///< stop peeling when a round selects fewer matches than this (not a config key)
  DynamicsOptions dynamics_options;
  /// The keys dynamics, rounds, min_consistency, extend, support_threshold, max_iterations, tolerance.
  void declare(config::OptionSet& s);
};

/// A selected match with its confidence in [0, 1].
struct Match {
  int candidate = 0;  ///< index into the candidates
  double weight = 0;  ///< x_a / max x within its round
  int round = 0;
};

/// Compatibility of candidate pairs, exp(-|d_M(p, p') - d_R(q, q')| / scale), 0 for pairs sharing p or q: the
/// payoff without the prior.
Eigen::MatrixXd distortion_compatibility(const std::vector<Candidate>& candidates, const Eigen::MatrixXd& dist_M,
                                         const Eigen::MatrixXd& dist_R, double scale);

/// Selects a sparse, one-to-one set of matches: solves the game from the barycentre, keeps the support of the
/// equilibrium, removes the candidates that share a p or q with a selected one, and repeats `rounds` times
/// (later rounds among the candidates consistent with the selection, see GameOptions), then optionally extends.
/// @param[in] compatibility  the payoff without the prior, for the consistency filter and the extension
///                           (null: the payoff itself)
/// Match::round of an extension match is `options.rounds`.
std::vector<Match> select_matches(const std::vector<Candidate>& candidates, const Eigen::MatrixXd& payoff,
                                  const GameOptions& options = {}, const Eigen::MatrixXd* compatibility = nullptr);

}  // namespace rfcorr::match
