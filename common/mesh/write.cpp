#include "mesh/write.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>

#include "io/output.hpp"
#include "util/error.hpp"

namespace rfcorr::mesh {
namespace {

/// Refuses meshes that no reader of ours would accept back.
void check_writable(const std::string& path, const TriMesh& mesh) {
  if (!mesh.V.allFinite()) throw NumericalError(path + ": cannot write a mesh with non-finite coordinates");
  const int n = mesh.num_vertices();
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      if (mesh.F(f, c) < 0 || mesh.F(f, c) >= n)
        throw InputError(path, "", "cannot write: face " + std::to_string(f) + " has vertex index " +
                                       std::to_string(mesh.F(f, c)) + " outside 0.." + std::to_string(n - 1));
}

template <class T>
void append_number(std::string& out, T value) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, r.ptr);
}

template <class T>
void append_le(std::string& out, T value) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  const unsigned one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  if (first != 1)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

}  // namespace

void write_off(const std::string& path, const TriMesh& mesh) {
  check_writable(path, mesh);
  std::string out = "OFF\n";
  out.reserve(size_t(mesh.num_vertices()) * 40 + size_t(mesh.num_faces()) * 24 + 32);
  append_number(out, mesh.num_vertices());
  out += ' ';
  append_number(out, mesh.num_faces());
  out += " 0\n";
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    for (int c = 0; c < 3; ++c) {
      if (c) out += ' ';
      append_number(out, mesh.V(i, c));  // shortest form that reads back to the same double
    }
    out += '\n';
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    out += '3';
    for (int c = 0; c < 3; ++c) {
      out += ' ';
      append_number(out, mesh.F(f, c));
    }
    out += '\n';
  }
  io::write_file(path, out);  // temporary, checked close, rename with the call's outputs
}

void write_ply(const std::string& path, const TriMesh& mesh, const VertexColors& colors, PlyPrecision precision) {
  check_writable(path, mesh);
  const bool with_colors = colors.rows() > 0;
  if (with_colors && colors.rows() != mesh.num_vertices())
    throw InputError(path, "", "cannot write: " + std::to_string(colors.rows()) + " colours for " +
                                   std::to_string(mesh.num_vertices()) + " vertices");
  const bool single = precision == PlyPrecision::kFloat32;
  if (single && mesh.V.size() > 0 && mesh.V.cwiseAbs().maxCoeff() > double(std::numeric_limits<float>::max()))
    throw NumericalError(path + ": coordinates too large for float; write with PlyPrecision::kFloat64");
  const char* type = single ? "float" : "double";
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by rfcorr\n";
  out += "element vertex " + std::to_string(mesh.num_vertices()) + "\n";
  for (const char* axis : {"x", "y", "z"}) out += std::string("property ") + type + " " + axis + "\n";
  if (with_colors) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += "element face " + std::to_string(mesh.num_faces()) + "\n";
  out += "property list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + size_t(mesh.num_vertices()) * (single ? 15 : 27) + size_t(mesh.num_faces()) * 13);
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    for (int c = 0; c < 3; ++c) {
      if (single) {
        append_le(out, float(mesh.V(i, c)));
      } else {
        append_le(out, mesh.V(i, c));
      }
    }
    if (with_colors)
      for (int c = 0; c < 3; ++c) out += char(colors(i, c));
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    out += char(3);
    for (int c = 0; c < 3; ++c) append_le(out, std::int32_t(mesh.F(f, c)));
  }
  io::write_file(path, out);  // temporary, checked close, rename with the call's outputs
}

}  // namespace rfcorr::mesh
