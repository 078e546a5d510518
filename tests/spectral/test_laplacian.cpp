#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

#include "mesh/geometry.hpp"
#include "spectral/laplacian.hpp"
#include "spectral/spectrum.hpp"
#include "spectral_test_util.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;
using rfcorr::spectral::MassType;

namespace {

mesh::TriMesh right_triangle() {
  mesh::TriMesh m;
  m.V.resize(3, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  m.F.resize(1, 3);
  m.F << 0, 1, 2;
  return m;
}

std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST_CASE("cotangent weights of a right triangle by hand", "[spectral]") {
  // Angles: 90 degrees at vertex 0 (cot 0), 45 at vertices 1 and 2 (cot 1). Edge 01 is opposite vertex 2,
  // edge 02 opposite vertex 1, edge 12 opposite vertex 0.
  const Eigen::MatrixXd W(spectral::cotangent_stiffness(right_triangle()));
  Eigen::Matrix3d expected;
  expected << 1, -0.5, -0.5, -0.5, 0.5, 0, -0.5, 0, 0.5;
  CHECK((W - expected).cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE("lumped masses of a right triangle by hand", "[spectral]") {
  const auto bary = spectral::lumped_mass(right_triangle(), MassType::kBarycentric);
  CHECK((bary - Eigen::Vector3d::Constant(0.5 / 3)).cwiseAbs().maxCoeff() < 1e-15);
  // Circumcentre at the hypotenuse midpoint (0.5, 0.5): the right corner's Voronoi cell is the square
  // [0, 0.5]^2, the other two corners get the triangles of area 1/8.
  const auto voronoi = spectral::lumped_mass(right_triangle(), MassType::kVoronoi);
  CHECK((voronoi - Eigen::Vector3d(0.25, 0.125, 0.125)).cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE("mixed Voronoi mass of an obtuse triangle gives half its area to the obtuse corner", "[spectral]") {
  mesh::TriMesh m;
  m.V.resize(3, 3);
  m.V << 0, 0, 0, 1, 0, 0, -1, 0.5, 0;  // obtuse at vertex 0; area 0.25
  m.F.resize(1, 3);
  m.F << 0, 1, 2;
  const auto voronoi = spectral::lumped_mass(m, MassType::kVoronoi);
  CHECK((voronoi - Eigen::Vector3d(0.125, 0.0625, 0.0625)).cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE("W is symmetric, annihilates constants, is positive semi-definite, and its Dirichlet energy is exact "
          "for linear functions", "[spectral]") {
  const mesh::TriMesh m = test::jittered_grid(6, 3);
  const spectral::SparseMatrix W = spectral::cotangent_stiffness(m);
  const Eigen::MatrixXd Wd(W);
  CHECK((Wd - Wd.transpose()).cwiseAbs().maxCoeff() == 0);
  CHECK((Wd * Eigen::VectorXd::Ones(m.num_vertices())).cwiseAbs().maxCoeff() < 1e-12);
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Wd).eigenvalues();
  CHECK(eig.minCoeff() > -1e-12);
  // f = a x + b y is linear on every triangle: f^T W f = integral |grad f|^2 = (a^2 + b^2) x area, exactly.
  const Eigen::VectorXd f = 2 * m.V.col(0) - 3 * m.V.col(1);
  CHECK(f.dot(W * f) == Approx(13 * mesh::surface_area(m)).epsilon(1e-12));
}

TEST_CASE("both lumped masses sum to the surface area", "[spectral]") {
  const mesh::TriMesh m = test::perturbed(test::icosphere(2), 0.1, 5);
  const double area = mesh::surface_area(m);
  CHECK(spectral::lumped_mass(m, MassType::kBarycentric).sum() == Approx(area).epsilon(1e-12));
  CHECK(spectral::lumped_mass(m, MassType::kVoronoi).sum() == Approx(area).epsilon(1e-12));
  CHECK(spectral::lumped_mass(m, MassType::kVoronoi).minCoeff() > 0);
}

TEST_CASE("mass and factorisation names parse, and others are usage errors", "[spectral]") {
  CHECK(config::parse_enum(spectral::mass_type_names(), "voronoi") == MassType::kVoronoi);
  CHECK(spectral::to_string(MassType::kBarycentric) == "barycentric");
  spectral::SpectrumOptions o;
  auto set = config::bind("spectrum", &o);
  CHECK_THROWS_AS(set.apply_text("mass", "cotan", "--set"), UsageError);
  set.apply_text("factorization", "eigen-ldlt", "--set");
  CHECK(o.factorization == spectral::Factorization::kEigenLdlt);
  CHECK_THROWS_WITH(set.apply_text("factorization", "lu", "--set"),
                    Catch::Contains("must be one of cholmod-simplicial | cholmod-supernodal | eigen-ldlt"));
}

TEST_CASE("meshes the Laplacian cannot use are input errors naming the file and element", "[spectral]") {
  mesh::TriMesh m = test::icosphere(1);
  CHECK(spectral::check_spectral_mesh(m, "ok.off") == 1);
  CHECK(spectral::check_spectral_mesh(test::two_copies(m, 3), "two.off") == 2);

  mesh::TriMesh nan = m;
  nan.V(5, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THAT(input_error_of([&] { spectral::check_spectral_mesh(nan, "nan.off"); }),
             Catch::Contains("nan.off") && Catch::Contains("5"));

  mesh::TriMesh repeated = m;
  repeated.F(7, 2) = repeated.F(7, 0);
  CHECK_THAT(input_error_of([&] { spectral::check_spectral_mesh(repeated, "rep.off"); }),
             Catch::Contains("rep.off") && Catch::Contains("face 7") && Catch::Contains("twice"));

  mesh::TriMesh flat = m;  // move vertex F(9,2) onto the midpoint of the edge F(9,0)-F(9,1): zero area
  flat.V.row(flat.F(9, 2)) = (flat.V.row(flat.F(9, 0)) + flat.V.row(flat.F(9, 1))) / 2;
  CHECK_THAT(input_error_of([&] { spectral::check_spectral_mesh(flat, "flat.off"); }),
             Catch::Contains("flat.off") && Catch::Contains("face 9") && Catch::Contains("zero area"));

  mesh::TriMesh unused = m;
  unused.V.conservativeResize(m.num_vertices() + 1, 3);
  unused.V.row(m.num_vertices()) << 2, 2, 2;
  CHECK_THAT(input_error_of([&] { spectral::check_spectral_mesh(unused, "unused.off"); }),
             Catch::Contains("unused.off") && Catch::Contains("vertex " + std::to_string(m.num_vertices())) &&
                 Catch::Contains("in no face"));

  mesh::TriMesh none;
  none.V = m.V;
  none.F.resize(0, 3);
  CHECK_THAT(input_error_of([&] { spectral::check_spectral_mesh(none, "none.off"); }), Catch::Contains("none.off"));
}
