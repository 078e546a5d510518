#include <omp.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <random>

#include "geodesic/exact.hpp"
#include "geodesic/heat.hpp"
#include "spectral/mesh_input.hpp"
#include "geodesic/shapes.hpp"
#include "geodesic/solver.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;
using geodesic::Method;

namespace {

// Corner (0,0) is vertex 0, corner (1,1) is the last vertex of the grid.
const std::vector<Method> kAllMethods = {Method::kExact, Method::kHeat, Method::kHeatCgal, Method::kHeatCgalIdt};

double max_abs(const Eigen::MatrixXd& a) { return a.cwiseAbs().maxCoeff(); }

}  // namespace

TEST_CASE("exact geodesics on the unit square are Euclidean distances", "[geodesic]") {
  auto square = test::grid_square(16);
  geodesic::ExactSolver exact(square);
  const int last = square.num_vertices() - 1;
  Eigen::MatrixXd d = exact.distances({0, last, 8});
  CHECK(d(last, 0) == Approx(std::sqrt(2.0)).epsilon(1e-9));
  CHECK(d(0, 1) == Approx(std::sqrt(2.0)).epsilon(1e-9));
  // A flat convex domain: every geodesic is the straight segment.
  for (int v = 0; v < square.num_vertices(); ++v) {
    CHECK(d(v, 0) == Approx(square.V.row(v).norm()).margin(1e-9));
    CHECK(d(v, 2) == Approx((square.V.row(v) - square.V.row(8)).norm()).margin(1e-9));
  }
}

TEST_CASE("every method finds the unit square's diagonal", "[geodesic]") {
  // The heat method's error on the diagonal shrinks with the edge length; at 32 x 32 cells it is below 2%
  // (Crane et al. report first-order convergence for t = h^2).
  auto square = test::grid_square(32);
  const int last = square.num_vertices() - 1;
  for (Method m : kAllMethods) {
    INFO(geodesic::method_name(m));
    auto solver = geodesic::make_solver(square, m);
    double diagonal = solver->distance(0)[last];
    CHECK(diagonal == Approx(std::sqrt(2.0)).epsilon(m == Method::kExact ? 1e-9 : 0.02));
  }
}

TEST_CASE("our heat method agrees with CGAL's on the same mesh", "[geodesic]") {
  // Same discretisation (cotangent Laplacian, lumped mass, t = h^2, Neumann boundary), so the two must agree
  // to solver precision up to CGAL's 1e-8 regularisation of the Laplacian and its edge-length average.
  auto sphere = test::icosphere(3);
  std::vector<int> sources = {0, 17, 300};
  Eigen::MatrixXd ours = geodesic::distance_maps(sphere, sources, Method::kHeat);
  Eigen::MatrixXd cgal = geodesic::distance_maps(sphere, sources, Method::kHeatCgal);
  CHECK(max_abs(ours - cgal) < 1e-3 * M_PI);
}

TEST_CASE("geodesics on the sphere approach great-circle distances", "[geodesic]") {
  auto sphere = test::icosphere(4);  // 2,562 vertices, edges ~0.06
  std::vector<int> sources = {0, 5, 1000};
  for (Method m : {Method::kExact, Method::kHeat}) {
    INFO(geodesic::method_name(m));
    Eigen::MatrixXd d = geodesic::distance_maps(sphere, sources, m);
    double worst = 0;
    for (size_t s = 0; s < sources.size(); ++s)
      for (int v = 0; v < sphere.num_vertices(); ++v) {
        double cosine = std::clamp(sphere.V.row(v).dot(sphere.V.row(sources[s])), -1.0, 1.0);
        worst = std::max(worst, std::abs(d(v, Eigen::Index(s)) - std::acos(cosine)));
      }
    // Exact on the inscribed polyhedron: shorter than the great circle by at most the chordal deficit
    // (~0.3% here); the heat method adds its smoothing error near the antipode.
    CHECK(worst < (m == Method::kExact ? 0.01 : 0.05) * M_PI);
  }
}

TEST_CASE("distances are symmetric and satisfy the triangle inequality", "[geodesic]") {
  auto sphere = test::icosphere(3);
  std::mt19937 rng(7);
  std::vector<int> samples(12);
  for (auto& s : samples) s = int(rng() % unsigned(sphere.num_vertices()));
  for (Method m : {Method::kExact, Method::kHeat}) {
    INFO(geodesic::method_name(m));
    auto solver = geodesic::make_solver(sphere, m);
    Eigen::MatrixXd raw = geodesic::pairwise_distances(*solver, samples, false);
    // Exact: symmetric to rounding. Heat: the two directions differ by its discretisation error only.
    CHECK(max_abs(raw - raw.transpose()) < (m == Method::kExact ? 1e-9 : 0.02 * M_PI));
    Eigen::MatrixXd d = geodesic::pairwise_distances(*solver, samples, true);
    const double slack = m == Method::kExact ? 1e-9 : 0.02 * M_PI;
    for (size_t i = 0; i < samples.size(); ++i)
      for (size_t j = 0; j < samples.size(); ++j)
        for (size_t k = 0; k < samples.size(); ++k) CHECK(d(i, k) <= d(i, j) + d(j, k) + slack);
  }
}

TEST_CASE("face orientation does not change any distance", "[geodesic]") {
  auto sphere = test::icosphere(2);
  auto scrambled = test::flip_every_other_face(sphere);
  std::vector<int> sources = {0, 33, 100};
  for (Method m : kAllMethods) {
    INFO(geodesic::method_name(m));
    Eigen::MatrixXd a = geodesic::distance_maps(sphere, sources, m);
    Eigen::MatrixXd b = geodesic::distance_maps(scrambled, sources, m);
    CHECK(max_abs(a - b) < 1e-9);
  }
}

TEST_CASE("vertices on another component are reported unreachable", "[geodesic]") {
  auto square = test::grid_square(4);
  auto two = test::disjoint_union(square, square, Eigen::RowVector3d(5, 0, 0));
  const int n = square.num_vertices();
  for (Method m : kAllMethods) {
    INFO(geodesic::method_name(m));
    Eigen::MatrixXd d = geodesic::distance_maps(two, {0, n}, m);
    for (int v = 0; v < 2 * n; ++v) {
      bool same = (v < n) == true;
      CHECK(std::isinf(d(v, 0)) == !same);
      CHECK(std::isinf(d(v, 1)) == same);
    }
    CHECK(geodesic::count_unreachable(d) == std::vector<long>{n, n});
    CHECK(d(n - 1, 0) == Approx(std::sqrt(2.0)).epsilon(m == Method::kExact ? 1e-9 : 0.1));
  }
}

TEST_CASE("a source outside the mesh is an input error", "[geodesic]") {
  auto square = test::grid_square(2);
  for (Method m : kAllMethods) {
    auto solver = geodesic::make_solver(square, m);
    CHECK_THROWS_AS(solver->distances({0, 9}), InputError);
    CHECK_THROWS_AS(solver->distances({-1}), InputError);
  }
}

TEST_CASE("results do not depend on the number of threads", "[geodesic]") {
  auto sphere = test::icosphere(3);
  std::vector<int> sources;
  for (int s = 0; s < 70; ++s) sources.push_back((s * 37) % sphere.num_vertices());
  for (Method m : {Method::kExact, Method::kHeat}) {
    INFO(geodesic::method_name(m));
    geodesic::HeatOptions heat;
    heat.block_size = 16;
    auto solver = geodesic::make_solver(sphere, m, heat);
    int before = omp_get_max_threads();
    omp_set_num_threads(1);
    Eigen::MatrixXd one = solver->distances(sources);
    omp_set_num_threads(2);
    Eigen::MatrixXd two = solver->distances(sources);
    omp_set_num_threads(before);
    CHECK((one.array() == two.array()).all());
  }
}

TEST_CASE("heat against exact on a TOSCA shape", "[geodesic][data]") {
  // wolf0 (4,344 vertices, holes, obtuse triangles). Measured over 6 farthest-point sources
  // (docs/geodesics.md): mean error 1.1% and max 6.1% of each source's eccentricity with the intrinsic Delaunay
  // triangulation; the tolerance leaves room for other sources: mean <= 2%, max <= 10%. Without intrinsic
  // Delaunay the cotangent Laplacian loses its maximum principle on TOSCA meshes and the error is several times
  // larger (wolf0: 5.8% mean; david0: 14%), which the last check keeps visible.
  RFCORR_REQUIRE_DATA("tosca/wolf0.off");
  auto wolf = spectral::load_mesh(test::data_file("tosca/wolf0.off").string());
  std::vector<int> sources = {0, 1500, 3000};
  Eigen::MatrixXd exact = geodesic::distance_maps(wolf, sources, Method::kExact);
  Eigen::MatrixXd heat = geodesic::distance_maps(wolf, sources, Method::kHeat);
  for (size_t s = 0; s < sources.size(); ++s) {
    double eccentricity = exact.col(Eigen::Index(s)).maxCoeff();
    Eigen::VectorXd error = (heat.col(Eigen::Index(s)) - exact.col(Eigen::Index(s))).cwiseAbs();
    INFO("source " << sources[s] << ": mean " << error.mean() / eccentricity << ", max " << error.maxCoeff() / eccentricity);
    CHECK(error.mean() <= 0.02 * eccentricity);
    CHECK(error.maxCoeff() <= 0.10 * eccentricity);
  }
  geodesic::HeatOptions direct;
  direct.intrinsic_delaunay = false;
  Eigen::MatrixXd raw = geodesic::distance_maps(wolf, sources, Method::kHeat, direct);
  CHECK((raw - exact).cwiseAbs().mean() > 2 * (heat - exact).cwiseAbs().mean());
}

TEST_CASE("distances handed over by blocks are the columns of distances(), each once", "[geodesic]") {
  auto sphere = test::icosphere(3);
  std::vector<int> sources;
  for (int s = 0; s < 70; ++s) sources.push_back((s * 37) % sphere.num_vertices());  // 4 blocks of 16 and one of 6
  for (Method m : {Method::kExact, Method::kHeat}) {
    INFO(geodesic::method_name(m));
    geodesic::HeatOptions heat;
    heat.block_size = 16;
    auto solver = geodesic::make_solver(sphere, m, heat);
    const Eigen::MatrixXd whole = solver->distances(sources);
    Eigen::MatrixXd pieces = Eigen::MatrixXd::Constant(whole.rows(), whole.cols(), -1.0);
    std::vector<int> times(sources.size(), 0);
    std::mutex guard;
    solver->distances_by_block(sources, [&](int first, const Eigen::Ref<const Eigen::MatrixXd>& block) {
      std::lock_guard<std::mutex> lock(guard);
      REQUIRE(block.rows() == whole.rows());
      REQUIRE(first + block.cols() <= whole.cols());
      pieces.middleCols(first, block.cols()) = block;
      for (Eigen::Index c = 0; c < block.cols(); ++c) ++times[size_t(first + c)];
    });
    CHECK(std::all_of(times.begin(), times.end(), [](int t) { return t == 1; }));
    CHECK((pieces.array() == whole.array()).all());
    // pairwise_distances goes through the blocks: the same values as reading the whole matrix.
    const std::vector<int> points(sources.begin(), sources.begin() + 40);
    const Eigen::MatrixXd pairs = geodesic::pairwise_distances(*solver, points, false);
    for (size_t i = 0; i < points.size(); ++i)
      for (size_t j = 0; j < points.size(); ++j)
        if (i != j) CHECK(pairs(Eigen::Index(i), Eigen::Index(j)) == whole(points[j], Eigen::Index(i)));
  }
}
