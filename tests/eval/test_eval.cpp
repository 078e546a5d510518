#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <random>

#include "eval/evaluate.hpp"
#include "eval/inputs.hpp"
#include "eval/output.hpp"
#include "spectral/mesh_input.hpp"
#include "geodesic/solver.hpp"
#include "geodesic/shapes.hpp"
#include "symmetry/symmetry.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;

namespace {

eval::VertexMap identity(int n) {
  eval::VertexMap m(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) m[size_t(i)] = i;
  return m;
}

// A map with errors of every size: each vertex goes to a random vertex among the 200 nearest ids.
eval::VertexMap nearby_map(int n, unsigned seed) {
  std::mt19937 rng(seed);
  eval::VertexMap map(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) map[size_t(v)] = std::clamp(v + int(rng() % 400) - 200, 0, n - 1);
  return map;
}

// The mirror symmetry of test::grid_square(k) across x = 0.5: (i, j) -> (k - i, j).
eval::VertexMap mirror_of_grid_square(int k) {
  eval::VertexMap sym(static_cast<size_t>((k + 1) * (k + 1)));
  for (int j = 0; j <= k; ++j)
    for (int i = 0; i <= k; ++i) sym[size_t(j * (k + 1) + i)] = j * (k + 1) + (k - i);
  return sym;
}

eval::EvalOptions all_vertices(const std::string& method) {
  eval::EvalOptions o;
  o.method = config::parse_enum(eval::distance_method_names(), method);
  o.num_samples = 0;
  return o;
}

}  // namespace

TEST_CASE("the identity map has zero error", "[eval]") {
  auto sphere = test::icosphere(2);
  auto id = identity(sphere.num_vertices());
  for (const char* method : {"exact", "heat"}) {
    auto r = eval::evaluate(sphere, id, id, {}, all_vertices(method));
    CHECK(r.vertices.size() == size_t(sphere.num_vertices()));
    CHECK_FALSE(r.sampled);
    for (double e : r.error) CHECK(e == 0.0);
    CHECK(r.summary.mean == 0.0);
    CHECK(r.summary.within_005 == 1.0);
    CHECK(r.summary.auc == Approx(1.0));
    for (double f : r.curve.fraction) CHECK(f == 1.0);
  }
}

TEST_CASE("a map shifted by a known amount has that error", "[eval]") {
  // Unit square (area 1), k x k cells: shifting every vertex of the columns 0..k-s by s cells along x moves
  // it by exactly s / k; geodesics on a flat convex domain are straight. 0.15 sits between grid points of
  // the curve and away from the 0.05 / 0.1 thresholds.
  auto shifted = [](int k, int s, eval::VertexMap& map, eval::VertexMap& truth) {
    auto square = test::grid_square(k);
    map = identity(square.num_vertices());
    truth.assign(size_t(square.num_vertices()), -1);
    for (int j = 0; j <= k; ++j)
      for (int i = 0; i + s <= k; ++i) {
        int v = j * (k + 1) + i;
        truth[size_t(v)] = v;
        map[size_t(v)] = v + s;
      }
    return square;
  };
  eval::VertexMap map, truth;
  auto square = shifted(20, 3, map, truth);
  auto exact = eval::evaluate(square, map, truth, {}, all_vertices("exact"));
  CHECK(exact.vertices.size() == size_t(21 * 18));
  for (size_t q = 0; q < exact.error.size(); ++q) {
    CHECK(exact.error[q] == Approx(0.15).epsilon(1e-9));
    CHECK(exact.source[q] == eval::Source::kExact);
  }
  CHECK(exact.summary.mean == Approx(0.15));
  CHECK(exact.summary.within_005 == 0.0);
  CHECK(exact.summary.within_010 == 0.0);
  // The curve steps from 0 to 1 at 0.15: its area on [0, 0.25] is (0.25 - 0.15) / 0.25 (to one curve step).
  CHECK(exact.summary.auc == Approx(0.4).margin(0.004));
  // The heat method is approximate, worst a few edges from the source and along the boundary (Neumann
  // condition). At 12 edges (60 x 60 cells, shift 0.2) it measures 0.185-0.201 here, -2.6% on the median
  // (docs/geodesics.md): each error within 10%, the mean within 3%.
  auto fine = shifted(60, 12, map, truth);
  auto heat = eval::evaluate(fine, map, truth, {}, all_vertices("heat"));
  for (double e : heat.error) CHECK(e == Approx(0.2).epsilon(0.1));
  CHECK(heat.summary.mean == Approx(0.2).epsilon(0.03));
}

TEST_CASE("a symmetric flip has zero symmetry-aware error", "[eval]") {
  // Unit square mirrored across x = 0.5: the symmetric solution maps (i, j) to (k - i, j).
  const int k = 16;
  auto square = test::grid_square(k);
  const int n = square.num_vertices();
  const eval::VertexMap sym = mirror_of_grid_square(k), flipped = sym;
  auto r = eval::evaluate(square, flipped, identity(n), sym, all_vertices("exact"));
  REQUIRE(r.error_sym.size() == size_t(n));
  double plain_sum = 0;
  for (size_t q = 0; q < r.error.size(); ++q) {
    CHECK(r.error_sym[q] == 0.0);
    // The plain error is the distance to the mirror point, |1 - 2x|: exact up to the curve's end, beyond it
    // only known to be beyond (then the heat method's value).
    int v = r.vertices[q];
    const double mirror = std::abs(1 - 2 * square.V(v, 0));
    if (mirror <= 0.25)
      CHECK(r.error[q] == Approx(mirror).margin(1e-9));
    else
      CHECK(r.error[q] >= 0.25);
    plain_sum += r.error[q];
  }
  CHECK(plain_sum > 0);
  CHECK(r.summary_sym.within_005 == 1.0);
  CHECK(r.summary.within_005 < 0.2);
}

TEST_CASE("the symmetric error is the smaller of both exact distances, also where the mirror is skipped", "[eval]") {
  // Unit square mirrored across x = 0.5 (geodesics are Euclidean); a map with errors of every size, some of
  // its images near the mirror point.
  const int k = 20;
  auto square = test::grid_square(k);
  const int n = square.num_vertices();
  const eval::VertexMap sym = mirror_of_grid_square(k);
  eval::VertexMap map = nearby_map(n, 7);
  for (int v = 0; v < n; v += 3) map[size_t(v)] = sym[size_t(v)];  // a third mapped to (near) the mirror
  auto r = eval::evaluate(square, map, identity(n), sym, all_vertices("exact"));
  int skipped = 0, solved = 0;
  for (size_t q = 0; q < r.vertices.size(); ++q) {
    const int f = r.mapped[q], g = r.truth[q];
    const double plain = (square.V.row(f) - square.V.row(g)).norm();
    const double mirror = (square.V.row(f) - square.V.row(sym[size_t(g)])).norm();
    const double expected = std::min(plain, mirror);
    INFO("vertex " << r.vertices[q] << ": plain " << plain << ", mirror " << mirror);
    if (expected <= 0.25) CHECK(r.error_sym[q] == Approx(expected).margin(1e-9));
    else CHECK(r.error_sym[q] >= 0.25);
    if (r.source_sym[q] == eval::Source::kMirrorFarther) {
      ++skipped;
      CHECK(mirror > plain);  // only a mirror that is farther may be skipped
    } else if (r.source_sym[q] == eval::Source::kExact) {
      ++solved;
    }
  }
  CHECK(skipped > 0);
  CHECK(solved > 0);
}

TEST_CASE("exact evaluation on a TOSCA shape agrees with full exact distance maps", "[eval][data]") {
  RFCORR_REQUIRE_DATA("tosca/wolf0.off");
  auto wolf = spectral::load_mesh(test::data_file("tosca/wolf0.off").string());
  const int n = wolf.num_vertices();
  const eval::VertexMap map = nearby_map(n, 2);
  eval::EvalOptions o;
  o.num_samples = 24;
  auto r = eval::evaluate(wolf, map, identity(n), {}, o);
  CHECK(r.sampled);
  REQUIRE(r.vertices.size() == 24);
  // Reference: full exact maps from every mapped vertex.
  std::vector<int> sources = r.mapped;
  Eigen::MatrixXd d = geodesic::distance_maps(wolf, sources, geodesic::Method::kExact);
  int exact_count = 0;
  for (size_t q = 0; q < r.vertices.size(); ++q) {
    double truth = d(r.truth[q], Eigen::Index(q)) / r.sqrt_area;
    if (r.source[q] == eval::Source::kExact || r.source[q] == eval::Source::kSame) {
      CHECK(r.error[q] == Approx(truth).epsilon(1e-9).margin(1e-12));
      ++exact_count;
    } else {
      CHECK(truth > 0.25 * (1 - 1e-9));  // beyond the curve, as claimed
    }
  }
  CHECK(exact_count > 10);
}

TEST_CASE("exact_max keeps the errors below it exact and puts the others beyond it", "[eval][data]") {
  RFCORR_REQUIRE_DATA("tosca/wolf0.off");
  auto wolf = spectral::load_mesh(test::data_file("tosca/wolf0.off").string());
  const int n = wolf.num_vertices();
  const eval::VertexMap map = nearby_map(n, 3);
  eval::EvalOptions full;
  full.num_samples = 60;
  eval::EvalOptions partial = full;
  partial.exact_max = 0.1;
  auto a = eval::evaluate(wolf, map, identity(n), {}, full);
  auto b = eval::evaluate(wolf, map, identity(n), {}, partial);
  REQUIRE(a.vertices == b.vertices);
  int below = 0, above = 0;
  for (size_t q = 0; q < a.vertices.size(); ++q) {
    if (a.error[q] <= 0.1) {
      CHECK(b.error[q] == Approx(a.error[q]).margin(1e-12));  // the same exact value
      ++below;
    } else {
      CHECK(b.error[q] > 0.1);  // still counted beyond 0.1, also when the heat method says less
      ++above;
    }
  }
  CHECK(below > 5);
  CHECK(above > 5);
  CHECK(a.summary.within_010 == Approx(b.summary.within_010));
}

TEST_CASE("sampling is seeded, without repeats, over the vertices with ground truth", "[eval]") {
  eval::VertexMap truth(1000, -1);
  for (int v = 0; v < 1000; v += 2) truth[size_t(v)] = v;
  auto a = eval::sample_vertices(truth, 100, 7), b = eval::sample_vertices(truth, 100, 7), c = eval::sample_vertices(truth, 100, 8);
  CHECK(a == b);
  CHECK(a != c);
  REQUIRE(a.size() == 100);
  CHECK(std::is_sorted(a.begin(), a.end()));
  CHECK(std::adjacent_find(a.begin(), a.end()) == a.end());
  for (int v : a) CHECK(truth[size_t(v)] >= 0);
  CHECK(eval::sample_vertices(truth, 0, 1).size() == 500);
  CHECK(eval::sample_vertices(truth, 900, 1).size() == 500);
}

TEST_CASE("curve and summary follow their definitions", "[eval]") {
  std::mt19937 rng(3);
  std::exponential_distribution<double> draw(20.0);
  std::vector<double> e(500);
  for (auto& x : e) x = draw(rng);
  e[0] = std::numeric_limits<double>::infinity();
  auto curve = eval::cumulative_curve(e, 0.25, 26);
  auto s = eval::summarise(e, curve);
  for (size_t i = 0; i < curve.x.size(); ++i) {
    long below = 0;
    for (double x : e) below += x <= curve.x[i];
    CHECK(curve.fraction[i] == Approx(double(below) / 500));
  }
  double sum = 0;
  long finite = 0, at005 = 0;
  for (double x : e)
    if (std::isfinite(x)) sum += x, ++finite, at005 += x <= 0.05;
  CHECK(s.unreachable == 1);
  CHECK(s.mean == Approx(sum / double(finite)));
  CHECK(s.within_005 == Approx(double(at005) / 500));
  double area = 0;
  for (size_t i = 1; i < curve.x.size(); ++i) area += 0.01 * 0.5 * (curve.fraction[i] + curve.fraction[i - 1]);
  CHECK(s.auc == Approx(area / 0.25));
}

TEST_CASE("ground truth and symmetry files in the datasets' forms", "[eval]") {
  auto dir = test::scratch_dir("eval_inputs");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  // TOPKIDS kidNN_ref.txt: "this kid, kid00" per line, 1-based, not every vertex listed.
  auto ref = write("ref.txt", "     1      3 \n     3      1 \n");
  CHECK(eval::read_truth(ref, 3, 4, 1) == eval::VertexMap{2, -1, 0});
  CHECK_THROWS_AS(eval::read_truth(write("dup.txt", "1 2\n1 3\n"), 3, 4, 1), InputError);
  CHECK_THROWS_AS(eval::read_truth(write("far.txt", "1 2\n2 9\n"), 3, 4, 1), InputError);
  // One index per line.
  CHECK(eval::read_truth(write("list.txt", "2\n1\n3\n"), 3, 4, 1) == eval::VertexMap{1, 0, 2});
  CHECK_THROWS_AS(eval::read_truth(write("short.txt", "2\n1\n"), 3, 4, 1), InputError);
  CHECK_THROWS_AS(eval::identity_truth(3, 4), InputError);
  // Maps: text, 0-based by default.
  CHECK(eval::read_map(write("map.txt", "3\n0\n1\n"), 4, 0) == eval::VertexMap{3, 0, 1});
  CHECK_THROWS_AS(eval::read_map(write("map4.txt", "4\n"), 4, 0), InputError);
  // Symmetry with 0 = none.
  CHECK(eval::read_symmetry(write("sym.txt", "2\n1\n0\n"), 3, 1) == eval::VertexMap{1, 0, -1});
}

TEST_CASE("evaluations with the same label pool into one curve", "[eval]") {
  eval::StoredEval a{"a", "rf", {0.0, 0.1}, {0.0, 0.0}}, b{"b", "rf", {0.2}, {0.2}}, c{"c", "wks", {0.3}, {}};
  auto curves = eval::combine({a, b, c}, 0.25, 6);
  REQUIRE(curves.size() == 2);
  CHECK(curves[0].label == "rf");
  CHECK(curves[0].evaluations == 2);
  CHECK(curves[0].error.size() == 3);
  CHECK(curves[0].has_sym);
  CHECK(curves[0].summary.within_010 == Approx(2.0 / 3));
  CHECK(curves[0].summary_sym.within_005 == Approx(2.0 / 3));
  CHECK_FALSE(curves[1].has_sym);
  CHECK(curves[1].summary.within_010 == 0.0);
}

TEST_CASE("several maps evaluated together give what each gives alone", "[eval]") {
  // The grid square with its mirror symmetry; maps at different distances from the truth, one mirrored, so
  // that a shared solve from g(m) answers targets near and far, on both sides.
  const int k = 16;
  auto square = test::grid_square(k);
  const int n = square.num_vertices();
  const eval::VertexMap sym = mirror_of_grid_square(k);
  std::vector<eval::VertexMap> maps;
  for (int shift : {0, 1, 3}) {
    eval::VertexMap m(static_cast<size_t>(n));
    for (int j = 0; j <= k; ++j)
      for (int i = 0; i <= k; ++i) m[size_t(j * (k + 1) + i)] = j * (k + 1) + std::min(k, i + shift);
    maps.push_back(m);
  }
  maps.push_back(sym);  // the mirrored solution
  for (const std::string method : {"exact", "heat"}) {
    eval::EvalOptions o = all_vertices(method);
    o.exact_max = 0.15;
    auto together = eval::evaluate_many(square, maps, identity(n), sym, o);
    REQUIRE(together.size() == maps.size());
    for (size_t i = 0; i < maps.size(); ++i) {
      INFO(method << ", map " << i);
      auto alone = eval::evaluate(square, maps[i], identity(n), sym, o);
      REQUIRE(together[i].vertices == alone.vertices);
      CHECK(together[i].mapped == alone.mapped);
      CHECK(together[i].source == alone.source);
      CHECK(together[i].source_sym == alone.source_sym);
      for (size_t q = 0; q < alone.error.size(); ++q) {
        CHECK(together[i].error[q] == Approx(alone.error[q]).margin(1e-12));
        CHECK(together[i].error_sym[q] == Approx(alone.error_sym[q]).margin(1e-12));
      }
      CHECK(together[i].summary.within_010 == alone.summary.within_010);
      CHECK(together[i].summary_sym.within_005 == alone.summary_sym.within_005);
    }
  }
  // The shifted maps' exact errors are their shift (unit square, rows of k + 1 vertices; clamped at the edge).
  auto r = eval::evaluate_many(square, maps, identity(n), sym, all_vertices("exact"));
  for (size_t q = 0; q < r[2].vertices.size(); ++q) {
    const int i = r[2].vertices[q] % (k + 1);
    CHECK(r[2].error[q] == Approx(double(std::min(k, i + 3) - i) / k).margin(1e-9));
    CHECK(r[0].error[q] == 0.0);
  }
}

TEST_CASE("evaluate_many rejects maps that do not fit", "[eval]") {
  auto square = test::grid_square(4);
  const int n = square.num_vertices();
  eval::VertexMap short_map(size_t(n - 1), 0), bad(size_t(n), 0);
  bad[3] = n;  // not a vertex
  CHECK_THROWS_AS(eval::evaluate_many(square, {}, identity(n), {}, all_vertices("exact")), UsageError);
  CHECK_THROWS_AS(eval::evaluate_many(square, {identity(n), short_map}, identity(n), {}, all_vertices("exact")), InputError);
  CHECK_THROWS_WITH(eval::evaluate_many(square, {identity(n), bad}, identity(n), {}, all_vertices("exact")),
                    Catch::Contains("map 2") && Catch::Contains("entry 3"));
}
