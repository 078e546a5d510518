#pragma once
// The evaluation protocol (paper Sec. 4.1, Eq. 19; Kim, Lipman, Funkhouser 2011): the per-vertex error
// e(m) = d_N(f(m), g(m)) / sqrt(Area(N)) of a map f against the ground truth g, plain and symmetry-aware
// (the smaller of the errors against g(m) and against sym(g(m))), its cumulative curve on [0, 0.25], the mean,
// the fractions within 0.05 and 0.1 and the area under the curve.
//
// Geodesics (docs/geodesics.md): never an n x n matrix. With method "exact", every error up to the curve's end
// is exact (geodesic::BoundedExact: CGAL on the piece of N that can hold the path) and larger ones, which are
// off the curve, come from the heat method; with "heat", all come from the heat method. Distances are solved
// from the truth side (sources g(m) and sym(g(m))), which lets several maps of one test share each solve. Vertices of M are
// evaluated all, or a seeded sample of them; the output states which.
#include <cstdint>
#include <string>
#include <vector>

#include "config/options.hpp"
#include "eval/inputs.hpp"
#include "mesh/mesh.hpp"

namespace rfcorr::eval {

/// The geodesics of an evaluation (eval.method).
enum class DistanceMethod {
  kExact,  ///< exact up to the curve's end (geodesic::BoundedExact), the heat method beyond
  kHeat,   ///< the heat method for every error
};
inline const config::EnumNames<DistanceMethod>& distance_method_names() {
  static const config::EnumNames<DistanceMethod> names = {{"exact", DistanceMethod::kExact}, {"heat", DistanceMethod::kHeat}};
  return names;
}

/// The "eval" config section.
struct EvalOptions {
  DistanceMethod method = DistanceMethod::kExact;
  int num_samples = 1000;
  uint64_t seed = 0;
  double curve_max = 0.25;
  double exact_max = 0;  ///< exact distances up to this error, heat beyond (0: curve_max)
  int curve_points = 251;
  int max_piece_vertices = 10000;
  double heat_skip_margin = 0.03;
  int map_base = 0;
  int truth_base = 1;
  int sym_base = 1;
  std::string label = "";

  void declare(config::OptionSet& s) {
    s.add_enum("method", &method, distance_method_names(), "exact (exact up to curve_max, heat beyond) | heat");
    s.add("num_samples", &num_samples, "vertices of M evaluated (a seeded sample); 0 or >= #V_M: all of them")
        .at_least(0);
    s.add("seed", &seed, "chooses the sample");
    s.add("curve_max", &curve_max, "end of the cumulative curve (normalised error); exact geodesics up to it")
        .above(0);
    s.add("exact_max", &exact_max,
          "exact: exact geodesics for errors up to this (0 = curve_max), the heat method's distance beyond; "
          "0.1 keeps the reported fractions within 0.05 and 0.1 exact at a fraction of the cost on poor maps")
        .at_least(0);
    s.add("curve_points", &curve_points, "points of the curve on [0, curve_max]").at_least(2);
    s.add("max_piece_vertices", &max_piece_vertices,
          "exact: a pair whose piece of N would exceed this many vertices gets the heat distance (counted)")
        .at_least(0);
    // A negative margin would skip exact solves of errors within the curve and report heat distances there.
    s.add("heat_skip_margin", &heat_skip_margin,
          "exact: pairs whose heat distance exceeds curve_max + this margin are not solved exactly, nor the "
          "distance to sym(g(m)) when its heat distance exceeds the one to g(m) by this margin")
        .at_least(0);
    s.add("map_base", &map_base, "index base of a text map (0 or 1)").base();
    s.add("truth_base", &truth_base, "index base of a text ground truth (the datasets use 1)").base();
    s.add("sym_base", &sym_base, "index base of a text symmetry map (the datasets use 1; base - 1 = none)").base();
    s.add("label", &label, "name of the method evaluated, used when curves are combined (default: the map's name)");
  }
};

/// How each error was obtained.
enum class Source : uint8_t {
  kExact = 0,          ///< exact geodesic (CGAL), within curve_max
  kHeatBeyond = 1,     ///< beyond curve_max (proved by the bounded exact solve, or heat above the skip margin)
  kHeatLargePiece = 2, ///< heat, because the exact piece was larger than max_piece_vertices
  kHeat = 3,           ///< method "heat"
  kSame = 4,           ///< f(m) = g(m): zero without any solve
  kMirrorFarther = 5,  ///< sym(g(m)) side only: not solved, the heat distance to it exceeds the one to g(m) by
                       ///< more than heat_skip_margin, so the symmetric error is the plain one
};

/// Summary figures of one set of errors (normalised by sqrt(Area(N))).
struct Summary {
  long count = 0;        ///< errors summarised
  long unreachable = 0;  ///< errors that are +inf (f(m) on another component than g(m)); not in the mean
  double mean = 0;       ///< mean of the finite errors
  double within_005 = 0; ///< fraction <= 0.05
  double within_010 = 0; ///< fraction <= 0.1
  double auc = 0;        ///< area under the cumulative curve on [0, curve_max], divided by curve_max (1 = perfect)
};

/// The cumulative curve: fraction of errors <= x for each x.
struct Curve {
  std::vector<double> x, fraction;
};

/// Everything an evaluation produces.
struct EvalResult {
  std::vector<int> vertices;      ///< evaluated vertex of M per evaluated point (increasing for a per-vertex truth)
  std::vector<int> mapped;        ///< f(m)
  std::vector<int> truth;         ///< g(m)
  std::vector<double> error;      ///< plain error per evaluated vertex
  std::vector<double> error_sym;  ///< symmetry-aware error (empty without a symmetry map)
  std::vector<Source> source;     ///< how the plain error was obtained
  std::vector<Source> source_sym; ///< how the distance to sym(g(m)) was obtained (empty without symmetry)
  double sqrt_area = 0;           ///< sqrt(Area(N)) in the mesh's units
  bool sampled = false;           ///< a sample, not all vertices with ground truth
  long candidates = 0;            ///< evaluation points (vertices of M with ground truth, or common points): the population sampled from
  Curve curve, curve_sym;
  Summary summary, summary_sym;
  double seconds = 0;
};

/// The evaluation points of a per-vertex ground truth: (m, g(m), sym(g(m))) for every m with g(m) >= 0, in
/// increasing m.
/// @param[in] truth  g: M -> N, -1 where unknown
/// @param[in] symmetry  sym: N -> N (-1 = none), or empty (then mirror is empty)
/// @param[in] num_target  #V_N, for the range check
/// @throws InputError for an index outside N
TruthPoints truth_points(const VertexMap& truth, const VertexMap& symmetry, int num_target);

/// Evaluates several maps M -> N at the given evaluation points (all, or a seeded sample of `num_samples`
/// of them drawn as sample_vertices draws vertices); evaluate_many is this on truth_points(truth, symmetry).
/// The result's `vertices` and `truth` are per evaluated point (a vertex of M may appear more than once).
/// @param[in] target  the mesh N
/// @param[in] maps  f_1..f_K: M -> N
/// @param[in] points  the ground truth's points
/// @param[in] options  method, sample, curve
/// @return one result per map, in order
std::vector<EvalResult> evaluate_points(const mesh::TriMesh& target, const std::vector<VertexMap>& maps,
                                        const TruthPoints& points, const EvalOptions& options);

/// Evaluates a map.
/// @param[in] target  the mesh N (distances in its units, normalised by sqrt of its area)
/// @param[in] map  f: M -> N, one vertex of N per vertex of M
/// @param[in] truth  g: M -> N, -1 where unknown (those vertices are not evaluated)
/// @param[in] symmetry  sym: N -> N (-1 = none: the plain error is used there), or empty
/// @param[in] options  method, sample, curve
/// @throws UsageError for bad options; InputError when the lengths do not fit
EvalResult evaluate(const mesh::TriMesh& target, const VertexMap& map, const VertexMap& truth,
                    const VertexMap& symmetry, const EvalOptions& options);

/// Evaluates several maps of one test against the same ground truth at once (e.g. the methods of an
/// experiment): the same vertices are evaluated for every map, and each exact solve starts from g(m) or
/// sym(g(m)) and answers every map's f(m) together, so that the cost is about that of the worst map rather
/// than the sum. Each result is what evaluate() gives for that map alone (exact distances to rounding).
/// @param[in] target  the mesh N
/// @param[in] maps  f_1..f_K: M -> N
/// @param[in] truth  g: M -> N, -1 where unknown
/// @param[in] symmetry  sym: N -> N, or empty
/// @param[in] options  method, sample, curve
/// @return one result per map, in order
std::vector<EvalResult> evaluate_many(const mesh::TriMesh& target, const std::vector<VertexMap>& maps,
                                      const VertexMap& truth, const VertexMap& symmetry, const EvalOptions& options);

/// The largest error whose geodesic distance is solved exactly (method exact): exact_max, or curve_max when
/// exact_max is 0 or beyond it.
double exact_range(const EvalOptions& options);

/// The cumulative curve of `errors` on [0, curve_max] at `points` evenly spaced points (x_0 = 0).
Curve cumulative_curve(const std::vector<double>& errors, double curve_max, int points);

/// Refuses (io::check_output_size) curves above the output size limit: `curves` plain and symmetric curves of
/// `points` points, 3 numbers a point in memory and in the artifact (24 B) and a CSV line (about 40 B).
void check_curves_size(std::size_t curves, int points);

/// Mean, fractions and area under the curve of `errors`.
Summary summarise(const std::vector<double>& errors, const Curve& curve);

/// The vertices evaluated: all candidates (vertices with ground truth) when count is 0 or at least their
/// number, otherwise `count` of them drawn without replacement by a seeded shuffle; increasing.
std::vector<int> sample_vertices(const VertexMap& truth, int count, uint64_t seed);

/// The evaluation points used: all `num_points` when count is 0 or at least that, otherwise `count` indices
/// drawn without replacement by the seeded shuffle of sample_vertices; increasing.
std::vector<int> sample_points(int num_points, int count, uint64_t seed);

}  // namespace rfcorr::eval
