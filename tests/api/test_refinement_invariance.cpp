// The regularisation measures the surface, not the vertices: one shape at two resolutions (every face split
// in four at its edges' midpoints, which keeps the surface and the original vertices' indices) gives the
// same predicted functional map and the same regularised map at the original vertices.
#include <catch2/catch.hpp>

#include <map>
#include <random>

#include "api/match.hpp"
#include "fmap/functional_map.hpp"
#include "mesh/read.hpp"
#include "spectral/spectrum.hpp"
#include "test_support.hpp"

using namespace rfcorr;

namespace {
// Every face split in four; vertex i of `coarse` is vertex i of the result.
mesh::TriMesh midpoint_subdivision(const mesh::TriMesh& coarse) {
  std::vector<Eigen::RowVector3d> V;
  for (int v = 0; v < coarse.num_vertices(); ++v) V.push_back(coarse.V.row(v));
  std::map<std::pair<int, int>, int> midpoint;
  auto mid = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto [it, fresh] = midpoint.emplace(key, int(V.size()));
    if (fresh) V.push_back(0.5 * (coarse.V.row(a) + coarse.V.row(b)));
    return it->second;
  };
  mesh::TriMesh fine;
  fine.F.resize(4 * coarse.num_faces(), 3);
  for (int f = 0; f < coarse.num_faces(); ++f) {
    const int a = coarse.F(f, 0), b = coarse.F(f, 1), c = coarse.F(f, 2);
    const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    fine.F.row(4 * f) << a, ab, ca;
    fine.F.row(4 * f + 1) << ab, b, bc;
    fine.F.row(4 * f + 2) << ca, bc, c;
    fine.F.row(4 * f + 3) << ab, bc, ca;
  }
  fine.V.resize(Eigen::Index(V.size()), 3);
  for (size_t v = 0; v < V.size(); ++v) fine.V.row(Eigen::Index(v)) = V[v];
  return fine;
}

// A forest-like prediction of `test` onto the labels of `reference` (its vertices): each vertex to the label
// of the reference vertex nearest in space, except a seeded 20% of them, sent to a random label.
match::Prediction noisy_prediction(const mesh::TriMesh& test, const mesh::TriMesh& reference, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> any(0, reference.num_vertices() - 1);
  std::vector<Eigen::Triplet<float>> entries;
  for (int m = 0; m < test.num_vertices(); ++m) {
    Eigen::Index nearest = 0;
    (reference.V.rowwise() - test.V.row(m)).rowwise().squaredNorm().minCoeff(&nearest);
    entries.emplace_back(int(nearest), m, 0.6f);
    entries.emplace_back(u(rng) < 0.2 ? any(rng) : int(nearest), m, 0.4f);
  }
  match::Prediction p;
  p.X.resize(reference.num_vertices(), test.num_vertices());
  p.X.setFromTriplets(entries.begin(), entries.end());
  match::most_likely_labels(p.X, p.label, p.probability);
  return p;
}
}  // namespace

TEST_CASE("refinement invariance: a subdivided test shape gives the coarse shape's predicted and regularised maps",
          "[api][fmap]") {
  const mesh::TriMesh coarse = mesh::read_mesh(test::source_file("data/demo/wolf0.off").string());
  const mesh::TriMesh fine = midpoint_subdivision(coarse);
  REQUIRE(fine.num_vertices() > 3 * coarse.num_vertices());
  spectral::SpectrumOptions so;
  so.num_eigenpairs = 40;
  const auto R = spectral::compute_spectrum(coarse, so, "wolf0");
  const auto M_coarse = spectral::compute_spectrum(coarse, so, "wolf0");
  const auto M_fine = spectral::compute_spectrum(fine, so, "wolf0 subdivided");

  // The predicted functional maps, compared through what they do to R's coordinate functions: C carries
  // x on M to x on R whatever the signs of either basis.
  auto problem_of = [&](const spectral::Spectrum& M, unsigned seed) {
    return api::make_problem(M, R, noisy_prediction(M.mesh, R.mesh, seed), {}, "test", "reference");
  };
  const auto coarse_problem = problem_of(M_coarse, 1);
  const auto fine_problem = problem_of(M_fine, 2);
  auto transported = [&](const match::MatchingProblem& p) {  // Phi_R C Phi_M^+ x_M, at R's vertices
    const Eigen::MatrixXd C = match::predicted_fmap(p);
    const Eigen::MatrixXd x = p.M.mesh.V.leftCols(1);
    return Eigen::VectorXd(p.R.eigenvectors * (C * (p.M.eigenvectors.transpose() * (p.M.mass.asDiagonal() * x))));
  };
  const Eigen::VectorXd x_coarse = transported(coarse_problem), x_fine = transported(fine_problem);
  INFO("coarse " << x_coarse.norm() << ", fine " << x_fine.norm());
  CHECK((x_fine - x_coarse).norm() < 0.1 * x_coarse.norm());  // the paper's vertex sums: 3x larger

  api::MatchOptions options;
  options.fmap.pred_map = false;
  const auto coarse_map = api::match_to_reference(coarse_problem, api::MatchMethod::kRegularized, options).map;
  const auto fine_map = api::match_to_reference(fine_problem, api::MatchMethod::kRegularized, options).map;
  // At the original vertices both maps land within a few edge lengths of each other and of the truth.
  int agree = 0, coarse_right = 0, fine_right = 0;
  const double tol = 0.05;  // unit-area shapes: 0.05 is the evaluation's usual threshold
  for (int v = 0; v < coarse.num_vertices(); ++v) {
    const auto at = [&](int r) { return R.mesh.V.row(r); };
    agree += (at(coarse_map[size_t(v)]) - at(fine_map[size_t(v)])).norm() < tol;
    coarse_right += (at(coarse_map[size_t(v)]) - at(v)).norm() < tol;
    fine_right += (at(fine_map[size_t(v)]) - at(v)).norm() < tol;
  }
  const double n = coarse.num_vertices();
  INFO("agree " << agree / n << ", coarse right " << coarse_right / n << ", fine right " << fine_right / n);
  CHECK(coarse_right / n > 0.9);
  CHECK(fine_right / n > 0.9);
  CHECK(agree / n > 0.9);
}
