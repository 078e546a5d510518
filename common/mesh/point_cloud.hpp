#pragma once
// The local triangulations of a point cloud (Sharp and Crane, "A Laplacian for Nonmanifold Triangle Meshes",
// 2020, Sec. 5): for every point, its k nearest neighbours projected to its tangent plane, their planar
// Delaunay triangulation, and the triangles of it that touch the point. Together these triangles are a soup
// whose tufted-cover Laplacian, divided by 3 (a triangle is typically found from each of its corners), is the
// point cloud's Laplacian (spectral/robust.hpp); de-duplicated and oriented by the normals, they are also the
// surface the later stages walk (docs/mesh-input.md, "Point clouds").
#include <Eigen/Core>
#include <vector>

#include "mesh/mesh.hpp"

namespace rfcorr::mesh {

/// The local triangles of a cloud.
struct LocalTriangulation {
  Faces triangles;  ///< every point's triangles, point by point: a triangle appears once per point that has it
  Vertices normals; ///< unit normal per point: the file's, or PCA's oriented consistently over the neighbours
  int points_without_triangles = 0;  ///< points whose neighbourhood gave no triangle (collinear, or too few)
};

/// Builds every point's local triangulation. Each triangle is counter-clockwise about its point's normal.
/// @param[in] points  n x 3, finite, without coincident points (weld them first: mesh/neighbours.hpp)
/// @param[in] normals  n x 3 normals from the file (any length, not zero), or empty for PCA normals
/// @param[in] k  neighbours per point (at least 2)
LocalTriangulation local_triangulations(const Vertices& points, const Vertices& normals, int k);

/// The local triangles as one soup on the cloud's points: each triangle once (the first point that found it
/// gives its orientation, counter-clockwise about that point's normal), in the order found.
Faces unique_triangles(const Faces& triangles);

}  // namespace rfcorr::mesh
