#include <catch2/catch.hpp>

#include <fstream>
#include <numeric>
#include <random>

#include "fmap/confidence.hpp"
#include "fmap/map_io.hpp"
#include "io/artifact.hpp"
#include "geodesic/solver.hpp"
#include "mesh/read.hpp"
#include "spectral/spectrum.hpp"
#include "symmetry/symmetry.hpp"
#include "test_support.hpp"

using namespace rfcorr;

TEST_CASE("confidence: high for the true map, low for its mirror image and for a shuffled map", "[fmap]") {
  // wolf0 against its own copy: the identity is right, the symmetry map is the mirrored map (intrinsically as
  // good, so only the orientation can tell), and a seeded shuffle of 40% of the vertices is half wrong.
  spectral::SpectrumOptions so;
  so.num_eigenpairs = 40;
  const auto wolf = spectral::compute_spectrum(mesh::read_mesh(test::source_file("data/demo/wolf0.off").string()), so, "wolf0");
  const int n = wolf.num_vertices();
  const auto solver = geodesic::make_solver(wolf.mesh, geodesic::Method::kHeat);
  fmap::ConfidenceOptions options;
  auto confidence = [&](const std::vector<int>& T) {
    return fmap::map_confidence(wolf.mesh, wolf.eigenvectors, wolf.mass, *solver, wolf.mesh, *solver, T, {}, options);
  };
  std::vector<int> identity(static_cast<size_t>(n));
  std::iota(identity.begin(), identity.end(), 0);
  const auto mirrored = symmetry::compute_symmetry(wolf.mesh).map;
  std::vector<int> shuffled = identity;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> any(0, n - 1);
  for (int& t : shuffled)
    if (u(rng) < 0.4) t = any(rng);

  const auto right = confidence(identity), mirror = confidence(mirrored), shuffle = confidence(shuffled);
  INFO(fmap::describe(right) << " | " << fmap::describe(mirror) << " | " << fmap::describe(shuffle));
  CHECK(right.value > 0.95);
  CHECK(right.orientation > 0.9);
  CHECK(mirror.consistency > 0.9);  // a mirror keeps the distances
  CHECK(mirror.orientation < -0.5);
  CHECK(mirror.value < 0.1);
  CHECK(shuffle.consistency > 0.35);  // about 60% of the samples keep their place...
  CHECK(shuffle.pair_agreement < right.pair_agreement - 0.3);  // ... and agree with few pairs
  CHECK(shuffle.value < 0.1);
}

TEST_CASE("confidence from distances: a sample sent far away disagrees with its partners", "[fmap]") {
  // Four points on a line at 0, 1, 2, 3 (units of sqrt(area)); the map moves the last one to 10.
  Eigen::MatrixXd D_M(4, 4), D_R(4, 4);
  const double x[4] = {0, 1, 2, 3}, y[4] = {0, 1, 2, 10};
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) D_M(a, b) = std::abs(x[a] - x[b]), D_R(a, b) = std::abs(y[a] - y[b]);
  fmap::ConfidenceOptions o;
  const auto c = fmap::confidence_from_distances(D_M, D_R, 1.0, o);
  CHECK(c.consistency == Approx(0.75));   // the moved point agrees with none, the others with 2 of 3
  CHECK(c.pair_agreement == Approx(6.0 / 12.0));
  CHECK(c.value == 0);                    // half the pairs disagree: below the default agreement_bad
  o.agreement_bad = 0.25;
  o.agreement_good = 0.75;
  CHECK(fmap::confidence_from_distances(D_M, D_R, 1.0, o).value == Approx(0.5));  // linear in between
  CHECK(fmap::confidence_from_distances(D_M, D_R, -1.0, o).value == 0);
  CHECK(fmap::confidence_from_distances(D_M, D_R, 0.1, o).value == Approx(0.5 * 0.5));
  std::swap(o.agreement_bad, o.agreement_good);
  CHECK_FALSE(o.agreement_bad < o.agreement_good);
}

TEST_CASE("a map's confidence survives its artifact, and only /map carries it", "[fmap]") {
  fmap::MapConfidence c;
  c.value = 0.42;
  c.consistency = 0.5;
  c.pair_agreement = 0.6;
  c.distortion = 0.07;
  c.orientation = -0.2;
  c.num_samples = 64;
  c.flagged = true;
  const auto dir = test::scratch_dir("confidence_io");
  const std::string path = (dir / "m.map.h5").string();
  {
    io::ArtifactWriter w(path, io::Provenance{"map", "rfcorr-test", nlohmann::json::object(), {}});
    fmap::write_point_map(w.root(), "map", {0, 1, 2});
    fmap::write_confidence(w.root(), c);
    w.commit();
  }
  fmap::MapConfidence r;
  REQUIRE(fmap::read_map_confidence(path, "map", r));
  CHECK(r.value == c.value);
  CHECK(r.consistency == c.consistency);
  CHECK(r.pair_agreement == c.pair_agreement);
  CHECK(r.distortion == c.distortion);
  CHECK(r.orientation == c.orientation);
  CHECK(r.num_samples == 64);
  CHECK(r.flagged);
  CHECK_FALSE(fmap::read_map_confidence(path, "map_forest", r));  // another dataset of the file has none
  std::ofstream(dir / "m.txt") << "0\n1\n2\n";
  CHECK_FALSE(fmap::read_map_confidence((dir / "m.txt").string(), "map", r));
}

TEST_CASE("the most trusted of several maps: the highest confidence, then the lowest distortion among equals", "[fmap]") {
  auto c = [](double value, double distortion) {
    fmap::MapConfidence m;
    m.value = value;
    m.distortion = distortion;
    return m;
  };
  // Brute force over small candidate lists: the kept map has the least distortion among those within tie.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<fmap::MapConfidence> list;
    const int n = 1 + trial % 4;
    for (int i = 0; i < n; ++i) list.push_back(c(std::round(u(rng) * 10) / 10, u(rng)));
    const double tie = trial % 2 ? 0.05 : 0.25;
    const size_t kept = fmap::most_trusted(list, tie);
    double highest = 0;
    for (const auto& m : list) highest = std::max(highest, m.value);
    REQUIRE(kept < list.size());
    CHECK(list[kept].value >= highest - tie);
    for (const auto& m : list)
      if (m.value >= highest - tie) CHECK(list[kept].distortion <= m.distortion);
  }
  CHECK(fmap::most_trusted({c(1.0, 0.05), c(0.98, 0.02)}, 0.05) == 1);  // both saturated: the tighter map
  CHECK(fmap::most_trusted({c(1.0, 0.05), c(0.90, 0.02)}, 0.05) == 0);  // a clearly lower confidence loses
  CHECK(fmap::most_trusted({c(0.5, 0.03), c(0.5, 0.03)}, 0.05) == 0);   // the first of equals
  CHECK_THROWS(fmap::most_trusted({}, 0.05));
}

TEST_CASE("confidence from distances: a part's enlarged distances agree at its scale, and only where allowed",
          "[fmap]") {
  // Ten points on a line, 0.2 apart on the target; the test shape is a part of 60% of the area, enlarged by
  // 1 / sqrt(0.6) = 1.29 at unit area, mapped right.
  const int n = 10;
  Eigen::MatrixXd D_M(n, n), D_R(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) D_R(a, b) = 0.2 * std::abs(a - b), D_M(a, b) = D_R(a, b) / std::sqrt(0.6);
  fmap::ConfidenceOptions o;
  const auto as_is = fmap::confidence_from_distances(D_M, D_R, 1.0, o);
  const auto searched = fmap::confidence_from_distances(D_M, D_R, 1.0, o, 0.6);
  INFO(fmap::describe(as_is) << " | " << fmap::describe(searched));
  CHECK(as_is.distance_scale == 1);
  CHECK(as_is.pair_agreement < 0.75);  // pairs over 0.5 apart differ by more than 0.05 + 15%
  CHECK(as_is.value == 0);
  CHECK(searched.pair_agreement == 1);
  CHECK(searched.value == 1);
  // sqrt(0.6) = 0.775: of the scales that agree, the one of the least distortion, in steps of 0.05
  CHECK(std::abs(searched.distance_scale - std::sqrt(0.6)) <= 0.025 + 1e-12);
  // A wrong map of the part does not become right at any scale: a reversed half.
  Eigen::MatrixXd D_wrong = D_R;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const double ya = a < n / 2 ? a : 3 * n / 2 - 1 - a, yb = b < n / 2 ? b : 3 * n / 2 - 1 - b;
      D_wrong(a, b) = 0.2 * std::abs(ya - yb);
    }
  CHECK(fmap::confidence_from_distances(D_M, D_wrong, 1.0, o, 0.6).value < 0.5);
}
