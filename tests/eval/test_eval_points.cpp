// Evaluation at common points: shapes that do not share a mesh (docs/correspondence.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "eval/evaluate.hpp"
#include "eval/inputs.hpp"
#include "eval/output.hpp"
#include "fmap/map_io.hpp"
#include "geodesic/shapes.hpp"
#include "io/artifact.hpp"
#include "io/hdf5.hpp"
#include "mesh/write.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {

// The vertex of test::grid_square(k) at lattice point (i, j).
int at(int k, int i, int j) { return j * (k + 1) + i; }

// The nearest vertex of grid_square(k) to (x, y) (the true map between two remeshings of one square).
int nearest(int k, double x, double y) { return at(k, int(std::lround(x * k)), int(std::lround(y * k))); }

// Two meshings of the unit square, A on a 12 x 12 grid and B on an 18 x 18 one; their common points are the
// points of the 6 x 6 lattice (vertices of both), each listed twice (duplicates), so that most vertices of A
// (those off the coarse lattice) are uncovered. Files are 1-based as FAUST_r's; B's mirror is x -> 1 - x.
struct Toy {
  static constexpr int ka = 12, kb = 18, kc = 6;
  mesh::TriMesh a = test::grid_square(ka), b = test::grid_square(kb);
  std::string a_points, b_points, b_mirror;
  Toy(const fs::path& dir) {
    std::ofstream pa(dir / "a.vts"), pb(dir / "b.vts"), ps(dir / "b.sym.vts");
    for (int j = 0; j <= kc; ++j)
      for (int i = 0; i <= kc; ++i)
        for (int twice = 0; twice < 2; ++twice) {
          pa << at(ka, i * (ka / kc), j * (ka / kc)) + 1 << "\n";
          pb << at(kb, i * (kb / kc), j * (kb / kc)) + 1 << "\n";
          ps << at(kb, (kc - i) * (kb / kc), j * (kb / kc)) + 1 << "\n";
        }
    a_points = (dir / "a.vts").string(), b_points = (dir / "b.vts").string(), b_mirror = (dir / "b.sym.vts").string();
  }
  // The true map A -> B, or its mirror image.
  eval::VertexMap map(bool mirrored) const {
    eval::VertexMap f(size_t(a.num_vertices()));
    for (int v = 0; v < a.num_vertices(); ++v) {
      const double x = a.V(v, 0), y = a.V(v, 1);
      f[size_t(v)] = nearest(kb, mirrored ? 1 - x : x, y);
    }
    return f;
  }
};

eval::EvalOptions all_points() {
  eval::EvalOptions o;
  o.num_samples = 0;
  return o;
}

}  // namespace

TEST_CASE("two meshings of one square: the true map has zero error at the common points, its mirror zero symmetric error",
          "[eval][correspondence]") {
  auto dir = test::scratch_dir("eval_points_toy");
  Toy toy(dir);
  const int n = toy.b.num_vertices();
  auto points = eval::read_common_point_truth(toy.a_points, toy.b_points, toy.b_mirror, toy.a.num_vertices(), n, 1);
  REQUIRE(points.source.size() == 2 * 7 * 7);
  auto results = eval::evaluate_points(toy.b, {toy.map(false), toy.map(true)}, points, all_points());
  const auto& truth = results[0];
  const auto& flipped = results[1];
  // Every line is a point, duplicates included; not sampled.
  REQUIRE(truth.error.size() == points.source.size());
  CHECK_FALSE(truth.sampled);
  CHECK(truth.vertices[0] == truth.vertices[1]);
  for (double e : truth.error) CHECK(e == 0.0);
  for (double e : truth.error_sym) CHECK(e == 0.0);
  CHECK(truth.summary.within_005 == 1.0);
  // The mirrored map: plain error |1 - 2x| (exact up to the curve's end), symmetric error 0.
  for (size_t q = 0; q < flipped.error.size(); ++q) {
    CHECK(flipped.error_sym[q] == Approx(0.0).margin(1e-12));
    const double x = toy.a.V(flipped.vertices[q], 0), expected = std::abs(1 - 2 * x);
    if (expected <= 0.25) CHECK(flipped.error[q] == Approx(expected).margin(1e-9));
    else CHECK(flipped.error[q] > 0.25);
  }
  CHECK(flipped.summary.within_005 < 0.3);
  CHECK(flipped.summary_sym.within_005 == 1.0);

  SECTION("a seeded sample of points is drawn as the vertices are") {
    auto o = all_points();
    o.num_samples = 20;
    o.seed = 3;
    auto sampled = eval::evaluate_points(toy.b, {toy.map(false)}, points, o)[0];
    CHECK(sampled.sampled);
    CHECK(sampled.candidates == long(points.source.size()));
    const auto chosen = eval::sample_points(int(points.source.size()), 20, 3);
    REQUIRE(sampled.vertices.size() == 20);
    for (size_t q = 0; q < 20; ++q) CHECK(sampled.vertices[q] == points.source[size_t(chosen[q])]);
    // The per-vertex sampler is this sampler over the vertices with ground truth.
    eval::VertexMap g(100, -1);
    for (int m = 0; m < 100; m += 3) g[size_t(m)] = m;
    auto by_vertex = eval::sample_vertices(g, 10, 5);
    auto by_point = eval::sample_points(34, 10, 5);
    for (size_t q = 0; q < 10; ++q) CHECK(by_vertex[q] == 3 * by_point[q]);
  }
}

TEST_CASE("rfcorr-eval on common points and on point pairs, and bad correspondence files", "[eval][correspondence][stage]") {
  auto dir = test::scratch_dir("eval_points_stage");
  Toy toy(dir);
  mesh::write_off((dir / "a.off").string(), toy.a);
  mesh::write_off((dir / "b.off").string(), toy.b);
  {
    std::ofstream truth(dir / "true.txt"), flip(dir / "flip.txt");
    for (int v : toy.map(false)) truth << v << "\n";
    for (int v : toy.map(true)) flip << v << "\n";
  }
  const std::string eval = test::q(test::stage("eval")) + " --quiet --set eval.num_samples=0 --target " +
                           test::q(dir / "b.off") + " --map " + test::q(dir / "true.txt") + " " + test::q(dir / "flip.txt");
  auto err = dir / "err.txt";
  REQUIRE(test::run(eval + " --points " + toy.a_points + " " + toy.b_points + " --sym-points " + toy.b_mirror +
                        " --out " + test::q(dir / "t.eval.h5") + " " + test::q(dir / "f.eval.h5"),
                    err) == 0);
  {
    io::ArtifactReader t((dir / "t.eval.h5").string(), "eval"), f((dir / "f.eval.h5").string(), "eval");
    Eigen::VectorXd et = io::read_vector<double>(t.root(), "error"), ef = io::read_vector<double>(f.root(), "error");
    Eigen::VectorXd sf = io::read_vector<double>(f.root(), "error_sym");
    CHECK(et.size() == 98);
    CHECK(et.maxCoeff() == 0.0);
    CHECK(sf.maxCoeff() < 1e-12);
    CHECK(ef.maxCoeff() > 0.25);
  }
  // Two datasets of one artifact, no labels: two curves, named by the file and the dataset.
  {
    io::ArtifactWriter w((dir / "two.map.h5").string(), io::Provenance{"map", "rfcorr-test", nlohmann::json::object(), {}});
    fmap::write_point_map(w.root(), "map", toy.map(false));
    fmap::write_point_map(w.root(), "map_forest", toy.map(true));
    w.commit();
  }
  const std::string two = test::q(test::stage("eval")) + " --quiet --set eval.num_samples=0 --target " +
                          test::q(dir / "b.off") + " --map " + test::q(dir / "two.map.h5") + " " +
                          test::q(dir / "two.map.h5") + " --map-dataset map map_forest --points " + toy.a_points + " " +
                          toy.b_points + " --out " + test::q(dir / "m.eval.h5") + " " + test::q(dir / "mf.eval.h5");
  REQUIRE(test::run(two, err) == 0);
  CHECK(eval::read_eval((dir / "m.eval.h5").string()).label == "two.map");
  CHECK(eval::read_eval((dir / "mf.eval.h5").string()).label == "two.map/map_forest");
  // The same truth as point pairs 'a b' (1-based), one line per common point.
  {
    std::ifstream pa(toy.a_points), pb(toy.b_points);
    std::ofstream pairs(dir / "ab.txt");
    int x, y;
    while (pa >> x && pb >> y) pairs << x << " " << y << "\n";
  }
  REQUIRE(test::run(eval + " --truth-pairs " + test::q(dir / "ab.txt") + " --out " + test::q(dir / "p1.eval.h5") +
                        " " + test::q(dir / "p2.eval.h5"),
                    err) == 0);
  {
    io::ArtifactReader p((dir / "p1.eval.h5").string(), "eval");
    Eigen::VectorXd e = io::read_vector<double>(p.root(), "error");
    CHECK(e.size() == 98);
    CHECK(e.maxCoeff() == 0.0);
  }
  // A point out of range: exit 2, the file and line named, nothing written.
  {
    std::ofstream bad(dir / "bad.vts");
    std::ifstream pb(toy.b_points);
    int y, line = 0;
    while (pb >> y) bad << (++line == 5 ? 100000 : y) << "\n";
  }
  CHECK(test::run(eval + " --points " + toy.a_points + " " + test::q(dir / "bad.vts") + " --out " +
                      test::q(dir / "x1.eval.h5") + " " + test::q(dir / "x2.eval.h5"),
                  err) == 2);
  CHECK(test::slurp(err).find("bad.vts: line 5: vertex 100000 is outside 1..361") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "x1.eval.h5"));
  // A wrong line count.
  std::ofstream(dir / "short.vts") << "1\n2\n";
  CHECK(test::run(eval + " --points " + toy.a_points + " " + test::q(dir / "short.vts") + " --out " +
                      test::q(dir / "x1.eval.h5") + " " + test::q(dir / "x2.eval.h5"),
                  err) == 2);
  CHECK(test::slurp(err).find("short.vts: has 2 common points where 98 are expected") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "x1.eval.h5"));
}
