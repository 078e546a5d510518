#pragma once
// One call from a test shape, a reference and the forest's prediction to a point map M -> R: what the
// pipelines do with rfcorr-fps, rfcorr-gtmatch, rfcorr-fmap and rfcorr-refine (paper Sec. 3.1 and ZoomOut),
// in memory. rfcorr-match and the Python module's match() both call it, so that the two fronts cannot drift
// apart; each step is the library function its stage calls, with the same options, and gives the same maps
// as the chain of stages (tests/python/test_match.py checks it bit for bit).
//
// Without a reference (paper Sec. 3.2, Eq. 18; the vlasic experiment's pairs), R is a second shape N that
// the forest has not seen either: both are predicted and the labels relate them, as rfcorr-gtmatch and
// rfcorr-fmap do with --reference-prediction.
//
// Direction: every map here is M -> R, one vertex of the reference R (or of N) per vertex of the test shape M.
#include <optional>
#include <string>
#include <vector>

#include "fmap/orientation.hpp"
#include "fmap/regularize.hpp"
#include "fmap/zoomout.hpp"
#include "geodesic/solver.hpp"
#include "match/problem.hpp"
#include "match/sparse_matching.hpp"
#include "sampling/fps.hpp"

namespace rfcorr::api {

/// Which point map a matching ends with.
enum class MatchMethod {
  kForest,       ///< the forest's most likely labels (no regularisation)
  kRegularized,  ///< the paper's regularisation (Eq. 16) from the game's sparse matches
  kZoomOut,      ///< the regularised map refined by ZoomOut
};

/// "forest", "regularized" (or "regularised"), "zoomout" -> MatchMethod; UsageError naming `origin` otherwise.
MatchMethod parse_match_method(const std::string& name, const std::string& origin = "method");
std::string method_name(MatchMethod method);

/// The config sections a matching reads, as the stages declare them (same keys, same defaults).
struct MatchOptions {
  sampling::FpsOptions fps;
  match::SparseMatchingOptions gtmatch;
  geodesic::GeodesicsOptions geodesics;
  fmap::RegularizeOptions fmap;
  fmap::ZoomOutOptions refine;

  /// Calls f(section name, options struct) for each section, e.g. to bind them to a Cli or an OptionSet.
  template <class F>
  void for_each_section(F&& f) {
    f("fps", fps);
    f("gtmatch", gtmatch);
    f("geodesics", geodesics);
    f("fmap", fmap);
    f("refine", refine);
  }
};

/// The reference's left/right symmetry map for the side decision, as rfcorr-fmap and rfcorr-refine take it
/// with --sym: the regularised map keeps the side its orientation says is right (fmap.orientation), and so
/// does the map before and after ZoomOut (refine.orientation, refine.orientation_at).
struct ReferenceSymmetry {
  std::vector<int> map;                 ///< sym(r), 0-based, one per vertex of R (-1 = none); empty = no decision
  std::optional<double> mean_residual;  ///< rfcorr-symmetry's quality check, when known: a section whose
                                        ///< orientation_max_residual is below it does not use the map (as the
                                        ///< stages do not use such an artifact)
  std::string source;                   ///< the file or what computed it, for messages
};

/// Everything a matching produced; the maps it did not get to are empty.
struct MatchResult {
  MatchMethod method = MatchMethod::kRegularized;
  std::vector<int> map;              ///< the map of `method`, M -> R
  std::vector<int> map_forest;       ///< the most likely labels' map (rfcorr-fmap /map_forest)
  std::vector<int> map_pred;         ///< C_pred's map (rfcorr-fmap /map_pred, when fmap.pred_map)
  std::vector<int> map_regularized;  ///< rfcorr-fmap /map
  std::vector<int> map_zoomout;      ///< rfcorr-refine /map
  std::vector<int> samples;          ///< the farthest point samples of M
  match::SparseMatches matches;      ///< the game's matches (p on M, q on R)
  Eigen::MatrixXd C_pred, C;         ///< functional maps before and after the regularisation
  Eigen::MatrixXd C_zoomout;         ///< ZoomOut's last pull-back map
  fmap::MapConfidence confidence;    ///< of `map` (point_map_confidence)
  bool side_decided = false;         ///< a symmetry map decided the side of the regularised map (rfcorr-fmap --sym)
  bool side_decided_zoomout = false; ///< ... and of the map around ZoomOut (rfcorr-refine --sym)
  fmap::SideDecision side;           ///< rfcorr-fmap's decision on the regularised map
  fmap::SideDecision side_before_zoomout, side_after_zoomout;  ///< rfcorr-refine's (refine.orientation_at)
  bool side_retried_zoomout = false;  ///< ZoomOut ran again with the local side decision (refine.orientation_retry)
  bool side_local_zoomout = false;    ///< ... and that map was kept
  std::vector<std::string> warnings; ///< why a given symmetry map was not used (also logged as warnings)
  double seconds_matching = 0, seconds_regularization = 0, seconds_zoomout = 0;
};

/// Builds a matching problem from data in memory, checked by match::check_problem (as load_problem checks files).
/// @param[in] M, R        spectra of the test shape and of the reference, or of the second shape N (moved in)
/// @param[in] X_M         the prediction of M
/// @param[in] label_of_R  T_R: the label of each vertex of R (-1 = none), empty = the identity (|R| = |L|);
///                        must be empty without a reference
/// @param[in] test_name, reference_name  for messages
/// @param[in] X_R         the prediction of N by the same forest: match without a reference (Eq. 18);
///                        empty: R is a reference carrying the labels
/// @throws InputError when the sizes do not fit, UsageError for a labelling of R without a reference
match::MatchingProblem make_problem(spectral::Spectrum M, spectral::Spectrum R, match::Prediction X_M,
                                    std::vector<int> label_of_R, const std::string& test_name,
                                    const std::string& reference_name,
                                    std::optional<match::Prediction> X_R = std::nullopt);

/// Matches a test shape to a reference, or to a second unseen shape when the problem has its prediction
/// (problem.reference_free()): farthest point samples of M, the game's sparse matches at them (Eq. 15; without
/// a reference the candidates come from the functional map of Eq. 18), the regularised functional map
/// (Eq. 16) and its point map, then ZoomOut when asked. The geodesic solvers of M and R are set up once for
/// the game and the regularisation. Progress on stderr (log), with an estimate of the regularisation's time
/// left.
/// @param[in] problem  the shapes and the prediction(s)
/// @param[in] method   the map to end with (later steps are skipped)
/// @param[in] options  the sections
/// @param[in] what     what the final map is called in the confidence's messages (e.g. "a.off -> r.off")
/// @param[in] symmetry the reference's symmetry map: with it the sides are decided exactly as rfcorr-fmap and
///                     rfcorr-refine decide them with --sym (each in its own section's orientation mode and
///                     residual limit); empty: no side decision. Without a reference it is N's (the pair
///                     plans pass N's symmetry map to rfcorr-fmap and rfcorr-refine)
/// @throws InputError when the symmetry map's length is not |R|
/// @return the maps M -> R, one vertex of R per test vertex, and the final map's confidence (a warning on
///         stderr when it is below the confidence_warn_below of the method's section: fmap, or refine for zoomout)
MatchResult match_to_reference(const match::MatchingProblem& problem, MatchMethod method, const MatchOptions& options,
                               const std::string& what = "the map", const ReferenceSymmetry& symmetry = {});

/// The names rfcorr-match writes each test's maps under (OUT/NAME.map.txt and OUT/NAME.map.h5): the test mesh's
/// stem; tests whose stems coincide are named by their path relative to the deepest folder holding all of them,
/// without the extension (a/x.off and b/x.off -> "a/x" and "b/x", subfolders of OUT), so no map overwrites
/// another.
/// @param[in] test_paths  the test meshes as given
/// @return one name per test, in order ('/' separating subfolders)
/// @throws UsageError naming both inputs when two tests would still get one name: the same file given twice
///         (also through a symlink), or x.off and x.ply in one folder
std::vector<std::string> map_output_names(const std::vector<std::string>& test_paths);

}  // namespace rfcorr::api
