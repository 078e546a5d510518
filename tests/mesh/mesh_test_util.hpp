#pragma once
// Shared by the mesh tests: small reference meshes, files written on the fly, and a way to capture the
// message of the InputError a reader must throw.
#include <catch2/catch.hpp>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "mesh/mesh.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

namespace rfcorr::test {

/// The unit right-corner tetrahedron, outward-oriented: 4 vertices, 4 faces, closed, consistent.
inline mesh::TriMesh tetrahedron() {
  mesh::TriMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.F.resize(4, 3);
  m.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return m;
}

/// The unit cube's 8 corners; its 6 outward quads are cube_quads().
inline mesh::Vertices cube_vertices() {
  mesh::Vertices V(8, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1;
  return V;
}
inline std::vector<std::array<int, 4>> cube_quads() {
  return {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
}

/// Writes `content` to dir/name (dir from scratch_dir) and returns the path.
inline std::string write_text(const std::filesystem::path& dir, const std::string& name, const std::string& content) {
  const auto path = dir / name;
  std::ofstream out(path, std::ios::binary);
  out << content;
  return path.string();
}

/// Runs `f`, which must throw InputError, and returns the message ("" and a failed check otherwise).
inline std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL_CHECK("expected InputError, got another exception: " << e.what());
    return "";
  }
  FAIL_CHECK("expected InputError, nothing was thrown");
  return "";
}

/// Same faces in the same order and vertex positions within `tolerance` (absolute).
inline bool same_mesh(const mesh::TriMesh& a, const mesh::TriMesh& b, double tolerance = 0) {
  if (a.V.rows() != b.V.rows() || a.F.rows() != b.F.rows()) return false;
  if (a.F != b.F) return false;
  return a.V.rows() == 0 || (a.V - b.V).cwiseAbs().maxCoeff() <= tolerance;
}

}  // namespace rfcorr::test
