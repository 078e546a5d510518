#include <catch2/catch.hpp>

#include <numeric>
#include <random>

#include "fmap/descriptor_map.hpp"
#include "fmap/orientation.hpp"
#include "mesh/read.hpp"
#include "spectral/spectrum.hpp"
#include "test_support.hpp"
#include "wks/wks.hpp"

using namespace rfcorr;
using namespace rfcorr::fmap;

namespace {
Eigen::MatrixXd wks_descriptors(const spectral::Spectrum& s, int count) {
  const auto grid = wks::fixed_energy_grid(1.0, 6.95, 100, 6);
  Eigen::MatrixXd D(s.num_vertices(), count);
  for (int i = 0; i < count; ++i)
    D.col(i) = wks::wks_signature(s.eigenvalues, s.eigenvectors, 1, grid.energies[i * 99 / (count - 1)],
                                  s.num_eigenpairs() - 1, grid.sigma, wks::Normalisation::kPerEnergy);
  return D;
}

// The objective of descriptor_map.hpp at C, term by term from its definition.
double energy(const Eigen::MatrixXd& C, const DescriptorShape& M, const DescriptorShape& R, const DescriptorMapOptions& o) {
  const int k = int(C.rows());
  auto normalised = [](const DescriptorShape& s) {
    Eigen::MatrixXd f = s.descriptors;
    for (Eigen::Index i = 0; i < f.cols(); ++i)
      f.col(i) /= std::sqrt((s.mass->array() * f.col(i).array().square()).sum());
    return f;
  };
  const Eigen::MatrixXd fM = normalised(M), fR = normalised(R);
  const Eigen::MatrixXd pM = M.phi->leftCols(k), pR = R.phi->leftCols(k);
  const Eigen::MatrixXd A = pM.transpose() * (M.mass->asDiagonal() * fM), B = pR.transpose() * (R.mass->asDiagonal() * fR);
  double e = o.descriptor_weight * (C * A - B).squaredNorm();
  Eigen::MatrixXd diff(k, k);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) diff(i, j) = std::pow((*R.eigenvalues)[i] - (*M.eigenvalues)[j], 2);
  diff /= diff.norm();
  e += o.laplacian_weight * (diff.array() * C.array().square()).sum();
  for (Eigen::Index i = 0; i < fM.cols(); ++i) {
    const Eigen::MatrixXd P = pM.transpose() * ((M.mass->array() * fM.col(i).array()).matrix().asDiagonal() * pM);
    const Eigen::MatrixXd Q = pR.transpose() * ((R.mass->array() * fR.col(i).array()).matrix().asDiagonal() * pR);
    e += o.commutativity_weight * (C * P - Q * C).squaredNorm();
    const Eigen::MatrixXd OP = reduced_orientation_operator(*M.mesh, *M.mass, *M.phi, k, fM.col(i), true);
    const Eigen::MatrixXd OQ = reduced_orientation_operator(*R.mesh, *R.mass, *R.phi, k, fR.col(i), true);
    e += o.orientation_weight * (C * OP - OQ * C).squaredNorm();
  }
  return e;
}
}  // namespace

TEST_CASE("descriptor map: the solve minimises its objective, and a permuted copy is matched to itself", "[fmap]") {
  spectral::SpectrumOptions so;
  so.num_eigenpairs = 30;
  const mesh::TriMesh wolf = mesh::read_mesh(test::source_file("data/demo/wolf0.off").string());
  const int n = wolf.num_vertices();
  // R: the same wolf with its vertices in another order.
  std::vector<int> perm(static_cast<size_t>(n));  // vertex m of M is vertex perm[m] of R
  for (int m = 0; m < n; ++m) perm[size_t(m)] = int((uint64_t(m) * 2749 + 11) % uint64_t(n));
  mesh::TriMesh shuffled;
  shuffled.V.resize(n, 3);
  for (int m = 0; m < n; ++m) shuffled.V.row(perm[size_t(m)]) = wolf.V.row(m);
  shuffled.F = wolf.F;
  for (Eigen::Index i = 0; i < shuffled.F.size(); ++i) shuffled.F.data()[i] = perm[size_t(wolf.F.data()[i])];
  const auto sM = spectral::compute_spectrum(wolf, so, "wolf0"), sR = spectral::compute_spectrum(shuffled, so, "wolf0 shuffled");

  DescriptorMapOptions o;
  o.num_eigenpairs = 20;
  o.num_descriptors = 8;
  DescriptorShape M{&sM.mesh, &sM.eigenvectors, &sM.mass, &sM.eigenvalues, wks_descriptors(sM, o.num_descriptors)};
  DescriptorShape R{&sR.mesh, &sR.eigenvectors, &sR.mass, &sR.eigenvalues, wks_descriptors(sR, o.num_descriptors)};
  const Eigen::MatrixXd C = descriptor_fmap(M, R, o);
  REQUIRE(C.rows() == 20);

  // A minimum of the quadratic objective: every small step raises it.
  const double e0 = energy(C, M, R, o);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (int t = 0; t < 5; ++t) {
    Eigen::MatrixXd D(20, 20);
    for (Eigen::Index i = 0; i < D.size(); ++i) D.data()[i] = g(rng);
    D *= 1e-3 / D.norm();
    const double plus = energy(C + D, M, R, o), minus = energy(C - D, M, R, o);
    CHECK(plus > e0);
    CHECK(minus > e0);
    CHECK(std::abs(plus - minus) < 1e-3 * (plus + minus - 2 * e0) + 1e-12);  // no first-order term
  }

  // The map is the permutation, up to a few vertices at the bottom of the spectral resolution.
  const auto T = p2p_from_fmap(C, sM.eigenvectors, sR.eigenvectors, NearestMethod::kBruteForce);
  int close = 0;
  for (int m = 0; m < n; ++m) close += (sR.mesh.V.row(T[size_t(m)]) - sR.mesh.V.row(perm[size_t(m)])).norm() < 0.05;
  INFO("within 0.05: " << double(close) / n);
  CHECK(double(close) / n > 0.8);
}
