#include "eval/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "geodesic/bounded.hpp"
#include "geodesic/heat.hpp"
#include "io/output.hpp"
#include "mesh/geometry.hpp"
#include "util/error.hpp"
#include "util/log.hpp"
#include "util/parallel.hpp"
#include "util/random.hpp"

namespace rfcorr::eval {

namespace {

void check_options(const EvalOptions& o) { config::validate("eval", o, "evaluation"); }

// The distances one evaluated vertex m needs, for every map f_i: d(f_i(m), g(m)) and d(f_i(m), sym(g(m))).
// They are solved from the truth side, so that the maps of one test share their sources: one bounded exact
// solve from g(m) answers all the f_i(m) at once, at about the cost of the farthest of them.
struct Side {
  int source = -1;                 // g(m) (side 0) or sym(g(m)) (side 1); -1: no such side
  std::vector<double> heat, dist;  // per map
  std::vector<Source> how;         // per map
};
struct Vertex {
  Side side[2];
};

// Heat distances from every g(m) and sym(g(m)) to the f_i(m), in chunks (a full S x #V block would not fit).
void heat_distances(const mesh::TriMesh& target, const std::vector<VertexMap>& maps,
                    const std::vector<int>& vertices, std::vector<Vertex>& at) {
  std::vector<std::pair<size_t, int>> needed;  // (evaluated vertex, side) whose source differs from some f_i(m)
  for (size_t k = 0; k < at.size(); ++k)
    for (int w = 0; w < 2; ++w) {
      const int src = at[k].side[w].source;
      if (src < 0) continue;
      bool any = false;
      for (const VertexMap& f : maps) any = any || f[size_t(vertices[k])] != src;
      if (any) needed.emplace_back(k, w);
    }
  if (needed.empty()) return;
  geodesic::HeatSolver heat(target);
  std::vector<int> sources;
  for (const auto& [k, w] : needed) sources.push_back(at[k].side[w].source);
  log::Progress progress("heat distances", long(needed.size()));
  std::mutex guard;
  heat.distances_by_block(sources, [&](int first, const Eigen::Ref<const Eigen::MatrixXd>& d) {
    for (Eigen::Index j = 0; j < d.cols(); ++j) {
      const auto [k, w] = needed[size_t(first + j)];
      Side& s = at[k].side[w];
      for (size_t i = 0; i < maps.size(); ++i) s.heat[i] = d(maps[i][size_t(vertices[k])], j);
    }
    std::lock_guard<std::mutex> lock(guard);
    progress.advance(long(d.cols()));
  });
}

void exact_distances(const mesh::TriMesh& target, const std::vector<VertexMap>& maps,
                     const std::vector<int>& vertices, std::vector<Vertex>& at, double bound, double skip_above,
                     double margin, int max_piece) {
  geodesic::BoundedExact exact(target);
  std::vector<std::pair<size_t, int>> jobs;
  for (size_t k = 0; k < at.size(); ++k)
    for (int w = 0; w < 2; ++w)
      if (at[k].side[w].source >= 0) jobs.emplace_back(k, w);
  log::Progress progress("exact distances", long(jobs.size()));
  util::ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 1)
  for (size_t j = 0; j < jobs.size(); ++j) {
    errors.run([&] {
      Side& s = at[jobs[j].first].side[jobs[j].second];
      const Side& plain = at[jobs[j].first].side[0];
      std::vector<int> targets;
      std::vector<double> hints;
      for (size_t i = 0; i < maps.size(); ++i) {
        const int f = maps[i][size_t(vertices[jobs[j].first])];
        if (f == s.source) {
          s.dist[i] = 0, s.how[i] = Source::kSame;
        } else if (&s != &plain && s.heat[i] > plain.heat[i] + margin) {
          // Only min(d(f, g), d(f, sym g)) is reported on this side: the plain distance decides it. (Both
          // sides run in parallel, so the test uses the heat distances of both, known before any solve.)
          s.dist[i] = std::numeric_limits<double>::infinity(), s.how[i] = Source::kMirrorFarther;
        } else if (s.heat[i] > skip_above) {
          s.dist[i] = s.heat[i], s.how[i] = Source::kHeatBeyond;
        } else if (std::find(targets.begin(), targets.end(), f) == targets.end()) {
          targets.push_back(f);
          hints.push_back(s.heat[i]);
        }
      }
      if (!targets.empty()) {
        auto result = exact.distances(s.source, targets, bound, max_piece, nullptr, hints);
        // The piece of several targets is the union of theirs: one that is too large together may not be
        // alone, so that each map gets what it would get evaluated by itself.
        if (targets.size() > 1)
          for (size_t q = 0; q < targets.size(); ++q)
            if (result[q].too_large) result[q] = exact.distances(s.source, {targets[q]}, bound, max_piece, nullptr, {hints[q]})[0];
        for (size_t i = 0; i < maps.size(); ++i) {
          const int f = maps[i][size_t(vertices[jobs[j].first])];
          const size_t q = size_t(std::find(targets.begin(), targets.end(), f) - targets.begin());
          if (q == targets.size()) continue;  // settled above
          if (result[q].within) {
            s.dist[i] = result[q].distance, s.how[i] = Source::kExact;
          } else if (result[q].too_large) {
            s.dist[i] = s.heat[i], s.how[i] = Source::kHeatLargePiece;
          } else {
            // Proved beyond the bound; the heat value says by how much. It is kept strictly above the bound:
            // an error of exactly exact_max would count as within it.
            s.dist[i] = std::max(s.heat[i], std::nextafter(bound, std::numeric_limits<double>::infinity())),
            s.how[i] = Source::kHeatBeyond;
          }
        }
      }
    });
    progress.advance();
  }
  errors.rethrow();
}

}  // namespace

double exact_range(const EvalOptions& options) {
  return options.exact_max > 0 ? std::min(options.exact_max, options.curve_max) : options.curve_max;
}

std::vector<int> sample_points(int num_points, int count, uint64_t seed) {
  util::SplitMix64 generator(seed);
  return util::seeded_sorted_subset(num_points, count, generator);
}

std::vector<int> sample_vertices(const VertexMap& truth, int count, uint64_t seed) {
  std::vector<int> candidates;
  for (size_t m = 0; m < truth.size(); ++m)
    if (truth[m] >= 0) candidates.push_back(int(m));
  std::vector<int> chosen = sample_points(int(candidates.size()), count, seed);
  for (int& k : chosen) k = candidates[size_t(k)];
  return chosen;
}

TruthPoints truth_points(const VertexMap& truth, const VertexMap& symmetry, int n) {
  for (size_t m = 0; m < truth.size(); ++m)
    if (truth[m] >= n)
      throw InputError("ground truth", "entry " + std::to_string(m), "vertex " + std::to_string(truth[m]) +
                                                                       " is not a vertex of the target");
  if (!symmetry.empty() && int(symmetry.size()) != n)
    throw InputError("symmetry map", "", "has " + std::to_string(symmetry.size()) + " entries for " +
                                             std::to_string(n) + " target vertices");
  TruthPoints p;
  for (size_t m = 0; m < truth.size(); ++m) {
    if (truth[m] < 0) continue;
    p.source.push_back(int(m));
    p.target.push_back(truth[m]);
    if (!symmetry.empty()) p.mirror.push_back(symmetry[size_t(truth[m])]);
  }
  return p;
}

Curve cumulative_curve(const std::vector<double>& errors, double curve_max, int points) {
  Curve c;
  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < points; ++i) {
    double x = curve_max * double(i) / double(points - 1);
    c.x.push_back(x);
    double below = double(std::upper_bound(sorted.begin(), sorted.end(), x) - sorted.begin());
    c.fraction.push_back(sorted.empty() ? 0.0 : below / double(sorted.size()));
  }
  return c;
}

void check_curves_size(std::size_t curves, int points) {
  io::check_output_size(64.0 * double(curves) * double(points),
                        "the curves (" + std::to_string(curves) + " x " + std::to_string(points) + " points)",
                        "eval.curve_points");
}

Summary summarise(const std::vector<double>& errors, const Curve& curve) {
  Summary s;
  s.count = long(errors.size());
  double sum = 0;
  long finite = 0, at005 = 0, at010 = 0;
  for (double e : errors) {
    if (std::isinf(e)) {
      ++s.unreachable;
      continue;
    }
    sum += e;
    ++finite;
    at005 += e <= 0.05;
    at010 += e <= 0.1;
  }
  s.mean = finite ? sum / double(finite) : std::numeric_limits<double>::quiet_NaN();
  s.within_005 = s.count ? double(at005) / double(s.count) : 0.0;
  s.within_010 = s.count ? double(at010) / double(s.count) : 0.0;
  double area = 0;
  for (size_t i = 1; i < curve.x.size(); ++i)
    area += 0.5 * (curve.fraction[i] + curve.fraction[i - 1]) * (curve.x[i] - curve.x[i - 1]);
  s.auc = curve.x.size() > 1 ? area / (curve.x.back() - curve.x.front()) : 0.0;
  return s;
}

std::vector<EvalResult> evaluate_many(const mesh::TriMesh& target, const std::vector<VertexMap>& maps,
                                      const VertexMap& truth, const VertexMap& symmetry, const EvalOptions& options) {
  check_options(options);
  check_curves_size(maps.size(), options.curve_points);
  for (size_t i = 0; i < maps.size(); ++i)
    if (maps[i].size() != truth.size())
      throw InputError("evaluation", "", "the " + (maps.size() > 1 ? "map " + std::to_string(i + 1) : std::string("map")) +
                                             " has " + std::to_string(maps[i].size()) + " entries but the ground truth " +
                                             std::to_string(truth.size()));
  TruthPoints points = truth_points(truth, symmetry, target.num_vertices());
  const bool with_sym = !symmetry.empty();
  std::vector<EvalResult> results = evaluate_points(target, maps, points, options);
  // Nothing to evaluate with a symmetry map: the symmetric figures are the (empty) plain ones.
  if (with_sym && points.source.empty())
    for (EvalResult& r : results) r.summary_sym = r.summary, r.curve_sym = r.curve;
  return results;
}

std::vector<EvalResult> evaluate_points(const mesh::TriMesh& target, const std::vector<VertexMap>& maps,
                                        const TruthPoints& points, const EvalOptions& options) {
  check_options(options);
  log::Timer timer;
  const int n = target.num_vertices();
  if (maps.empty()) throw UsageError("evaluation: no map given");
  for (size_t i = 0; i < maps.size(); ++i) {
    const VertexMap& map = maps[i];
    const std::string which = maps.size() > 1 ? "map " + std::to_string(i + 1) : "map";
    if (map.size() != maps[0].size())
      throw InputError("evaluation", "", "the " + which + " has " + std::to_string(map.size()) + " entries but map 1 " +
                                             std::to_string(maps[0].size()));
    for (size_t m = 0; m < map.size(); ++m)
      if (map[m] < 0 || map[m] >= n)
        throw InputError(which, "entry " + std::to_string(m), "vertex " + std::to_string(map[m]) +
                                                              " is not a vertex of the target (0.." + std::to_string(n - 1) + ")");
  }
  if (points.target.size() != points.source.size() || (!points.mirror.empty() && points.mirror.size() != points.source.size()))
    throw InputError("ground truth", "", "the evaluation points' sources, targets and mirrors differ in number");
  for (size_t k = 0; k < points.source.size(); ++k) {
    const std::string where = "point " + std::to_string(k + 1);
    if (points.source[k] < 0 || size_t(points.source[k]) >= maps[0].size())
      throw InputError("ground truth", where, "source vertex " + std::to_string(points.source[k]) +
                                                  " is not a vertex of the mapped shape (" + std::to_string(maps[0].size()) + " vertices)");
    if (points.target[k] < 0 || points.target[k] >= n)
      throw InputError("ground truth", where, "vertex " + std::to_string(points.target[k]) + " is not a vertex of the target");
    if (!points.mirror.empty() && points.mirror[k] >= n)
      throw InputError("ground truth", where, "mirror vertex " + std::to_string(points.mirror[k]) + " is not a vertex of the target");
  }

  const double sqrt_area = std::sqrt(mesh::surface_area(target));
  const std::vector<int> chosen = sample_points(int(points.source.size()), options.num_samples, options.seed);
  std::vector<int> vertices;
  for (int k : chosen) vertices.push_back(points.source[size_t(k)]);
  const long candidates = long(points.source.size());
  const double bound = exact_range(options) * sqrt_area;

  const size_t K = maps.size();
  std::vector<Vertex> at(vertices.size());
  for (size_t k = 0; k < at.size(); ++k) {
    const int g = points.target[size_t(chosen[k])];
    const int mirror = points.mirror.empty() ? -1 : points.mirror[size_t(chosen[k])];
    at[k].side[0].source = g;
    // sym(g(m)) = g(m) needs no second solve: the mirror distance is the plain one.
    if (mirror >= 0 && mirror != g) at[k].side[1].source = mirror;
    for (Side& s : at[k].side) {
      s.heat.assign(K, 0.0);
      s.dist.assign(K, 0.0);
      s.how.assign(K, Source::kExact);
    }
  }
  heat_distances(target, maps, vertices, at);
  if (options.method == DistanceMethod::kHeat) {
    for (size_t k = 0; k < at.size(); ++k)
      for (Side& s : at[k].side)
        for (size_t i = 0; i < K; ++i) {
          const bool same = maps[i][size_t(vertices[k])] == s.source;
          s.dist[i] = same ? 0.0 : s.heat[i];
          s.how[i] = same ? Source::kSame : Source::kHeat;
        }
  } else {
    exact_distances(target, maps, vertices, at, bound, bound + options.heat_skip_margin * sqrt_area,
                    options.heat_skip_margin * sqrt_area, options.max_piece_vertices);
  }

  const bool with_sym = !points.mirror.empty();
  std::vector<EvalResult> results(K);
  for (size_t i = 0; i < K; ++i) {
    EvalResult& r = results[i];
    r.sqrt_area = sqrt_area;
    r.vertices = vertices;
    r.candidates = candidates;
    r.sampled = long(vertices.size()) < candidates;
    for (size_t k = 0; k < at.size(); ++k) {
      const Side& plain = at[k].side[0];
      const Side& mirror = at[k].side[1];
      r.mapped.push_back(maps[i][size_t(vertices[k])]);
      r.truth.push_back(plain.source);
      const double e = plain.dist[i] / sqrt_area;
      r.error.push_back(e);
      r.source.push_back(plain.how[i]);
      if (with_sym) {
        const bool has_mirror = mirror.source >= 0;
        r.error_sym.push_back(has_mirror ? std::min(e, mirror.dist[i] / sqrt_area) : e);
        r.source_sym.push_back(has_mirror ? mirror.how[i] : plain.how[i]);
      }
    }
    r.curve = cumulative_curve(r.error, options.curve_max, options.curve_points);
    r.summary = summarise(r.error, r.curve);
    if (with_sym) {
      r.curve_sym = cumulative_curve(r.error_sym, options.curve_max, options.curve_points);
      r.summary_sym = summarise(r.error_sym, r.curve_sym);
    }
  }
  const double seconds = timer.seconds();
  for (EvalResult& r : results) r.seconds = seconds;
  return results;
}

EvalResult evaluate(const mesh::TriMesh& target, const VertexMap& map, const VertexMap& truth,
                    const VertexMap& symmetry, const EvalOptions& options) {
  return std::move(evaluate_many(target, {map}, truth, symmetry, options).front());
}

}  // namespace rfcorr::eval
