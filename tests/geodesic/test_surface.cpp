#include <CGAL/Polygon_mesh_processing/orientation.h>

#include <catch2/catch.hpp>
#include <set>
#include <string>

#include "geodesic/intrinsic.hpp"
#include "spectral/mesh_input.hpp"
#include "geodesic/shapes.hpp"
#include "geodesic/surface.hpp"
#include "test_support.hpp"

using namespace rfcorr;

namespace {

// What every repaired surface must satisfy, whatever the input.
void check_repair(const mesh::TriMesh& soup, const geodesic::RepairedSurface& r) {
  REQUIRE(r.mesh.is_valid(false));
  CHECK(int(r.mesh.number_of_faces()) + r.num_dropped_faces == soup.num_faces());
  CHECK(r.face_original.size() == r.mesh.number_of_faces());
  // Every copy sits where its soup vertex is, and every soup vertex on a kept face has a copy.
  for (size_t v = 0; v < r.original.size(); ++v) CHECK((r.oriented.V.row(Eigen::Index(v)) - soup.V.row(r.original[v])).norm() == 0);
  std::vector<char> on_face(size_t(soup.num_vertices()), 0);
  for (int f : r.face_original)
    for (int k = 0; k < 3; ++k) on_face[size_t(soup.F(f, k))] = 1;
  for (int v = 0; v < soup.num_vertices(); ++v) CHECK(r.copies[size_t(v)].empty() == !on_face[size_t(v)]);
  // Each kept face is its soup face, possibly reversed, with copies in place of vertices.
  for (size_t f = 0; f < r.face_original.size(); ++f) {
    std::multiset<int> a, b;
    for (int k = 0; k < 3; ++k) {
      a.insert(soup.F(r.face_original[f], k));
      b.insert(r.original[size_t(r.oriented.F(Eigen::Index(f), k))]);
    }
    CHECK(a == b);
  }
  // Consistently oriented and manifold: no directed edge twice (this throws otherwise).
  CHECK_NOTHROW(geodesic::intrinsic_from_mesh(r.oriented));
}

}  // namespace

TEST_CASE("repair keeps a clean mesh as it is", "[geodesic][repair]") {
  auto sphere = test::icosphere(2);
  auto r = geodesic::repair_surface(sphere);
  check_repair(sphere, r);
  CHECK(r.num_reversed_faces == 0);
  CHECK(r.num_split_vertices == 0);
  CHECK(r.mesh.number_of_vertices() == size_t(sphere.num_vertices()));
}

TEST_CASE("repair reorients flipped faces and splits a pinched vertex", "[geodesic][repair]") {
  // Two squares touching at one corner (vertex 0 of the second is vertex 24 of the first): a singular vertex.
  auto a = test::grid_square(4);
  auto b = test::grid_square(4);
  mesh::TriMesh m = test::disjoint_union(a, test::flip_every_other_face(b), Eigen::RowVector3d(1, 1, 0));
  const int n = a.num_vertices();
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (m.F(f, k) == n) m.F(f, k) = n - 1;  // glue b's corner (1,1) onto a's corner (1,1)
  auto r = geodesic::repair_surface(m);
  check_repair(m, r);
  CHECK(r.num_reversed_faces > 0);
  CHECK(r.num_split_vertices == 1);
  CHECK(r.copies[size_t(n - 1)].size() == 2);
}

TEST_CASE("repair of TOSCA meshes with inconsistent orientation", "[geodesic][repair][data]") {
  // centaur3 is closed; michael0 and david0 have 100 boundary edges (data README).
  for (const char* name : {"tosca/centaur3.off", "tosca/michael0.off", "tosca/david0.off"}) {
    RFCORR_REQUIRE_DATA(name);
    INFO(name);
    auto soup = spectral::load_mesh(test::data_file(name).string());
    auto r = geodesic::repair_surface(soup);
    check_repair(soup, r);
    CHECK(r.num_reversed_faces > 0);
    CHECK(CGAL::is_closed(r.mesh) == (std::string(name) == "tosca/centaur3.off"));  // holes stay holes
  }
}
