#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "fmap/orientation.hpp"
#include "mesh/orient.hpp"
#include "spectral/spectrum.hpp"
#include "../spectral/spectral_test_util.hpp"

using namespace rfcorr;

namespace {
// Smooth ambient functions and their gradients by central differences.
double f_amb(const Eigen::Vector3d& p) { return std::sin(2 * p.x()) + p.y() * p.z(); }
double g_amb(const Eigen::Vector3d& p) { return p.x() * p.y() + std::cos(1.5 * p.z()); }
template <class F>
Eigen::Vector3d fd_gradient(F f, const Eigen::Vector3d& p, double h = 1e-5) {
  Eigen::Vector3d g;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[i] = h;
    g[i] = (f(p + e) - f(p - e)) / (2 * h);
  }
  return g;
}
Eigen::VectorXd sample(const mesh::TriMesh& m, double (*f)(const Eigen::Vector3d&)) {
  Eigen::VectorXd v(m.num_vertices());
  for (int i = 0; i < m.num_vertices(); ++i) v[i] = f(m.V.row(i).transpose());
  return v;
}
// The relative RMS difference between the discrete O_g f on the unit sphere and the continuous
// <n, grad_S f x grad_S g> from finite differences of the ambient functions (n = p on the unit sphere).
double sphere_error(int level) {
  const mesh::TriMesh m = test::icosphere(level);
  const auto O = fmap::orientation_operator(m, fmap::face_gradients(m, sample(m, g_amb)));
  const Eigen::VectorXd discrete = O * sample(m, f_amb);
  double num = 0, den = 0;
  for (int i = 0; i < m.num_vertices(); ++i) {
    const Eigen::Vector3d p = m.V.row(i).transpose(), n = p.normalized();
    Eigen::Vector3d gf = fd_gradient(f_amb, p), gg = fd_gradient(g_amb, p);
    gf -= gf.dot(n) * n;
    gg -= gg.dot(n) * n;
    const double exact = n.dot(gf.cross(gg));
    num += (discrete[i] - exact) * (discrete[i] - exact);
    den += exact * exact;
  }
  return std::sqrt(num / den);
}
mesh::TriMesh mirrored(mesh::TriMesh m) {  // x -> -x, faces reversed to stay outward
  m.V.col(0) *= -1;
  for (int f = 0; f < m.num_faces(); ++f) std::swap(m.F(f, 1), m.F(f, 2));
  return m;
}
}  // namespace

TEST_CASE("the orientation operator agrees with finite differences and converges", "[fmap][orientation]") {
  const double e3 = sphere_error(3), e4 = sphere_error(4);
  INFO("relative RMS error: level 3 " << e3 << ", level 4 " << e4);
  CHECK(e4 < 0.03);
  CHECK(e4 < 0.6 * e3);
}

TEST_CASE("the orientation operator is antisymmetric in f, g and changes sign on the mirror image",
          "[fmap][orientation]") {
  const mesh::TriMesh m = test::perturbed(test::icosphere(2), 0.1, 5), w = mirrored(m);
  const Eigen::VectorXd f = sample(m, f_amb), g = sample(m, g_amb);
  const Eigen::VectorXd Ogf = fmap::orientation_operator(m, fmap::face_gradients(m, g)) * f;
  const Eigen::VectorXd Ofg = fmap::orientation_operator(m, fmap::face_gradients(m, f)) * g;
  CHECK((Ogf + Ofg).norm() < 1e-10 * Ogf.norm());
  // The functions are the same vertex values on the mirror (they live on the vertices, not in space).
  const Eigen::VectorXd Wgf = fmap::orientation_operator(w, fmap::face_gradients(w, g)) * f;
  CHECK((Wgf + Ogf).norm() < 1e-10 * Ogf.norm());
  CHECK(Ogf.norm() > 1e-3);
  // In the reduced basis: the peer Phi^T A O Phi from the sparse operator, and the sign change.
  spectral::SpectrumOptions so;
  so.num_eigenpairs = 15;
  const auto s = spectral::compute_spectrum(m, so, "m.off");
  const int k = 15;
  const Eigen::MatrixXd phi = s.eigenvectors;
  const Eigen::MatrixXd reduced = fmap::reduced_orientation_operator(s.mesh, s.mass, phi, k, g);
  const Eigen::MatrixXd peer =
      phi.transpose() * (s.mass.asDiagonal() * (fmap::orientation_operator(s.mesh, fmap::face_gradients(s.mesh, g)) * phi));
  CHECK((reduced - peer).norm() < 1e-10 * peer.norm());
  const Eigen::MatrixXd reduced_w = fmap::reduced_orientation_operator(mirrored(s.mesh), s.mass, phi, k, g);
  CHECK((reduced_w + reduced).norm() < 1e-10 * reduced.norm());
  // Normalised gradients (pyFM's form) change sign as well.
  const Eigen::MatrixXd rn = fmap::reduced_orientation_operator(s.mesh, s.mass, phi, k, g, true);
  const Eigen::MatrixXd rnw = fmap::reduced_orientation_operator(mirrored(s.mesh), s.mass, phi, k, g, true);
  CHECK((rn + rnw).norm() < 1e-10 * rn.norm());
}

TEST_CASE("the orientation score tells a map from its mirror, and choose_side keeps the right side",
          "[fmap][orientation]") {
  std::vector<int> sym;
  const mesh::TriMesh m = test::lopsided_sphere(3, sym);
  int fixed_points = 0;
  for (size_t v = 0; v < sym.size(); ++v) {
    REQUIRE(sym[sym[v]] == int(v));
    fixed_points += sym[v] == int(v);
  }
  spectral::SpectrumOptions so;
  so.num_eigenpairs = 40;
  const auto s = spectral::compute_spectrum(m, so, "lopsided.off");
  std::vector<int> identity(sym.size());
  for (size_t v = 0; v < identity.size(); ++v) identity[v] = int(v);
  const auto keep = fmap::orientation_score(s.mesh, s.eigenvectors, s.mass, s.mesh, identity, 30);
  const auto flip = fmap::orientation_score(s.mesh, s.eigenvectors, s.mass, s.mesh, sym, 30);
  CHECK(keep.global > 0.95);
  CHECK(flip.global < -0.95);
  CHECK(keep.mirrored_area == 0);
  CHECK(flip.mirrored_area > 0.95);
  // The same shape against its mirror image: the identity of indices is the mirror map there.
  const auto across = fmap::orientation_score(s.mesh, s.eigenvectors, s.mass, mirrored(s.mesh), identity, 30);
  CHECK(across.global < -0.95);

  fmap::OrientationOptions o;
  for (const auto mode : {fmap::OrientationMode::kGlobal, fmap::OrientationMode::kLocal}) {
    INFO(config::enum_name(fmap::orientation_mode_names(), mode));
    o.mode = mode;
    std::vector<int> T = sym;  // the mirrored map goes back whole
    auto d = fmap::choose_side(T, s.mesh, s.eigenvectors, s.mass, s.mesh, sym, o);
    CHECK(d.mirrored_whole);
    CHECK(T == identity);
    CHECK(d.score_after > 0.95);
    T = identity;  // the right map stays
    d = fmap::choose_side(T, s.mesh, s.eigenvectors, s.mass, s.mesh, sym, o);
    CHECK_FALSE(d.mirrored_whole);
    CHECK(T == identity);
  }
  // A "limb" on the mirror side: the cap y > 0.6 (the lopsided end) mapped to its mirror image.
  std::vector<int> limb = identity;
  int in_cap = 0;
  for (size_t v = 0; v < limb.size(); ++v)
    if (m.V(Eigen::Index(v), 1) > 0.6 * m.V.col(1).maxCoeff() && sym[v] != int(v)) limb[v] = sym[v], ++in_cap;
  REQUIRE(in_cap > 50);
  auto count_right = [&](const std::vector<int>& T) {
    int n = 0;
    for (size_t v = 0; v < T.size(); ++v) n += T[v] == int(v);
    return n;
  };
  o.mode = fmap::OrientationMode::kGlobal;
  std::vector<int> T = limb;
  fmap::choose_side(T, s.mesh, s.eigenvectors, s.mass, s.mesh, sym, o);
  CHECK(T == limb);  // most of the map is right: global keeps it, limb and all
  o.mode = fmap::OrientationMode::kLocal;
  const auto d = fmap::choose_side(T, s.mesh, s.eigenvectors, s.mass, s.mesh, sym, o);
  INFO("right before " << count_right(limb) << ", after " << count_right(T) << " of " << T.size());
  CHECK(count_right(T) > count_right(limb) + in_cap / 2);
  CHECK(d.mirrored_area > 0);
  CHECK_FALSE(d.mirrored_whole);
}

#include "fmap/least_squares.hpp"

TEST_CASE("Eq. 16 with the orientation term: the minimum, and Eq. 16 itself without the term",
          "[fmap][orientation]") {
  std::mt19937 rng(4);
  std::normal_distribution<double> g;
  auto random = [&](int r, int c) {
    Eigen::MatrixXd X(r, c);
    for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = g(rng);
    return X;
  };
  const int k = 12, ko = 7, P = 9;
  const Eigen::MatrixXd C_pred = random(k, k), D_p = random(k, P), D_q = random(k, P);
  Eigen::VectorXd w = random(P, 1).cwiseAbs();
  std::vector<Eigen::MatrixXd> O_M, O_R;
  for (int j = 0; j < 4; ++j) O_M.push_back(random(ko, ko)), O_R.push_back(random(ko, ko));
  const Eigen::VectorXd v = random(4, 1).cwiseAbs();
  const double mu = 3, rho = 2;
  int iterations = 0;
  const Eigen::MatrixXd C = fmap::regularized_fmap_oriented(C_pred, D_p, D_q, w, mu, O_M, O_R, v, rho, &iterations);
  CHECK(iterations > 0);
  const double e = fmap::regularized_fmap_oriented_energy(C, C_pred, D_p, D_q, w, mu, O_M, O_R, v, rho);
  // The energy is quadratic: at the minimum every direction raises it by exactly its quadratic part, and the
  // central difference (its gradient) vanishes.
  for (int t = 0; t < 10; ++t) {
    const Eigen::MatrixXd d = random(k, k) * 1e-3;
    const double up = fmap::regularized_fmap_oriented_energy(C + d, C_pred, D_p, D_q, w, mu, O_M, O_R, v, rho);
    const double down = fmap::regularized_fmap_oriented_energy(C - d, C_pred, D_p, D_q, w, mu, O_M, O_R, v, rho);
    CHECK(up > e);
    CHECK(down > e);
    CHECK(std::abs(up - down) < 1e-3 * (up + down - 2 * e));
  }
  // The term pulls toward commuting: its residual is smaller than at Eq. 16's solution.
  const Eigen::MatrixXd C16 = fmap::regularized_fmap(C_pred, D_p, D_q, w, mu);
  auto residual = [&](const Eigen::MatrixXd& X) {
    double r = 0;
    for (size_t j = 0; j < O_M.size(); ++j)
      r += v[Eigen::Index(j)] * (X.topLeftCorner(ko, ko) * O_M[j] - O_R[j] * X.topLeftCorner(ko, ko)).squaredNorm();
    return r;
  };
  CHECK(residual(C) < residual(C16));
  const Eigen::MatrixXd C0 = fmap::regularized_fmap_oriented(C_pred, D_p, D_q, w, mu, O_M, O_R, v, 0.0);
  CHECK((C0 - C16).norm() < 1e-12);
}
