#pragma once
// The heat method's intrinsic triangulation (mesh/intrinsic.hpp: connectivity and edge lengths only, flips
// without moving a vertex; Fisher, Springborn, Bobenko, Schröder 2007; Sharp, Soliman, Crane 2019). Flipping to the intrinsic Delaunay triangulation makes every cotangent weight non-negative, so
// the heat method's M + tL is an M-matrix and its solves stay accurate far from the source. On TOSCA meshes,
// where ~17% of the edges have negative weights, the direct cotangent Laplacian gives heat values that turn
// negative far from the source and distances off by 5-20% of the diameter (docs/geodesics.md).
#include <Eigen/Core>
#include <vector>

#include "mesh/intrinsic.hpp"
#include "mesh/mesh.hpp"

namespace rfcorr::geodesic {

// The triangulation itself, its flips and its cotangents are shared with the robust Laplacian.
using mesh::IntrinsicTriangulation;
using mesh::flip_to_delaunay;
using mesh::is_delaunay_edge;
using mesh::opposite_cotangent;

/// The triangulation of an oriented manifold mesh (every edge used at most once in each direction; the
/// repaired soup of geodesic/surface.hpp), with the Euclidean edge lengths.
/// @throws std::logic_error when a directed edge occurs twice (the mesh was not repaired)
IntrinsicTriangulation intrinsic_from_mesh(const mesh::TriMesh& oriented);

/// What intrinsic_from_soup had to do.
struct SoupOrientation {
  int reversed_faces = 0;   ///< faces turned to agree with their neighbours
  int cut_edges = 0;        ///< edges left without a twin: more than two faces, or orientation cannot agree
                            ///< (a Moebius-like strip); no flip crosses them
  int dropped_faces = 0;    ///< faces with a repeated vertex or (numerically) zero area
};

/// The triangulation of any triangle soup, on its own vertex indices: faces are reoriented (breadth-first
/// over shared edges) so that every edge of two faces is traversed once in each direction; edges that cannot
/// be made so get no twin. Vertices are never split: a vertex whose faces form several fans stays one vertex,
/// which the operators built on this need (they only sum over faces) and flips do not mind (they only look
/// across edges). Faces keep their order, reversed ones with corners 1 and 2 swapped.
/// @param[in] soup  vertices and faces as read
/// @param[out] report  what was changed (may be null)
/// @param[out] kept_faces  for every face of the result, its soup face (may be null)
IntrinsicTriangulation intrinsic_from_soup(const mesh::TriMesh& soup, SoupOrientation* report = nullptr,
                                           std::vector<int>* kept_faces = nullptr);

}  // namespace rfcorr::geodesic
