#pragma once
// Pieces the dataset-making tools of experiments/ share (rfcorr-remesh-dataset, rfcorr-discretise-dataset):
// their command-line numbers, per-shape seeds, the way between rfcorr's triangle soups and CGAL's half-edge
// meshes, and the common-point files they write. Not part of the library: only the experiment tools link it.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace rfcorr::experiments {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

/// FNV-1a hash of a name: mixed into a tool's seed so that every shape gets its own generator.
uint64_t fnv1a(const std::string& s);

/// A command-line number: the whole of `text` must parse and be finite.
/// @param[in] flag  the option, for the message
/// @throws UsageError "FLAG: 'TEXT' is not a number"
double parse_double(const std::string& flag, const std::string& text);
/// The same for a non-negative integer.
uint64_t parse_unsigned(const std::string& flag, const std::string& text);

/// The comma-separated items of `text`, empty items left out ("a,,b" -> a, b).
std::vector<std::string> split_list(const std::string& text);

/// The mesh as a CGAL Surface_mesh: the triangles oriented consistently (rfcorr's orient_faces, then CGAL's
/// soup orientation, which also splits non-manifold vertices so that the soup becomes a polygon mesh); faces
/// that repeat a vertex are left out (they have no surface).
/// @param[in] m     the mesh
/// @param[in] file  where it came from, for the message
/// @throws InputError when CGAL cannot make the soup a polygon mesh
SurfaceMesh to_surface_mesh(mesh::TriMesh m, const std::string& file);

/// The Surface_mesh as a triangle soup, vertices in the mesh's order (call collect_garbage() first).
/// @throws std::logic_error for a face that is not a triangle
mesh::TriMesh to_trimesh(const SurfaceMesh& sm);

/// Mean edge length of a Surface_mesh.
double mean_edge_length(const SurfaceMesh& sm);

/// Writes a common-point file: one 1-based vertex index per line, unless the file already holds exactly that
/// (pipeline::write_if_changed: a temporary renamed into place).
/// @param[in] path  the file
/// @param[in] idx   0-based vertex indices, -1 for a point absent from a partial shape (written 0)
/// @param[in] declare_absent  head the file with "# absent = 0", so that readers take the 0s as absent points
/// @throws IoError when it cannot be written
void write_indices(const std::string& path, const std::vector<int>& idx, bool declare_absent = false);

/// Writes a file through `write` (which writes a whole file, atomically, at the path it is given) unless the
/// file already holds exactly those bytes: then it is left as it was, with its modification time, so that a
/// dataset made again with the same options makes make redo nothing.
/// @param[in] path   the file
/// @param[in] write  writes the content to the path it is given (here a candidate beside `path`)
/// @return whether the file changed
/// @throws IoError when it cannot be written or renamed
bool write_if_changed(const std::string& path, const std::function<void(const std::string&)>& write);

}  // namespace rfcorr::experiments
