#include <catch2/catch.hpp>

#include "mesh/read.hpp"
#include "mesh_test_util.hpp"

using namespace rfcorr;
using Catch::Matchers::Contains;

TEST_CASE("OBJ: v with w or colours, the four corner forms, negative indices, ignored statements", "[mesh][obj]") {
  const auto dir = test::scratch_dir("obj_forms");
  const std::string text =
      "# a tetrahedron\r\n"
      "mtllib tetra.mtl\r\n"
      "o tetra\r\n"
      "v 0 0 0\r\n"
      "v 1 0 0 1.0\r\n"
      "v 0 1 0 0.5 0.5 0.5\r\n"
      "vt 0 0\r\nvt 1 0\r\nvt 0 1\r\n"
      "vn 0 0 1\r\n"
      "g side\r\nusemtl red\r\ns 1\r\n"
      "f 1 3 2\r\n"
      "v 0 0 1 # defined after the first face\r\n"
      "f 1/1 2/2 4/3\r\n"
      "f -4//1 -1//1 -2//1\r\n"
      "s off\r\n"
      "f 2/2/1 3/3/1 4/1/1\r\n"
      "l 1 2\r\n";
  CHECK(test::same_mesh(mesh::read_obj(test::write_text(dir, "t.obj", text)), test::tetrahedron()));
  CHECK(test::same_mesh(mesh::read_mesh(test::write_text(dir, "T.OBJ", text)), test::tetrahedron()));
}

TEST_CASE("OBJ: faces may name vertices defined further down", "[mesh][obj]") {
  const auto dir = test::scratch_dir("obj_forward");
  const std::string text = "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  CHECK(test::same_mesh(mesh::read_obj(test::write_text(dir, "t.obj", text)), test::tetrahedron()));
}

TEST_CASE("OBJ: quads are triangulated or rejected", "[mesh][obj]") {
  const auto dir = test::scratch_dir("obj_quads");
  std::string text;
  const mesh::Vertices V = test::cube_vertices();
  for (int i = 0; i < 8; ++i)
    text += "v " + std::to_string(V(i, 0)) + " " + std::to_string(V(i, 1)) + " " + std::to_string(V(i, 2)) + "\n";
  for (const auto& q : test::cube_quads()) {
    text += "f";
    for (int k : q) text += " " + std::to_string(k - 8) + "//" + std::to_string(k + 1);  // relative indices
    text += "\n";
  }
  const std::string path = test::write_text(dir, "cube.obj", text);
  const mesh::TriMesh m = mesh::read_obj(path);
  REQUIRE(m.num_faces() == 12);
  CHECK(m.V == V);
  CHECK(m.F.row(0) == Eigen::RowVector3i(0, 3, 2));
  CHECK(m.F.row(1) == Eigen::RowVector3i(0, 2, 1));
  mesh::ReadOptions reject;
  reject.polygons = mesh::PolygonPolicy::kReject;
  CHECK_THAT(test::input_error([&] { mesh::read_obj(path, reject); }),
             Contains(path) && Contains("line 9") && Contains("polygon with 4 vertices"));
}

TEST_CASE("OBJ: malformed files name the file, the line and the problem", "[mesh][obj]") {
  const auto dir = test::scratch_dir("obj_errors");
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  struct Case {
    const char* name;
    std::string text;
    std::vector<std::string> expected;
  };
  const Case cases[] = {
      {"two_coords.obj", "v 0 0 0\nv 1 0\n", {"line 2", "vertex with 2 coordinates"}},
      {"word.obj", "v 0 zero 0\n", {"line 1", "'zero'"}},
      {"inf.obj", "v 0 inf 0\n", {"line 1", "non-finite"}},
      {"zero_index.obj", v3 + "f 0 1 2\n", {"line 4", "vertex index 0", "start at 1"}},
      {"before_first.obj", v3 + "f -1 -2 -4\n", {"line 4", "relative vertex index -4", "3 vertices defined"}},
      {"out_of_range.obj", v3 + "f 1 2 3\nf 1 2 4\n# nothing\n", {"line 5", "vertex index 4 out of range"}},
      {"bad_corner.obj", v3 + "f 1 2 x/1\n", {"line 4", "'x/1'"}},
      {"empty_corner.obj", v3 + "f 1 2 /1\n", {"line 4", "'/1'"}},
      {"two_corners.obj", v3 + "f 1 2\n", {"line 4", "face with 2 vertices"}},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const std::string path = test::write_text(dir, c.name, c.text);
    const std::string message = test::input_error([&] { mesh::read_obj(path); });
    CHECK_THAT(message, Contains(path));
    for (const std::string& e : c.expected) CHECK_THAT(message, Contains(e));
  }
}

TEST_CASE("read_mesh: dispatch on the extension in any case, unknown extensions refused", "[mesh]") {
  const auto dir = test::scratch_dir("read_mesh_dispatch");
  const std::string off = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  CHECK(test::same_mesh(mesh::read_mesh(test::write_text(dir, "a.OfF", off)), test::tetrahedron()));
  for (const char* name : {"a.stl", "noextension"}) {
    const std::string path = test::write_text(dir, name, off);
    CHECK_THAT(test::input_error([&] { mesh::read_mesh(path); }),
               Contains(path) && Contains(".off, .ply, .obj, .mat") && Contains("unknown mesh format"));
  }
  // A PLY body behind an .off name is reported by the OFF reader, not silently accepted.
  CHECK_THAT(test::input_error([&] { mesh::read_mesh(test::write_text(dir, "b.off", "ply\nformat ascii 1.0\n")); }),
             Contains("not an OFF file"));
}
