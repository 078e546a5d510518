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
  /// A part of a shape (a cut or holed scan) is scaled to unit area like a whole one, which enlarges it by
  /// 1 / sqrt(share of the whole): its distances are too long by that factor and few matches stay consistent.
  /// The game is played with M's distances scaled by each factor from 1 down to this one (steps of 0.05) and
  /// the scale whose matches agree best (the sum of their pairwise compatibilities) is kept; a smaller scale
  /// must beat scale 1 by scale_search_margin. 1: no search (whole shapes only). The default 0.6 reaches a part
  /// of 36% of the reference's area.
  double scale_search_min = 0.6;
  /// How much more agreement (a fraction of scale 1's) a smaller scale needs.
  double scale_search_margin = 0.1;
  /// The search runs only for a test shape whose boundary is longer than the reference's by more than this
  /// (unit-area lengths, mesh::boundary_length): a cut or hole leaves a rim, a whole shape has none (a closed
  /// mesh, a point cloud) or the reference's. Without the gate whole TOSCA shapes took 0.9-0.95 in a quarter of
  /// their matchings.
  double scale_search_boundary = 0.1;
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
  /// The factor by which M's unit-area distances were multiplied to agree with R's (1 for a whole shape; about
  /// sqrt(share) for a part holding that share of R's area).
  double distance_scale = 1;
  double seconds_distances = 0, seconds_game = 0;
};

/// The game's matches at the distance scale of M that agrees best (SparseMatchingOptions::scale_search_min).
struct ScaledSelection {
  std::vector<Match> matches;
  double scale = 1;           ///< the factor on dist_M kept
  double agreement = 0;       ///< the sum of the kept matches' pairwise compatibilities at that scale
  double agreement_at_1 = 0;  ///< the same at scale 1
};

/// Plays the matching game with dist_M scaled by 1, 0.95, ... down to options.scale_search_min and keeps the
/// selection of the scale that agrees best (by more than options.scale_search_margin over scale 1's).
/// @param[in] candidates  Candidate::p indexes dist_M, Candidate::q indexes dist_R
/// @param[in] dist_M, dist_R  distances among the samples of M and among the candidate targets on R (finite)
ScaledSelection select_at_best_scale(const std::vector<Candidate>& candidates, const Eigen::MatrixXd& dist_M,
                                     const Eigen::MatrixXd& dist_R, const SparseMatchingOptions& options);

/// Runs the sparse matching.
/// @param[in] candidates  Candidate::p = index into `samples`, Candidate::q = vertex of R
/// @param[in] samples     the farthest point samples of M (vertices)
/// @param[in] solver_M    distances on M
/// @param[in] solver_R    distances on R
SparseMatches sparse_matching(std::vector<Candidate> candidates, const std::vector<int>& samples,
                              const geodesic::DistanceSolver& solver_M, const geodesic::DistanceSolver& solver_R,
                              const SparseMatchingOptions& options);

}  // namespace rfcorr::match
