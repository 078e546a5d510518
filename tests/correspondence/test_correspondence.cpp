#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <random>

#include "correspondence/correspondence.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

// The message of the InputError `f` throws ("" if it throws none).
template <class F>
std::string input_error(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A strip of 2 x n vertices (x = i, y = 0 or 1), triangulated.
mesh::TriMesh strip(int n) {
  mesh::TriMesh m;
  m.V.resize(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    m.V.row(2 * i) << i, 0, 0;
    m.V.row(2 * i + 1) << i, 1, 0;
  }
  m.F.resize(2 * (n - 1), 3);
  for (int i = 0; i + 1 < n; ++i) {
    m.F.row(2 * i) << 2 * i, 2 * i + 2, 2 * i + 1;
    m.F.row(2 * i + 1) << 2 * i + 1, 2 * i + 2, 2 * i + 3;
  }
  return m;
}

}  // namespace

TEST_CASE("common-point files are 1-based, may name a vertex twice and leave vertices uncovered", "[correspondence]") {
  auto dir = test::scratch_dir("corr_read");
  // 5 common points on a shape of 6 vertices: vertex 3 (1-based) twice, vertices 2 and 6 uncovered.
  auto a = write(dir, "a.vts", "1\n3\n# a comment\n\n3\n4\n5\n");
  auto points = correspondence::read_common_points(a.string(), 6, 1);
  CHECK(points == std::vector<int>{0, 2, 2, 3, 4});
  CHECK(correspondence::read_common_points(a.string(), 6, 0) == std::vector<int>{1, 3, 3, 4, 5});
  CHECK(correspondence::read_common_points(a.string(), 6, 1, 5).size() == 5);

  SECTION("an index out of range names the file and its line") {
    auto msg = input_error([&] { correspondence::read_common_points(a.string(), 4, 1); });
    CHECK(msg.find(a.string() + ": line 7") != std::string::npos);
    CHECK(msg.find("vertex 5 is outside 1..4") != std::string::npos);
    auto zero = write(dir, "zero.vts", "1\n0\n");
    msg = input_error([&] { correspondence::read_common_points(zero.string(), 4, 1); });
    CHECK(msg.find("zero.vts: line 2: vertex 0 is outside 1..4") != std::string::npos);
  }
  SECTION("a wrong line count, two numbers on a line, an empty file") {
    auto msg = input_error([&] { correspondence::read_common_points(a.string(), 6, 1, 6); });
    CHECK(msg.find("has 5 common points where 6 are expected") != std::string::npos);
    auto two = write(dir, "two.vts", "1\n2 3\n");
    msg = input_error([&] { correspondence::read_common_points(two.string(), 6, 1); });
    CHECK(msg.find("two.vts: line 2: has 2 numbers") != std::string::npos);
    auto empty = write(dir, "empty.vts", "# nothing\n");
    CHECK(input_error([&] { correspondence::read_common_points(empty.string(), 6, 1); }).find("holds no common points") !=
          std::string::npos);
    auto text = write(dir, "text.vts", "1\nx\n");
    CHECK(input_error([&] { correspondence::read_common_points(text.string(), 6, 1); }).find("text.vts: line 2") !=
          std::string::npos);
  }
  SECTION("a missing file is an I/O error") {
    CHECK_THROWS_AS(correspondence::read_common_points((dir / "absent.vts").string(), 6, 1), IoError);
  }
}

TEST_CASE("two shapes' common points pair line by line, and differing counts name both files", "[correspondence]") {
  auto dir = test::scratch_dir("corr_pair");
  auto a = correspondence::read_common_points(write(dir, "a.vts", "1\n3\n3\n").string(), 3, 1);
  auto b = correspondence::read_common_points(write(dir, "b.vts", "2\n1\n4\n").string(), 4, 1);
  auto s = correspondence::read_common_points(write(dir, "b.sym.vts", "3\n4\n1\n").string(), 4, 1);
  auto pairs = correspondence::pair_common_points(a, b, s, "a.vts", "b.vts", "b.sym.vts");
  CHECK(pairs.source == std::vector<int>{0, 2, 2});
  CHECK(pairs.target == std::vector<int>{1, 0, 3});
  CHECK(pairs.mirror == std::vector<int>{2, 3, 0});
  auto msg = input_error([&] { correspondence::pair_common_points(a, {0, 1}, {}, "a.vts", "b.vts"); });
  CHECK(msg.find("a.vts: has 3 common points but b.vts has 2") != std::string::npos);
  msg = input_error([&] { correspondence::pair_common_points(a, b, {0}, "a.vts", "b.vts", "b.sym.vts"); });
  CHECK(msg.find("b.sym.vts: has 1 mirrored common points but b.vts has 3") != std::string::npos);
}

TEST_CASE("a partial shape's common points: absent where its file declares it, and left out of the pairs", "[correspondence]") {
  auto dir = test::scratch_dir("corr_absent");
  // 4 common points; the part lacks points 2 and 4 (its file declares 0 = absent); the whole has them all.
  auto part = write(dir, "part.vts", "# absent = 0\n3\n0\n1\n0\n");
  auto whole = write(dir, "whole.vts", "1\n2\n3\n4\n");
  const auto a = correspondence::read_common_points(part.string(), 3, 1);
  CHECK(a == std::vector<int>{2, -1, 0, -1});
  const auto b = correspondence::read_common_points(whole.string(), 4, 1, long(a.size()));
  const auto mirror = std::vector<int>{3, 2, -1, 0};
  auto pairs = correspondence::pair_common_points(a, b, mirror, "part.vts", "whole.vts", "whole.sym.vts");
  CHECK(pairs.source == std::vector<int>{2, 0});
  CHECK(pairs.target == std::vector<int>{0, 2});
  CHECK(pairs.mirror == std::vector<int>{3, -1});
  CHECK(pairs.where == std::vector<std::string>{"common point 1", "common point 3"});
  // Absent on the target side too, and a part sharing nothing with the other shape.
  pairs = correspondence::pair_common_points(b, a, {}, "whole.vts", "part.vts");
  CHECK(pairs.source == std::vector<int>{0, 2});
  CHECK(input_error([&] { correspondence::pair_common_points({-1, 0}, {1, -1}, {}, "p.vts", "q.vts"); })
            .find("p.vts: shares no common point with q.vts") != std::string::npos);
  // Without the declaration 0 stays out of range in a 1-based file (a 0-based file read as 1-based is caught);
  // a declaration that does not fit the base is refused.
  auto undeclared = write(dir, "undeclared.vts", "3\n0\n");
  CHECK(input_error([&] { correspondence::read_common_points(undeclared.string(), 3, 1); }).find("line 2: vertex 0 is outside") !=
        std::string::npos);
  CHECK(input_error([&] { correspondence::read_common_points(part.string(), 3, 0); })
            .find("declares '# absent = 0', but read with base 0 an absent point is marked '# absent = -1'") != std::string::npos);
  auto zero_based = write(dir, "zero_based.vts", "# absent = -1\n2\n-1\n");
  CHECK(correspondence::read_common_points(zero_based.string(), 3, 0) == std::vector<int>{2, -1});
}

TEST_CASE("vertex-pair files: 'a b' per line, a may repeat, bad lines named", "[correspondence]") {
  auto dir = test::scratch_dir("corr_pairs");
  auto f = write(dir, "ab.txt", "1 2\n1 3\n4 1\n");
  auto pairs = correspondence::read_vertex_pairs(f.string(), 4, 3, 1);
  CHECK(pairs.source == std::vector<int>{0, 0, 3});
  CHECK(pairs.target == std::vector<int>{1, 2, 0});
  CHECK(pairs.mirror.empty());
  CHECK(input_error([&] { correspondence::read_vertex_pairs(f.string(), 3, 3, 1); }).find("ab.txt: line 3: source vertex 4 is outside 1..3") !=
        std::string::npos);
  CHECK(input_error([&] { correspondence::read_vertex_pairs(f.string(), 4, 2, 1); }).find("ab.txt: line 2: target vertex 3 is outside 1..2") !=
        std::string::npos);
  auto bad = write(dir, "bad.txt", "1 2\n3\n");
  CHECK(input_error([&] { correspondence::read_vertex_pairs(bad.string(), 4, 3, 1); }).find("bad.txt: line 2: has 1 numbers") !=
        std::string::npos);
}

TEST_CASE("labels from pairs: the first pair of a vertex wins, and uncovered vertices take the nearest named one's", "[correspondence]") {
  correspondence::PointPairs pairs;
  pairs.source = {0, 4, 4, 9};
  pairs.target = {7, 5, 6, 2};
  auto labels = correspondence::labels_from_pairs(pairs, 10);
  CHECK(labels == std::vector<int>{7, -1, -1, -1, 5, -1, -1, -1, -1, 2});

  // On a strip (vertex 2i at (i, 0), 2i+1 at (i, 1)) the filled label is the nearest named vertex's.
  const mesh::TriMesh m = strip(5);
  auto filled = labels;
  CHECK(correspondence::fill_from_nearest(m, filled) == 7);
  // The brute force: all-pairs shortest edge paths (Floyd-Warshall), then the nearest of the named vertices.
  const int n = m.num_vertices();
  std::vector<std::vector<double>> d(size_t(n), std::vector<double>(size_t(n), 1e18));
  for (int i = 0; i < n; ++i) d[size_t(i)][size_t(i)] = 0;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int e = 0; e < 3; ++e) {
      int i = m.F(f, e), j = m.F(f, (e + 1) % 3);
      double w = (m.V.row(i) - m.V.row(j)).norm();
      d[size_t(i)][size_t(j)] = d[size_t(j)][size_t(i)] = std::min(d[size_t(i)][size_t(j)], w);
    }
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) d[size_t(i)][size_t(j)] = std::min(d[size_t(i)][size_t(j)], d[size_t(i)][size_t(k)] + d[size_t(k)][size_t(j)]);
  for (int v = 0; v < n; ++v) {
    int best = -1;
    for (int u : {0, 4, 9})
      if (best < 0 || d[size_t(v)][size_t(u)] < d[size_t(v)][size_t(best)] - 1e-12) best = u;
    INFO("vertex " << v);
    CHECK(filled[size_t(v)] == labels[size_t(best)]);
  }

  SECTION("a component without named vertices stays unlabelled") {
    mesh::TriMesh two = strip(2);
    mesh::TriMesh both;
    both.V.resize(8, 3);
    both.V << two.V, (two.V.array() + 10).matrix();
    both.F.resize(4, 3);
    both.F << two.F, (two.F.array() + 4).matrix();
    std::vector<int> l = {3, -1, -1, -1, -1, -1, -1, -1};
    CHECK(correspondence::fill_from_nearest(both, l) == 3);
    CHECK(l == std::vector<int>{3, 3, 3, 3, -1, -1, -1, -1});
  }
}

TEST_CASE("labels of a point cloud: an unnamed point takes the label of the nearest named point", "[correspondence]") {
  // 200 seeded points in the unit square, 12 of them named: with straight paths through the dense neighbour
  // graph the nearest along it is, up to the graph's detours, the Euclidean nearest; brute force decides.
  mesh::TriMesh cloud;
  cloud.V.resize(200, 3);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 200; ++i) cloud.V.row(i) << u(rng), u(rng), 0;
  std::vector<int> labels(200, -1);
  for (int k = 0; k < 12; ++k) labels[size_t(17 * k)] = 100 + k;
  auto filled = labels;
  CHECK(correspondence::fill_from_nearest(cloud, filled) == 188);
  int agree = 0;
  for (int v = 0; v < 200; ++v) {
    int best = -1;
    for (int k = 0; k < 12; ++k)
      if (best < 0 || (cloud.V.row(v) - cloud.V.row(17 * k)).norm() < (cloud.V.row(v) - cloud.V.row(best)).norm()) best = 17 * k;
    agree += filled[size_t(v)] == labels[size_t(best)];
  }
  CHECK(agree >= 190);
}

TEST_CASE("composition through a reference inverts B -> R where it is onto and takes the nearest image elsewhere", "[correspondence]") {
  // R: 6 points on a line at x = 0..5. f_B hits 0, 2, 3, 5 (vertex 1 and 4 of R are not images); vertices 3
  // and 4 of B share the image 3 (the smaller wins).
  mesh::Vertices R(6, 3);
  for (int i = 0; i < 6; ++i) R.row(i) << i, 0, 0;
  const std::vector<int> b_to_r = {5, 0, 2, 3, 3};
  const std::vector<int> a_to_r = {0, 2, 3, 5, 1, 4};
  const auto ab = correspondence::compose_through(a_to_r, b_to_r, R);
  // Brute force: the smallest y of B whose image is nearest to f_A(x) (ties between images: the lower image,
  // as the kd-tree's ties go to the smaller target index, and images are listed in increasing R index).
  for (size_t x = 0; x < a_to_r.size(); ++x) {
    int best = -1;
    double d = 1e9;
    for (int r = 0; r < 6; ++r)
      for (size_t y = 0; y < b_to_r.size(); ++y)
        if (b_to_r[y] == r && std::abs(r - a_to_r[x]) < d - 1e-12) d = std::abs(r - a_to_r[x]), best = int(y);
    INFO("x = " << x);
    CHECK(ab[x] == best);
  }
  CHECK(ab == std::vector<int>{1, 2, 3, 0, 1, 3});
  CHECK_THROWS_AS(correspondence::compose_through({6}, b_to_r, R), InputError);
}
