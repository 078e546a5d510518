#pragma once
// The matching chain's steps (paper Sec. 3): the bodies of rfcorr-gtmatch, rfcorr-fmap and rfcorr-refine as
// library calls on data in memory. The stages call them on what they read, and match_to_reference (rfcorr-match,
// the Python match()) calls them in a row, so that the chain is written once and its maps are the same
// whichever front runs it.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fmap/descriptor_map.hpp"
#include "fmap/orientation.hpp"
#include "fmap/regularize.hpp"
#include "fmap/zoomout.hpp"
#include "geodesic/solver.hpp"
#include "match/problem.hpp"
#include "match/sparse_matching.hpp"
#include "spectral/spectrum.hpp"
#include "wks/wks_table.hpp"

namespace rfcorr::api {

/// The geodesic solvers of the test shape and of the reference, set up once and shared by the game, the
/// regularisation's landmark functions and the confidence.
struct ShapeSolvers {
  std::unique_ptr<geodesic::DistanceSolver> M, R;
  double seconds_setup = 0;  ///< the set-up of both (factorisations)
};

/// @param[in] problem  the matching problem (the solvers work on its unit-area meshes)
/// @param[in] options  the "geodesics" section
ShapeSolvers make_solvers(const match::MatchingProblem& problem, const geodesic::GeodesicsOptions& options);

/// rfcorr-gtmatch: the prediction's candidates at the samples of M (Eq. 15; without a reference, those of the
/// predicted functional map, Eq. 18) and the game's sparse matches among them.
/// @param[in] problem  the matching problem
/// @param[in] samples  the farthest point samples of M
/// @param[in] C_pred   match::predicted_fmap(problem) when matching without a reference (unused with one)
/// @param[in] options  the "gtmatch" section
/// @param[in] solvers  make_solvers(problem, ...)
match::SparseMatches game_matches(const match::MatchingProblem& problem, const std::vector<int>& samples,
                                  const Eigen::MatrixXd& C_pred, const match::SparseMatchingOptions& options,
                                  const ShapeSolvers& solvers);

/// rfcorr-fmap: the predicted functional map C_pred regularised by the matches (Eq. 16), and the point maps
/// of both.
/// @param[in] problem  the matching problem
/// @param[in] C_pred   match::predicted_fmap(problem)
/// @param[in] matches  the game's matches (none: C = C_pred)
/// @param[in] options  the "fmap" section
/// @param[in] solvers  make_solvers(problem, ...); unused (and may be empty) without matches
fmap::RegularizedMap regularized_map(const match::MatchingProblem& problem, const Eigen::MatrixXd& C_pred,
                                     const match::SparseMatches& matches, const fmap::RegularizeOptions& options,
                                     const ShapeSolvers& solvers);

/// The side of a map M -> R (rfcorr-fmap --sym, rfcorr-refine --sym): fmap::choose_side with R's symmetry
/// map, logged as "orientation [when ]score -> score, share of the area on the mirror side".
/// @param[in,out] map  the map, moved to the side its orientation says is right
/// @param[in] M, R     the spectra of the test shape and of the reference
/// @param[in] sym      R's symmetry map (one mirror vertex per vertex of R)
/// @param[in] options  the orientation keys of the "fmap" or "refine" section
/// @param[in] when     for the message, e.g. "before ZoomOut" (empty: nothing)
fmap::SideDecision decide_side(std::vector<int>& map, const spectral::Spectrum& M, const spectral::Spectrum& R,
                               const std::vector<int>& sym, const fmap::OrientationOptions& options,
                               const std::string& when);

/// What ZoomOut gives (zoomout_map).
struct ZoomOutMap {
  std::vector<int> map;              ///< M -> R
  Eigen::MatrixXd C;                 ///< the last pull-back functional map
  fmap::SideDecision before, after;  ///< the side decisions (when a symmetry map was given)
  int k_end = 0;                     ///< the last spectral size (refine.k_end, capped by the spectra)
};

/// rfcorr-refine: ZoomOut from a map M -> R, with the side decided before and/or after it
/// (refine.orientation_at) when R's symmetry map is given.
/// @param[in] M, R     the spectra of the test shape and of the reference
/// @param[in] start    the map to refine
/// @param[in] options  the "refine" section
/// @param[in] sym      R's symmetry map, or null: no side decision
ZoomOutMap zoomout_map(const spectral::Spectrum& M, const spectral::Spectrum& R, std::vector<int> start,
                       const fmap::ZoomOutOptions& options, const std::vector<int>* sym);

/// What refine_map gives.
struct RefinedZoomOut {
  ZoomOutMap zoomed;               ///< the map kept, with its side decisions
  fmap::MapConfidence confidence;  ///< of zoomed.map, measured and not yet reported (report_confidence)
  bool retried = false;            ///< ZoomOut ran again with the local side decision (refine.orientation_retry)
  bool took_local = false;         ///< ... and its map, of higher confidence, was kept
};

/// rfcorr-refine's map: zoomout_map and its map's confidence; with refine.orientation_retry, a global side
/// decision and a confidence below 1, zoomout_map again with the local side decision, keeping the map of
/// higher confidence (the first on a tie).
/// @param[in] M, R     the spectra of the test shape and of the reference
/// @param[in] start    the map to refine
/// @param[in] options  the "refine" section
/// @param[in] sym      R's symmetry map, or null: no side decision and no retry
/// @param[in] heat_M, heat_R  heat-method solvers for the confidence, when the caller has them
RefinedZoomOut refine_map(const spectral::Spectrum& M, const spectral::Spectrum& R, const std::vector<int>& start,
                          const fmap::ZoomOutOptions& options, const std::vector<int>* sym,
                          const geodesic::DistanceSolver* heat_M = nullptr,
                          const geodesic::DistanceSolver* heat_R = nullptr);

/// What unsupervised_map gives.
struct UnsupervisedMap {
  Eigen::MatrixXd C;     ///< the descriptor functional map C_MR (k x k)
  std::vector<int> map;  ///< the point map M -> R it encodes
};

/// rfcorr-fmap unsupervised: a map without training (fmap::descriptor_fmap on both shapes' WKS tables, with the
/// orientation term that keeps left and right), for classes no forest was trained on and as the map a learned
/// one must beat; rfcorr-refine then refines it as it refines the learned maps.
/// @param[in] M, R          the spectra of the test shape and of the reference
/// @param[in] wks_M, wks_R  their WKS tables (the same grid)
/// @param[in] options       the "unsupervised" section's descriptor map keys
/// @throws InputError when the tables do not match their spectra or each other's grid
UnsupervisedMap unsupervised_map(const spectral::Spectrum& M, const spectral::Spectrum& R, const wks::WksTable& wks_M,
                                 const wks::WksTable& wks_R, const fmap::DescriptorMapOptions& options);

}  // namespace rfcorr::api
