#include "eval/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "geodesic/bounded.hpp"
#include "geodesic/heat.hpp"
#include "mesh/geometry.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

namespace rfcorr::eval {

namespace {

uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

void check_options(const EvalOptions& o) {
  if (o.method != "exact" && o.method != "heat")
    throw UsageError("eval.method = '" + o.method + "': expected exact or heat");
  if (!(o.curve_max > 0)) throw UsageError("eval.curve_max must be positive");
  if (o.curve_points < 2) throw UsageError("eval.curve_points must be at least 2");
  if (o.num_samples < 0) throw UsageError("eval.num_samples must be 0 (all) or positive");
  if (o.max_piece_vertices < 0) throw UsageError("eval.max_piece_vertices must be 0 (no limit) or positive");
}

// One evaluated vertex: the pair(s) whose distances are needed, from f(m) to g(m) and to sym(g(m)).
struct Pair {
  int from = -1, truth = -1, mirror = -1;  // mirror = sym(g(m)), -1 without
  double heat_truth = 0, heat_mirror = 0;
  double d_truth = 0, d_mirror = 0;
  Source s_truth = Source::kExact, s_mirror = Source::kExact;
};

// Heat distances from every f(m) to g(m) and sym(g(m)), in chunks (a full S x #V block would not fit).
void heat_distances(const mesh::TriMesh& target, std::vector<Pair>& pairs) {
  // Pairs with f(m) = g(m) (and = sym(g(m))) need no distance at all.
  std::vector<size_t> needed;
  for (size_t k = 0; k < pairs.size(); ++k)
    if (pairs[k].from != pairs[k].truth || (pairs[k].mirror >= 0 && pairs[k].from != pairs[k].mirror)) needed.push_back(k);
  if (needed.empty()) return;
  geodesic::HeatSolver heat(target);
  const size_t chunk = 128;
  log::Progress progress("heat distances", long(needed.size()));
  for (size_t first = 0; first < needed.size(); first += chunk) {
    size_t count = std::min(chunk, needed.size() - first);
    std::vector<int> sources;
    for (size_t k = 0; k < count; ++k) sources.push_back(pairs[needed[first + k]].from);
    Eigen::MatrixXd d = heat.distances(sources);
    for (size_t k = 0; k < count; ++k) {
      Pair& p = pairs[needed[first + k]];
      p.heat_truth = d(p.truth, Eigen::Index(k));
      p.heat_mirror = p.mirror >= 0 ? d(p.mirror, Eigen::Index(k)) : 0.0;
    }
    progress.advance(long(count));
  }
}

void exact_distances(const mesh::TriMesh& target, std::vector<Pair>& pairs, double bound, double skip_above,
                     int max_piece) {
  geodesic::BoundedExact exact(target);
  log::Progress progress("exact distances", long(pairs.size()));
  std::exception_ptr failure;
  std::mutex guard;
#pragma omp parallel for schedule(dynamic, 1)
  for (size_t k = 0; k < pairs.size(); ++k) {
    try {
      Pair& p = pairs[k];
      // Which distances need an exact solve: 0 = to g(m), 1 = to sym(g(m)).
      std::vector<int> targets, which;
      double* d[2] = {&p.d_truth, &p.d_mirror};
      Source* src[2] = {&p.s_truth, &p.s_mirror};
      const double heat[2] = {p.heat_truth, p.heat_mirror};
      const int to[2] = {p.truth, p.mirror};
      const int wanted = p.mirror >= 0 && p.mirror != p.truth ? 2 : 1;
      for (int w = 0; w < wanted; ++w) {
        if (to[w] == p.from) {
          *d[w] = 0, *src[w] = Source::kSame;
        } else if (heat[w] > skip_above) {
          *d[w] = heat[w], *src[w] = Source::kHeatBeyond;
        } else {
          targets.push_back(to[w]);
          which.push_back(w);
        }
      }
      if (!targets.empty()) {
        std::vector<double> hints;
        for (int w : which) hints.push_back(heat[w]);
        auto result = exact.distances(p.from, targets, bound, max_piece, nullptr, hints);
        for (size_t q = 0; q < targets.size(); ++q) {
          const int w = which[q];
          if (result[q].within) {
            *d[w] = result[q].distance, *src[w] = Source::kExact;
          } else if (result[q].too_large) {
            *d[w] = heat[w], *src[w] = Source::kHeatLargePiece;
          } else {
            // Proved beyond the bound; the heat value says by how much (at least the bound).
            *d[w] = std::max(heat[w], bound), *src[w] = Source::kHeatBeyond;
          }
        }
      }
      if (p.mirror >= 0 && p.mirror == p.truth) p.d_mirror = p.d_truth, p.s_mirror = p.s_truth;
    } catch (...) {
      std::lock_guard<std::mutex> lock(guard);
      if (!failure) failure = std::current_exception();
    }
    progress.advance();
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace

std::vector<int> sample_vertices(const VertexMap& truth, int count, uint64_t seed) {
  std::vector<int> candidates;
  for (size_t m = 0; m < truth.size(); ++m)
    if (truth[m] >= 0) candidates.push_back(int(m));
  if (count <= 0 || size_t(count) >= candidates.size()) return candidates;
  // Partial Fisher-Yates with splitmix64, so that the sample is the same on every platform.
  uint64_t state = seed;
  for (size_t i = 0; i < size_t(count); ++i) {
    size_t j = i + size_t(splitmix64(state) % uint64_t(candidates.size() - i));
    std::swap(candidates[i], candidates[j]);
  }
  candidates.resize(size_t(count));
  std::sort(candidates.begin(), candidates.end());
  return candidates;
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

EvalResult evaluate(const mesh::TriMesh& target, const VertexMap& map, const VertexMap& truth,
                    const VertexMap& symmetry, const EvalOptions& options) {
  check_options(options);
  log::Timer timer;
  const int n = target.num_vertices();
  if (map.size() != truth.size())
    throw InputError("evaluation", "", "the map has " + std::to_string(map.size()) + " entries but the ground truth " +
                                           std::to_string(truth.size()));
  for (size_t m = 0; m < map.size(); ++m)
    if (map[m] < 0 || map[m] >= n)
      throw InputError("map", "entry " + std::to_string(m), "vertex " + std::to_string(map[m]) +
                                                              " is not a vertex of the target (0.." + std::to_string(n - 1) + ")");
  for (size_t m = 0; m < truth.size(); ++m)
    if (truth[m] >= n)
      throw InputError("ground truth", "entry " + std::to_string(m), "vertex " + std::to_string(truth[m]) +
                                                                       " is not a vertex of the target");
  if (!symmetry.empty() && int(symmetry.size()) != n)
    throw InputError("symmetry map", "", "has " + std::to_string(symmetry.size()) + " entries for " +
                                             std::to_string(n) + " target vertices");

  EvalResult r;
  r.sqrt_area = std::sqrt(mesh::surface_area(target));
  r.vertices = sample_vertices(truth, options.num_samples, options.seed);
  for (int g : truth) r.candidates += g >= 0;
  r.sampled = long(r.vertices.size()) < r.candidates;
  if (options.exact_max < 0) throw UsageError("eval.exact_max must be 0 (curve_max) or positive");
  const double bound = (options.exact_max > 0 ? std::min(options.exact_max, options.curve_max) : options.curve_max) * r.sqrt_area;

  std::vector<Pair> pairs(r.vertices.size());
  for (size_t k = 0; k < pairs.size(); ++k) {
    const int m = r.vertices[k];
    pairs[k].from = map[size_t(m)];
    pairs[k].truth = truth[size_t(m)];
    if (!symmetry.empty()) pairs[k].mirror = symmetry[size_t(truth[size_t(m)])];
  }
  heat_distances(target, pairs);
  if (options.method == "heat") {
    for (Pair& p : pairs) {
      p.d_truth = p.from == p.truth ? 0.0 : p.heat_truth;
      p.s_truth = p.from == p.truth ? Source::kSame : Source::kHeat;
      p.d_mirror = p.from == p.mirror ? 0.0 : p.heat_mirror;
      p.s_mirror = p.from == p.mirror ? Source::kSame : Source::kHeat;
    }
  } else {
    exact_distances(target, pairs, bound, bound + options.heat_skip_margin * r.sqrt_area,
                    options.max_piece_vertices);
  }

  const bool with_sym = !symmetry.empty();
  for (size_t k = 0; k < pairs.size(); ++k) {
    const Pair& p = pairs[k];
    r.mapped.push_back(p.from);
    r.truth.push_back(p.truth);
    const double e = p.d_truth / r.sqrt_area;
    r.error.push_back(e);
    r.source.push_back(p.s_truth);
    if (with_sym) {
      r.error_sym.push_back(p.mirror >= 0 ? std::min(e, p.d_mirror / r.sqrt_area) : e);
      r.source_sym.push_back(p.mirror >= 0 ? p.s_mirror : p.s_truth);
    }
  }
  r.curve = cumulative_curve(r.error, options.curve_max, options.curve_points);
  r.summary = summarise(r.error, r.curve);
  if (with_sym) {
    r.curve_sym = cumulative_curve(r.error_sym, options.curve_max, options.curve_points);
    r.summary_sym = summarise(r.error_sym, r.curve_sym);
  }
  r.seconds = timer.seconds();
  return r;
}

}  // namespace rfcorr::eval
