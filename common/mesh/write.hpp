#pragma once
// Writing meshes. Both writers fill a temporary file next to the target and rename it into place once it is
// complete, so that a reader never sees a half-written mesh and a failed write leaves the old file intact.
#include <cstdint>
#include <string>

#include "mesh/mesh.hpp"

namespace rfcorr::mesh {

/// Per-vertex 8-bit RGB colours (one row per vertex).
using VertexColors = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// Scalar type of the coordinates in a binary PLY file.
enum class PlyPrecision {
  kFloat32,  ///< "property float x": half the size; coordinates rounded to float (relative error <= 2^-24)
  kFloat64,  ///< "property double x": exact
};

/// Writes an ASCII OFF file; coordinates in the shortest decimal form that reads back to the same double.
/// @param[in] path  output file (replaced atomically)
/// @param[in] mesh  mesh with finite coordinates and in-range indices
/// @throws InputError for out-of-range indices, NumericalError for non-finite coordinates, IoError when
///         the file cannot be written
void write_off(const std::string& path, const TriMesh& mesh);

/// Writes a binary little-endian PLY file: vertex x, y, z (float or double), optionally uchar red, green,
/// blue, and faces as "property list uchar int vertex_indices".
/// @param[in] path       output file (replaced atomically)
/// @param[in] mesh       mesh with finite coordinates and in-range indices
/// @param[in] colors     empty (no colour properties) or one RGB row per vertex
/// @param[in] precision  coordinate type
/// @throws as write_off; InputError too when `colors` is neither empty nor #V x 3
void write_ply(const std::string& path, const TriMesh& mesh, const VertexColors& colors = VertexColors(),
               PlyPrecision precision = PlyPrecision::kFloat32);

}  // namespace rfcorr::mesh
