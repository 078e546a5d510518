#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <random>

#include "mesh/geometry.hpp"
#include "mesh/read.hpp"
#include "mesh/topology.hpp"
#include "mesh_test_util.hpp"

using namespace rfcorr;
using Catch::Matchers::Contains;

namespace {

mesh::TriMesh cube() {
  mesh::TriMesh m;
  m.V = test::cube_vertices();
  m.F.resize(12, 3);
  int f = 0;
  for (const auto& q : test::cube_quads()) {
    m.F.row(f++) << q[0], q[1], q[2];
    m.F.row(f++) << q[0], q[2], q[3];
  }
  return m;
}

}  // namespace

TEST_CASE("geometry: face and surface areas in closed form", "[mesh][geometry]") {
  const mesh::TriMesh t = test::tetrahedron();
  const Eigen::VectorXd a = mesh::face_areas(t);
  REQUIRE(a.size() == 4);
  CHECK(a(0) == Approx(0.5));
  CHECK(a(1) == Approx(0.5));
  CHECK(a(2) == Approx(0.5));
  CHECK(a(3) == Approx(std::sqrt(3.0) / 2));  // equilateral, side sqrt(2)
  CHECK(mesh::surface_area(cube()) == Approx(6.0));
}

TEST_CASE("geometry: boundary length in closed form: none on a closed cube, the rim of an open one", "[mesh][geometry]") {
  mesh::TriMesh m = cube();
  CHECK(mesh::boundary_length(m) == 0);
  // Without its last quad (two triangles) the cube has a square rim of four unit edges.
  mesh::TriMesh open = m;
  open.F.conservativeResize(10, 3);
  CHECK(mesh::boundary_length(open) == Approx(4.0));
  // Scaled by 2.5: the rim is 2.5 times longer. A face naming a vertex twice neither opens nor closes anything.
  open.V *= 2.5;
  open.F.conservativeResize(11, 3);
  open.F.row(10) << 0, 0, 1;
  CHECK(mesh::boundary_length(open) == Approx(10.0));
  mesh::TriMesh cloud;
  cloud.V = m.V;
  CHECK(mesh::boundary_length(cloud) == 0);
}

TEST_CASE("geometry: scale_to_unit_area returns s = 1/sqrt(area) and leaves area 1", "[mesh][geometry]") {
  mesh::TriMesh m = cube();
  m.V = (m.V * 3.7).rowwise() + Eigen::RowVector3d(1, -2, 5);  // area 6 * 3.7^2
  const mesh::TriMesh original = m;
  const double s = mesh::scale_to_unit_area(m);
  CHECK(s == Approx(1.0 / (3.7 * std::sqrt(6.0))));
  CHECK(mesh::surface_area(m) == Approx(1.0).epsilon(1e-12));
  CHECK((m.V - original.V * s).cwiseAbs().maxCoeff() < 1e-14);
  CHECK(mesh::unit_area_scale(m) == Approx(1.0));

  mesh::TriMesh flat;  // collinear corners: zero area
  flat.V.resize(3, 3);
  flat.V << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  flat.F.resize(1, 3);
  flat.F << 0, 1, 2;
  CHECK_THROWS_AS(mesh::scale_to_unit_area(flat), NumericalError);
}

TEST_CASE("topology: connected components numbered by smallest vertex, isolated vertices -1", "[mesh][topology]") {
  mesh::TriMesh m;
  m.V = mesh::Vertices::Random(9, 3);
  m.F.resize(3, 3);
  m.F << 5, 7, 6, 1, 2, 3, 3, 8, 2;  // components {1,2,3,8} and {5,6,7}; 0 and 4 unused
  Eigen::VectorXi component;
  CHECK(mesh::connected_components(m, component) == 2);
  Eigen::VectorXi expected(9);
  expected << -1, 0, 0, 0, -1, 1, 1, 1, 0;
  CHECK(component == expected);
}

TEST_CASE("topology: vertex-face adjacency lists every corner once, in face order", "[mesh][topology]") {
  std::mt19937 rng(3);
  mesh::TriMesh m;
  m.V = mesh::Vertices::Random(30, 3);
  m.F.resize(80, 3);
  for (int f = 0; f < 80; ++f)
    for (int c = 0; c < 3; ++c) m.F(f, c) = int(rng() % 30);
  const mesh::VertexFaceAdjacency adj = mesh::vertex_face_adjacency(m);
  REQUIRE(adj.offsets.size() == 31);
  for (int v = 0; v < 30; ++v) {
    std::vector<int> brute;
    for (int f = 0; f < 80; ++f)
      for (int c = 0; c < 3; ++c)
        if (m.F(f, c) == v) brute.push_back(f);
    const std::vector<int> listed(adj.faces.begin() + adj.offsets[v], adj.faces.begin() + adj.offsets[v + 1]);
    CHECK(listed == brute);
    CHECK(adj.degree(v) == int(brute.size()));
  }
}
