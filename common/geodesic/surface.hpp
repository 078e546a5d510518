#pragma once
// A CGAL half-edge mesh (Surface_mesh) made from a triangle soup that CGAL would otherwise reject, with the
// way back to the soup's vertex indices. TOSCA and KIDS meshes have faces whose orientation disagrees with
// their neighbours' and a few singular vertices; both CGAL geodesic packages need a Surface_mesh, which
// cannot hold them. The repair reorients faces consistently and splits a vertex wherever the faces around it
// do not form a single fan (CGAL Polygon_mesh_processing::orient_polygon_soup). A split vertex has several
// copies; they are the same point of the surface, so a distance from it starts at all copies and a distance
// to it is the smallest over its copies.
//
// Only the geodesic module's .cpp files and its tests include this header (it pulls in CGAL).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <vector>

#include "mesh/mesh.hpp"

namespace rfcorr::geodesic {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;

/// A repaired half-edge copy of a soup.
struct RepairedSurface {
  SurfaceMesh mesh;
  /// For every Surface_mesh vertex (index i = vertex i of `mesh`), the soup vertex it is a copy of.
  std::vector<int> original;
  /// For every soup vertex, its Surface_mesh vertices (one, several when split, none when no kept face uses
  /// it).
  std::vector<std::vector<int>> copies;
  /// The same mesh as a soup: V holds every Surface_mesh vertex (copies included), F the kept faces in order,
  /// consistently oriented.
  mesh::TriMesh oriented;
  /// For every face of `mesh` (in order), the soup face it came from.
  std::vector<int> face_original;
  int num_reversed_faces = 0;     ///< faces whose orientation was flipped
  int num_split_vertices = 0;     ///< soup vertices that got more than one copy
  int num_dropped_faces = 0;      ///< faces left out because they are degenerate (see below)
};

/// Builds the repaired half-edge mesh.
/// @param[in] soup  vertices and faces as read; faces that repeat a vertex index are always left out
/// @param[in] drop_zero_area  also leave out faces of (numerically) zero area, which CGAL's heat method
///                            and shortest paths do not accept; the surface they span has no area, so
///                            geodesic distances do not change
/// @return the mesh and the maps between its vertices and the soup's
/// @throws InputError when a face index is out of range
RepairedSurface repair_surface(const mesh::TriMesh& soup, bool drop_zero_area = true);

/// Whether a triangle is degenerate for geodesic purposes: twice its area is at most 1e-12 times the square of
/// its longest side (a needle or a cap whose angles cannot be computed reliably).
bool is_degenerate_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace rfcorr::geodesic
