#include "pipeline/summary.hpp"

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "eval/evaluate.hpp"
#include "eval/output.hpp"
#include "pipeline/makefile.hpp"
#include "util/error.hpp"

namespace rfcorr::pipeline {

std::vector<CurveRow> read_curve_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open");
  const std::string header = "curve,errors,evaluations,vertices,mean,within_0.05,within_0.10,auc";
  const std::string flips = ",flipped,mirrored", failures = ",failed,flagged,failed_flagged",
                    coverage = ",covered,covered_truth";
  std::string line;
  if (!std::getline(in, line) || (line != header && line != header + flips && line != header + flips + failures &&
                                   line != header + flips + failures + coverage))
    throw InputError(path, "line 1", "expected the header '" + header + "' (or with '" + flips + "', then '" +
                                         failures + "', then '" + coverage + "')");
  const size_t fields = line == header ? 8 : line == header + flips ? 10 : line == header + flips + failures ? 13 : 15;
  std::vector<CurveRow> rows;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<std::string> f(1);  // every field, also empty trailing ones ("...,auc,," has no flip counts)
    for (char ch : line) {
      if (ch == ',') f.emplace_back();
      else f.back() += ch;
    }
    if (f.size() != fields)
      throw InputError(path, "line " + std::to_string(n), "expected " + std::to_string(fields) + " fields, found " + std::to_string(f.size()));
    try {
      rows.push_back({f[0], f[1], std::stol(f[2]), std::stol(f[3]), std::stod(f[4]), std::stod(f[5]), std::stod(f[6]),
                      std::stod(f[7])});
      if (fields >= 10 && !f[8].empty()) {
        rows.back().flipped = std::stol(f[8]);
        rows.back().mirrored = std::stol(f[9]);
      }
      if (fields == 15 && !f[13].empty()) {
        rows.back().covered = std::stod(f[13]);
        rows.back().covered_truth = std::stod(f[14]);
      }
      if (fields >= 13) {
        rows.back().failed = std::stol(f[10]);
        if (!f[11].empty()) {
          rows.back().flagged = std::stol(f[11]);
          rows.back().failed_flagged = std::stol(f[12]);
        }
      }
    } catch (const std::exception&) {
      throw InputError(path, "line " + std::to_string(n), "a number field does not parse");
    }
  }
  return rows;
}

void write_summary(const nlohmann::json& pipeline, const std::string& pipeline_file, const std::string& curves_csv,
                   const std::string& out_path, const nlohmann::json& eval_config, bool viewer_pages) {
  auto rows = read_curve_table(curves_csv);
  const nlohmann::json report = pipeline.value("report", nlohmann::json::object());
  std::ostringstream md;
  char buf[256];
  md << "# " << pipeline.value("name", "experiment") << "\n\n";
  if (pipeline.contains("description")) md << pipeline["description"].get<std::string>() << "\n\n";
  md << "Pipeline: `" << pipeline_file << "`. Errors are geodesic distances on the target shape divided by the "
     << "square root of its area (paper Eq. 19); *symmetric* counts a match to the left/right mirror of the "
     << "true point as correct (as the paper does), *plain* does not.";
  if (eval_config.contains("method") && eval_config.contains("num_samples")) {
    const int samples = eval_config["num_samples"].get<int>();
    md << " Vertices per matching: " << (samples > 0 ? "a seeded sample of " + std::to_string(samples) : std::string("all"))
       << ". Geodesics: ";
    eval::EvalOptions range;
    range.curve_max = eval_config.value("curve_max", range.curve_max);
    range.exact_max = eval_config.value("exact_max", range.exact_max);
    if (eval_config["method"] == "exact") {
      std::snprintf(buf, sizeof buf, "%g", eval::exact_range(range));
      md << "exact (CGAL) for errors up to " << buf << ", the heat method's distances beyond.";
    } else {
      md << "the heat method's.";
    }
  }
  md << "\n\n";
  const bool flips = std::any_of(rows.begin(), rows.end(), [](const CurveRow& r) { return r.flipped >= 0; });
  const bool confidence = std::any_of(rows.begin(), rows.end(), [](const CurveRow& r) { return r.flagged >= 0; });
  // The image's extent matters where the test shapes are parts: shown when some maps cover visibly less than
  // the whole target.
  const bool coverage = std::any_of(rows.begin(), rows.end(), [](const CurveRow& r) {
    return r.covered_truth >= 0 && r.covered_truth < 0.95;
  });
  md << "| curve | errors | matchings | vertices | mean error | within 0.05 | within 0.10 | area under curve |"
     << (flips ? " flipped / mirrored |" : "") << (confidence ? " failed / flagged / both |" : "")
     << (coverage ? " covered / truth's |" : "") << "\n"
     << "|---|---|---:|---:|---:|---:|---:|---:|" << (flips ? "---:|" : "") << (confidence ? "---:|" : "")
     << (coverage ? "---:|" : "") << "\n";
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "| %s | %s | %ld | %ld | %.4f | %.1f%% | %.1f%% | %.4f |", r.curve.c_str(),
                  r.errors.c_str(), r.evaluations, r.vertices, r.mean, 100 * r.within_005, 100 * r.within_010, r.auc);
    md << buf;
    if (flips) {
      if (r.flipped >= 0 && r.errors == "plain") {
        std::snprintf(buf, sizeof buf, " %ld / %ld |", r.flipped, r.mirrored);
        md << buf;
      } else {
        md << " |";
      }
    }
    if (confidence) {
      if (r.flagged >= 0 && r.errors == "plain") {
        std::snprintf(buf, sizeof buf, " %ld / %ld / %ld |", r.failed, r.flagged, r.failed_flagged);
        md << buf;
      } else {
        md << " |";
      }
    }
    if (coverage) {
      if (r.covered >= 0 && r.errors == "plain") {
        std::snprintf(buf, sizeof buf, " %.0f%% / %.0f%% |", 100 * r.covered, 100 * r.covered_truth);
        md << buf;
      } else {
        md << " |";
      }
    }
    md << "\n";
  }
  if (flips) {
    std::snprintf(buf, sizeof buf,
                  "\n*Flipped*: matchings whose plain fraction within 0.05 is at least %.0f points below the symmetric "
                  "one (a region of the map on the mirror side); *mirrored*: at least %.0f points (most of it).\n",
                  100 * eval::kFlipMargin, 100 * eval::kMirrorMargin);
    md << buf;
  }
  if (confidence) {
    // Streamed, not formatted into buf: the sentence is longer than the buffer.
    md << "\n*Failed*: matchings whose plain fraction within 0.05 is below " << std::lround(100 * eval::kFailedBelow)
       << "%; *flagged*: those whose map's confidence (computed without ground truth, docs/confidence.md) reported it "
          "as probably wrong; *both*: failed and flagged. Curves without a confidence (the forest's labels) leave it "
          "empty.\n";
  }
  if (coverage)
    md << "\n*Covered*: the share of the target's area within 0.03 (Euclidean, in units of the square root of its "
          "area) of the map's image, beside the same for the true image of the test shape's points: a part mapped "
          "to a whole shape should cover the part's share, and no more.\n";
  if (report.contains("paper")) {
    md << "\nThe paper's figures (" << report.value("source", std::string("Rodola et al. 2014")) << "):\n\n";
    for (auto it = report["paper"].begin(); it != report["paper"].end(); ++it) {
      md << "- **" << it.key() << "**: " << it.value().get<std::string>();
      for (const auto& r : rows)
        if (r.curve == it.key() && r.errors == "symmetric") {
          std::snprintf(buf, sizeof buf, " — here: %.1f%% within 0.05, %.1f%% within 0.10 (symmetric)", 100 * r.within_005,
                        100 * r.within_010);
          md << buf;
        }
      md << "\n";
    }
  }
  md << "\n![cumulative error curves](curves.png)\n";
  if (pipeline.contains("export") && pipeline["export"].is_array() && !pipeline["export"].empty()) {
    if (viewer_pages)
      md << "\nViewer pages and coloured PLY pairs (paper Fig. 1; the reference coloured by position, each test vertex "
            "in the colour of its image). A page opens offline in a browser: drag to turn both shapes, hover a vertex "
            "to see its image. The PLY pairs open side by side in MeshLab or Blender.\n\n";
    else
      md << "\nColoured PLY pairs (paper Fig. 1; the reference coloured by position, each test vertex in the colour of "
            "its image; open side by side in MeshLab or Blender):\n\n";
    for (const auto& e : pipeline["export"]) {
      const std::string test = e.value("test", std::string()), method = e.value("method", std::string("regularized"));
      const std::string stem = "export/" + test + "." + method;
      md << "- ";
      if (viewer_pages) md << "[" << test << ", " << method << "](" << stem << ".html): ";
      md << "`" << stem << ".test.ply` and `" << stem << ".reference.ply` (run " << e.value("run", std::string()) << ")\n";
    }
  }
  write_if_changed(out_path, md.str());
}

}  // namespace rfcorr::pipeline
