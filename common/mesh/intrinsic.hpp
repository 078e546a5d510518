#pragma once
// Intrinsic triangulations: a triangulation described by its connectivity and edge lengths only, so that
// edges can be flipped without moving any vertex (Fisher, Springborn, Bobenko, Schröder 2007; Sharp, Soliman,
// Crane 2019). Flipping to the intrinsic Delaunay triangulation makes every interior cotangent weight
// non-negative. Two users: the heat method (geodesic/heat.hpp, on the soup reoriented breadth-first:
// geodesic/intrinsic.hpp) and the robust Laplacian (spectral/robust.hpp, on the tufted cover below).
//
// Half-edge slots: slot 3f + k is the half-edge of face f from corner k to corner k + 1 (mod 3). A face may
// name a vertex twice (a Delta-complex: after flips, or on the tufted cover of a degenerate face); the
// operators built on it only need the corners and lengths.
#include <Eigen/Core>
#include <vector>

#include "mesh/mesh.hpp"

namespace rfcorr::mesh {

struct IntrinsicTriangulation {
  int num_vertices = 0;
  std::vector<int> tail;       ///< per slot: the vertex the half-edge starts at (= corner k of face slot/3)
  std::vector<int> twin;       ///< per slot: the opposite half-edge, -1 on the boundary
  std::vector<double> length;  ///< per slot: length of its edge (equal on both half-edges)
  int num_faces() const { return int(tail.size() / 3); }
};

/// Area of a triangle from its side lengths (Kahan's stable form of Heron's formula); 0 when rounding breaks
/// the triangle inequality.
double area_from_lengths(double a, double b, double c);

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

/// The flip bound both users pass: 100 flips per half-edge, plus 1000.
long default_max_flips(const IntrinsicTriangulation& t);

/// Lengths of the sides of every face, side k of face f (from corner k to corner k + 1) at 3f + k: the
/// Euclidean distances of the corners.
/// @param[in] soup  any triangle soup with in-range indices
std::vector<double> side_lengths(const TriMesh& soup);

/// Intrinsic mollification (Sharp and Crane 2020, Sec. 4.5): adds the same epsilon to every side length so
/// that every triangle satisfies the triangle inequality with a margin of at least `margin`
/// (l_a + l_b >= l_c + margin for every ordering); epsilon = max(0, max over faces and sides of
/// l_c - l_a - l_b + margin), so a mesh that already has that margin is left unchanged.
/// @param[in,out] lengths  per face side, as side_lengths gives them
/// @param[in] margin  the margin (the robust Laplacian: a small factor times the mean side length)
/// @return epsilon
double mollify_lengths(std::vector<double>& lengths, double margin);

/// What tufted_cover built.
struct TuftedCoverReport {
  int nonmanifold_edges = 0;  ///< edges of three or more faces, glued in their angular order
  int boundary_edges = 0;     ///< edges of one face, glued to the face's other copy
};

/// The intrinsic tufted cover of a triangle soup (Sharp and Crane, "A Laplacian for Nonmanifold Triangle
/// Meshes", 2020, Sec. 4.2): every face twice, front (as given, faces 0..F-1) and back (reversed, faces
/// F..2F-1), and around every edge the copies of its faces glued front to back in the order the faces turn
/// about the edge, so that every edge has exactly two sides and the result is a closed, oriented,
/// edge-manifold Delta-complex on the soup's own vertices, whatever the soup was (boundaries, non-manifold
/// edges and vertices, inconsistent orientation, faces naming a vertex twice). Its cotangent operators are
/// twice the soup's where the soup is a clean manifold.
/// @param[in] soup  vertices (used only to sort the faces about a non-manifold edge) and faces, in range
/// @param[in] lengths  per face side, as side_lengths gives them (mollified or not)
/// @param[out] report  what was glued how (may be null)
IntrinsicTriangulation tufted_cover(const TriMesh& soup, const std::vector<double>& lengths,
                                    TuftedCoverReport* report = nullptr);

}  // namespace rfcorr::mesh
