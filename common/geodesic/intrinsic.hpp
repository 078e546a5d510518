#pragma once
// Intrinsic triangulations: a triangulation described by its connectivity and edge lengths only, so that
// edges can be flipped without moving any vertex (Fisher, Springborn, Bobenko, Schröder 2007; Sharp, Soliman,
// Crane 2019). Flipping to the intrinsic Delaunay triangulation makes every cotangent weight non-negative, so
// the heat method's M + tL is an M-matrix and its solves stay accurate far from the source. On TOSCA meshes,
// where ~17% of the edges have negative weights, the direct cotangent Laplacian gives heat values that turn
// negative far from the source and distances off by 5-20% of the diameter (docs/geodesics.md).
//
// Half-edge slots: slot 3f + k is the half-edge of face f from corner k to corner k + 1 (mod 3). A face may
// name a vertex twice after flips (a Delta-complex); the operators below only need the corners and lengths.
#include <Eigen/Core>
#include <vector>

#include "mesh/mesh.hpp"

namespace rfcorr::geodesic {

struct IntrinsicTriangulation {
  int num_vertices = 0;
  std::vector<int> tail;       ///< per slot: the vertex the half-edge starts at (= corner k of face slot/3)
  std::vector<int> twin;       ///< per slot: the opposite half-edge, -1 on the boundary
  std::vector<double> length;  ///< per slot: length of its edge (equal on both half-edges)
  int num_faces() const { return int(tail.size() / 3); }
};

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

/// Cotangent of the angle at the corner opposite slot s (in s's face), from the lengths.
double opposite_cotangent(const IntrinsicTriangulation& t, int slot);

/// Whether interior edge `slot` is Delaunay: the cotangents opposite it sum to at least -tolerance.
bool is_delaunay_edge(const IntrinsicTriangulation& t, int slot, double tolerance = 1e-10);

/// Flips edges until every interior edge is Delaunay.
/// @param[in,out] t  the triangulation
/// @param[in] max_flips  safety bound (the algorithm terminates in theory; rounding could make it cycle)
/// @return number of flips done
/// @throws NumericalError when max_flips is reached
long flip_to_delaunay(IntrinsicTriangulation& t, long max_flips);

}  // namespace rfcorr::geodesic
