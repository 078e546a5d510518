// Point clouds as input (files with vertices and no faces, their normals kept), the neighbourhoods of points
// (k nearest against brute force, welding), the local triangulations of a cloud, and the tufted cover.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "mesh/intrinsic.hpp"
#include "mesh/neighbours.hpp"
#include "mesh/point_cloud.hpp"
#include "mesh/read.hpp"
#include "mesh/validate.hpp"
#include "mesh_test_util.hpp"

using namespace rfcorr;
using Catch::Matchers::Contains;

namespace {

const char* kPoints = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
const char* kNormals = "0 0 0 -1 -1 -1\n1 0 0 1 0 0\n0 1 0 0 1 0\n0 0 1 0 0 1\n";

void check_cloud(const mesh::TriMesh& m, bool with_normals) {
  CHECK(m.num_vertices() == 4);
  CHECK(m.num_faces() == 0);
  CHECK(m.is_point_cloud());
  CHECK(m.V(3, 2) == 1);
  if (with_normals) {
    REQUIRE(m.N.rows() == 4);
    CHECK(m.N.row(0) == Eigen::RowVector3d(-1, -1, -1));
    CHECK(m.N.row(2) == Eigen::RowVector3d(0, 1, 0));
  } else {
    CHECK(m.N.rows() == 0);
  }
}

int next_slot(int s) { return s - s % 3 + (s % 3 + 1) % 3; }

mesh::TriMesh random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  mesh::TriMesh m;
  m.V.resize(n, 3);
  for (int i = 0; i < n; ++i) m.V.row(i) << u(rng), u(rng), u(rng);
  return m;
}

}  // namespace

TEST_CASE("point clouds: PLY, OFF and OBJ files without faces, with and without normals", "[mesh][point-cloud]") {
  const auto dir = test::scratch_dir("point_cloud_read");
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n";
  check_cloud(mesh::read_mesh(test::write_text(dir, "a.ply", header + "end_header\n" + kPoints)), false);
  check_cloud(mesh::read_mesh(test::write_text(dir, "b.ply", header + "property float nx\nproperty float ny\n"
                                                             "property float nz\nend_header\n" + kNormals)), true);
  check_cloud(mesh::read_mesh(test::write_text(dir, "c.ply", header + "element face 0\nproperty list uchar int "
                                                             "vertex_indices\nend_header\n" + kPoints)), false);
  check_cloud(mesh::read_mesh(test::write_text(dir, "d.off", std::string("OFF\n4 0 0\n") + kPoints)), false);
  check_cloud(mesh::read_mesh(test::write_text(dir, "e.off", std::string("NOFF\n4 0 0\n") + kNormals)), true);
  check_cloud(mesh::read_mesh(test::write_text(dir, "f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n")), false);
  check_cloud(mesh::read_mesh(test::write_text(dir, "g.obj", "v 0 0 0\nvn -1 -1 -1\nv 1 0 0\nvn 1 0 0\nv 0 1 0\n"
                                                             "vn 0 1 0\nv 0 0 1\nvn 0 0 1\n")), true);
  // A mesh's normals are not kept (nor checked): the faces orient it.
  const mesh::TriMesh noff = mesh::read_mesh(
      test::write_text(dir, "h.off", std::string("NOFF\n4 1 0\n") + kNormals + "3 0 1 2\n"));
  CHECK(noff.N.rows() == 0);
  const mesh::TriMesh obj = mesh::read_mesh(test::write_text(dir, "i.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn x\nf 1 2 3\n"));
  CHECK(obj.num_faces() == 1);
  // Malformed normals of a point cloud name the line.
  CHECK_THROWS_WITH(mesh::read_mesh(test::write_text(dir, "j.off", "NOFF\n2 0 0\n0 0 0 1 0\n1 0 0 1 0 0\n")),
                    Contains("j.off") && Contains("line 3") && Contains("normal"));
  CHECK_THROWS_WITH(mesh::read_mesh(test::write_text(dir, "k.obj", "v 0 0 0\nv 1 0 0\nvn 0 0 1\n")),
                    Contains("k.obj") && Contains("one normal per vertex"));
  CHECK_THROWS_WITH(mesh::read_mesh(test::write_text(dir, "l.obj", "v 0 0 0\nvn 0 zero 1\n")),
                    Contains("l.obj") && Contains("line 2"));
  // The other stages get a clear word on a bare point cloud: its spectrum artifact is what they read.
  const mesh::TriMesh cloud = mesh::read_mesh(dir / "a.ply");
  CHECK_THROWS_WITH(mesh::check_mesh(cloud, "a.ply"), Contains("a.ply") && Contains("point cloud"));
}

TEST_CASE("nearest_neighbours and weld_coincident against brute force", "[mesh][point-cloud]") {
  mesh::TriMesh m = random_points(300, 5);
  const auto knn = mesh::nearest_neighbours(m.V, 12);
  for (int i = 0; i < m.num_vertices(); i += 7) {
    std::vector<std::pair<double, int>> all;
    for (int j = 0; j < m.num_vertices(); ++j)
      if (j != i) all.emplace_back((m.V.row(i) - m.V.row(j)).squaredNorm(), j);
    std::sort(all.begin(), all.end());
    REQUIRE(knn[size_t(i)].size() == 12);
    for (int r = 0; r < 12; ++r) CHECK(knn[size_t(i)][size_t(r)] == all[size_t(r)].second);
  }
  // Copies of points 3 and 7 (twice), one a hair away: welded to the first of each group.
  m.V.conservativeResize(303, 3);
  m.V.row(300) = m.V.row(7);
  m.V.row(301) = m.V.row(3) + Eigen::RowVector3d(1e-12, 0, 0);
  m.V.row(302) = m.V.row(7);
  const mesh::Welding w = mesh::weld_coincident(m.V, mesh::kDefaultWeldTolerance);
  CHECK(w.num_welded == 300);
  CHECK(w.num_merged() == 3);
  CHECK(w.welded[300] == w.welded[7]);
  CHECK(w.welded[302] == w.welded[7]);
  CHECK(w.welded[301] == w.welded[3]);
  CHECK(w.group_size[size_t(w.welded[7])] == 3);
  for (int i = 0; i < 300; ++i) CHECK(w.welded[size_t(i)] == i);  // no other point is that close
  CHECK(mesh::weld_coincident(m.V, 0).num_merged() == 0);
}

TEST_CASE("the tufted cover of any soup is closed, oriented and edge-manifold", "[mesh][intrinsic]") {
  // A non-manifold edge (0-1, three faces), inconsistent orientation, a bowtie at 1, boundary edges, a face
  // naming a vertex twice, and a face repeated.
  mesh::TriMesh m;
  m.V.resize(7, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1, 1.5, 0.5, 0.2, 1.5, -0.5, 0.1;
  m.F.resize(7, 3);
  m.F << 0, 1, 2, 0, 1, 3, 0, 1, 4, 1, 5, 6, 0, 0, 1, 2, 1, 5, 0, 1, 2;
  std::vector<double> lengths = mesh::side_lengths(m);
  const double epsilon = mesh::mollify_lengths(lengths, 1e-3);
  CHECK(epsilon == Approx(1e-3));  // the face (0, 0, 1) has l_c - l_a - l_b = 0 before
  for (size_t f = 0; f < lengths.size(); f += 3)
    for (int k = 0; k < 3; ++k)
      CHECK(lengths[f + k] + lengths[f + (k + 1) % 3] - lengths[f + (k + 2) % 3] >= 1e-3 - 1e-12);
  mesh::TuftedCoverReport report;
  mesh::IntrinsicTriangulation t = mesh::tufted_cover(m, lengths, &report);
  CHECK(report.nonmanifold_edges == 2);  // 0-1 (four faces, one of them twice) and 1-2 (with the repeat)
  CHECK(t.num_faces() == 14);
  auto check = [&] {
    for (int s = 0; s < int(t.tail.size()); ++s) {
      const int o = t.twin[size_t(s)];
      REQUIRE(o >= 0);
      CHECK(t.twin[size_t(o)] == s);
      CHECK(t.tail[size_t(o)] == t.tail[size_t(next_slot(s))]);
      CHECK(t.tail[size_t(s)] == t.tail[size_t(next_slot(o))]);
      CHECK(t.length[size_t(o)] == t.length[size_t(s)]);
    }
  };
  check();
  double before = 0, after = 0;
  for (int f = 0; f < t.num_faces(); ++f) before += mesh::area_from_lengths(t.length[3 * f], t.length[3 * f + 1], t.length[3 * f + 2]);
  mesh::flip_to_delaunay(t, mesh::default_max_flips(t));
  check();
  for (int f = 0; f < t.num_faces(); ++f) after += mesh::area_from_lengths(t.length[3 * f], t.length[3 * f + 1], t.length[3 * f + 2]);
  CHECK(after == Approx(before).epsilon(1e-12));  // a flip keeps the area of its two triangles
  for (int s = 0; s < int(t.tail.size()); ++s) CHECK(mesh::is_delaunay_edge(t, s));
  // A mesh that has the margin already is left alone.
  std::vector<double> clean = mesh::side_lengths(test::tetrahedron());
  CHECK(mesh::mollify_lengths(clean, 1e-3) == 0);
  CHECK(clean == mesh::side_lengths(test::tetrahedron()));
}

TEST_CASE("local triangulations of a planar cloud are its Delaunay triangles around each point",
          "[mesh][point-cloud]") {
  // A jittered planar grid: every interior point's triangles form a closed fan (its Delaunay star), each
  // counter-clockwise about the normal, and every triangle is found from its three corners.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  mesh::Vertices V(100, 3);
  for (int i = 0; i < 100; ++i) V.row(i) << i % 10 + u(rng), i / 10 + u(rng), 0;
  mesh::Vertices normals = mesh::Vertices::Zero(100, 3);
  normals.col(2).setOnes();
  const mesh::LocalTriangulation local = mesh::local_triangulations(V, normals, 30);
  CHECK(local.points_without_triangles == 0);
  for (Eigen::Index f = 0; f < local.triangles.rows(); ++f) {
    const Eigen::RowVector3d a = V.row(local.triangles(f, 0)), b = V.row(local.triangles(f, 1)),
                             c = V.row(local.triangles(f, 2));
    CHECK((b - a).cross(c - a).z() > 0);
  }
  const mesh::Faces unique = mesh::unique_triangles(local.triangles);
  // The planar Delaunay triangulation of 100 points in general position has 2n - 2 - h triangles (h on the
  // hull); the local ones agree with it away from the border, where 30 neighbours see the whole star.
  CHECK(unique.rows() >= 2 * 100 - 2 - 36);
  CHECK(local.triangles.rows() <= 3 * unique.rows());
  int interior_found_thrice = 0, interior = 0;
  for (Eigen::Index f = 0; f < unique.rows(); ++f) {
    bool inner = true;
    for (int c = 0; c < 3; ++c) {
      const int v = unique(f, c);
      inner = inner && v % 10 > 1 && v % 10 < 8 && v / 10 > 1 && v / 10 < 8;
    }
    if (!inner) continue;
    ++interior;
    std::array<int, 3> key = {unique(f, 0), unique(f, 1), unique(f, 2)};
    std::sort(key.begin(), key.end());
    int found = 0;
    for (Eigen::Index g = 0; g < local.triangles.rows(); ++g) {
      std::array<int, 3> other = {local.triangles(g, 0), local.triangles(g, 1), local.triangles(g, 2)};
      std::sort(other.begin(), other.end());
      found += other == key;
    }
    interior_found_thrice += found == 3;
  }
  CHECK(interior >= 40);
  CHECK(interior_found_thrice == interior);
}
