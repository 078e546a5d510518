// The meshings of rfcorr-discretise-dataset (experiments/discretise/variants.hpp) against closed forms and
// invariants: marching cubes closed and facing out, its coincident vertices where the field is exactly 0,
// the resolutions the remeshes aim at, the uneven mesh on the input surface, the cloud's area-uniform samples.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <map>
#include <random>

#include "discretise/variants.hpp"
#include "geodesic/shapes.hpp"
#include "mesh/geometry.hpp"
#include "mesh/orient.hpp"
#include "mesh/topology.hpp"

using namespace rfcorr;
using namespace rfcorr::experiments::discretise;

namespace {

// Every directed edge once and its reverse once: closed and consistently oriented (indices, not positions).
bool closed_and_oriented(const mesh::TriMesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) ++directed[{m.F(f, k), m.F(f, (k + 1) % 3)}];
  for (const auto& [e, n] : directed) {
    auto reverse = directed.find({e.second, e.first});
    if (n != 1 || reverse == directed.end() || reverse->second != 1) return false;
  }
  return true;
}

Grid field(int n, double h, const std::function<double(const Eigen::Vector3d&)>& f) {
  Grid g;
  g.h = h;
  g.nx = g.ny = g.nz = n;
  g.values.resize(size_t(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) g.at(i, j, k) = f(g.point(i, j, k));
  return g;
}

}  // namespace

TEST_CASE("marching cubes of a sphere's distance: closed, facing out, on the sphere, its volume", "[experiments][discretise]") {
  const double r = 0.8;
  const Eigen::Vector3d c(1.013, 0.987, 1.021);  // off the grid's points
  const Grid g = field(41, 0.05, [&](const Eigen::Vector3d& p) { return (p - c).norm() - r; });
  const mesh::TriMesh m = marching_cubes(g);
  REQUIRE(m.num_faces() > 1000);
  CHECK(closed_and_oriented(m));
  CHECK(count_degeneracies(m).duplicate_vertices == 0);
  // Vertices on the sphere up to the linear interpolation's error (h^2 / 8r at most along an edge).
  double worst = 0;
  for (int v = 0; v < m.num_vertices(); ++v) worst = std::max(worst, std::abs((m.V.row(v).transpose() - c).norm() - r));
  CHECK(worst < 0.05 * 0.05 / r);
  // Facing out: the signed volume is the ball's, within the polyhedron's inscribed shortfall.
  const double volume = mesh::signed_volume(m, c.transpose()), ball = 4.0 / 3 * M_PI * r * r * r;
  CHECK(volume > 0.98 * ball);
  CHECK(volume < ball);
  int inward = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::RowVector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), d = m.V.row(m.F(f, 2));
    inward += (b - a).cross(d - a).dot((a + b + d) / 3 - c.transpose()) <= 0;
  }
  CHECK(inward == 0);
}

TEST_CASE("marching cubes of random fields: ambiguous faces and cubes close up with their neighbours, every edge of two faces",
          "[experiments][discretise]") {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    // Random values inside, positive on the border so that every surface is closed; many ambiguous faces.
    Grid g = field(7, 1.0, [](const Eigen::Vector3d&) { return 1.0; });
    for (int k = 1; k < 6; ++k)
      for (int j = 1; j < 6; ++j)
        for (int i = 1; i < 6; ++i) g.at(i, j, k) = double(rng() % 2001) / 1000.0 - 1.1;
    const mesh::TriMesh m = marching_cubes(g);
    INFO("trial " << trial);
    REQUIRE(m.num_faces() > 0);
    CHECK(closed_and_oriented(m));
    CHECK(mesh::signed_volume(m, Eigen::RowVector3d::Zero()) > 0);
  }
}

TEST_CASE("marching cubes where the field is exactly 0: coincident vertices and zero-area faces, kept", "[experiments][discretise]") {
  // One grid point at exactly 0 with two inside neighbours: the two crossing edges at it both put their vertex
  // on it, so exactly one vertex is a duplicate, and the faces joining the two have no area.
  Grid g = field(5, 1.0, [](const Eigen::Vector3d&) { return 1.0; });
  g.at(2, 2, 2) = 0;
  g.at(1, 2, 2) = -1;
  g.at(2, 1, 2) = -1;
  const mesh::TriMesh m = marching_cubes(g);
  const Degeneracies d = count_degeneracies(m);
  CHECK(d.duplicate_vertices == 1);
  CHECK(d.zero_area_faces >= 1);
  CHECK(d.repeated_index_faces == 0);
  CHECK(closed_and_oriented(m));
  CHECK(d.boundary_edges == 0);
  CHECK(d.nonmanifold_edges == 0);
}

TEST_CASE("the marching-cubes variant of a closed mesh: near the vertex target, its zeros where the volume is quantised", "[experiments][discretise]") {
  const mesh::TriMesh sphere = test::icosphere(4);
  MarchingCubesOptions o;
  o.target_vertices = 3000;
  MarchingCubesReport report;
  const mesh::TriMesh m = marching_cubes_variant(sphere, o, "sphere", &report);
  CHECK(std::abs(m.num_vertices() / 3000.0 - 1) < 0.05);
  CHECK(report.unbalanced_lines == 0);
  CHECK(closed_and_oriented(m));
  // The grid points at exactly 0 are those within half a quantum of the surface; each gives a vertex on it.
  CHECK(report.zero_points > 0);
  for (int v = 0; v < m.num_vertices(); ++v) REQUIRE(std::abs(m.V.row(v).norm() - 1) < report.h * 0.1);
  o.quantum = 0;
  const mesh::TriMesh smooth = marching_cubes_variant(sphere, o, "sphere", &report);
  CHECK(report.zero_points == 0);
  CHECK(count_degeneracies(smooth).duplicate_vertices == 0);
}

TEST_CASE("isotropic remeshing and decimation reach the vertex ratios they are named after", "[experiments][discretise]") {
  // Edges of unequal lengths, as a scan's or a remesher's are: on an icosphere, whose edges are all alike, the
  // vertex count is a step function of the target length (no edge is split until all are).
  mesh::TriMesh sphere = test::icosphere(4);  // 2,562 vertices
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> bump(0.9, 1.1);
  for (int v = 0; v < sphere.num_vertices(); ++v) sphere.V.row(v) *= bump(rng);
  for (double ratio : {1.3, 3.0}) {
    const mesh::TriMesh m = isotropic(sphere, ratio, 5, "sphere");
    INFO("iso x" << ratio << ": " << m.num_vertices() << " vertices");
    CHECK(std::abs(m.num_vertices() / (ratio * sphere.num_vertices()) - 1) < 0.03);
    CHECK(closed_and_oriented(m));
    CHECK(mesh::signed_volume(m, Eigen::RowVector3d::Zero()) > 0);
  }
  const mesh::TriMesh d = decimate(sphere, 0.4, "sphere");
  CHECK(std::abs(d.num_vertices() / (0.4 * sphere.num_vertices()) - 1) < 0.03);
  CHECK(closed_and_oriented(d));
}

TEST_CASE("the uneven variant: its density rises several times near the seeds, its vertices stay on the surface", "[experiments][discretise]") {
  const mesh::TriMesh sphere = test::icosphere(4);
  UnevenOptions o;
  o.seeds = 2;
  o.radius = 0.2;
  UnevenReport report;
  const mesh::TriMesh m = uneven(sphere, o, 11, "sphere", &report);
  CHECK(report.seed_faces.size() == 2);
  CHECK(report.inner_density > 4 * report.outer_density);
  CHECK(report.inner_density < 12 * report.outer_density);
  CHECK(closed_and_oriented(m));
  // On the input's surface: no farther from the centre than its vertices, no nearer than its faces' planes
  // less the sag of a chord of the finest length (edges that CGAL splits on a region's border are split at
  // their midpoints, which stay on the chord).
  double longest = 0;
  for (int f = 0; f < sphere.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      longest = std::max(longest, (sphere.V.row(sphere.F(f, c)) - sphere.V.row(sphere.F(f, (c + 1) % 3))).norm());
  const double sag = longest * longest / 8;
  double nearest_plane = 1;
  for (int f = 0; f < sphere.num_faces(); ++f) {
    const Eigen::RowVector3d a = sphere.V.row(sphere.F(f, 0)), b = sphere.V.row(sphere.F(f, 1)), c = sphere.V.row(sphere.F(f, 2));
    nearest_plane = std::min(nearest_plane, std::abs((b - a).cross(c - a).normalized().dot(a)));
  }
  for (int v = 0; v < m.num_vertices(); ++v) {
    REQUIRE(m.V.row(v).norm() < 1 + 1e-9);
    REQUIRE(m.V.row(v).norm() > nearest_plane - sag);
  }
  // The same seed gives the same mesh.
  const mesh::TriMesh again = uneven(sphere, o, 11, "sphere");
  CHECK(again.V == m.V);
  CHECK(again.F == m.F);
}

TEST_CASE("the point cloud: area-uniform samples with unit outward normals, the same for a seed", "[experiments][discretise]") {
  // A cube of two triangles per side, one side stretched: each side's share of the samples is its share of
  // the area.
  mesh::TriMesh box;
  box.V.resize(8, 3);
  for (int c = 0; c < 8; ++c) box.V.row(c) << 3.0 * (c & 1), (c >> 1) & 1, (c >> 2) & 1;
  box.F.resize(12, 3);
  box.F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  const int n = 20000;
  const PointCloud cloud = sample_cloud(box, n, 3);
  REQUIRE(cloud.points.rows() == n);
  int on_end = 0;  // the two unit squares x = 0 and x = 3, 2 of the area 14
  for (int s = 0; s < n; ++s) {
    CHECK(std::abs(cloud.normals.row(s).norm() - 1) < 1e-6);
    const Eigen::RowVector3d p = cloud.points.row(s);
    on_end += std::abs(p(0)) < 1e-6 || std::abs(p(0) - 3) < 1e-6;
    // Outward: along the offset from the box's centre.
    REQUIRE(cloud.normals.row(s).dot(p - Eigen::RowVector3d(1.5, 0.5, 0.5)) > 0);
  }
  const double share = 2.0 / 14, sd = std::sqrt(share * (1 - share) / n);
  CHECK(std::abs(double(on_end) / n - share) < 4 * sd);
  const PointCloud again = sample_cloud(box, n, 3), other = sample_cloud(box, n, 4);
  CHECK(again.points == cloud.points);
  CHECK(other.points != cloud.points);
}

TEST_CASE("parts: a plane cut and geodesic holes keep the area asked, as a subset of the input's vertices", "[experiments][discretise]") {
  const mesh::TriMesh sphere = test::icosphere(4);  // 2,562 vertices, closed
  const double area = mesh::surface_area(sphere);
  auto check_subset = [&](const Part& part) {
    // Every kept vertex sits where it was in the input, and the part's faces are input faces.
    int kept = 0;
    for (int v = 0; v < sphere.num_vertices(); ++v) {
      const int n = part.new_index[size_t(v)];
      if (n < 0) continue;
      ++kept;
      REQUIRE(part.mesh.V.row(n) == sphere.V.row(v));
    }
    CHECK(kept == part.mesh.num_vertices());
    CHECK(mesh::surface_area(part.mesh) / area == Approx(part.kept_area).epsilon(1e-9));
    Eigen::VectorXi component;
    CHECK(mesh::connected_components(part.mesh, component) == 1);
  };
  for (double keep : {0.4, 0.6, 0.8}) {
    const Part cut = plane_cut(sphere, keep, 7, "sphere");
    INFO("cut keeping " << keep << ": " << cut.kept_area);
    check_subset(cut);
    // On a sphere every plane leaves one cap: the area is the one asked, to a face's area.
    CHECK(std::abs(cut.kept_area - keep) < 0.01);
    // A cap: the kept vertices lie on one side of a plane, so their mean is off the centre along it.
    CHECK(cut.mesh.V.colwise().mean().norm() > 0.05);
  }
  for (double remove : {0.1, 0.2}) {
    const Part holed = geodesic_holes(sphere, remove, 2, 3, "sphere");
    INFO("holes removing " << remove << ": " << holed.kept_area);
    check_subset(holed);
    CHECK(std::abs(1 - holed.kept_area - remove) < 0.01);
  }
  // The same seed, the same part; another seed, another one.
  CHECK(plane_cut(sphere, 0.6, 7, "sphere").new_index == plane_cut(sphere, 0.6, 7, "sphere").new_index);
  CHECK(plane_cut(sphere, 0.6, 8, "sphere").new_index != plane_cut(sphere, 0.6, 7, "sphere").new_index);
}

TEST_CASE("variant names: the ratio in tenths, unknown names refused", "[experiments][discretise]") {
  CHECK(parse_variant("iso13").ratio == Approx(1.3));
  CHECK(parse_variant("iso30").kind == Variant::Kind::kIsotropic);
  CHECK(parse_variant("decim04").ratio == Approx(0.4));
  CHECK(parse_variant("mc").kind == Variant::Kind::kMarchingCubes);
  CHECK_THROWS_WITH(parse_variant("decim12"), Catch::Contains("less than 10 tenths"));
  CHECK_THROWS_WITH(parse_variant("iso"), Catch::Contains("tenths"));
  CHECK_THROWS_WITH(parse_variant("voxels"), Catch::Contains("unknown variant 'voxels'"));
  CHECK(parse_variant("cut60").kind == Variant::Kind::kCut);
  CHECK(parse_variant("cut60").ratio == Approx(0.6));
  CHECK(parse_variant("holes15").ratio == Approx(0.15));
  CHECK_THROWS_WITH(parse_variant("cut6"), Catch::Contains("percent, two digits"));
}
