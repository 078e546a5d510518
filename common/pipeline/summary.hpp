#pragma once
// The short Markdown summary that ends every experiment: the project's figures per curve beside the paper's.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rfcorr::pipeline {

/// One row of the table `rfcorr-eval combine --table` writes.
struct CurveRow {
  std::string curve;   ///< e.g. "regularized"
  std::string errors;  ///< "plain" or "symmetric"
  long evaluations = 0, vertices = 0;
  double mean = 0, within_005 = 0, within_010 = 0, auc = 0;
  /// Matchings with a region (flipped) or most (mirrored) of the map on the mirror side (eval::kFlipMargin,
  /// eval::kMirrorMargin); -1 when the table has no such column or the curve no symmetry maps.
  long flipped = -1, mirrored = -1;
  /// Matchings that failed (plain within 0.05 below eval::kFailedBelow), whose map's confidence flagged it, and
  /// both; -1 when the table has no such column (flagged: or no map carried a confidence).
  long failed = -1, flagged = -1, failed_flagged = -1;
  /// Mean covered fractions of the maps' and the truth's images (geodesic::covered_fraction); -1 where not recorded.
  double covered = -1, covered_truth = -1;
};

/// Reads the table (header: curve,errors,evaluations,vertices,mean,within_0.05,within_0.10,auc, optionally
/// followed by flipped,mirrored, then by failed,flagged,failed_flagged, then by covered,covered_truth).
/// Throws InputError naming the file and line for a malformed table.
std::vector<CurveRow> read_curve_table(const std::string& path);

/// Writes the summary: the pipeline's name and description, a table of every curve's figures, the paper's
/// figures where the pipeline's "report" names them, the plot (curves.png beside the table) and the exports
/// (export/ beside it), each viewer page as a relative link.
/// @param[in] eval_config  the "eval" section the evaluations ran with (defaults + the pipeline's), which the
///            summary states (vertices per matching, where geodesics are exact); empty: not stated
/// @param[in] viewer_pages  whether the exports include their viewer pages (MakefileOptions::viewer_pages)
void write_summary(const nlohmann::json& pipeline, const std::string& pipeline_file, const std::string& curves_csv,
                   const std::string& out_path, const nlohmann::json& eval_config = nlohmann::json::object(),
                   bool viewer_pages = false);

}  // namespace rfcorr::pipeline
