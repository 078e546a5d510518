#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>

#include "mesh/read.hpp"
#include "mesh_test_util.hpp"

using namespace rfcorr;
using Catch::Matchers::Contains;

namespace {

/// Appends binary values in a chosen byte order.
struct Bytes {
  bool big_endian = false;
  std::string data;
  template <class T>
  Bytes& put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    const uint16_t one = 1;
    const bool host_little = *reinterpret_cast<const char*>(&one) == 1;
    if (host_little == big_endian) std::reverse(b, b + sizeof(T));
    data.append(b, sizeof(T));
    return *this;
  }
};

const char* kAsciiTetra =
    "ply\r\n"
    "format ascii 1.0\r\n"
    "comment made by hand\r\n"
    "obj_info a tetrahedron\r\n"
    "element vertex 4\r\n"
    "property uchar red\r\n"
    "property float x\r\n"
    "property float nx\r\n"
    "property double y\r\n"
    "property int z\r\n"
    "property list uchar float texture\r\n"
    "element edge 2\r\n"
    "property int vertex1\r\n"
    "property int vertex2\r\n"
    "element face 4\r\n"
    "property list uint int vertex_index\r\n"
    "property uchar flags\r\n"
    "end_header\r\n"
    "255 0 0.1 0 0 2 0.5 0.5\r\n"
    "0 1 0 0 0 0\r\n"
    "7 0 0 1e0 0 1 3.5\r\n"
    "9 0 -1 +0 1 0\r\n"
    "0 1\r\n1 2\r\n"
    "3 0 2 1 0\r\n"
    "3 0 1 3 1\r\n"
    "3 0 3 2 2\r\n"
    "3 1 2 3 3\r\n";

/// A binary PLY of the tetrahedron with mixed coordinate types (x double, y float, z short), extra vertex
/// properties, an element of fixed size and one with a list before the faces, and an extra face property.
std::string binary_tetra(bool big_endian) {
  std::string header = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                       " 1.0\ncomment mixed types\n"
                       "element vertex 4\nproperty float nx\nproperty double x\nproperty float y\n"
                       "property uchar red\nproperty short z\n"
                       "element edge 2\nproperty int vertex1\nproperty int vertex2\n"
                       "element material 1\nproperty list ushort double weights\nproperty char flag\n"
                       "element face 4\nproperty uchar flags\nproperty list uchar uint vertex_indices\n"
                       "end_header\n";
  Bytes b;
  b.big_endian = big_endian;
  const mesh::TriMesh t = test::tetrahedron();
  for (int i = 0; i < 4; ++i)
    b.put(float(0.5)).put(double(t.V(i, 0))).put(float(t.V(i, 1))).put(uint8_t(200)).put(int16_t(t.V(i, 2)));
  b.put(int32_t(0)).put(int32_t(1)).put(int32_t(1)).put(int32_t(2));
  b.put(uint16_t(2)).put(1.5).put(2.5).put(int8_t(-1));
  for (int f = 0; f < 4; ++f) {
    b.put(uint8_t(7)).put(uint8_t(3));
    for (int c = 0; c < 3; ++c) b.put(uint32_t(t.F(f, c)));
  }
  return header + b.data;
}

}  // namespace

TEST_CASE("PLY: ascii with comments, obj_info, extra properties and a skipped element", "[mesh][ply]") {
  const auto dir = test::scratch_dir("ply_ascii");
  const mesh::TriMesh m = mesh::read_ply(test::write_text(dir, "t.ply", kAsciiTetra));
  CHECK(test::same_mesh(m, test::tetrahedron()));
}

TEST_CASE("PLY: binary little and big endian with mixed types and skipped elements", "[mesh][ply]") {
  const auto dir = test::scratch_dir("ply_binary");
  for (bool big : {false, true}) {
    INFO((big ? "big endian" : "little endian"));
    const mesh::TriMesh m = mesh::read_ply(test::write_text(dir, "t.ply", binary_tetra(big)));
    CHECK(test::same_mesh(m, test::tetrahedron()));
  }
}

TEST_CASE("PLY: an element without properties costs nothing whatever its count", "[mesh][ply]") {
  const auto dir = test::scratch_dir("ply_empty_element");
  for (const char* format : {"ascii", "binary_little_endian"}) {
    INFO(format);
    const std::string text = std::string("ply\nformat ") + format +
                             " 1.0\nelement nothing 1000000000000000000\nelement vertex 0\nproperty float x\n"
                             "property float y\nproperty float z\nelement face 0\n"
                             "property list uchar int vertex_indices\nend_header\n";
    const mesh::TriMesh m = mesh::read_ply(test::write_text(dir, "e.ply", text));
    CHECK(m.num_vertices() == 0);
    CHECK(m.num_faces() == 0);
  }
}

TEST_CASE("PLY: quads are triangulated or rejected", "[mesh][ply]") {
  const auto dir = test::scratch_dir("ply_quads");
  std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
      "property float z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n";
  Bytes b;
  const mesh::Vertices V = test::cube_vertices();
  for (int i = 0; i < 8; ++i)
    for (int c = 0; c < 3; ++c) b.put(float(V(i, c)));
  for (const auto& q : test::cube_quads()) {
    b.put(uint8_t(4));
    for (int k : q) b.put(int32_t(k));
  }
  const std::string path = test::write_text(dir, "cube.ply", header + b.data);
  const mesh::TriMesh m = mesh::read_ply(path);
  CHECK(m.num_faces() == 12);
  CHECK(m.V == V);
  mesh::ReadOptions reject;
  reject.polygons = mesh::PolygonPolicy::kReject;
  CHECK_THAT(test::input_error([&] { mesh::read_ply(path, reject); }),
             Contains(path) && Contains("face element 0") && Contains("polygon with 4 vertices"));
}

TEST_CASE("PLY: malformed files name the file, the line or element, and the problem", "[mesh][ply]") {
  const auto dir = test::scratch_dir("ply_errors");
  const std::string ascii = kAsciiTetra;
  const std::string binary = binary_tetra(false);
  const size_t body = binary.find("end_header\n") + 11;
  auto replace = [](std::string s, const std::string& from, const std::string& to) {
    const size_t at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
  };
  // The byte offset of face f's first index in binary_tetra: 4 vertices of 19 bytes, 2 edges of 8 bytes,
  // the material of 2 + 16 + 1 bytes, then faces of 1 + 1 + 12 bytes.
  auto face_index_offset = [&](int f) { return body + 4 * 19 + 2 * 8 + 19 + size_t(f) * 14 + 2; };
  std::string bad_index = binary;
  const uint32_t big = 4;
  std::memcpy(&bad_index[face_index_offset(2) + 4], &big, 4);
  struct Case {
    const char* name;
    std::string text;
    std::vector<std::string> expected;
  };
  const Case cases[] = {
      {"not_ply.ply", "plx\n", {"line 1", "not a PLY file"}},
      {"no_end.ply", "ply\nformat ascii 1.0\nelement vertex 0\n", {"no 'end_header'"}},
      {"no_format.ply", "ply\nelement vertex 0\nend_header\n", {"no 'format' line"}},
      {"bad_format.ply", "ply\nformat binary_middle_endian 1.0\n", {"line 2", "unknown PLY format"}},
      {"bad_type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\n", {"line 4", "'float128'"}},
      {"orphan_property.ply", "ply\nformat ascii 1.0\nproperty float x\n", {"line 3", "before any element"}},
      {"keyword.ply", "ply\nformat ascii 1.0\nelephant 3\n", {"line 3", "unknown PLY header keyword"}},
      {"bad_count.ply", "ply\nformat ascii 1.0\nelement vertex many\n", {"line 3", "invalid count"}},
      {"no_z.ply", replace(ascii, "property int z", "property int w"), {"line 5", "no property 'z'"}},
      {"no_index_list.ply", replace(ascii, "vertex_index", "corners"), {"line 15", "no list property"}},
      {"ascii_word.ply", replace(ascii, "7 0 0 1e0", "7 0 0 one"), {"line 21", "'one'", "property 'y'"}},
      {"ascii_range.ply", replace(ascii, "3 0 3 2 2", "3 0 3 4 2"), {"line 27", "vertex index 4 out of range"}},
      {"ascii_negative.ply", replace(ascii, "3 0 3 2 2", "3 0 -3 2 2"), {"line 27", "vertex index -3"}},
      {"ascii_two.ply", replace(ascii, "3 0 3 2 2", "2 0 3 2"), {"line 27", "face with 2 vertices"}},
      {"ascii_nan.ply", replace(ascii, "7 0 0 1e0", "7 0 0 nan"), {"line 21", "non-finite"}},
      {"ascii_truncated.ply", ascii.substr(0, ascii.find("3 1 2 3")), {"line 28", "ends inside face element 3 of 4"}},
      {"ascii_extra.ply", ascii + "3 0 1 2 0\n", {"line 29", "unexpected data after the last element"}},
      {"binary_truncated_vertex.ply", binary.substr(0, body + 3 * 19 + 5),
       {"header announces", "truncated"}},
      {"binary_truncated_face.ply", binary.substr(0, binary.size() - 3),
       {"face element 3", "ends inside face element 3 of 4"}},
      {"binary_range.ply", bad_index, {"face element 2", "vertex index 4 out of range"}},
      {"binary_extra.ply", binary + "junk", {"4 bytes of unexpected data"}},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const std::string path = test::write_text(dir, c.name, c.text);
    const std::string message = test::input_error([&] { mesh::read_ply(path); });
    CHECK_THAT(message, Contains(path));
    for (const std::string& e : c.expected) CHECK_THAT(message, Contains(e));
  }
  // A trailing newline after the binary body is common and harmless.
  CHECK(test::same_mesh(mesh::read_ply(test::write_text(dir, "nl.ply", binary + "\n")), test::tetrahedron()));
}
