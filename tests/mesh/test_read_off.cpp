#include <catch2/catch.hpp>

#include <fstream>

#include "mesh/read.hpp"
#include "mesh_test_util.hpp"

using namespace rfcorr;
using Catch::Matchers::Contains;

namespace {

/// The tetrahedron as OFF text with `vertex_extra` appended to each vertex line and `face_extra` to each
/// face line, and `keyword` as the first token.
std::string tetra_off(const std::string& keyword, const std::string& vertex_extra = "",
                      const std::string& face_extra = "") {
  const mesh::TriMesh t = test::tetrahedron();
  std::string s = keyword + "\n4 4 6\n";
  for (int i = 0; i < 4; ++i)
    s += std::to_string(int(t.V(i, 0))) + " " + std::to_string(int(t.V(i, 1))) + " " +
         std::to_string(int(t.V(i, 2))) + vertex_extra + "\n";
  for (int f = 0; f < 4; ++f)
    s += "3 " + std::to_string(t.F(f, 0)) + " " + std::to_string(t.F(f, 1)) + " " + std::to_string(t.F(f, 2)) +
         face_extra + "\n";
  return s;
}

std::string crlf(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '\n' ? std::string("\r\n") : std::string(1, c);
  return out;
}

}  // namespace

TEST_CASE("OFF: plain, keyword variants with extra per-vertex fields, face colours", "[mesh][off]") {
  const auto dir = test::scratch_dir("off_variants");
  const mesh::TriMesh expected = test::tetrahedron();
  struct Case {
    const char* name;
    std::string text;
  };
  const Case cases[] = {
      {"plain.off", tetra_off("OFF")},
      {"coff_rgba.off", tetra_off("COFF", " 255 0 0 255")},
      {"coff_float_rgb.off", tetra_off("COFF", " 0.5 0.25 1.0")},
      {"noff.off", tetra_off("NOFF", " 0 0 1")},
      {"cnoff.off", tetra_off("CNOFF", " 0 0 1 10 20 30 255")},
      {"stoff.off", tetra_off("STOFF", " 0.5 0.5")},
      {"face_colour.off", tetra_off("OFF", "", " 255 128 0")},
      {"face_colour_rgba.off", tetra_off("COFF", " 1 2 3 4", " 0.1 0.2 0.3 0.4")},
      {"nooff.off", tetra_off("nOFF\n3")},
      {"no_keyword.off", tetra_off("").substr(1)},
      {"windows.off", crlf(tetra_off("COFF", " 255 0 0 255", " 1 2 3"))},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const mesh::TriMesh m = mesh::read_off(test::write_text(dir, c.name, c.text));
    CHECK(test::same_mesh(m, expected));
  }
}

TEST_CASE("OFF: comments and blank lines anywhere, counts on the keyword line", "[mesh][off]") {
  const auto dir = test::scratch_dir("off_comments");
  const std::string text =
      "# a comment before the keyword\n\nOFF 4 4 0 # counts on the same line\n"
      "# vertices\n0 0 0\n\n1 0 0 # trailing comment\n   \n0 1 0\n\t0 0 1\n"
      "# faces\n3 0 2 1\n3 0 1 3\n\n# between faces\n3 0 3 2\n3 1 2 3\n# after the last face\n\n";
  CHECK(test::same_mesh(mesh::read_off(test::write_text(dir, "c.off", text)), test::tetrahedron()));
  CHECK(test::same_mesh(mesh::read_off(test::write_text(dir, "crlf.off", crlf(text))), test::tetrahedron()));
  // A UTF-8 byte order mark and a file without a final newline.
  std::string bom = "\xEF\xBB\xBF" + tetra_off("OFF");
  bom.pop_back();
  CHECK(test::same_mesh(mesh::read_off(test::write_text(dir, "bom.off", bom)), test::tetrahedron()));
}

TEST_CASE("OFF: quads are fan-triangulated by default or rejected with the line named", "[mesh][off]") {
  const auto dir = test::scratch_dir("off_quads");
  std::string text = "OFF\n8 6 12\n";
  const mesh::Vertices V = test::cube_vertices();
  for (int i = 0; i < 8; ++i)
    text += std::to_string(int(V(i, 0))) + " " + std::to_string(int(V(i, 1))) + " " + std::to_string(int(V(i, 2))) + "\n";
  for (const auto& q : test::cube_quads())
    text += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
            std::to_string(q[3]) + "\n";
  const std::string path = test::write_text(dir, "cube.off", text);
  const mesh::TriMesh m = mesh::read_off(path);
  REQUIRE(m.num_faces() == 12);
  CHECK(m.V == V);
  const auto quads = test::cube_quads();
  for (int q = 0; q < 6; ++q) {  // fan (v0, v1, v2), (v0, v2, v3) keeps the quad's orientation
    CHECK(m.F.row(2 * q) == Eigen::RowVector3i(quads[q][0], quads[q][1], quads[q][2]));
    CHECK(m.F.row(2 * q + 1) == Eigen::RowVector3i(quads[q][0], quads[q][2], quads[q][3]));
  }
  mesh::ReadOptions reject;
  reject.polygons = mesh::PolygonPolicy::kReject;
  const std::string message = test::input_error([&] { mesh::read_off(path, reject); });
  CHECK_THAT(message, Contains(path) && Contains("line 11") && Contains("polygon with 4 vertices"));
}

TEST_CASE("OFF: malformed files name the file, the line and the problem", "[mesh][off]") {
  const auto dir = test::scratch_dir("off_errors");
  struct Case {
    const char* name;
    std::string text;
    std::vector<std::string> expected;  // substrings of the message
  };
  const std::string good = tetra_off("OFF");
  const Case cases[] = {
      {"empty.off", "", {"empty file"}},
      {"only_comments.off", "# nothing\n\n", {"empty file"}},
      {"keyword.off", "OFX\n4 4 0\n", {"line 1", "not an OFF file", "'OFX'"}},
      {"no_counts.off", "OFF\n", {"line 1", "before the vertex and face counts"}},
      {"bad_count.off", "OFF\n4 x 0\n", {"line 2", "number of faces", "'x'"}},
      {"neg_count.off", "OFF\n-4 4 0\n", {"line 2", "invalid number of vertices"}},
      {"extra_count.off", "OFF\n4 4 0 9\n", {"line 2", "'9'"}},
      {"binary.off", "OFF BINARY\n", {"line 1", "binary OFF"}},
      {"4d.off", "4OFF\n1 0 0\n0 0 0 1\n", {"line 1", "4-dimensional"}},
      {"ndim.off", "nOFF\n4\n4 4 0\n", {"line 2", "only 3-dimensional"}},
      {"truncated_vertices.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n", {"line 4", "file ends after 2 of 4 vertices"}},
      {"truncated_faces.off", good.substr(0, good.rfind("3 1 2 3")), {"line 9", "file ends after 3 of 4 faces"}},
      {"two_coords.off", "OFF\n4 4 0\n0 0 0\n1 0\n", {"line 4", "vertex 1 has 2 coordinates"}},
      {"nonnumeric.off", "OFF\n4 4 0\n0 0 0\n1 abc 0\n", {"line 4", "expected a number", "'abc'"}},
      {"glued.off", "OFF\n4 4 0\n0 0 0\n1 0 0x\n", {"line 4", "'0x'"}},
      {"nan.off", "OFF\n4 4 0\n0 0 0\n1 nan 0\n", {"line 4", "non-finite"}},
      {"face_size.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\nthree 0 1 2\n", {"line 6", "'three'"}},
      {"face_short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", {"line 6", "announces 3 vertices but lists 2"}},
      {"face_two.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", {"line 6", "face with 2 vertices"}},
      {"index_range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", {"line 6", "vertex index 3 out of range"}},
      {"index_negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", {"line 6", "vertex index -1 out of range"}},
      {"index_float.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n", {"line 6", "'1.5'"}},
      {"extra_face.off", good + "3 0 1 2\n", {"line 11", "unexpected data after the last face"}},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const std::string path = test::write_text(dir, c.name, c.text);
    const std::string message = test::input_error([&] { mesh::read_off(path); });
    CHECK_THAT(message, Contains(path));
    for (const std::string& e : c.expected) CHECK_THAT(message, Contains(e));
  }
}

TEST_CASE("OFF: a missing file or a folder is an IoError", "[mesh][off]") {
  const auto dir = test::scratch_dir("off_missing");
  CHECK_THROWS_AS(mesh::read_off((dir / "absent.off").string()), IoError);
  CHECK_THROWS_WITH(mesh::read_off((dir / "absent.off").string()), Contains("absent.off"));
  CHECK_THROWS_AS(mesh::read_off(dir.string()), IoError);
}

TEST_CASE("OFF: TOSCA and TOPKIDS files read as a plain stream parser reads them", "[mesh][off][data]") {
  for (const char* name : {"tosca/wolf0.off", "topkids_lowres/kid00.off"}) {
    RFCORR_REQUIRE_DATA(name);
    INFO(name);
    const std::string path = test::data_file(name).string();
    // Reference: the obvious iostream parser, valid for these files (no comments, triangles only).
    std::ifstream in(path);
    std::string keyword;
    int nv, nf, ne;
    in >> keyword >> nv >> nf >> ne;
    mesh::TriMesh expected;
    expected.V.resize(nv, 3);
    expected.F.resize(nf, 3);
    for (int i = 0; i < nv; ++i) in >> expected.V(i, 0) >> expected.V(i, 1) >> expected.V(i, 2);
    for (int f = 0; f < nf; ++f) {
      int n;
      in >> n >> expected.F(f, 0) >> expected.F(f, 1) >> expected.F(f, 2);
      REQUIRE(n == 3);
    }
    REQUIRE(in);
    CHECK(test::same_mesh(mesh::read_off(path), expected));
    CHECK(test::same_mesh(mesh::read_mesh(path), expected));
  }
}
