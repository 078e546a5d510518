#pragma once
// Nearest neighbours among points that sample a surface, using the surface: the rows of a spectral
// embedding of a mesh's vertices (Phi_R C) vary smoothly over the mesh, so the nearest row to a query can be
// found by brute force over a coarse subset of the vertices followed by steepest descent along the mesh's
// edges from the best few coarse candidates. Not exact in general (a descent can stop in a local minimum);
// docs/regularisation.md gives its agreement with the exact search and the effect on the final maps.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "fmap/nearest.hpp"
#include "mesh/mesh.hpp"

namespace rfcorr::fmap {

struct SurfaceNearestOptions {
  int coarse_points = 2048;  ///< vertices searched by brute force (a seeded uniform subset)
  int seeds = 4;             ///< best coarse points each query descends from
  uint64_t seed = 1;
};

class SurfaceNearest {
 public:
  /// @param[in] targets  #V x d embedding of the mesh's vertices
  /// @param[in] faces    the mesh's faces (their edges are the descent's moves)
  SurfaceNearest(RowMatrixXf targets, const mesh::Faces& faces, const SurfaceNearestOptions& options = {});
  /// For each query row, the target vertex found (deterministic, independent of the number of threads).
  /// @param[in] initial  if not null, one more descent per query starts from initial[i] (a warm start, e.g. the
  ///                     previous iteration's map)
  std::vector<int> query(const RowMatrixXf& queries, const std::vector<int>* initial = nullptr) const;

 private:
  RowMatrixXf targets_;
  std::vector<int> coarse_;
  RowMatrixXf coarse_targets_;
  std::vector<int> offsets_, neighbours_;  // vertex adjacency in compressed rows
  SurfaceNearestOptions options_;
};

}  // namespace rfcorr::fmap
