#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "mesh/read.hpp"
#include "mesh/write.hpp"
#include "mesh_test_util.hpp"

using namespace rfcorr;
using Catch::Matchers::Contains;

namespace {

/// A mesh with awkward coordinates (tiny, huge, negative, many digits) and random faces.
mesh::TriMesh random_mesh(int nv, int nf, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> exponent(-30, 30);
  std::uniform_int_distribution<int> vertex(0, nv - 1);
  mesh::TriMesh m;
  m.V.resize(nv, 3);
  for (int i = 0; i < nv; ++i)
    for (int c = 0; c < 3; ++c) m.V(i, c) = u(rng) * std::pow(10.0, exponent(rng));
  m.V(0, 0) = 0.0;
  m.V(0, 1) = -0.0;
  m.V(0, 2) = 0.1;
  m.F.resize(nf, 3);
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) m.F(f, c) = vertex(rng);
  return m;
}

std::vector<std::string> folder_listing(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST_CASE("write_off: round trip is exact", "[mesh][write]") {
  const auto dir = test::scratch_dir("write_off");
  const mesh::TriMesh m = random_mesh(200, 300, 1);
  const std::string path = (dir / "m.off").string();
  mesh::write_off(path, m);
  const mesh::TriMesh back = mesh::read_off(path);
  CHECK(test::same_mesh(back, m));  // shortest round-trip decimal form: bit-identical doubles
  CHECK(folder_listing(dir) == std::vector<std::string>{"m.off"});
}

TEST_CASE("write_ply: float32 rounds to float, float64 is exact", "[mesh][write]") {
  const auto dir = test::scratch_dir("write_ply");
  mesh::TriMesh m = random_mesh(200, 300, 2);
  const std::string path = (dir / "m.ply").string();
  mesh::write_ply(path, m);
  const mesh::TriMesh single = mesh::read_ply(path);
  mesh::TriMesh rounded = m;
  rounded.V = m.V.cast<float>().cast<double>();
  CHECK(test::same_mesh(single, rounded));
  mesh::write_ply(path, m, {}, mesh::PlyPrecision::kFloat64);
  CHECK(test::same_mesh(mesh::read_ply(path), m));
  CHECK(folder_listing(dir) == std::vector<std::string>{"m.ply"});
}

TEST_CASE("write_ply: per-vertex colours are stored as uchar red, green, blue", "[mesh][write]") {
  const auto dir = test::scratch_dir("write_ply_colors");
  const mesh::TriMesh t = test::tetrahedron();
  mesh::VertexColors rgb(4, 3);
  rgb << 255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 20, 30;
  const std::string path = (dir / "c.ply").string();
  mesh::write_ply(path, t, rgb);
  CHECK(test::same_mesh(mesh::read_ply(path), t));  // the reader skips the colours
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t body = bytes.find("end_header\n") + 11;
  const std::string header = bytes.substr(0, body);
  CHECK_THAT(header, Contains("format binary_little_endian 1.0") &&
                         Contains("property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"));
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 3; ++c) CHECK(uint8_t(bytes[body + i * 15 + 12 + c]) == rgb(i, c));
  CHECK_THAT(test::input_error([&] { mesh::write_ply(path, t, rgb.topRows(3)); }), Contains("3 colours for 4"));
}

TEST_CASE("writers: the target is replaced whole or not at all", "[mesh][write]") {
  const auto dir = test::scratch_dir("write_atomic");
  const mesh::TriMesh t = test::tetrahedron();
  const std::string path = (dir / "t.off").string();
  test::write_text(dir, "t.off", "old content");
  mesh::write_off(path, t);
  CHECK(test::same_mesh(mesh::read_off(path), t));
  // Refused meshes leave the old file untouched and no temporary behind.
  mesh::TriMesh bad = t;
  bad.F(2, 1) = 4;
  CHECK_THAT(test::input_error([&] { mesh::write_off(path, bad); }), Contains("face 2") && Contains("index 4"));
  bad = t;
  bad.V(1, 1) = std::nan("");
  CHECK_THROWS_AS(mesh::write_ply(path, bad), NumericalError);
  CHECK(test::same_mesh(mesh::read_off(path), t));
  CHECK(folder_listing(dir) == std::vector<std::string>{"t.off"});
  // An unwritable target is an IoError.
  CHECK_THROWS_AS(mesh::write_off((dir / "no_such_folder" / "t.off").string(), t), IoError);
  CHECK_THROWS_AS(mesh::write_ply((dir / "no_such_folder" / "t.ply").string(), t), IoError);
  CHECK(folder_listing(dir) == std::vector<std::string>{"t.off"});
}
