#pragma once
// Areas and the unit-area normalisation every stage applies first (docs/spectrum.md, "Unit area first").
#include <Eigen/Core>

#include "mesh/mesh.hpp"

namespace rfcorr::mesh {

/// Area of each triangle, |(b - a) x (c - a)| / 2.
/// @param[in] mesh  mesh with in-range indices
/// @return #F vector of areas
Eigen::VectorXd face_areas(const TriMesh& mesh);

/// Total surface area (sum of face_areas).
double surface_area(const TriMesh& mesh);

/// Total length of the boundary: the edges that exactly one face uses (faces naming a vertex twice left out).
/// A closed surface has none; a cut or holed part of one has the cut's or the holes' rims.
/// @param[in] mesh  mesh with in-range indices (a point cloud: 0)
double boundary_length(const TriMesh& mesh);

/// How much longer M's boundary is than R's (boundary_length(M) - boundary_length(R)): a cut or holed part of
/// R has its rims beyond R's own, a whole shape about none (the test for "M may be a part of R").
/// @param[in] M, R  meshes in the same units (unit area after the spectrum stage)
double extra_boundary_length(const TriMesh& M, const TriMesh& R);

/// The factor s = 1 / sqrt(area) that brings the mesh to unit total area.
/// @throws NumericalError when the area is zero or not finite
double unit_area_scale(const TriMesh& mesh);

/// Scales the vertex positions by s = 1 / sqrt(area) about the origin, so that the total area becomes 1.
/// Distances on the scaled mesh are s times the original ones; keep s to report them in the original units.
/// @param[in,out] mesh  mesh to scale
/// @return s
/// @throws NumericalError when the area is zero or not finite
double scale_to_unit_area(TriMesh& mesh);

}  // namespace rfcorr::mesh
