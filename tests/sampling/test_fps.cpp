#include <omp.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <limits>
#include <random>

#include "geodesic/exact.hpp"
#include "geodesic/shapes.hpp"
#include "sampling/fps.hpp"
#include "sampling/index_list.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;

namespace {

mesh::TriMesh random_points(int n, unsigned seed) {
  mesh::TriMesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  m.V.resize(n, 3);
  for (int i = 0; i < n; ++i) m.V.row(i) << u(rng), u(rng), 0.3 * u(rng);
  return m;
}

// The definition, computed the slow way: each next sample maximises the distance to the nearest earlier one.
std::vector<int> brute_force_fps(const mesh::TriMesh& m, int count, int first) {
  std::vector<int> s = {first};
  while (int(s.size()) < count) {
    int best = -1;
    double best_d = -1;
    for (int v = 0; v < m.num_vertices(); ++v) {
      double d = std::numeric_limits<double>::infinity();
      for (int p : s) d = std::min(d, (m.V.row(v) - m.V.row(p)).norm());
      if (d > best_d) best_d = d, best = v;
    }
    s.push_back(best);
  }
  return s;
}

}  // namespace

TEST_CASE("Euclidean farthest point sampling follows its definition", "[sampling]") {
  auto m = random_points(800, 5);
  for (uint64_t seed : {0ULL, 1ULL, 99ULL}) {
    auto fps = sampling::farthest_points_euclidean(m, 40, seed);
    CHECK(fps.samples.front() == sampling::first_sample(m.num_vertices(), seed));
    CHECK(fps.samples == brute_force_fps(m, 40, fps.samples.front()));
    CHECK(std::isinf(fps.radius.front()));
    for (size_t k = 1; k < fps.radius.size(); ++k) {
      double nearest = std::numeric_limits<double>::infinity();
      for (size_t j = 0; j < k; ++j) nearest = std::min(nearest, (m.V.row(fps.samples[k]) - m.V.row(fps.samples[j])).norm());
      CHECK(fps.radius[k] == Approx(nearest));
      if (k > 1) CHECK(fps.radius[k] <= fps.radius[k - 1]);
    }
  }
  CHECK(sampling::farthest_points_euclidean(m, 40, 0).samples != sampling::farthest_points_euclidean(m, 40, 1).samples);
}

TEST_CASE("farthest point sampling does not depend on the number of threads", "[sampling]") {
  auto m = random_points(3000, 8);
  int before = omp_get_max_threads();
  omp_set_num_threads(1);
  auto one = sampling::farthest_points_euclidean(m, 50, 3);
  omp_set_num_threads(2);
  auto two = sampling::farthest_points_euclidean(m, 50, 3);
  omp_set_num_threads(before);
  CHECK(one.samples == two.samples);
  CHECK(one.radius == two.radius);
}

TEST_CASE("geodesic farthest point sampling on a flat square equals the Euclidean one", "[sampling]") {
  // On a flat convex domain geodesic and Euclidean distances coincide; exact geodesics reproduce them to
  // rounding, so both orders agree (ties are broken the same way only if they are exact ties, so use a
  // jittered grid without them).
  auto square = test::grid_square(12);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  for (int v = 0; v < square.num_vertices(); ++v) {
    bool border = square.V(v, 0) == 0 || square.V(v, 0) == 1 || square.V(v, 1) == 0 || square.V(v, 1) == 1;
    if (!border) square.V.row(v) += Eigen::RowVector3d(jitter(rng), jitter(rng), 0);
  }
  geodesic::ExactSolver exact(square);
  auto geo = sampling::farthest_points_geodesic(exact, 15, 2);
  auto euc = sampling::farthest_points_euclidean(square, 15, 2);
  CHECK(geo.samples == euc.samples);
}

TEST_CASE("sample counts outside 1..#V are usage errors", "[sampling]") {
  auto m = random_points(10, 1);
  CHECK_THROWS_AS(sampling::farthest_points_euclidean(m, 0, 0), UsageError);
  CHECK_THROWS_AS(sampling::farthest_points_euclidean(m, 11, 0), UsageError);
  CHECK(sampling::farthest_points_euclidean(m, 10, 0).samples.size() == 10);
}

TEST_CASE("index lists read the datasets' text forms", "[sampling]") {
  auto dir = test::scratch_dir("index_list");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  // KIDS sym.txt: one line of 1-based indices written as floats.
  auto kids = write("sym.txt", "   2.0000000e+00   1.0000000e+00   3.0000000e+00\n");
  CHECK(sampling::read_vertex_list(kids, 1, 3) == std::vector<int>{1, 0, 2});
  // TOPKIDS kidNN_sym.txt: one per line, 1-based, 0 = no match.
  auto topkids = write("kid_sym.txt", "     3 \n     0 \n     1 \n");
  CHECK(sampling::read_vertex_list(topkids, 1, 3, true) == std::vector<int>{2, -1, 0});
  CHECK_THROWS_AS(sampling::read_vertex_list(topkids, 1, 3, false), InputError);
  // Errors name the file and the line.
  auto bad = write("bad.txt", "1\n2\nx7\n");
  try {
    sampling::read_vertex_list(bad, 0, 10);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("bad.txt: line 3") != std::string::npos);
  }
  auto range = write("range.txt", "1\n\n# comment\n12\n");
  try {
    sampling::read_vertex_list(range, 0, 10);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("line 4") != std::string::npos);
  }
  CHECK_THROWS_AS(sampling::read_vertex_list(write("frac.txt", "1.5\n"), 0, 10), InputError);
}
