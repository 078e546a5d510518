#pragma once
// Canonical labellings T_i : V(R_i) -> L of the reference shapes (paper Sec. 2) read from text files, for
// shapes that do not share connectivity with the canonical shape (e.g. a ground-truth correspondence).
#include <string>
#include <vector>

namespace rfcorr::forest {

/// Reads a labelling file. Two forms are accepted:
///  - one label per vertex, in vertex order (one per line or all on one line; KIDS sym.txt-like);
///  - two columns "vertex label" per line (TOPKIDS kidNN_ref.txt-like): vertices not listed are unlabelled.
/// Numbers count from `base` (0 or 1); in the first form the value base - 1 marks an unlabelled vertex.
/// @param[in] path          the file
/// @param[in] num_vertices  vertices of the shape it labels
/// @param[in] num_labels    |L|: labels must lie in 0..num_labels-1 after the base is removed
/// @param[in] base          0 or 1
/// @return a label per vertex, -1 for unlabelled vertices
/// @throws InputError "FILE: line N: ..." for a wrong entry count, a vertex or label out of range or a vertex
///         listed twice; IoError when the file cannot be read
std::vector<int> read_labelling(const std::string& path, int num_vertices, int num_labels, int base);

}  // namespace rfcorr::forest
