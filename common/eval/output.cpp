#include "eval/output.hpp"

#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "io/hdf5.hpp"
#include "io/output.hpp"
#include "util/error.hpp"
#include "util/process.hpp"

namespace rfcorr::eval {

namespace {

Eigen::VectorXd to_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size()));
}
Eigen::VectorXi to_vector(const std::vector<int>& v) {
  return Eigen::Map<const Eigen::VectorXi>(v.data(), Eigen::Index(v.size()));
}

void write_summary_attrs(const io::Group& g, const Summary& s, const std::string& suffix) {
  io::write_attr(g, "count" + suffix, int64_t(s.count));
  io::write_attr(g, "unreachable" + suffix, int64_t(s.unreachable));
  io::write_attr(g, "mean" + suffix, s.mean);
  io::write_attr(g, "within_005" + suffix, s.within_005);
  io::write_attr(g, "within_010" + suffix, s.within_010);
  io::write_attr(g, "auc" + suffix, s.auc);
}

void write_sources(const io::Group& g, const std::string& name, const std::vector<Source>& sources) {
  std::vector<uint8_t> raw(sources.size());
  for (size_t i = 0; i < sources.size(); ++i) raw[i] = uint8_t(sources[i]);
  io::write_array<uint8_t>(g, name, raw.data(), {hsize_t(raw.size())});
}

// Through io::TextOutput: a temporary beside the file, renamed with the call's other outputs (io/output.hpp).
io::TextOutput open_csv(const std::string& path) {
  io::TextOutput out(path);
  out << std::setprecision(9);
  return out;
}

void close_csv(io::TextOutput& out, const std::string&) { out.commit(); }

std::string csv_label(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '"' || c == '\n') c = '_';
  return s;
}

}  // namespace

std::string geodesics_description(const EvalOptions& o) {
  std::ostringstream s;
  if (o.method == DistanceMethod::kExact)
    s << "exact (CGAL Surface_mesh_shortest_path on the piece that can hold the path) for errors up to "
      << exact_range(o)
      << ", heat method (intrinsic Delaunay) beyond, and where a piece exceeded "
      << o.max_piece_vertices << " vertices";
  else
    s << "heat method (intrinsic Delaunay, t = mean edge length squared)";
  return s.str();
}

void write_eval(const std::string& path, const io::Provenance& provenance, const EvalResult& r,
                const EvalOptions& options, const EvalInfo& info) {
  io::ArtifactWriter w(path, provenance);
  const io::Group g = w.root();
  io::write_vector(g, "vertices", to_vector(r.vertices));
  io::write_vector(g, "mapped", to_vector(r.mapped));
  io::write_vector(g, "truth", to_vector(r.truth));
  io::write_vector(g, "error", to_vector(r.error));
  write_sources(g, "source", r.source);
  const bool sym = !r.error_sym.empty();
  if (sym) {
    io::write_vector(g, "error_sym", to_vector(r.error_sym));
    write_sources(g, "source_sym", r.source_sym);
  }
  auto [curve_handle, curve] = g.create_group("curve");
  io::write_vector(curve, "x", to_vector(r.curve.x));
  io::write_vector(curve, "plain", to_vector(r.curve.fraction));
  if (sym) io::write_vector(curve, "symmetric", to_vector(r.curve_sym.fraction));
  io::write_attr(g, "label", info.label);
  io::write_attr(g, "truth", info.truth);
  io::write_attr(g, "symmetry", info.symmetry);
  if (info.has_map_confidence) {
    io::write_attr(g, "map_confidence", info.map_confidence);
    io::write_attr(g, "map_confidence_flagged", int64_t(info.map_flagged));
  }
  if (info.covered >= 0) io::write_attr(g, "covered", info.covered);
  if (info.covered_truth >= 0) io::write_attr(g, "covered_truth", info.covered_truth);
  io::write_attr(g, "method", config::enum_name(distance_method_names(), options.method));
  io::write_attr(g, "geodesics", geodesics_description(options));
  io::write_attr(g, "sampled", int64_t(r.sampled));
  io::write_attr(g, "num_candidates", int64_t(r.candidates));
  io::write_attr(g, "seed", int64_t(options.seed));
  io::write_attr(g, "sqrt_area", r.sqrt_area);
  io::write_attr(g, "curve_max", options.curve_max);
  io::write_attr(g, "seconds", r.seconds);
  long counts[6] = {0, 0, 0, 0, 0, 0};
  for (Source s : r.source) ++counts[int(s)];
  io::write_attr(g, "num_exact", int64_t(counts[int(Source::kExact)] + counts[int(Source::kSame)]));
  io::write_attr(g, "num_heat_beyond", int64_t(counts[int(Source::kHeatBeyond)]));
  io::write_attr(g, "num_heat_large_piece", int64_t(counts[int(Source::kHeatLargePiece)]));
  io::write_attr(g, "num_heat", int64_t(counts[int(Source::kHeat)]));
  write_summary_attrs(g, r.summary, "");
  if (sym) write_summary_attrs(g, r.summary_sym, "_sym");
  w.commit();
}

void write_eval_csv(const std::string& prefix, const EvalResult& r) {
  const bool sym = !r.error_sym.empty();
  const std::vector<std::string> paths = eval_csv_paths(prefix);
  {
    const std::string& path = paths[0];
    auto out = open_csv(path);
    out << "vertex,mapped,truth,error,error_sym,source,source_sym\n";
    for (size_t k = 0; k < r.vertices.size(); ++k) {
      out << r.vertices[k] << "," << r.mapped[k] << "," << r.truth[k] << "," << r.error[k] << ",";
      if (sym) out << r.error_sym[k];
      out << "," << int(r.source[k]) << ",";
      if (sym) out << int(r.source_sym[k]);
      out << "\n";
    }
    close_csv(out, path);
  }
  {
    const std::string& path = paths[1];
    auto out = open_csv(path);
    out << "x,plain,symmetric\n";
    for (size_t i = 0; i < r.curve.x.size(); ++i) {
      out << r.curve.x[i] << "," << r.curve.fraction[i] << ",";
      if (sym) out << r.curve_sym.fraction[i];
      out << "\n";
    }
    close_csv(out, path);
  }
  {
    const std::string& path = paths[2];
    auto out = open_csv(path);
    out << "figure,plain,symmetric\n";
    auto row = [&](const char* name, double a, double b) {
      out << name << "," << a << ",";
      if (sym) out << b;
      out << "\n";
    };
    row("count", double(r.summary.count), double(r.summary_sym.count));
    row("unreachable", double(r.summary.unreachable), double(r.summary_sym.unreachable));
    row("mean", r.summary.mean, r.summary_sym.mean);
    row("within_0.05", r.summary.within_005, r.summary_sym.within_005);
    row("within_0.1", r.summary.within_010, r.summary_sym.within_010);
    row("auc", r.summary.auc, r.summary_sym.auc);
    close_csv(out, path);
  }
}

namespace {

/// An error is a distance: >= 0, or +infinity for a vertex whose image the geodesics cannot reach. NaN or a
/// negative value would pass into the pooled mean and curves unseen.
void check_errors(const std::string& path, const std::string& dataset, const Eigen::VectorXd& error) {
  for (Eigen::Index k = 0; k < error.size(); ++k)
    if (std::isnan(error[k]) || error[k] < 0)
      throw InputError(path, "/" + dataset + "[" + std::to_string(k) + "]",
                       "error " + std::to_string(error[k]) + ": an error is a distance, >= 0 (or +inf when unreachable)");
}

}  // namespace

std::vector<std::string> eval_csv_paths(const std::string& prefix) {
  return {prefix + ".errors.csv", prefix + ".curve.csv", prefix + ".summary.csv"};
}

StoredEval read_eval(const std::string& path) {
  io::ArtifactReader reader(path, "eval");
  StoredEval e;
  e.path = path;
  e.label = io::read_attr_string(reader.root(), "label");
  Eigen::VectorXd err = io::read_vector<double>(reader.root(), "error");
  check_errors(path, "error", err);
  e.error.assign(err.data(), err.data() + err.size());
  if (reader.root().has("error_sym")) {
    Eigen::VectorXd s = io::read_vector<double>(reader.root(), "error_sym", err.size());
    check_errors(path, "error_sym", s);
    e.error_sym.assign(s.data(), s.data() + s.size());
  }
  if (io::has_attr(reader.root(), "map_confidence_flagged"))
    e.map_flagged = io::read_attr_int(reader.root(), "map_confidence_flagged") != 0;
  if (io::has_attr(reader.root(), "covered") && io::has_attr(reader.root(), "covered_truth")) {
    e.covered = io::read_attr_double(reader.root(), "covered");
    e.covered_truth = io::read_attr_double(reader.root(), "covered_truth");
  }
  return e;
}

std::vector<CombinedCurve> combine(const std::vector<StoredEval>& evals, double curve_max, int points) {
  check_curves_size(evals.size(), points);  // at most one curve per evaluation
  std::vector<CombinedCurve> curves;
  std::map<std::string, size_t> index;
  std::vector<int> covered_count;
  for (const auto& e : evals) {
    auto it = index.find(e.label);
    if (it == index.end()) {
      it = index.emplace(e.label, curves.size()).first;
      curves.emplace_back();
      curves.back().label = e.label;
      curves.back().has_sym = true;
      covered_count.push_back(0);
    }
    CombinedCurve& c = curves[it->second];
    ++c.evaluations;
    if (e.covered >= 0 && e.covered_truth >= 0) {
      // Running means, kept as sums until the end.
      c.covered = std::max(c.covered, 0.0) + e.covered;
      c.covered_truth = std::max(c.covered_truth, 0.0) + e.covered_truth;
      ++covered_count[it->second];
    }
    if (!e.error.empty()) {
      long within = 0;
      for (double x : e.error) within += x <= 0.05;
      const bool failed = double(within) < kFailedBelow * double(e.error.size());
      c.failed += failed;
      if (e.map_flagged >= 0) {
        c.flagged = std::max(c.flagged, 0) + e.map_flagged;
        c.failed_flagged += failed && e.map_flagged == 1;
      }
    }
    c.error.insert(c.error.end(), e.error.begin(), e.error.end());
    c.has_sym = c.has_sym && !e.error_sym.empty();
    c.error_sym.insert(c.error_sym.end(), e.error_sym.begin(), e.error_sym.end());
    if (!e.error_sym.empty() && !e.error.empty()) {
      // A mirrored region costs the plain error and not the symmetric one: the gap counts flipped maps.
      long plain = 0, sym = 0;
      for (double x : e.error) plain += x <= 0.05;
      for (double x : e.error_sym) sym += x <= 0.05;
      const double gap = double(sym - plain) / double(e.error.size());
      c.flipped += gap >= kFlipMargin;
      c.mirrored += gap >= kMirrorMargin;
    }
  }
  for (size_t i = 0; i < curves.size(); ++i)
    if (covered_count[i] > 0) curves[i].covered /= covered_count[i], curves[i].covered_truth /= covered_count[i];
  for (auto& c : curves) {
    c.curve = cumulative_curve(c.error, curve_max, points);
    c.summary = summarise(c.error, c.curve);
    if (c.has_sym) {
      c.curve_sym = cumulative_curve(c.error_sym, curve_max, points);
      c.summary_sym = summarise(c.error_sym, c.curve_sym);
    } else {
      c.error_sym.clear();
    }
  }
  return curves;
}

void write_combined(const std::string& path, const io::Provenance& provenance, const std::vector<CombinedCurve>& curves) {
  io::ArtifactWriter w(path, provenance);
  auto [handle, group] = w.root().create_group("curves");
  for (size_t i = 0; i < curves.size(); ++i) {
    const CombinedCurve& c = curves[i];
    auto [h, g] = group.create_group(std::to_string(i));
    io::write_attr(g, "label", c.label);
    io::write_attr(g, "evaluations", int64_t(c.evaluations));
    io::write_vector(g, "x", to_vector(c.curve.x));
    io::write_vector(g, "plain", to_vector(c.curve.fraction));
    write_summary_attrs(g, c.summary, "");
    if (c.has_sym) {
      io::write_vector(g, "symmetric", to_vector(c.curve_sym.fraction));
      write_summary_attrs(g, c.summary_sym, "_sym");
    }
  }
  io::write_attr(w.root(), "num_curves", int64_t(curves.size()));
  w.commit();
}

void write_combined_csv(const std::string& path, const std::vector<CombinedCurve>& curves) {
  auto out = open_csv(path);
  out << "x";
  for (const auto& c : curves) {
    out << "," << csv_label(c.label) << " plain";
    if (c.has_sym) out << "," << csv_label(c.label) << " symmetric";
  }
  out << "\n";
  const size_t points = curves.empty() ? 0 : curves.front().curve.x.size();
  for (size_t i = 0; i < points; ++i) {
    out << curves.front().curve.x[i];
    for (const auto& c : curves) {
      out << "," << c.curve.fraction[i];
      if (c.has_sym) out << "," << c.curve_sym.fraction[i];
    }
    out << "\n";
  }
  close_csv(out, path);
}

void write_combined_table(const std::string& path, const std::vector<CombinedCurve>& curves) {
  auto out = open_csv(path);
  out << "curve,errors,evaluations,vertices,mean,within_0.05,within_0.10,auc,flipped,mirrored,failed,flagged,"
         "failed_flagged,covered,covered_truth\n";
  auto row = [&](const CombinedCurve& c, const char* kind, const Summary& s) {
    out << csv_label(c.label) << "," << kind << "," << c.evaluations << "," << s.count << "," << s.mean << ","
        << s.within_005 << "," << s.within_010 << "," << s.auc << ",";
    if (c.has_sym) out << c.flipped << "," << c.mirrored;
    else out << ",";
    out << "," << c.failed << ",";
    if (c.flagged >= 0) out << c.flagged << "," << c.failed_flagged;
    else out << ",";
    out << ",";
    if (c.covered >= 0 && std::string(kind) == "plain") out << c.covered << "," << c.covered_truth;
    else out << ",";
    out << "\n";
  };
  for (const auto& c : curves) {
    row(c, "plain", c.summary);
    if (c.has_sym) row(c, "symmetric", c.summary_sym);
  }
  close_csv(out, path);
}

namespace {

/// Whether `bytes` is a whole PNG: the signature, then chunks up to IEND. gnuplot exits 0 also when it could not
/// finish the image.
bool complete_png(const std::string& bytes) {
  static const std::string signature = "\x89PNG\r\n\x1a\n";
  static const std::string end("IEND\xae\x42\x60\x82", 8);
  return bytes.size() > signature.size() + end.size() && bytes.compare(0, signature.size(), signature) == 0 &&
         bytes.compare(bytes.size() - end.size(), end.size(), end) == 0;
}

}  // namespace

void plot_curves(const std::string& png, const std::vector<CombinedCurve>& curves, const std::string& title) {
  auto quote = [](std::string s) {
    std::string q;
    for (char c : s) q += (c == '\'' ? std::string("''") : std::string(1, c));
    return "'" + q + "'";
  };
  // The whole plot, data included, goes to gnuplot's standard input and the PNG comes back on its standard
  // output: the file is written here, through io::write_file (temporary, checked close, rename with the
  // call's other outputs), so that a full disk is an error and never a truncated plot in place of the last.
  std::ostringstream s;
  s << std::setprecision(9);
  s << "set terminal pngcairo size 900,650 font ',11'\n"
    << "set title " << quote(title) << " noenhanced\n"
    << "set xlabel 'geodesic error (normalised by sqrt(area))'\n"
    << "set ylabel '% correspondences'\n"
    << "set xrange [0:" << (curves.empty() ? 0.25 : curves.front().curve.x.back()) << "]\n"
    << "set yrange [0:100]\nset grid\nset key bottom right noenhanced\n";
  s << "$curves << EOD\n";
  for (size_t i = 0; i < (curves.empty() ? 0 : curves.front().curve.x.size()); ++i) {
    s << curves.front().curve.x[i];
    for (const auto& c : curves) s << " " << 100 * c.curve.fraction[i] << " " << (c.has_sym ? 100 * c.curve_sym.fraction[i] : -1);
    s << "\n";
  }
  s << "EOD\n$paper << EOD\n0.05 90\nEOD\nplot ";
  for (size_t i = 0; i < curves.size(); ++i) {
    const auto& c = curves[i];
    const int plain_col = int(2 + 2 * i), sym_col = plain_col + 1;
    if (c.has_sym)
      s << "$curves using 1:" << sym_col << " with lines lw 2 lc " << i + 1 << " title " << quote(c.label + " (symmetric)")
        << ", ";
    s << "$curves using 1:" << plain_col << " with lines lw 1 dt 2 lc " << i + 1 << " title "
      << quote(c.label + (c.has_sym ? " (plain)" : "")) << ", ";
  }
  s << "$paper with points pt 7 ps 1.6 lc rgb 'black' title 'paper: 90% within 0.05'\n";
  const util::ProgramResult gnuplot = util::run_program({"gnuplot"}, s.str());
  if (!gnuplot.started) throw IoError(png + ": gnuplot not found (Debian: gnuplot-nox)");
  if (gnuplot.exit_status != 0 || !complete_png(gnuplot.out))
    throw IoError(png + ": gnuplot could not draw the plot (exit status " + std::to_string(gnuplot.exit_status) + ")" +
                  (gnuplot.err.empty() ? std::string() : ": " + gnuplot.err));
  io::write_file(png, gnuplot.out);
}

}  // namespace rfcorr::eval
