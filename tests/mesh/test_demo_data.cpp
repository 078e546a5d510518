#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>

#include "mesh/read.hpp"
#include "mesh/validate.hpp"
#include "mesh_test_util.hpp"

using namespace rfcorr;

namespace {
std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
}  // namespace

TEST_CASE("demo data: every shape reads, is usable and shares its class's vertex count", "[mesh][demo]") {
  for (int i = 0; i < 3; ++i) {
    const std::string path = test::source_file("data/demo/wolf" + std::to_string(i) + ".off").string();
    INFO(path);
    const mesh::TriMesh m = mesh::read_mesh(path);
    CHECK(m.num_vertices() == 4344);
    CHECK(mesh::is_usable(mesh::validate_mesh(m)));
  }
  for (int i = 0; i < 6; ++i) {
    const std::string path = test::source_file("data/demo/centaur" + std::to_string(i) + ".ply").string();
    INFO(path);
    const mesh::TriMesh m = mesh::read_mesh(path);
    CHECK(m.num_vertices() == 15768);
    const mesh::MeshReport r = mesh::validate_mesh(m);
    CHECK(mesh::is_usable(r));
    CHECK(r.boundary_edges.count == 0);
    CHECK(r.num_components == 1);
  }
}

TEST_CASE("demo data: the PLY centaurs are the TOSCA OFF centaurs rounded to float", "[mesh][demo][data]") {
  for (int i = 0; i < 6; ++i) {
    const std::string name = "centaur" + std::to_string(i);
    RFCORR_REQUIRE_DATA("tosca/" + name + ".off");
    INFO(name);
    const mesh::TriMesh off = mesh::read_off(test::data_file("tosca/" + name + ".off").string());
    const mesh::TriMesh ply = mesh::read_ply(test::source_file("data/demo/" + name + ".ply").string());
    // float32 storage: each coordinate is exactly the nearest float to the OFF value (relative error <= 2^-24).
    mesh::TriMesh rounded = off;
    rounded.V = off.V.cast<float>().cast<double>();
    CHECK(test::same_mesh(ply, rounded));
    CHECK((ply.V - off.V).cwiseAbs().maxCoeff() <= std::ldexp(1.0, -24) * off.V.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("demo data: the wolves are the TOSCA files as shipped", "[mesh][demo][data]") {
  for (int i = 0; i < 3; ++i) {
    const std::string name = "wolf" + std::to_string(i) + ".off";
    RFCORR_REQUIRE_DATA("tosca/" + name);
    INFO(name);
    CHECK(file_bytes(test::source_file("data/demo/" + name).string()) ==
          file_bytes(test::data_file("tosca/" + name).string()));
  }
}
