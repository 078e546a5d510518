#pragma once
// Writing and reading evaluations (docs/artifacts.md, kind "eval"), their CSV forms, and combining many
// evaluations into one curve per method, plotted with gnuplot.
#include <string>
#include <vector>

#include "eval/evaluate.hpp"
#include "io/artifact.hpp"

namespace rfcorr::eval {

/// What was evaluated, recorded beside the numbers.
struct EvalInfo {
  std::string label;     ///< the method evaluated
  std::string truth;     ///< ground-truth file, or "identity"
  std::string symmetry;  ///< symmetry map file, or "" (no symmetry-aware error)
  std::string method;    ///< eval method: exact or heat
  bool has_map_confidence = false;  ///< the map artifact carried a confidence (fmap::write_confidence)
  double map_confidence = 0;        ///< its value
  bool map_flagged = false;         ///< it was reported as probably wrong
  double covered = -1;        ///< covered_fraction of the map's image (< 0: not measured)
  double covered_truth = -1;  ///< covered_fraction of the truth's image at every evaluation point
};

/// One line naming the geodesics behind the numbers, e.g. "exact (CGAL Surface_mesh_shortest_path) up to
/// 0.25, heat method beyond".
std::string geodesics_description(const EvalOptions& options);

/// Writes an "eval" artifact.
void write_eval(const std::string& path, const io::Provenance& provenance, const EvalResult& result,
                const EvalOptions& options, const EvalInfo& info);

/// Writes PREFIX.errors.csv (one row per evaluated vertex), PREFIX.curve.csv (x, plain, symmetric) and
/// PREFIX.summary.csv (figure, plain, symmetric).
void write_eval_csv(const std::string& prefix, const EvalResult& result);

/// The files write_eval_csv writes for `prefix`, in that order.
std::vector<std::string> eval_csv_paths(const std::string& prefix);

/// The per-vertex errors of an "eval" artifact, with its label.
struct StoredEval {
  std::string path, label;
  std::vector<double> error, error_sym;  ///< error_sym empty when the evaluation had no symmetry map
  int map_flagged = -1;  ///< the map's confidence said it is probably wrong (1) or not (0); -1: no confidence
  double covered = -1, covered_truth = -1;  ///< EvalInfo's, -1 where the artifact has none
};

/// Reads what combining needs from an "eval" artifact. InputError for an error that is NaN or negative.
StoredEval read_eval(const std::string& path);

/// One curve per label: the errors of all evaluations with that label pooled.
struct CombinedCurve {
  std::string label;
  int evaluations = 0;
  bool has_sym = false;  ///< every pooled evaluation had a symmetry map
  std::vector<double> error, error_sym;
  Curve curve, curve_sym;
  Summary summary, summary_sym;
  /// Matchings whose plain fraction within 0.05 is below the symmetric one by at least kFlipMargin (a region or
  /// all of the map on the mirror side), and by at least kMirrorMargin (most of it); 0 without symmetry maps.
  int flipped = 0, mirrored = 0;
  /// Matchings whose plain fraction within 0.05 is below kFailedBelow (failed), those whose map's confidence
  /// reported it as probably wrong (flagged; -1 when no matching's map carried a confidence), and both.
  int failed = 0, flagged = -1, failed_flagged = 0;
  /// Mean covered fractions of the map's and the truth's images over the matchings that record both (-1: none).
  double covered = -1, covered_truth = -1;
};

/// A matching counts as failed below this plain fraction within 0.05.
constexpr double kFailedBelow = 0.5;

/// The margins of CombinedCurve::flipped and ::mirrored, in fractions of the matching's vertices.
constexpr double kFlipMargin = 0.10, kMirrorMargin = 0.50;

/// Groups evaluations by label (in order of first appearance) and computes the pooled curves.
std::vector<CombinedCurve> combine(const std::vector<StoredEval>& evals, double curve_max, int points);

/// Writes the summary table of combined curves, one row per curve and kind of error:
/// curve,errors,evaluations,vertices,mean,within_0.05,within_0.10,auc,flipped,mirrored,failed,flagged,failed_flagged,
/// covered,covered_truth
/// (errors = plain | symmetric; the flip counts on both rows of a curve, empty without symmetry maps; flagged and
/// failed_flagged empty without confidences, the covered fractions on the plain rows, empty where not recorded);
/// rfcorr-plan summary reads it.
void write_combined_table(const std::string& path, const std::vector<CombinedCurve>& curves);

/// Writes an "eval-combined" artifact: per label a group /curves/<i> with attribute label and datasets x,
/// plain (and symmetric), plus the summary figures as attributes.
void write_combined(const std::string& path, const io::Provenance& provenance,
                    const std::vector<CombinedCurve>& curves);

/// CSV of the curves: column x, then "<label> plain" and "<label> symmetric" per label.
void write_combined_csv(const std::string& path, const std::vector<CombinedCurve>& curves);

/// Plots the curves (symmetry-aware where available, plain dashed) with gnuplot into a PNG, with the paper's
/// reference point (90% of the matches within 0.05) marked.
/// @throws IoError when gnuplot is missing or fails
void plot_curves(const std::string& png, const std::vector<CombinedCurve>& curves, const std::string& title);

}  // namespace rfcorr::eval
