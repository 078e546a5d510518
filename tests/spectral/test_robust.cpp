// The robust Laplacian (tufted cover, mollification, intrinsic Delaunay; welding) and the point-cloud
// Laplacian against closed forms, the cotangent Laplacian where they must agree, and a mesh's cleaned version.
#include <catch2/catch.hpp>

#include <Eigen/SVD>
#include <cmath>

#include "mesh/geometry.hpp"
#include "spectral/robust.hpp"
#include "spectral/spectrum.hpp"
#include "spectral_test_util.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;

namespace {

spectral::SpectrumOptions robust_options(int k) {
  spectral::SpectrumOptions o;
  o.num_eigenpairs = k;
  o.laplacian = spectral::LaplacianType::kRobust;
  return o;
}

double max_abs(const spectral::SparseMatrix& m) { return Eigen::MatrixXd(m).cwiseAbs().maxCoeff(); }

/// The closed form of the unit-area sphere: 4 pi l(l+1), multiplicity 2l + 1, for the first `count` pairs.
Eigen::VectorXd sphere_eigenvalues(int count) {
  Eigen::VectorXd out(count);
  for (int i = 0, l = 0; i < count; ++l)
    for (int m = 0; m < 2 * l + 1 && i < count; ++m) out(i++) = 4 * M_PI * l * (l + 1);
  return out;
}

}  // namespace

TEST_CASE("robust Laplacian: the cotangent Laplacian on a clean intrinsic Delaunay mesh", "[spectral][robust]") {
  // The icosphere's triangles are nearly equilateral: Delaunay as it is, no flip, no mollification; both
  // sheets of the cover then carry the mesh's own cotangents, halved back.
  const mesh::TriMesh sphere = test::icosphere(2);
  const spectral::RobustOperators a = spectral::robust_laplacian(sphere, {});
  CHECK(a.flips == 0);
  CHECK(a.mollify_epsilon == 0);
  CHECK(a.welding.num_merged() == 0);
  const spectral::SparseMatrix W = spectral::cotangent_stiffness(sphere);
  CHECK(max_abs(a.W - W) <= 1e-12 * max_abs(W));
  CHECK((a.mass - spectral::lumped_mass(sphere)).cwiseAbs().maxCoeff() <= 1e-15);
  // Orientation does not matter to the cover: every other face reversed gives the same operators.
  mesh::TriMesh scrambled = sphere;
  for (int f = 0; f < scrambled.num_faces(); f += 2) std::swap(scrambled.F(f, 1), scrambled.F(f, 2));
  const spectral::RobustOperators b = spectral::robust_laplacian(scrambled, {});
  CHECK(max_abs(a.W - b.W) <= 1e-12 * max_abs(a.W));
}

TEST_CASE("robust Laplacian: a regular grid gives the cotangent Laplacian exactly", "[spectral][robust]") {
  mesh::TriMesh grid = test::jittered_grid(8, 1);
  for (int v = 0; v < grid.num_vertices(); ++v) grid.V.row(v) << (v % 9) / 8.0, (v / 9) / 8.0, 0;
  const spectral::RobustOperators op = spectral::robust_laplacian(grid, {});
  CHECK(op.flips == 0);
  CHECK(op.cover.boundary_edges == 32);
  const spectral::SparseMatrix W = spectral::cotangent_stiffness(grid);
  CHECK(max_abs(op.W - W) <= 1e-12 * max_abs(W));
  CHECK((op.mass - spectral::lumped_mass(grid)).cwiseAbs().maxCoeff() <= 1e-15);
}

TEST_CASE("robust Laplacian: a jittered flat grid against the Neumann eigenvalues of the square",
          "[spectral][robust]") {
  // The unit square's Neumann eigenvalues pi^2 (a^2 + b^2): 0, pi^2 (x2), 2 pi^2, 4 pi^2 (x2), 5 pi^2 (x2).
  const mesh::TriMesh grid = test::jittered_grid(24, 7);
  const spectral::RobustOperators op = spectral::robust_laplacian(grid, {});
  CHECK(op.flips > 0);  // the jitter makes some edges non-Delaunay
  const auto dense = test::dense_eigenpairs(op.W, op.mass);
  const double pi2 = M_PI * M_PI;
  const double expected[] = {0, pi2, pi2, 2 * pi2, 4 * pi2, 4 * pi2, 5 * pi2, 5 * pi2};
  CHECK(std::abs(dense.eigenvalues()(0)) < 1e-8);
  // Linear elements on a mesh of spacing h = 1/24 are O(h^2 lambda) off in relative terms: 1.7% at 5 pi^2.
  for (int i = 1; i < 8; ++i) CHECK(dense.eigenvalues()(i) == Approx(expected[i]).epsilon(0.02));
  // Every weight of the intrinsic Delaunay Laplacian is non-negative (the maximum principle).
  for (int c = 0; c < op.W.outerSize(); ++c)
    for (spectral::SparseMatrix::InnerIterator it(op.W, c); it; ++it)
      if (it.row() != it.col()) CHECK(it.value() <= 1e-12);
}

TEST_CASE("robust Laplacian: a sphere mesh against 4 pi l(l+1)", "[spectral][robust]") {
  // Every eigenpair by the dense solver: the icosphere's symmetry makes exact multiplicities, which a Lanczos
  // run need not resolve. At unit area (the operators scaled by the total mass).
  const spectral::RobustOperators op = spectral::robust_laplacian(test::icosphere(3), {});
  const Eigen::VectorXd values = test::dense_eigenpairs(op.W, op.mass).eigenvalues() * op.mass.sum();
  const Eigen::VectorXd expected = sphere_eigenvalues(16);
  CHECK(std::abs(values(0)) < 1e-8);
  // 642 vertices, edges of 0.1 on the unit sphere: linear elements are 2.2% low at l = 3 here (the icosphere's
  // own discretisation error, which the robust Laplacian equals: the test above); 3% up to l = 3.
  for (int i = 1; i < 16; ++i) CHECK(values(i) == Approx(expected(i)).epsilon(0.03));
  CHECK(values(16) > 1.5 * expected(15));  // l = 4 starts after 16 pairs
}

TEST_CASE("robust Laplacian: a mesh with zero-area faces and duplicate vertices has its cleaned version's spectrum",
          "[spectral][robust]") {
  const mesh::TriMesh clean = test::perturbed(test::icosphere(3), 0.05, 4);
  const mesh::TriMesh broken = test::damaged(clean, 7, 25);
  REQUIRE(broken.num_vertices() > clean.num_vertices() + 100);
  // The cotangent Laplacian refuses it, naming the option that accepts it.
  spectral::SpectrumOptions cotangent;
  cotangent.laplacian = spectral::LaplacianType::kCotangent;
  CHECK_THROWS_WITH(spectral::compute_spectrum(broken, cotangent, "broken.off"),
                    Catch::Contains("broken.off") && Catch::Contains("spectrum.laplacian = robust"));
  // auto (the default) takes the robust Laplacian for it, and the cotangent one for the clean mesh.
  CHECK(spectral::resolve_laplacian(broken, spectral::SpectrumOptions{}, "broken.off") == spectral::LaplacianType::kRobust);
  CHECK(spectral::resolve_laplacian(clean, spectral::SpectrumOptions{}, "clean.off") == spectral::LaplacianType::kCotangent);
  CHECK(spectral::resolve_laplacian(test::damaged(clean, 7, 25, false), spectral::SpectrumOptions{}, "cracked.off") ==
        spectral::LaplacianType::kRobust);
  CHECK(spectral::resolve_laplacian(broken, cotangent, "broken.off") == spectral::LaplacianType::kCotangent);
  const int k = 16;
  const spectral::Spectrum a = spectral::compute_spectrum(clean, robust_options(k), "clean.off");
  const spectral::Spectrum b = spectral::compute_spectrum(broken, robust_options(k), "broken.off");
  REQUIRE(b.num_vertices() == broken.num_vertices());
  CHECK(b.num_components == 1);  // welding closed the cracks
  // Welding restores the clean surface exactly; what remains is the mollification (every length + 1e-5 of the
  // mean edge: measured 6e-7 relative on the eigenvalues without the midpoints) and the collinear faces,
  // whose midpoints the flips fold into their neighbours' triangles as extra vertices (each splits a triangle
  // of one sheet: measured up to 5e-4 relative over these 16 eigenvalues).
  for (int i = 1; i < k; ++i) CHECK(b.eigenvalues(i) == Approx(a.eigenvalues(i)).epsilon(1e-3));
  const spectral::Spectrum c =
      spectral::compute_spectrum(test::damaged(clean, 7, 25, false), robust_options(k), "cracked.off");
  for (int i = 1; i < k; ++i) CHECK(c.eigenvalues(i) == Approx(a.eigenvalues(i)).epsilon(1e-5));
  // Phi^T A Phi = I on the input's vertices, copies included.
  const Eigen::MatrixXd gram = b.eigenvectors.transpose() * b.mass.asDiagonal() * b.eigenvectors;
  CHECK((gram - Eigen::MatrixXd::Identity(k, k)).cwiseAbs().maxCoeff() < 1e-5);
  // Every copy has the values of the vertex it duplicates.
  for (int v = clean.num_vertices(); v < broken.num_vertices(); ++v) {
    int original = -1;
    for (int u = 0; u < clean.num_vertices() && original < 0; ++u)
      if (broken.V.row(v) == clean.V.row(u)) original = u;
    if (original >= 0) CHECK((b.eigenvectors.row(v) - b.eigenvectors.row(original)).cwiseAbs().maxCoeff() == 0);
  }
  // The eigenvector subspaces of l <= 2 (9 pairs; a clear gap to l = 3) agree: every principal angle's cosine
  // (singular value of Phi_a^T A Phi_b on the clean vertices) is at least 0.999.
  const int n = clean.num_vertices(), block = 9;
  const Eigen::MatrixXd cross = a.eigenvectors.leftCols(block).transpose() * a.mass.asDiagonal() *
                                b.eigenvectors.topRows(n).leftCols(block);
  const Eigen::VectorXd cosines = Eigen::JacobiSVD<Eigen::MatrixXd>(cross).singularValues();
  CHECK(cosines.minCoeff() > 0.999);
  // And pair by pair where the perturbed sphere separates them: |phi_a^T A phi_b| close to 1.
  for (int i = 1; i < block; ++i) CHECK(std::abs(cross(i, i)) > 0.99);
}

TEST_CASE("robust Laplacian: non-manifold edges and vertices and faces naming a vertex twice are accepted",
          "[spectral][robust]") {
  // Three sheets on one edge, a bowtie vertex, and a face (0, 0, 1): the cover is closed and the operator a
  // Laplacian (symmetric, W 1 = 0, non-negative off the diagonal after the flips, positive mass).
  mesh::TriMesh m;
  m.V.resize(7, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1, 1.5, 0.5, 0.2, 1.5, -0.5, 0.1;
  m.F.resize(6, 3);
  m.F << 0, 1, 2, 1, 0, 3, 0, 1, 4, 1, 5, 6, 0, 0, 1, 2, 1, 5;
  const spectral::RobustOperators op = spectral::robust_laplacian(m, {});
  CHECK(op.cover.nonmanifold_edges == 1);
  CHECK(op.mollify_epsilon > 0);  // the face naming a vertex twice has no area
  const Eigen::MatrixXd W(op.W);
  CHECK((W - W.transpose()).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((W * Eigen::VectorXd::Ones(7)).cwiseAbs().maxCoeff() < 1e-10 * W.cwiseAbs().maxCoeff());
  CHECK(W.allFinite());
  CHECK((op.mass.array() > 0).all());
  CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(W).eigenvalues().minCoeff() > -1e-10);
}

TEST_CASE("point-cloud Laplacian: a sampled sphere against 4 pi l(l+1) with multiplicities 2l + 1",
          "[spectral][robust][point-cloud]") {
  // 4,000 Fibonacci points, h^2 = 4 pi / 4000 the area per point on the unit sphere. The discretisation error of
  // lambda_l is first order in that area: measured c h^2 l(l+1) relative with c = 0.11-0.12 at 1,500 and 4,000
  // points (l <= 3; halving h^2 halves it). The tolerance is 0.3 h^2 l(l+1): 0.19% for l = 1, 1.1% for l = 3.
  const int k = 16;
  const mesh::TriMesh cloud = test::fibonacci_sphere(4000);
  for (bool with_normals : {true, false}) {
    INFO((with_normals ? "normals from the file" : "PCA normals"));
    mesh::TriMesh input = cloud;
    if (!with_normals) input.N.resize(0, 3);
    spectral::SpectrumOptions o;
    o.num_eigenpairs = k;
    const spectral::Spectrum s = spectral::compute_spectrum(input, o, "cloud.ply");
    CHECK(s.point_cloud());
    CHECK(s.num_components == 1);
    CHECK(std::abs(s.eigenvalues(0)) < 1e-8);
    const Eigen::VectorXd expected = sphere_eigenvalues(k);
    const double h2 = 4 * M_PI / cloud.num_vertices();
    for (int i = 1; i < k; ++i) {
      const double l = std::floor(std::sqrt(double(i)));
      CHECK(s.eigenvalues(i) == Approx(expected(i)).epsilon(0.3 * h2 * l * (l + 1)));
    }
    // The multiplicities: the gaps between l-blocks are large, within a block small.
    CHECK(s.eigenvalues(4) / s.eigenvalues(3) > 2.5);
    CHECK(s.eigenvalues(9) / s.eigenvalues(8) > 1.6);
    CHECK(s.eigenvalues(3) / s.eigenvalues(1) < 1.02);
    CHECK(s.eigenvalues(8) / s.eigenvalues(4) < 1.02);
    // The surface the later stages walk: the points and their local triangles, oriented outward.
    REQUIRE(s.mesh.num_faces() > 0);
    CHECK(s.mesh.num_vertices() == 4000);
    double outward = 0;
    for (int f = 0; f < s.mesh.num_faces(); ++f) {
      const Eigen::RowVector3d a = s.mesh.V.row(s.mesh.F(f, 0)), b = s.mesh.V.row(s.mesh.F(f, 1)),
                               c = s.mesh.V.row(s.mesh.F(f, 2));
      outward += ((b - a).cross(c - a)).dot(a + b + c) > 0;
    }
    CHECK(outward / s.mesh.num_faces() > 0.999);
    CHECK(s.mass.sum() == Approx(1).epsilon(1e-12));
  }
}

TEST_CASE("point-cloud Laplacian: duplicate points share their values and split their mass",
          "[spectral][robust][point-cloud]") {
  mesh::TriMesh cloud = test::fibonacci_sphere(800);
  const int n = cloud.num_vertices();
  cloud.V.conservativeResize(n + 3, 3);
  cloud.N.conservativeResize(n + 3, 3);
  for (int j = 0; j < 3; ++j) {
    cloud.V.row(n + j) = cloud.V.row(100 * j);
    cloud.N.row(n + j) = cloud.N.row(100 * j);
  }
  spectral::SpectrumOptions o;
  o.num_eigenpairs = 10;
  const spectral::Spectrum s = spectral::compute_spectrum(cloud, o, "dup.ply");
  for (int j = 0; j < 3; ++j) {
    CHECK((s.eigenvectors.row(n + j) - s.eigenvectors.row(100 * j)).cwiseAbs().maxCoeff() == 0);
    CHECK(s.mass(n + j) == s.mass(100 * j));
  }
  const Eigen::MatrixXd gram = s.eigenvectors.transpose() * s.mass.asDiagonal() * s.eigenvectors;
  CHECK((gram - Eigen::MatrixXd::Identity(10, 10)).cwiseAbs().maxCoeff() < 1e-5);
}

TEST_CASE("spectrum.laplacian parses, and voronoi mass needs the cotangent Laplacian", "[spectral][robust]") {
  spectral::SpectrumOptions o;
  auto set = config::bind("spectrum", &o);
  set.apply_text("laplacian", "robust", "--set");
  CHECK(o.laplacian == spectral::LaplacianType::kRobust);
  CHECK_THROWS_AS(set.apply_text("laplacian", "tufted", "--set"), UsageError);
  set.apply_text("mass", "voronoi", "--set");
  CHECK_THROWS_WITH(set.check_relations("--set"), Catch::Contains("spectrum.laplacian = cotangent"));
  set.apply_text("laplacian", "auto", "--set");
  CHECK_NOTHROW(set.check_relations("--set"));
  // auto with voronoi mass on a mesh that needs the robust Laplacian: refused, naming what to change.
  CHECK_THROWS_WITH(spectral::resolve_laplacian(test::damaged(test::icosphere(2), 7, 5), o, "broken.off"),
                    Catch::Contains("broken.off") && Catch::Contains("spectrum.mass = barycentric"));
}
