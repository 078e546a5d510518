#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "geodesic/bounded.hpp"
#include "geodesic/exact.hpp"
#include "spectral/mesh_input.hpp"
#include "geodesic/shapes.hpp"
#include "mesh/geometry.hpp"
#include "test_support.hpp"

using namespace rfcorr;

namespace {

// Compares bounded queries with full exact distance maps: within the bound they must agree to rounding,
// beyond it they must say so, and a pair the full solve puts within the bound must never be called beyond.
void check_against_exact(const mesh::TriMesh& m, double bound, int sources, int targets_per_source) {
  geodesic::ExactSolver exact(m);
  geodesic::BoundedExact bounded(m);
  std::mt19937 rng(11);
  std::vector<int> src(static_cast<size_t>(sources));
  for (auto& s : src) s = int(rng() % unsigned(m.num_vertices()));
  Eigen::MatrixXd truth = exact.distances(src);
  int within = 0, beyond = 0;
  for (int k = 0; k < sources; ++k) {
    std::vector<int> targets;
    for (int q = 0; q < targets_per_source; ++q) targets.push_back(int(rng() % unsigned(m.num_vertices())));
    auto result = bounded.distances(src[size_t(k)], targets, bound);
    for (size_t q = 0; q < targets.size(); ++q) {
      double d = truth(targets[q], k);
      if (d <= bound * (1 - 1e-9)) {
        REQUIRE(result[q].within);
        CHECK(result[q].distance == Approx(d).epsilon(1e-9).margin(1e-12));
        ++within;
      } else if (d > bound * (1 + 1e-9)) {
        CHECK_FALSE(result[q].within);
        ++beyond;
      }
    }
  }
  CHECK(within > 0);
  CHECK(beyond > 0);
}

}  // namespace

TEST_CASE("bounded exact distances equal full exact ones within the bound", "[geodesic][bounded]") {
  check_against_exact(test::icosphere(3), 1.2, 6, 40);
}

TEST_CASE("bounded exact distances on the unit square are Euclidean", "[geodesic][bounded]") {
  auto square = test::grid_square(20);
  geodesic::BoundedExact bounded(square);
  const int centre = 10 * 21 + 10;
  std::vector<int> targets;
  for (int v = 0; v < square.num_vertices(); v += 7) targets.push_back(v);
  auto result = bounded.distances(centre, targets, 0.4);
  for (size_t q = 0; q < targets.size(); ++q) {
    double d = (square.V.row(targets[q]) - square.V.row(centre)).norm();
    CHECK(result[q].within == (d <= 0.4));
    if (result[q].within) CHECK(result[q].distance == Approx(d).margin(1e-9));
  }
}

TEST_CASE("bounded exact distances on a TOSCA shape with holes", "[geodesic][bounded][data]") {
  // wolf0 is small enough for full exact maps; its bound 0.25 sqrt(area) is the evaluation's.
  RFCORR_REQUIRE_DATA("tosca/wolf0.off");
  auto wolf = spectral::load_mesh(test::data_file("tosca/wolf0.off").string());
  check_against_exact(wolf, 0.25 * std::sqrt(mesh::surface_area(wolf)), 4, 60);
}
