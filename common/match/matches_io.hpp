#pragma once
// The matches artifact (kind "matches", docs/artifacts.md): rfcorr-gtmatch's sparse, weighted matches between a
// test shape M and a reference R, read by rfcorr-fmap. Layout: /p, /q int32 [n] (vertices of M and of R),
// /weight float64 [n] (confidences in [0, 1]), /round int32 [n] (peel round of each), and attributes saying how
// they were found.
#include <string>

#include "io/hdf5.hpp"
#include "match/sparse_matching.hpp"

namespace rfcorr::match {

/// What a matches artifact records beside the matches themselves.
struct MatchesRecord {
  int num_samples = 0;            ///< farthest point samples of M the candidates came from
  bool reference_free = false;    ///< R is a second unseen shape (Sec. 3.2)
  std::string geodesic_method;    ///< geodesics.method of the distances
  double seconds_solver_setup = 0, seconds_total = 0;
};

/// Writes /p, /q, /weight, /round and the attributes into `root` (an ArtifactWriter's root).
/// @param[in] root     where to write
/// @param[in] matches  the matches and their counts and timings
/// @param[in] record   the rest of the attributes
void write_matches(const io::Group& root, const SparseMatches& matches, const MatchesRecord& record);

/// Reads the matches (p, q, weight) of a matches artifact for shapes M and R.
/// @param[in] path          the file
/// @param[in] num_vertices_M, num_vertices_R  the shapes' vertex counts: every match must name vertices of both
/// @throws InputError naming the file: the wrong kind, datasets of different lengths, and
///         "match i: vertex out of range for these shapes"
SparseMatches read_matches(const std::string& path, int num_vertices_M, int num_vertices_R);

}  // namespace rfcorr::match
