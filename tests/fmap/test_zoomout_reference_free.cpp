#include <catch2/catch.hpp>

#include <Eigen/QR>
#include <random>

#include <numeric>

#include "fmap/reference_free.hpp"
#include "fmap/zoomout.hpp"
#include "mesh/read.hpp"
#include "spectral/spectrum.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;
using namespace rfcorr::fmap;

namespace {
Basis orthonormal_basis(int n, int k, unsigned seed) {  // Phi^T diag(1/n) Phi = I
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd R(n, k);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) R(i, j) = g(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(R);
  return Eigen::MatrixXd(qr.householderQ() * Eigen::MatrixXd::Identity(n, k)) * std::sqrt(double(n));
}

SparseRowMatrix label_matrix(const std::vector<int>& label_of_vertex, int labels) {
  SparseRowMatrix X(labels, int(label_of_vertex.size()));
  std::vector<Eigen::Triplet<double>> t;
  for (size_t v = 0; v < label_of_vertex.size(); ++v) t.emplace_back(label_of_vertex[v], int(v), 1.0);
  X.setFromTriplets(t.begin(), t.end());
  return X;
}
}  // namespace

TEST_CASE("reference-free: two relabelled copies are matched through the labels", "[fmap]") {
  const int n = 150;
  Basis phi_L = orthonormal_basis(n, n, 1);  // the full basis: Phi Phi^T A is the identity
  std::vector<int> label_M(n), label_N(n);
  for (int v = 0; v < n; ++v) {
    label_M[size_t(v)] = (v * 17 + 5) % n;
    label_N[size_t(v)] = (v * 31 + 2) % n;
  }
  Basis phi_M(n, n), phi_N(n, n);  // each shape's basis is the label basis in its own vertex order
  for (int v = 0; v < n; ++v) {
    phi_M.row(v) = phi_L.row(label_M[size_t(v)]);
    phi_N.row(v) = -phi_L.row(label_N[size_t(v)]);  // and with flipped signs on N
  }
  Eigen::VectorXd mass = Eigen::VectorXd::Constant(n, 1.0 / n);
  Eigen::MatrixXd C = reference_free_fmap(label_matrix(label_M, n), label_matrix(label_N, n), phi_M, mass, phi_N, mass);
  CHECK(C.isApprox(-Eigen::MatrixXd::Identity(n, n), 1e-9));
  std::vector<int> samples = {0, 7, 42, 149};
  Eigen::MatrixXi cand = reference_free_candidates(C, phi_M, phi_N, samples, 3);
  for (size_t s = 0; s < samples.size(); ++s) {
    int m = samples[s];
    CHECK(label_N[size_t(cand(Eigen::Index(s), 0))] == label_M[size_t(m)]);
  }
}

TEST_CASE("ZoomOut recovers a permutation from a 30% corrupted map", "[fmap]") {
  const int n = 3000, k = 30;
  Basis phi_M = orthonormal_basis(n, k, 2);
  std::vector<int> truth(n);
  for (int m = 0; m < n; ++m) truth[size_t(m)] = int((uint64_t(m) * 1103 + 7) % n);
  Basis phi_R(n, k);
  for (int m = 0; m < n; ++m) phi_R.row(truth[size_t(m)]) = phi_M.row(m);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> any(0, n - 1);
  std::vector<int> start = truth;
  int corrupted = 0;
  for (int m = 0; m < n; ++m)
    if (m % 10 < 3) {
      start[size_t(m)] = any(rng);
      corrupted += start[size_t(m)] != truth[size_t(m)];
    }
  REQUIRE(corrupted > n / 4);
  ZoomOutOptions o;
  o.keep_input_within = 0;  // plain ZoomOut: these bases have no mesh
  o.k_start = 10;
  o.k_end = k;
  o.step = 5;
  SECTION("every vertex in every step") { o.num_samples = 0; }
  SECTION("intermediate steps on a sample of 600 vertices") { o.num_samples = 600; }
  Eigen::VectorXd mass = Eigen::VectorXd::Constant(n, 1.0 / n);
  Eigen::MatrixXd C;
  auto refined = zoomout(start, phi_M, mass, phi_R, o, &C);
  CHECK(refined == truth);
  CHECK(C.rows() == k);
  CHECK(C.isApprox(Eigen::MatrixXd::Identity(k, k), 1e-6));
}

TEST_CASE("ZoomOut keeps the ground truth between two poses of a real shape", "[fmap][data]") {
  // TOSCA wolf0 and wolf1 share their connectivity, so the identity is the true map. A refinement must not
  // move it: an approximate (surface-descent) search once turned 99.8% into 81% on cat9 -> cat0.
  spectral::SpectrumOptions so;
  so.num_eigenpairs = 60;
  const auto wolf0 = spectral::compute_spectrum(mesh::read_mesh(test::source_file("data/demo/wolf0.off").string()), so, "wolf0");
  const auto wolf1 = spectral::compute_spectrum(mesh::read_mesh(test::source_file("data/demo/wolf1.off").string()), so, "wolf1");
  const int n = wolf1.num_vertices();
  REQUIRE(n == wolf0.num_vertices());
  std::vector<int> identity(static_cast<size_t>(n));
  std::iota(identity.begin(), identity.end(), 0);
  ZoomOutOptions o;
  o.k_start = 20;
  o.k_end = 60;
  o.num_samples = 2000;  // fewer than the 4,344 vertices: the sampled path
  o.final_nearest = FinalNearest::kExact;
  const auto exact = zoomout(identity, wolf1.eigenvectors, wolf1.mass, wolf0.eigenvectors, o, nullptr, &wolf0.mesh);
  o.final_nearest = FinalNearest::kSurface;
  const auto surface = zoomout(identity, wolf1.eigenvectors, wolf1.mass, wolf0.eigenvectors, o, nullptr, &wolf0.mesh);
  for (const auto* refined : {&exact, &surface}) {
    int close = 0;
    for (int v = 0; v < n; ++v) close += (wolf0.mesh.V.row((*refined)[size_t(v)]) - wolf0.mesh.V.row(v)).norm() <= 0.05;
    INFO((refined == &exact ? "exact" : "surface") << " last step: within 0.05 of the truth: " << close << " of " << n);
    CHECK(close >= 0.97 * n);
  }
  // The surface search of the last step finds the exact nearest vertex or one beside it (within two mean
  // edge lengths) for almost every vertex (measured here: 95.6% the same, 98.1% within two edges; on TOSCA
  // michael at 52K vertices 97% the same and 99.9% within three edges).
  double edges = 0;
  for (Eigen::Index f = 0; f < wolf0.mesh.F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      edges += (wolf0.mesh.V.row(wolf0.mesh.F(f, c)) - wolf0.mesh.V.row(wolf0.mesh.F(f, (c + 1) % 3))).norm();
  const double mean_edge = edges / (3.0 * double(wolf0.mesh.F.rows()));
  int same = 0, beside = 0;
  for (int v = 0; v < n; ++v) {
    same += exact[size_t(v)] == surface[size_t(v)];
    beside += (wolf0.mesh.V.row(exact[size_t(v)]) - wolf0.mesh.V.row(surface[size_t(v)])).norm() <= 2 * mean_edge;
  }
  INFO("same target: " << same << ", within two edges: " << beside << " of " << n);
  CHECK(same >= 0.9 * n);
  CHECK(beside >= 0.97 * n);
}

TEST_CASE("ZoomOut keeping the input where it moved it little: all of it or none of it, a wrong region is mended",
          "[fmap]") {
  spectral::SpectrumOptions so;
  so.num_eigenpairs = 40;
  const auto wolf0 = spectral::compute_spectrum(mesh::read_mesh(test::source_file("data/demo/wolf0.off").string()), so, "wolf0");
  const auto wolf1 = spectral::compute_spectrum(mesh::read_mesh(test::source_file("data/demo/wolf1.off").string()), so, "wolf1");
  const int n = wolf1.num_vertices();
  // The true map (the identity) with one region sent to a single far-away vertex of wolf0.
  std::vector<int> input(static_cast<size_t>(n));
  std::iota(input.begin(), input.end(), 0);
  const Eigen::RowVector3d centre = wolf0.mesh.V.row(0);
  int far = 0;
  for (int v = 0; v < n; ++v)
    if ((wolf0.mesh.V.row(v) - centre).norm() > (wolf0.mesh.V.row(far) - centre).norm()) far = v;
  std::vector<bool> sent(static_cast<size_t>(n), false);
  int wrong = 0;
  for (int v = 0; v < n; ++v)
    if ((wolf0.mesh.V.row(v) - centre).norm() < 0.08) input[size_t(v)] = far, sent[size_t(v)] = true, ++wrong;
  REQUIRE(wrong > 20);
  ZoomOutOptions o;
  o.k_start = 10;
  o.k_end = 40;
  o.final_nearest = FinalNearest::kExact;
  o.keep_input_within = 0;  // plain ZoomOut
  auto run = [&](const ZoomOutOptions& options) {
    return zoomout(input, wolf1.eigenvectors, wolf1.mass, wolf0.eigenvectors, options, nullptr, &wolf0.mesh);
  };
  auto within = [&](const std::vector<int>& map, double r) {
    int close = 0;
    for (int v = 0; v < n; ++v) close += (wolf0.mesh.V.row(map[size_t(v)]) - wolf0.mesh.V.row(v)).norm() <= r;
    return close;
  };
  // A limit beyond the shape keeps the whole input: one step at k_end from it, as ZoomOut starting at k_end.
  ZoomOutOptions everything = o, one_step = o;
  everything.keep_input_within = 100;
  one_step.k_start = o.k_end;
  CHECK(run(everything) == run(one_step));
  // The sent region is far from where ZoomOut puts it, so with a limit of 0.1 it takes ZoomOut's targets.
  ZoomOutOptions keep = o;
  keep.keep_input_within = 0.1;
  const auto plain = run(o), kept = run(keep);
  int mended = 0;
  for (int v = 0; v < n; ++v)
    if (sent[size_t(v)]) mended += (wolf0.mesh.V.row(kept[size_t(v)]) - wolf0.mesh.V.row(v)).norm() <= 0.05;
  INFO("of the " << wrong << " vertices sent away, " << mended << " within 0.05 of the truth");
  CHECK(mended >= 0.9 * wrong);
  INFO("within 0.02 of the truth: plain ZoomOut " << within(plain, 0.02) << ", keeping the input " << within(kept, 0.02)
                                                  << " of " << n);
  CHECK(within(kept, 0.05) >= 0.97 * n);
  CHECK(within(kept, 0.02) >= within(plain, 0.02));
  // Without R's vertices there is nothing to measure the distance with.
  CHECK_THROWS_AS(zoomout(input, wolf1.eigenvectors, wolf1.mass, wolf0.eigenvectors, keep), UsageError);
}
