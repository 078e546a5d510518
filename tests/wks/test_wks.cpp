#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>
#include <limits>

#include "api/steps.hpp"
#include "fmap/orientation.hpp"
#include "forest/forest.hpp"
#include "io/artifact.hpp"
#include "spectral/spectrum.hpp"
#include "spectral/spectral_test_util.hpp"
#include "test_support.hpp"
#include "util/error.hpp"
#include "wks/wks.hpp"
#include "wks/wks_io.hpp"

using namespace rfcorr;

namespace {

spectral::Spectrum spectrum_of(const mesh::TriMesh& m, int k, double min_component_share = 0.01) {
  spectral::SpectrumOptions o;
  o.num_eigenpairs = k;
  o.min_component_share = min_component_share;
  return spectral::compute_spectrum(m, o, "test.off");
}

wks::WksTable table_of(const spectral::Spectrum& s, const std::vector<int>& ks, int num_energies = 30) {
  wks::WksOptions o;
  o.k_values = ks;
  o.num_energies = num_energies;
  const auto k_values = wks::resolve_k_values(o, s.num_eigenpairs(), s.num_components, "test.h5");
  const auto grid = wks::resolve_energy_grid(o, s.eigenvalues, s.num_components);
  return wks::compute_wks_table(s.eigenvalues, s.eigenvectors, s.num_components, grid, k_values);
}

double max_relative_difference(const wks::FeatureMatrix& a, const wks::FeatureMatrix& b) {
  return ((a - b).cwiseAbs().array() / a.cwiseAbs().array().max(1e-30f)).maxCoeff();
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

TEST_CASE("WKS by hand: one term is phi^2, an energy midway in log between two eigenvalues weighs them equally",
          "[wks]") {
  // Synthetic eigenpairs (the formula does not need them to come from a mesh): lambda = 0, 1, 4.
  Eigen::VectorXd lambda(3);
  lambda << 0, 1, 4;
  Eigen::MatrixXd phi(2, 3);
  phi << 1, 0.5, -2, 1, 3, 0.25;
  // k = 1: a single term, whatever its weight.
  const Eigen::VectorXd one = wks::wks_signature(lambda, phi, 1, 123.0, 1, 0.7);
  CHECK(one(0) == Approx(0.25));
  CHECK(one(1) == Approx(9));
  // e = 2 is the geometric mean of 1 and 4: equal weights, so p = (phi_1^2 + phi_2^2) / 2.
  const Eigen::VectorXd two = wks::wks_signature(lambda, phi, 1, 2.0, 2, 0.7);
  CHECK(two(0) == Approx((0.25 + 4) / 2));
  CHECK(two(1) == Approx((9 + 0.0625) / 2));
  // e = 1, sigma = 1: weights 1 and exp(-(log 4)^2 / 2).
  const double w = std::exp(-std::pow(std::log(4.0), 2) / 2);
  const Eigen::VectorXd three = wks::wks_signature(lambda, phi, 1, 1.0, 2, 1.0);
  CHECK(three(0) == Approx((0.25 + w * 4) / (1 + w)));
  // The table computes the same numbers.
  wks::EnergyGrid grid{Eigen::Vector2d(1.0, 2.0), 1.0};
  const auto table = wks::compute_wks_table(lambda, phi, 1, grid, Eigen::Vector2i(1, 2));
  REQUIRE(table.num_features() == 4);
  CHECK(table.values(table.feature_index(1, 0), 0) == Approx((0.25 + w * 4) / (1 + w)));
  CHECK(table.values(table.feature_index(0, 1), 1) == Approx(9));
  CHECK(table.values(table.feature_index(1, 1), 1) == Approx(wks::wks_signature(lambda, phi, 1, 2.0, 2, 1.0)(1)));
}

TEST_CASE("WKS of the regular tetrahedron with all eigenpairs is 1 everywhere", "[wks]") {
  // By symmetry lambda_1 = lambda_2 = lambda_3, so the weights are equal; A = I/4 at unit area, and the
  // complete A-orthonormal basis has sum_i phi_i(x)^2 = 1 / A_xx = 4 with phi_0 = 1: p = (4 - 1) / 3 = 1.
  mesh::TriMesh m;
  m.V.resize(4, 3);
  m.V << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  m.F.resize(4, 3);
  m.F << 0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2;
  const auto p = spectral::make_laplacian_problem(m, spectral::MassType::kBarycentric, "tet.off");
  const auto dense = test::dense_eigenpairs(p.W, p.mass);
  const Eigen::VectorXd lambda = dense.eigenvalues();
  CHECK(lambda(1) == Approx(lambda(3)));
  for (double e : {lambda(1) / 10, lambda(1), lambda(1) * 7}) {
    const Eigen::VectorXd s = wks::wks_signature(lambda, dense.eigenvectors(), 1, e, 3, 0.5);
    CHECK((s.array() - 1).abs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("the area integral of every WKS feature is 1, and the table equals the formula", "[wks]") {
  const auto s = spectrum_of(test::perturbed(test::icosphere(3), 0.05, 21), 40);
  const auto t = table_of(s, {1, 3, 10, 25});
  REQUIRE(t.num_k() == 5);  // 39 (all) is added
  CHECK(t.k_values(4) == 39);
  REQUIRE(t.num_energies() == 30);
  REQUIRE(t.num_vertices() == s.num_vertices());
  const Eigen::VectorXf mass = s.mass.cast<float>();
  for (int f = 0; f < t.num_features(); ++f) {
    INFO("feature " << f);
    CHECK(double(t.values.row(f).dot(mass.transpose())) == Approx(1).epsilon(1e-5));
  }
  for (int ik = 0; ik < t.num_k(); ++ik)
    for (int ie = 0; ie < t.num_energies(); ie += 7) {
      const Eigen::VectorXd direct = wks::wks_signature(s.eigenvalues, s.eigenvectors, 1, t.energies(ie), t.k_values(ik), t.sigma);
      const Eigen::VectorXd tabled = t.values.row(t.feature_index(ik, ie)).transpose().cast<double>();
      CHECK(((tabled - direct).cwiseAbs().array() / direct.cwiseAbs().array()).maxCoeff() < 1e-6);
    }
}

TEST_CASE("unnormalised WKS (paper Eq. 5 as written) integrates to its sum of weights and equals the formula",
          "[wks]") {
  const auto s = spectrum_of(test::perturbed(test::icosphere(3), 0.05, 21), 40);
  wks::WksOptions o;
  o.k_values = {2, 10, 25};
  o.num_energies = 20;
  o.normalisation = wks::Normalisation::kNone;
  const auto k_values = wks::resolve_k_values(o, s.num_eigenpairs(), s.num_components, "test.h5");
  const auto grid = wks::resolve_energy_grid(o, s.eigenvalues, s.num_components);
  const auto t = wks::compute_wks_table(s.eigenvalues, s.eigenvectors, s.num_components, grid, k_values,
                                        o.normalisation);
  const auto normalised = wks::compute_wks_table(s.eigenvalues, s.eigenvectors, s.num_components, grid, k_values);
  CHECK(t.normalisation == wks::Normalisation::kNone);
  CHECK(normalised.normalisation == wks::Normalisation::kPerEnergy);
  const Eigen::VectorXf mass = s.mass.cast<float>();
  for (int ik = 0; ik < t.num_k(); ++ik)
    for (int ie = 0; ie < t.num_energies(); ++ie) {
      INFO("k " << t.k_values(ik) << ", energy " << ie);
      // With A-orthonormal phi the integral of phi_i^2 is 1: what is left is the sum of the weights.
      double weights = 0;
      for (int i = 1; i <= t.k_values(ik); ++i) {
        const double d = std::log(t.energies(ie)) - std::log(s.eigenvalues(i));
        weights += std::exp(-d * d / (2 * t.sigma * t.sigma));
      }
      const int f = t.feature_index(ik, ie);
      CHECK(double(t.values.row(f).dot(mass.transpose())) == Approx(weights).epsilon(1e-5));
      // ... and the normalised feature is this one divided by that sum, which the table keeps.
      CHECK(max_relative_difference(t.values.row(f) / float(weights), normalised.values.row(f)) < 1e-5);
      CHECK(t.weight_sums(f) == Approx(weights).epsilon(1e-12));
      CHECK(max_relative_difference(wks::per_energy_row(t, f, "t.h5").transpose(), normalised.values.row(f)) < 1e-5);
      CHECK(wks::per_energy_row(normalised, f, "n.h5") == normalised.values.row(f).transpose());
      if (ie % 7 == 0) {
        const Eigen::VectorXd direct = wks::wks_signature(s.eigenvalues, s.eigenvectors, 1, t.energies(ie),
                                                          t.k_values(ik), t.sigma, wks::Normalisation::kNone);
        const Eigen::VectorXd tabled = t.values.row(f).transpose().cast<double>();
        CHECK(((tabled - direct).cwiseAbs().array() / direct.cwiseAbs().array()).maxCoeff() < 1e-6);
      }
    }
  auto without_sums = t;
  without_sums.weight_sums.resize(0);
  CHECK_THAT(input_error_of([&] { wks::per_energy_row(without_sums, 0, "old.h5"); }),
             Catch::Contains("old.h5") && Catch::Contains("weight sums"));
  // Another name is refused when the config is read, with the accepted names.
  auto set = config::bind("wks", &o);
  CHECK_THROWS_MATCHES(set.apply_text("normalisation", "aubry", "--set"), UsageError,
                       Catch::Message("--set: wks.normalisation = \"aubry\": must be one of none | per_energy"));
  CHECK(o.normalisation == wks::Normalisation::kNone);
}

TEST_CASE("Aubry's energy grid: log-spaced from lambda_1 to lambda_max^(1/1.02), sigma = 6 x spacing", "[wks]") {
  Eigen::VectorXd lambda(5);
  lambda << 1e-12, 3, 10, 50, 200;
  const auto g = wks::aubry_energy_grid(lambda, 1, 100, 6);
  REQUIRE(g.energies.size() == 100);
  CHECK(g.energies(0) == Approx(3));
  CHECK(std::log(g.energies(99)) == Approx(std::log(200.0) / 1.02));
  const double spacing = (std::log(200.0) / 1.02 - std::log(3.0)) / 99;
  CHECK(g.sigma == Approx(6 * spacing));
  for (int i = 1; i < 100; ++i) CHECK(std::log(g.energies(i) / g.energies(i - 1)) == Approx(spacing));
  // With two zero modes the grid starts at the first non-zero eigenvalue.
  lambda(1) = 2e-13;
  CHECK(wks::aubry_energy_grid(lambda, 2, 10, 6).energies(0) == Approx(10));
  const auto fixed = wks::fixed_energy_grid(1, 5, 5, 2);
  CHECK(fixed.energies(2) == Approx(std::exp(3.0)));
  CHECK(fixed.sigma == Approx(2));
  CHECK_THROWS_AS(wks::fixed_energy_grid(5, 1, 5, 2), UsageError);
  CHECK_THROWS_AS(wks::aubry_energy_grid(lambda, 1, 1, 6), UsageError);
}

TEST_CASE("WKS is invariant to rigid motion, uniform scale and eigenvector signs, equivariant to renumbering",
          "[wks]") {
  const mesh::TriMesh m = test::perturbed(test::icosphere(3), 0.05, 22);
  const auto s = spectrum_of(m, 30);
  const auto ref = table_of(s, {5, 12});
  SECTION("rigid motion and uniform scale") {
    const auto moved = table_of(spectrum_of(test::rigidly_moved(m, 42.0, 23), 30), {5, 12});
    CHECK(moved.energies.isApprox(ref.energies, 1e-10));
    CHECK(max_relative_difference(ref.values, moved.values) < 1e-5);
  }
  SECTION("eigenvector signs") {
    auto flipped = s;
    for (int i = 0; i < 30; i += 3) flipped.eigenvectors.col(i) *= -1;
    CHECK(table_of(flipped, {5, 12}).values == ref.values);
  }
  SECTION("vertex renumbering") {
    const Eigen::VectorXi perm = test::random_permutation(m.num_vertices(), 24);
    const auto renum = table_of(spectrum_of(test::renumbered(m, perm), 30), {5, 12});
    wks::FeatureMatrix back(renum.values.rows(), renum.values.cols());
    for (int v = 0; v < m.num_vertices(); ++v) back.col(perm(v)) = renum.values.col(v);  // new v = old perm(v)
    CHECK(max_relative_difference(ref.values, back) < 1e-5);
  }
}

TEST_CASE("WKS tables are finite far from the spectrum and identical for any number of threads", "[wks]") {
  const auto s = spectrum_of(test::perturbed(test::icosphere(4), 0.02, 25), 30);  // 2,562 vertices: 6 blocks
  wks::EnergyGrid far{Eigen::Vector3d(1e-30, 1.0, 1e30), 0.01};  // every weight would underflow unscaled
  const auto t = wks::compute_wks_table(s.eigenvalues, s.eigenvectors, 1, far, Eigen::Vector2i(3, 29));
  CHECK(t.values.allFinite());
  // Far below the spectrum the smallest eigenvalue dominates, far above the largest (of those up to k).
  CHECK((t.values.row(t.feature_index(1, 0)).transpose().cast<double>() - s.eigenvectors.col(1).cwiseAbs2()).cwiseAbs().maxCoeff() < 1e-4);
  CHECK((t.values.row(t.feature_index(0, 2)).transpose().cast<double>() - s.eigenvectors.col(3).cwiseAbs2()).cwiseAbs().maxCoeff() < 1e-4);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = table_of(s, {4, 9});
  omp_set_num_threads(2);
  const auto two = table_of(s, {4, 9});
  omp_set_num_threads(threads);
  CHECK(one.values == two.values);
}

TEST_CASE("k values are sorted, deduplicated, completed by the standard WKS and checked", "[wks]") {
  wks::WksOptions o;
  o.k_values = {20, 5, 5, 10};
  const Eigen::VectorXi k = wks::resolve_k_values(o, 100, 1, "s.h5");
  CHECK(k == (Eigen::VectorXi(4) << 5, 10, 20, 99).finished());
  o.k_values = {100};
  CHECK_THAT(input_error_of([&] { wks::resolve_k_values(o, 100, 1, "s.h5"); }),
             Catch::Contains("s.h5") && Catch::Contains("100"));
  o.k_values = {1};
  CHECK(wks::resolve_k_values(o, 100, 2, "s.h5") == (Eigen::VectorXi(2) << 1, 99).finished());  // shifted when computed
  o.k_values = {0};
  CHECK_THROWS_AS(wks::resolve_k_values(o, 100, 1, "s.h5"), UsageError);
  o.log_energy_range = {1.0};
  CHECK_THROWS_AS(wks::resolve_energy_grid(o, Eigen::VectorXd::LinSpaced(10, 0, 9), 1), UsageError);
}

TEST_CASE("a shape with a stray component: k counts the modes after every zero mode, so the main part's WKS is its own",
          "[wks]") {
  // A sphere, and a small tetrahedron far from it (a marching-cubes island) kept as a component of its own
  // (spectrum.min_component_share = 0; by default the spectrum leaves it out): the union's spectrum is the
  // sphere's (its area grows by a ten-thousandth) with a second zero eigenvalue and the island's modes far above.
  const mesh::TriMesh sphere = test::perturbed(test::icosphere(3), 0.05, 2);
  mesh::TriMesh both = sphere;
  const int n = sphere.num_vertices();
  both.V.conservativeResize(n + 4, 3);
  both.V.bottomRows(4) << 10, 0, 0, 10.01, 0, 0, 10, 0.01, 0, 10, 0, 0.01;
  both.F.conservativeResize(sphere.num_faces() + 4, 3);
  both.F.bottomRows(4) << n, n + 2, n + 1, n, n + 1, n + 3, n, n + 3, n + 2, n + 1, n + 2, n + 3;
  const auto alone = spectrum_of(sphere, 40), with_island = spectrum_of(both, 40, 0.0);
  REQUIRE(with_island.num_components == 2);
  const auto a = table_of(alone, {5, 9, 17}), b = table_of(with_island, {5, 9, 17});
  CHECK(b.k_values == a.k_values);  // the features a forest of connected shapes knows
  // Per feature, the sphere's vertices: equal up to the area's change (1e-4) and the last k's cap (39 -> 39).
  for (int f = 0; f < 3 * 30; ++f) {
    INFO("feature " << f);
    const Eigen::VectorXf x = a.values.row(f).transpose(), y = b.values.row(f).head(n).transpose();
    CHECK((x - y).cwiseAbs().maxCoeff() <= 2e-3 * x.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("a WKS table survives writing and reading, and malformed files are input errors", "[wks]") {
  const auto s = spectrum_of(test::perturbed(test::icosphere(2), 0.05, 26), 20);
  const auto t = table_of(s, {3, 8});
  const auto dir = test::scratch_dir("wks_io");
  auto write = [&](const std::string& name, const std::string& kind, const wks::WksTable& table) {
    const std::string path = (dir / name).string();
    io::ArtifactWriter w(path, {kind, "rfcorr-test", nlohmann::json::object(), {}});
    wks::write_wks_table(w.root(), table);
    w.commit();
    return path;
  };
  const auto r = wks::read_wks_table(write("t.h5", "wks", t));
  CHECK(r.energies == t.energies);
  CHECK(r.k_values == t.k_values);
  CHECK(r.sigma == t.sigma);
  CHECK(r.values == t.values);
  CHECK(r.normalisation == wks::Normalisation::kPerEnergy);
  auto unnormalised = t;
  unnormalised.normalisation = wks::Normalisation::kNone;
  const auto none = wks::read_wks_table(write("none.h5", "wks", unnormalised));
  CHECK(none.normalisation == wks::Normalisation::kNone);
  CHECK(none.weight_sums == t.weight_sums);
  auto no_sums = t;  // tables written before the weight sums were stored
  no_sums.weight_sums.resize(0);
  CHECK(wks::read_wks_table(write("old.h5", "wks", no_sums)).weight_sums.size() == 0);
  CHECK_THAT(input_error_of([&] { wks::read_wks_table(write("kind.h5", "spectrum", t)); }),
             Catch::Contains("kind.h5") && Catch::Contains("wks"));
  auto short_table = t;
  short_table.values.conservativeResize(t.num_features() - 1, t.num_vertices());
  CHECK_THAT(input_error_of([&] { wks::read_wks_table(write("short.h5", "wks", short_table)); }),
             Catch::Contains("short.h5") && Catch::Contains("values"));
  auto unsorted = t;
  std::swap(unsorted.energies(0), unsorted.energies(1));
  CHECK_THAT(input_error_of([&] { wks::read_wks_table(write("order.h5", "wks", unsorted)); }),
             Catch::Contains("order.h5") && Catch::Contains("energies"));
  auto nan = t;
  nan.values(2, 3) = NAN;
  CHECK_THAT(input_error_of([&] { wks::read_wks_table(write("nan.h5", "wks", nan)); }),
             Catch::Contains("nan.h5") && Catch::Contains("values"));
}

TEST_CASE("orientation rows: the WKS rows are the same on a mirror image, the orientation rows change sign",
          "[wks][orientation]") {
  // A shape without symmetries and its mirror image (x -> -x, faces reversed to stay outward): the same
  // Laplacian, so the same WKS, but the opposite orientation.
  const mesh::TriMesh m = test::perturbed(test::icosphere(3), 0.08, 31);
  mesh::TriMesh w = m;
  w.V.col(0) *= -1;
  for (int f = 0; f < w.num_faces(); ++f) std::swap(w.F(f, 1), w.F(f, 2));
  spectral::SpectrumOptions so;
  so.num_eigenpairs = 30;
  wks::WksOptions o;
  o.k_values = {9};
  o.log_energy_range = {};
  o.num_energies = 20;
  o.orientation_energies = {0.1, 0.3, 0.5};
  o.orientation_smoothing = 20;
  const auto tm = api::wks_table(api::stored_spectrum(m, so, "m.off"), o, "m");
  const auto tw = api::wks_table(api::stored_spectrum(w, so, "w.off"), o, "w");
  REQUIRE(tm.num_orientation_features() == 3);  // pairs of the energy indices 2, 6, 10 (0.1, 0.3, 0.5 of 19)
  CHECK(tm.orientation_pairs(0, 0) == 2);
  CHECK(tm.orientation_pairs(2, 1) == 10);
  CHECK(tm.num_features() == tm.num_wks_features() + 3);
  const int n = tm.num_wks_features();
  const wks::FeatureMatrix wm = tm.values.topRows(n), ww = tw.values.topRows(n);
  const wks::FeatureMatrix om = tm.values.bottomRows(3), ow = tw.values.bottomRows(3);
  CHECK((wm - ww).norm() < 1e-4 * wm.norm());
  // Not trivially zero: far above the float rounding of the WKS values they are computed from.
  CHECK(om.norm() > 1e3 * std::numeric_limits<float>::epsilon() * wm.norm());
  CHECK((om + ow).norm() < 1e-3 * om.norm());
  // The same rows from the orientation operator by hand: O_{f_b} f_a, projected on 20 eigenpairs.
  const auto s = api::stored_spectrum(m, so, "m.off");
  const int ik = tm.num_k() - 1;
  const Eigen::VectorXd fa = wks::per_energy_row(tm, tm.feature_index(ik, 2), "m").cast<double>();
  const Eigen::VectorXd fb = wks::per_energy_row(tm, tm.feature_index(ik, 6), "m").cast<double>();
  const Eigen::VectorXd raw = fmap::orientation_operator(s.mesh, fmap::face_gradients(s.mesh, fb)) * fa;
  const Eigen::MatrixXd phi = s.eigenvectors.leftCols(20);
  const Eigen::VectorXd peer = phi * (phi.transpose() * s.mass.asDiagonal() * raw);
  CHECK((om.row(0).transpose().cast<double>() - peer).norm() < 1e-4 * peer.norm());
  // Off: no rows; a spectrum without faces (bare eigenpairs): no rows either.
  o.orientation_energies = {};
  CHECK(api::wks_table(s, o, "m").num_orientation_features() == 0);
}

TEST_CASE("orientation rows survive writing and reading, and a forest's grid tells tables with and without them apart",
          "[wks][orientation]") {
  const mesh::TriMesh m = test::perturbed(test::icosphere(2), 0.05, 26);
  spectral::SpectrumOptions so;
  so.num_eigenpairs = 20;
  wks::WksOptions o;
  o.k_values = {8};
  o.log_energy_range = {};
  o.num_energies = 12;
  o.orientation_energies = {0.2, 0.5, 0.8};
  o.orientation_smoothing = 15;
  const auto t = api::wks_table(api::stored_spectrum(m, so, "m.off"), o, "m");
  const auto dir = test::scratch_dir("wks_orientation_io");
  auto write = [&](const std::string& name, const wks::WksTable& table) {
    const std::string path = (dir / name).string();
    io::ArtifactWriter wr(path, {"wks", "rfcorr-test", nlohmann::json::object(), {}});
    wks::write_wks_table(wr.root(), table);
    wr.commit();
    return path;
  };
  const auto r = wks::read_wks_table(write("t.h5", t));
  CHECK(r.orientation_pairs == t.orientation_pairs);
  CHECK(r.orientation_smoothing == 15);
  CHECK(r.values == t.values);
  auto bad = t;
  bad.orientation_pairs(1, 1) = 12;  // one past the last energy index
  CHECK_THAT(input_error_of([&] { wks::read_wks_table(write("bad.h5", bad)); }),
             Catch::Contains("bad.h5") && Catch::Contains("orientation_pairs"));
  auto plain = t;  // the rows without their pairs: the row count no longer fits
  plain.orientation_pairs.resize(0, 2);
  CHECK_THAT(input_error_of([&] { wks::read_wks_table(write("rows.h5", plain)); }),
             Catch::Contains("rows.h5") && Catch::Contains("values"));
  const forest::FeatureGrid with = forest::grid_of(t);
  CHECK(with.num_features() == t.num_features());
  o.orientation_energies = {};
  const auto without = api::wks_table(api::stored_spectrum(m, so, "m.off"), o, "m");
  CHECK_THAT(input_error_of([&] { forest::check_table(without, with, "without.h5"); }),
             Catch::Contains("without.h5") && Catch::Contains("orientation rows"));
  CHECK_NOTHROW(forest::check_table(t, with, "t.h5"));
}
