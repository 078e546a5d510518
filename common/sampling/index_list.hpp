#pragma once
// Vertex index lists in text form: samples, maps, ground-truth correspondences and symmetry maps as the
// datasets ship them (TOPKIDS kidNN_ref.txt: two columns, 1-based; kidNN_sym.txt: one per line, 1-based, 0 =
// none; KIDS sym.txt: one line of 1-based indices written as floats, 1.0000000e+00).
#include <cstdint>
#include <string>
#include <vector>

#include "io/hdf5.hpp"
#include "mesh/mesh.hpp"

namespace rfcorr::sampling {

/// The numbers of a text file, line by line: whitespace-separated tokens, each an integer or a float with an
/// integral value ("12", "1.2000000e+01"); blank lines and '#' comments are skipped.
struct IndexTable {
  std::vector<std::vector<long long>> rows;
  std::vector<int> line;  ///< source line (1-based) of each row, for messages
  /// The text after '#' on each line that has one, without surrounding blanks (for declarations such as a
  /// common-point file's "absent = 0").
  std::vector<std::string> comments;
  /// All numbers in file order.
  std::vector<long long> flat() const;
};

/// Reads an index table.
/// @throws IoError when the file cannot be read; InputError "FILE: line N: ..." for a token that is not an
///         integral number
IndexTable read_index_table(const std::string& path);

/// A list of vertex indices, one per entry of the file (one per line, or all on one line).
/// @param[in] path  the file
/// @param[in] base  1 when the file counts from 1, 0 when from 0
/// @param[in] num_vertices  valid indices are 0..num_vertices-1 after the base is removed (< 0: no check)
/// @param[in] allow_none  keep entries equal to base - 1 (e.g. 0 in a 1-based symmetry file: "no match") as -1
/// @throws InputError naming the file and the entry for an index out of range
std::vector<int> read_vertex_list(const std::string& path, int base, int num_vertices, bool allow_none = false);

/// Sample indices from an "fps" artifact (.h5: dataset `samples`) or a text file of 0-based indices.
/// InputError for an index out of range, for no samples, and for an artifact whose recorded vertex count
/// (attribute num_vertices) is not `num_vertices`.
/// @param[in] num_vertices  range check (< 0: none)
std::vector<int> read_samples(const std::string& path, int num_vertices);

/// As above, for samples of `mesh`: an fps artifact that records the mesh it sampled (write_sampled_mesh)
/// must name this one (vertex and face counts and connectivity), else InputError naming both (samples of
/// another shape whose indices happen to be in range). An artifact written before the record is checked
/// by its indices and vertex count only.
/// @param[in] mesh       the mesh the samples are used on
/// @param[in] mesh_name  its file, for the message
std::vector<int> read_samples(const std::string& path, const mesh::TriMesh& mesh, const std::string& mesh_name);

/// A fingerprint of a mesh's connectivity that its coordinates (unit-area scaling) and its faces' orientation
/// and order do not change: the artifacts of one mesh agree, those of another differ (but for hash collisions).
std::uint64_t connectivity_fingerprint(const mesh::TriMesh& mesh);

/// Records in an fps artifact what identifies the mesh it sampled: attributes num_vertices, num_faces and
/// connectivity (connectivity_fingerprint as 16 hex digits).
void write_sampled_mesh(const io::Group& root, const mesh::TriMesh& mesh);

}  // namespace rfcorr::sampling
