#pragma once
// The symmetry artifact (kind "symmetry", docs/artifacts.md): what rfcorr-symmetry computes. Layout:
// /symmetry int32 [#V] (sym(v), 0-based, -1 = none), /residual float32 [#V], /plane float64 [4] (normal,
// offset); attributes mean_residual, max_residual, involution, sqrt_area, num_vertices, and with a comparison
// against another symmetry map compare_file, compare_vertices, compare_identical, compare_mean,
// compare_median, compare_max, compare_within_005, compare_within_010.
#include <string>
#include <vector>

#include "io/hdf5.hpp"
#include "symmetry/symmetry.hpp"

namespace rfcorr::symmetry {

/// The agreement of a computed symmetry map with another one (rfcorr-symmetry --compare).
struct SymmetryComparison {
  std::string file;        ///< the other map
  long vertices = 0;       ///< vertices compared
  double identical = 0;    ///< fraction of vertices with the same image
  double mean = 0, median = 0, max = 0;  ///< geodesic distance between the two images, / sqrt(area)
  double within_005 = 0, within_010 = 0;
};

/// Writes the map and its quality into `root` (an ArtifactWriter's root).
/// @param[in] num_vertices  the mesh's vertex count (recorded)
void write_symmetry(const io::Group& root, const SymmetryResult& symmetry, int num_vertices);

/// Adds a comparison's attributes.
void write_comparison(const io::Group& root, const SymmetryComparison& comparison);

/// Reads /symmetry of a symmetry artifact (eval::read_symmetry also reads the datasets' text files).
/// @param[in] num_vertices  entries must be vertices 0..num_vertices-1 or -1 (none)
/// @throws InputError naming the file and the entry
std::vector<int> read_symmetry_map(const std::string& path, int num_vertices);

}  // namespace rfcorr::symmetry
