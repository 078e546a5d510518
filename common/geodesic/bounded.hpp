#pragma once
// Exact geodesic distances from one vertex to a few others, when they are at most a bound apart. The
// evaluation needs d(f(m), g(m)) for thousands of different sources, but only up to 0.25 sqrt(area): larger
// errors are off its curve. A full exact solve per source costs seconds (CGAL, ~30 s at 52K vertices); here
// each query solves exactly on the part of the surface that can hold the shortest path:
//  1. every point of a path of length r from a lies in the Euclidean ball B(a, r) (geodesic >= Euclidean);
//  2. the shortest path along mesh edges (Dijkstra) is an upper bound U >= the geodesic distance d;
//  3. so with r = min(U, bound) the faces meeting B(a, r) contain the shortest path whenever d <= r, and the
//     exact distance on that piece (CGAL shortest paths on the repaired piece) equals d; a piece distance
//     above r, or no path at all, proves d > r.
// Results are exact (as CGAL is) for every target within the bound and flagged beyond it otherwise.
#include <memory>
#include <vector>

#include "mesh/mesh.hpp"

namespace rfcorr::geodesic {

class BoundedExact {
 public:
  /// Indexes the mesh (kd-tree, edge graph, faces around vertices).
  explicit BoundedExact(const mesh::TriMesh& mesh);
  ~BoundedExact();

  /// One query's answer per target.
  struct Result {
    double distance = 0;   ///< the exact distance when `within`, otherwise meaningless
    bool within = false;   ///< distance <= bound (and exact)
    bool too_large = false;  ///< not solved: the piece would have had more than max_piece_vertices vertices
  };

  /// Exact distances from `source` to `targets` that are at most `bound`. Thread-safe.
  /// @param[in] source  vertex index
  /// @param[in] targets  vertex indices
  /// @param[in] bound  largest distance of interest, in mesh units
  /// @param[in] max_piece_vertices  do not solve on a piece larger than this (0: no limit); the targets that
  ///            needed it are marked too_large (CGAL's cost grows about quadratically with the piece)
  /// @param[out] piece_vertices  vertices of the largest piece cut (0 when no exact solve was needed); may be null
  /// @param[in] hints  approximate distances (e.g. the heat method's), one per target, or empty: a first
  ///            attempt on the thinner piece they suggest; results stay exact whatever the hints
  std::vector<Result> distances(int source, const std::vector<int>& targets, double bound,
                                int max_piece_vertices = 0, int* piece_vertices = nullptr,
                                const std::vector<double>& hints = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rfcorr::geodesic
