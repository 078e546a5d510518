// ZoomOut from a part of a shape to the whole shape: the functional map of a part is rectangular (its spectrum
// is denser), and a square one pulls the part's map apart.
#include <catch2/catch.hpp>

#include <numeric>
#include <random>

#include "discretise/variants.hpp"
#include "fmap/zoomout.hpp"
#include "mesh/read.hpp"
#include "spectral/spectrum.hpp"
#include "test_support.hpp"

using namespace rfcorr;

namespace {

// The part of `m` whose faces' centroids lie above the plane x . n = offset (its largest piece), with the
// input vertex of each part vertex.
mesh::TriMesh cut(const mesh::TriMesh& m, const Eigen::RowVector3d& n, double offset, std::vector<int>& input_vertex) {
  std::vector<char> keep(static_cast<size_t>(m.num_faces()));
  for (int f = 0; f < m.num_faces(); ++f)
    keep[size_t(f)] = ((m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3).dot(n) >= offset;
  experiments::discretise::Part part = experiments::discretise::keep_largest_part(m, keep);
  input_vertex.assign(size_t(part.mesh.num_vertices()), -1);
  for (int v = 0; v < m.num_vertices(); ++v)
    if (part.new_index[size_t(v)] >= 0) input_vertex[size_t(part.new_index[size_t(v)])] = v;
  return std::move(part.mesh);
}

}  // namespace

TEST_CASE("ZoomOut from a cut part of a shape to the whole: the partial map keeps more of it than a square one", "[fmap][data]") {
  // TOSCA wolf1 cut by a plane across its body (about 60% of the area kept) against the whole wolf0: the two
  // share their connectivity, so the truth is the part's vertex's own index on wolf0.
  spectral::SpectrumOptions so;
  so.num_eigenpairs = 60;
  const mesh::TriMesh whole = mesh::read_mesh(test::source_file("data/demo/wolf0.off").string());
  const mesh::TriMesh other_pose = mesh::read_mesh(test::source_file("data/demo/wolf1.off").string());
  const Eigen::RowVector3d n(1, 0, 0);
  const double offset = other_pose.V.col(0).minCoeff() + 0.4 * (other_pose.V.col(0).maxCoeff() - other_pose.V.col(0).minCoeff());
  std::vector<int> truth;
  const mesh::TriMesh part = cut(other_pose, n, offset, truth);
  const auto R = spectral::compute_spectrum(whole, so, "wolf0");
  const auto M = spectral::compute_spectrum(part, so, "wolf1 cut");
  const int m = M.num_vertices();
  INFO(m << " of " << R.num_vertices() << " vertices kept");
  REQUIRE(m > 0.3 * R.num_vertices());
  REQUIRE(m < 0.8 * R.num_vertices());

  // The input: the truth with a third of the part's vertices sent to a random vertex of the part's image.
  std::mt19937 rng(3);
  std::vector<int> input = truth;
  std::uniform_int_distribution<int> pick(0, m - 1);
  for (int v = 0; v < m; ++v)
    if (rng() % 3 == 0) input[size_t(v)] = truth[size_t(pick(rng))];
  auto close_share = [&](const std::vector<int>& map) {
    int close = 0;
    for (int v = 0; v < m; ++v) close += (R.mesh.V.row(map[size_t(v)]) - R.mesh.V.row(truth[size_t(v)])).norm() <= 0.05;
    return double(close) / m;
  };
  const double share = fmap::image_share(truth, &R.mesh);
  INFO("the truth covers " << share << " of the whole; the input is right at " << close_share(input));
  CHECK(share < 0.8);
  CHECK(fmap::image_share(input, &R.mesh) == Approx(share).margin(0.05));

  // Measured here: from the corrupted input, partial 73% within 0.05, square 66%; from the truth itself 71% and
  // 61%. ZoomOut alone does not keep a part's map (the cut's boundary changes the part's low eigenfunctions),
  // which is why rfcorr-refine keeps the input where ZoomOut moved it little (refine.keep_input_within).
  fmap::ZoomOutOptions o;
  o.k_start = 20;
  o.k_end = 60;
  o.keep_input_within = 0;  // ZoomOut alone
  o.final_nearest = fmap::FinalNearest::kExact;
  const double partial = close_share(fmap::zoomout(input, M.eigenvectors, M.mass, R.eigenvectors, o, nullptr, &R.mesh));
  o.partial_below = 0;  // square, as for a whole shape
  const double square = close_share(fmap::zoomout(input, M.eigenvectors, M.mass, R.eigenvectors, o, nullptr, &R.mesh));
  INFO("within 0.05 of the truth: partial " << partial << ", square " << square);
  CHECK(partial >= 0.7);
  CHECK(partial >= square + 0.04);
  // With the input kept where ZoomOut moved it little (the default), the part's map is better than its input.
  o.partial_below = fmap::ZoomOutOptions().partial_below;
  o.keep_input_within = fmap::ZoomOutOptions().keep_input_within;
  const double kept = close_share(fmap::zoomout(input, M.eigenvectors, M.mass, R.eigenvectors, o, nullptr, &R.mesh));
  INFO("with keep_input_within " << o.keep_input_within << ": " << kept);
  CHECK(kept >= close_share(input));
}
