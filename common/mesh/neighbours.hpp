#pragma once
// Neighbourhoods of points in R^3: the k nearest neighbours of every point (nanoflann kd-tree; the
// point-cloud Laplacian's local triangulations) and groups of coincident points (duplicate vertices that
// marching cubes and unwelded exports leave, which the robust Laplacian welds).
#include <Eigen/Core>
#include <vector>

#include "mesh/mesh.hpp"

namespace rfcorr::mesh {

/// The k nearest other points of every point, nearest first (ties: the smaller index).
/// @param[in] points  n x 3
/// @param[in] k  neighbours wanted; fewer when n <= k
/// @return n rows of min(k, n - 1) indices, each row without the point itself
std::vector<std::vector<int>> nearest_neighbours(const Vertices& points, int k);

/// Coincident points merged: points closer than `tolerance` are one (transitively), represented by the
/// smallest index of their group.
struct Welding {
  std::vector<int> welded;      ///< per point: its welded vertex, 0..num_welded-1, in order of first point
  int num_welded = 0;           ///< welded vertices
  std::vector<int> group_size;  ///< per welded vertex: how many points it stands for
  int num_merged() const { return int(welded.size()) - num_welded; }  ///< points that lost their identity
};

/// The tolerance the robust Laplacian and the geodesic solvers weld with unless told otherwise: far below any
/// sampling distance, far above the rounding of a coordinate written twice.
constexpr double kDefaultWeldTolerance = 1e-8;

/// Groups the points closer than `relative_tolerance` times the diagonal of their bounding box.
/// @param[in] points  n x 3, finite
/// @param[in] relative_tolerance  >= 0; 0 welds nothing
Welding weld_coincident(const Vertices& points, double relative_tolerance);

/// The welded points (each the position of its group's first point) and faces renumbered to them.
TriMesh apply_welding(const TriMesh& mesh, const Welding& welding);

}  // namespace rfcorr::mesh
