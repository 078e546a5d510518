#pragma once
// The inputs of an evaluation: a map M -> N (one vertex of N per vertex of M), the ground truth M -> N and
// optionally the left/right symmetry map of N, in the forms the pipeline writes and the datasets ship.
#include <optional>
#include <string>
#include <vector>

namespace rfcorr::eval {

/// A vertex map: entry m is a vertex of the target, or -1 where there is none.
using VertexMap = std::vector<int>;

/// The ground truth as evaluation points: point k has its vertex source[k] on M, the true target[k] on N and,
/// for the symmetry-aware error, mirror[k] on N (the target's left/right mirror; -1 = none: the plain error
/// there). Shapes in vertex correspondence have one point per vertex of M with ground truth; independently
/// meshed shapes have one per common point (a vertex of M may carry several: docs/correspondence.md).
struct TruthPoints {
  std::vector<int> source, target;
  std::vector<int> mirror;  ///< empty: no symmetry-aware error
};

/// Reads a map M -> N: an HDF5 file with a dataset `map` (int32 [#V_M], 0-based; any artifact kind), or a
/// text file with one index per line (`base` 0 or 1).
/// @param[in] num_target  #V_N, for the range check
/// @throws InputError naming the file and the entry for an index out of range
VertexMap read_map(const std::string& path, int num_target, int base, const std::string& dataset = "map");

/// Reads a ground-truth correspondence M -> N of a source with `num_source` vertices:
///  - text with two columns "m n" per line (TOPKIDS kidNN_ref.txt: this kid, then kid00; `base` 1): the map is
///    defined on the listed m only (-1 elsewhere);
///  - text with one index per line or all on one line: g(m) for every m;
///  - HDF5 with a dataset `map`, as read_map.
/// @throws InputError for an index out of range or an m listed twice
VertexMap read_truth(const std::string& path, int num_source, int num_target, int base);

/// The identity M -> N, for shapes in vertex correspondence (TOSCA within a class, KIDS).
/// @throws InputError when the vertex counts differ
/// @param[in] hint  how the caller's front gives a ground truth, for the message
VertexMap identity_truth(int num_source, int num_target,
                         const std::string& hint = "give --truth, --truth-pairs or --points");

/// Reads a symmetry map of N: an HDF5 "symmetry" artifact (dataset `symmetry`, int32 [#V_N], 0-based, -1 =
/// none) or text with one index per entry (`base`; an entry of base - 1, e.g. 0 in TOPKIDS kidNN_sym.txt,
/// means none). KIDS sym.txt (one line of 1-based floats) reads as text with base 1.
/// @throws InputError when the length is not #V_N or an index is out of range
VertexMap read_symmetry(const std::string& path, int num_vertices, int base);

/// A symmetry map (0-based, as read_symmetry with base 0: the stages' --sym) and, for an rfcorr-symmetry
/// artifact, its quality check (the `mean_residual` attribute; none for text maps and older artifacts).
struct SymmetryWithQuality {
  VertexMap map;
  std::optional<double> mean_residual;
};
SymmetryWithQuality read_symmetry_with_quality(const std::string& path, int num_vertices);

/// The warning that a symmetry map (named `what`) is too far from a mirror symmetry to decide a side.
std::string untrusted_symmetry_message(const std::string& what, double residual, double max_residual);

/// The symmetry map (0-based, as read_symmetry) for a side decision, or an empty map with a warning naming the
/// file when it is not to be trusted: an rfcorr-symmetry artifact whose `mean_residual` attribute is above
/// `max_residual`. Text maps and artifacts without the attribute are trusted.
VertexMap read_trusted_symmetry(const std::string& path, int num_vertices, double max_residual);

/// Reads a ground truth of point pairs: "m n" per line (vertex m of M corresponds to n of N; m may repeat,
/// every line is one evaluation point), `base` as the file counts. No mirror.
/// @throws InputError "FILE: line N: ..." for a malformed line or an index out of range
TruthPoints read_truth_pairs(const std::string& path, int num_source, int num_target, int base);

/// The ground truth of two shapes' common-point files (docs/correspondence.md): point k has source line k of
/// `source_points` on M, target line k of `target_points` on N and, when `target_mirror_points` is given,
/// mirror line k of it on N.
/// @throws InputError "FILE: line N: ..." for an index out of range, "FILE: ..." for differing point counts
TruthPoints read_common_point_truth(const std::string& source_points, const std::string& target_points,
                                    const std::string& target_mirror_points, int num_source, int num_target, int base);

/// Mirrors for a ground truth of points from a per-vertex symmetry map of N: mirror[k] = sym(target[k]).
/// @throws InputError when the map's length is not #V_N
void mirror_by_symmetry(TruthPoints& points, const VertexMap& symmetry, int num_target);

}  // namespace rfcorr::eval
