// ZoomOut from a part of a shape to the whole shape: the functional map of a part is rectangular (its spectrum
// is denser), and a square one pulls the part's map apart.
#include <catch2/catch.hpp>

#include <numeric>
#include <random>

#include "fmap/zoomout.hpp"
#include "mesh/read.hpp"
#include "spectral/spectrum.hpp"
#include "test_support.hpp"

using namespace rfcorr;

namespace {

// The faces of `m` whose centroid lies above the plane x . n = offset, as a mesh of their vertices, with the
// input vertex of each part vertex.
mesh::TriMesh cut(const mesh::TriMesh& m, const Eigen::RowVector3d& n, double offset, std::vector<int>& input_vertex) {
  std::vector<int> index(static_cast<size_t>(m.num_vertices()), -1);
  std::vector<Eigen::RowVector3i> faces;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::RowVector3d c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3;
    if (c.dot(n) < offset) continue;
    Eigen::RowVector3i g;
    for (int k = 0; k < 3; ++k) {
      int& i = index[size_t(m.F(f, k))];
      if (i < 0) i = int(input_vertex.size()), input_vertex.push_back(m.F(f, k));
      g(k) = i;
    }
    faces.push_back(g);
  }
  mesh::TriMesh part;
  part.V.resize(Eigen::Index(input_vertex.size()), 3);
  for (size_t v = 0; v < input_vertex.size(); ++v) part.V.row(Eigen::Index(v)) = m.V.row(input_vertex[v]);
  part.F.resize(Eigen::Index(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) part.F.row(Eigen::Index(f)) = faces[f];
  return part;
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
