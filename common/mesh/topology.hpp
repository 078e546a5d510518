#pragma once
// Connectivity of a triangle soup: connected components and the faces around each vertex. Nothing here
// assumes a manifold or consistently oriented mesh.
#include <Eigen/Core>
#include <vector>

#include "mesh/mesh.hpp"

namespace rfcorr::mesh {

/// Connected components, two faces being connected when they share a vertex.
/// Components are numbered in the order of their smallest vertex index.
/// @param[in]  mesh       mesh with in-range indices
/// @param[out] component  #V vector: the component of each vertex, -1 for a vertex no face uses
/// @return number of components (isolated vertices are not counted)
int connected_components(const TriMesh& mesh, Eigen::VectorXi& component);

/// The faces around each vertex, in compressed form: the faces of vertex v are
/// faces[offsets[v]] .. faces[offsets[v+1] - 1], in increasing order (a face is listed once per corner, so a
/// face with a repeated index appears twice at that vertex).
struct VertexFaceAdjacency {
  std::vector<int> offsets;  ///< #V + 1
  std::vector<int> faces;    ///< 3 #F face indices
  /// Number of faces around vertex v.
  int degree(int v) const { return offsets[v + 1] - offsets[v]; }
};

/// Builds the vertex-face adjacency in O(#V + #F).
/// @param[in] mesh  mesh with in-range indices
VertexFaceAdjacency vertex_face_adjacency(const TriMesh& mesh);

}  // namespace rfcorr::mesh
