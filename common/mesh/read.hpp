#pragma once
// Reading triangle meshes from OFF, PLY, OBJ and TOSCA's MATLAB .mat files. The accepted syntax, what is an
// error and what is only a warning are documented in docs/mesh-input.md.
//
// Every reader throws IoError when the file cannot be read and InputError, with a message
// "FILE: line N: problem" (or "FILE: face element N: problem" for binary PLY), when it is malformed. Vertex
// indices are range-checked while reading, so that the offending line can be named.
#include <string>
#include <string_view>

#include "mesh/mesh.hpp"

namespace rfcorr::mesh {

/// What to do with faces of more than 3 vertices.
enum class PolygonPolicy {
  kTriangulate,  ///< split into a fan (v0, vi, vi+1) and warn once with the number of polygons split
  kReject,       ///< throw InputError naming the line (or element) of the first such polygon
};

/// Options shared by all readers.
struct ReadOptions {
  PolygonPolicy polygons = PolygonPolicy::kTriangulate;
};

/// Reads a mesh, choosing the reader from the extension (.off, .ply, .obj, .mat, any case).
/// @param[in] path     file to read
/// @param[in] options  polygon policy
/// @return the mesh, 0-based faces
/// @throws InputError for an unknown extension (naming the file and the accepted formats) or a malformed
///         file, IoError when the file cannot be read
TriMesh read_mesh(const std::string& path, const ReadOptions& options = {});

/// Reads an OFF file: keyword variants [ST][C][N]OFF (extra per-vertex fields ignored), the counts on the
/// keyword's line or the next, '#' comments and blank lines anywhere, per-face colours after the indices.
TriMesh read_off(const std::string& path, const ReadOptions& options = {});

/// Reads a PLY file: ascii, binary_little_endian or binary_big_endian; vertex x, y, z of any scalar type
/// among other properties; face list "vertex_indices" or "vertex_index" of any count/index type; any other
/// element skipped.
TriMesh read_ply(const std::string& path, const ReadOptions& options = {});

/// Reads a Wavefront OBJ file: `v` and `f` lines (1-based or negative relative indices, forms a, a/b, a//c,
/// a/b/c); every other statement ignored.
TriMesh read_obj(const std::string& path, const ReadOptions& options = {});

/// Reads a TOSCA MATLAB file: a struct `surface` with numeric vectors X, Y, Z and an m x 3 (or 3 x m)
/// matrix TRIV of 1-based indices, any numeric class. MATLAB v4, v5/v7 and, when matio was built with HDF5,
/// v7.3 files are read; a v7.3 file matio cannot open is reported as such.
/// The options are accepted for symmetry (TRIV holds triangles only).
TriMesh read_mat(const std::string& path, const ReadOptions& options = {});

/// The parsers behind read_off / read_ply / read_obj, on bytes already in memory.
/// @param[in] data     the file's content
/// @param[in] name     file name used in error messages
/// @param[in] options  polygon policy
TriMesh parse_off(std::string_view data, const std::string& name, const ReadOptions& options = {});
TriMesh parse_ply(std::string_view data, const std::string& name, const ReadOptions& options = {});
TriMesh parse_obj(std::string_view data, const std::string& name, const ReadOptions& options = {});

}  // namespace rfcorr::mesh
