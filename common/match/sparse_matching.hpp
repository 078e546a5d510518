#pragma once
// The sparse matching step of the regularisation (paper Sec. 3.1, Eq. 15): candidates at the farthest point
// samples of M from the prediction, distances among the samples on M and among the candidate targets on R
// (only those), the game of game.hpp, and its equilibrium's support as weighted matches.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "config/options.hpp"
#include "geodesic/solver.hpp"
#include "match/candidates.hpp"
#include "match/game.hpp"

namespace rfcorr::match {

/// The "gtmatch" config section.
struct SparseMatchingOptions {
  int max_candidates_per_sample = 10;  ///< most probable targets kept per sample (Eq. 15 capped)
  double min_probability = 0.0;        ///< targets below this probability are no candidates
  /// Distortion scale of the payoff exp(-|d_M - d_R| / scale), in units of sqrt(area) (all shapes have unit
  /// area after the spectrum stage, so this is an absolute distance there).
  double distortion_scale = 0.05;
  bool use_prior = true;               ///< weight the payoff by sqrt(prior_a prior_b)
  GameOptions game;                    ///< the game's keys of the section (dynamics, rounds, ...)
  void declare(config::OptionSet& s);
};

/// The selected matches and what it took to find them.
struct SparseMatches {
  std::vector<int> p;          ///< vertices of M
  std::vector<int> q;          ///< vertices of R
  std::vector<double> weight;  ///< confidences in [0, 1]
  std::vector<int> round;      ///< peel round that selected each
  int num_candidates = 0;
  int num_targets = 0;         ///< distinct candidate vertices of R (distance sources on R)
  double seconds_distances = 0, seconds_game = 0;
};

/// Runs the sparse matching.
/// @param[in] candidates  Candidate::p = index into `samples`, Candidate::q = vertex of R
/// @param[in] samples     the farthest point samples of M (vertices)
/// @param[in] solver_M    distances on M
/// @param[in] solver_R    distances on R
SparseMatches sparse_matching(std::vector<Candidate> candidates, const std::vector<int>& samples,
                              const geodesic::DistanceSolver& solver_M, const geodesic::DistanceSolver& solver_R,
                              const SparseMatchingOptions& options);

}  // namespace rfcorr::match
