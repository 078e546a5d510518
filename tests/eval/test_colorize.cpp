// Colour-coded correspondences: the library's colours and the rfcorr-colorize stage's PLY pair.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "eval/colorize.hpp"
#include "spectral/mesh_input.hpp"
#include "geodesic/shapes.hpp"
#include "io/artifact.hpp"
#include "mesh/read.hpp"
#include "symmetry/symmetry.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {

std::vector<int> random_map(int size, int targets, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, targets - 1);
  std::vector<int> map(static_cast<size_t>(size));
  for (auto& t : map) t = pick(rng);
  return map;
}

// The per-vertex colours of a binary little-endian PLY, read independently of the writer: the vertex
// element's properties (float, double, uchar) from the header, then fixed-size records.
mesh::VertexColors read_ply_colors(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in);
  std::string line, element;
  long vertices = -1;
  size_t record = 0, red = 0;
  bool has_red = false, little_endian = false;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream ss(line);
    std::string word, type, name;
    ss >> word;
    if (word == "format") {
      ss >> type;
      little_endian = type == "binary_little_endian";
    } else if (word == "element") {
      ss >> element;
      if (element == "vertex") ss >> vertices;
    } else if (word == "property" && element == "vertex") {
      ss >> type >> name;
      if (name == "red") red = record, has_red = true;
      record += type == "double" ? 8 : type == "float" ? 4 : type == "uchar" ? 1 : 0;
    }
  }
  REQUIRE(little_endian);
  REQUIRE(has_red);
  REQUIRE(vertices >= 0);
  mesh::VertexColors colors(vertices, 3);
  std::vector<char> buffer(record);
  for (long v = 0; v < vertices; ++v) {
    REQUIRE(in.read(buffer.data(), long(record)));
    for (int c = 0; c < 3; ++c) colors(v, c) = std::uint8_t(buffer[red + size_t(c)]);
  }
  return colors;
}

void write_map(const fs::path& path, const std::vector<int>& map) {
  io::ArtifactWriter w(path.string(), io::Provenance{"map", "rfcorr-test", nlohmann::json::object(), {}});
  io::write_vector(w.root(), "map", Eigen::Map<const Eigen::VectorXi>(map.data(), Eigen::Index(map.size())));
  w.commit();
}

int run_quiet(const std::string& command, const fs::path& err) { return test::run(command + " --quiet", err); }

}  // namespace

TEST_CASE("position colours are a linear map of the bounding box", "[eval][colorize]") {
  auto sphere = test::icosphere(2);
  sphere.V.col(0) *= 3.0;  // unequal extents: each axis is normalised on its own
  sphere.V.col(2).array() += 5.0;
  auto colors = eval::position_colors(sphere.V);
  REQUIRE(colors.rows() == sphere.num_vertices());
  const Eigen::RowVector3d lo = sphere.V.colwise().minCoeff(), extent = sphere.V.colwise().maxCoeff() - lo;
  for (int c = 0; c < 3; ++c) {
    CHECK(colors.col(c).minCoeff() == 0);
    CHECK(colors.col(c).maxCoeff() == 255);
  }
  // Monotone in each coordinate and Lipschitz: nearby points have similar colours.
  for (int a = 0; a < sphere.num_vertices(); ++a)
    for (int b = 0; b < sphere.num_vertices(); ++b)
      for (int c = 0; c < 3; ++c) {
        const double dt = (sphere.V(b, c) - sphere.V(a, c)) / extent[c];
        const int dc = int(colors(b, c)) - int(colors(a, c));
        CHECK(std::abs(dc) <= 255 * std::abs(dt) + 1);
        if (dt > 0) CHECK(dc >= 0);
      }
  // A flat mesh has no extent along z: the middle of the channel.
  auto flat = test::grid_square(4);
  auto flat_colors = eval::position_colors(flat.V);
  CHECK((flat_colors.col(2).array() == 128).all());
  CHECK(flat_colors(0, 0) == 0);
  CHECK(flat_colors(flat.num_vertices() - 1, 0) == 255);
}

TEST_CASE("far-apart vertices get distinct colours, left and right differ", "[eval][colorize]") {
  auto wolf = mesh::read_mesh(test::source_file("data/demo/wolf0.off").string());
  auto colors = eval::position_colors(wolf.V);
  const double diagonal = (wolf.V.colwise().maxCoeff() - wolf.V.colwise().minCoeff()).norm();
  long far_pairs = 0, same = 0;
  for (int a = 0; a < wolf.num_vertices(); ++a)
    for (int b = a + 1; b < wolf.num_vertices(); ++b)
      if ((wolf.V.row(a) - wolf.V.row(b)).norm() > 0.05 * diagonal) {
        ++far_pairs;
        same += colors.row(a) == colors.row(b);
      }
  CHECK(far_pairs > 1000000);
  CHECK(same == 0);
  // Left and right: a vertex off the wolf's plane of symmetry and its mirror image differ visibly, so that a
  // flipped map shows. Mirror images are apart across the plane only, so the difference is in the channel of
  // the axis closest to the plane's normal.
  auto sym = symmetry::compute_symmetry(wolf);
  std::vector<int> difference;
  for (int v = 0; v < wolf.num_vertices(); ++v) {
    const int s = sym.map[size_t(v)];
    if (s < 0 || (wolf.V.row(v) - wolf.V.row(s)).norm() < 0.05 * diagonal) continue;
    difference.push_back((colors.row(v).cast<int>() - colors.row(s).cast<int>()).cwiseAbs().maxCoeff());
  }
  REQUIRE(difference.size() > size_t(wolf.num_vertices()) / 2);
  std::nth_element(difference.begin(), difference.begin() + long(difference.size() / 2), difference.end());
  CHECK(*std::min_element(difference.begin(), difference.end()) >= 6);  // 255 * 0.05 / sqrt(3) - 1
  CHECK(difference[difference.size() / 2] >= 64);  // a quarter of the range (163 on wolf0)
}

TEST_CASE("colours pulled back through a map are the reference's colours at the image", "[eval][colorize]") {
  auto reference = test::icosphere(2), shape = test::icosphere(1);
  auto map = random_map(shape.num_vertices(), reference.num_vertices(), 3);
  auto pair = eval::colorize_pair(shape, reference, map);
  CHECK(pair.reference == eval::position_colors(reference.V));
  REQUIRE(pair.test.rows() == shape.num_vertices());
  for (int m = 0; m < shape.num_vertices(); ++m) CHECK(pair.test.row(m) == pair.reference.row(map[size_t(m)]));

  std::vector<int> identity(size_t(reference.num_vertices()));
  for (size_t i = 0; i < identity.size(); ++i) identity[i] = int(i);
  auto same = eval::colorize_pair(reference, reference, identity);
  CHECK(same.test == same.reference);

  map.back() = reference.num_vertices();
  CHECK_THROWS_AS(eval::colorize_pair(shape, reference, map), InputError);
  map.back() = -1;
  CHECK_THROWS_AS(eval::transfer_colors(pair.reference, map), InputError);
  map.pop_back();
  CHECK_THROWS_WITH(eval::colorize_pair(shape, reference, map), Catch::Contains("entries, but the test shape has"));
}

TEST_CASE("rfcorr-colorize writes the coloured pair and rejects a map that does not fit", "[eval][colorize][stages]") {
  auto dir = test::scratch_dir("colorize_stage");
  const fs::path M = dir / "wolf1.spectrum.h5", R = dir / "wolf0.spectrum.h5";
  for (const auto& [mesh, out] : {std::pair{"wolf1", M}, std::pair{"wolf0", R}})
    REQUIRE(run_quiet(test::q(test::stage("spectrum")) + " --mesh " +
                          test::q(test::source_file(std::string("data/demo/") + mesh + ".off")) + " --out " + test::q(out) +
                          " --set spectrum.num_eigenpairs=6",
                      dir / "spectrum.err") == 0);
  const auto test_mesh = spectral::load_mesh(M.string()), reference_mesh = spectral::load_mesh(R.string());
  const int nm = test_mesh.num_vertices(), nr = reference_mesh.num_vertices();
  auto colorize = [&](const fs::path& map, const std::string& extra = "") {
    return run_quiet(test::q(test::stage("colorize")) + " --test " + test::q(M) + " --reference " + test::q(R) +
                         " --map " + test::q(map) + " --out-test " + test::q(dir / "test.ply") + " --out-reference " +
                         test::q(dir / "reference.ply") + extra,
                     dir / "colorize.err");
  };

  // A seeded random map: every vertex of M carries the colour of its image, read back from the files.
  const auto map = random_map(nm, nr, 11);
  write_map(dir / "random.h5", map);
  REQUIRE(colorize(dir / "random.h5") == 0);
  auto test_colors = read_ply_colors(dir / "test.ply"), reference_colors = read_ply_colors(dir / "reference.ply");
  REQUIRE(test_colors.rows() == nm);
  REQUIRE(reference_colors.rows() == nr);
  for (int m = 0; m < nm; ++m) CHECK(test_colors.row(m) == reference_colors.row(map[size_t(m)]));
  CHECK(reference_colors == eval::position_colors(reference_mesh.V));
  // The geometry is the spectrum's unit-area mesh (float coordinates).
  auto back = mesh::read_mesh((dir / "reference.ply").string());
  CHECK(back.F == reference_mesh.F);
  CHECK((back.V - reference_mesh.V).cwiseAbs().maxCoeff() < 1e-6);

  // TOSCA wolves share their connectivity: the identity map paints both in the same colours.
  std::vector<int> identity(static_cast<size_t>(nm));
  for (int i = 0; i < nm; ++i) identity[size_t(i)] = i;
  write_map(dir / "identity.h5", identity);
  REQUIRE(colorize(dir / "identity.h5") == 0);
  CHECK(read_ply_colors(dir / "test.ply") == read_ply_colors(dir / "reference.ply"));

  // Bad maps: input errors naming the file and the entry; neither output is written, no temporary is left.
  fs::remove(dir / "test.ply");
  fs::remove(dir / "reference.ply");
  auto short_map = identity;
  short_map.pop_back();
  write_map(dir / "short.h5", short_map);
  CHECK(colorize(dir / "short.h5") == 2);
  CHECK_THAT(test::slurp(dir / "colorize.err"), Catch::Contains("short.h5: /map: has " + std::to_string(nm - 1) + " entries"));
  auto wild = identity;
  wild[7] = nr;
  write_map(dir / "wild.h5", wild);
  CHECK(colorize(dir / "wild.h5") == 2);
  CHECK_THAT(test::slurp(dir / "colorize.err"), Catch::Contains("wild.h5: /map[7]: vertex index " + std::to_string(nr)));
  CHECK(colorize(dir / "identity.h5", " --map-dataset map_forest") == 2);
  CHECK_THAT(test::slurp(dir / "colorize.err"), Catch::Contains("no dataset 'map_forest'"));
  for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().extension() != ".ply");
  for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().string().find(".tmp") == std::string::npos);
}
