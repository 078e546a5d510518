#pragma once
// Connected components of a triangle soup, as the geodesic solvers see it: two vertices are connected when a
// chain of faces sharing vertices joins them. A vertex on no face is a component of its own.
#include <vector>

#include "mesh/mesh.hpp"

namespace rfcorr::geodesic {

/// Labels every vertex with its component, 0..count-1 in order of the components' smallest vertex.
/// @param[in] mesh  the soup
/// @param[out] count  number of components (may be null)
/// @return one label per vertex
std::vector<int> vertex_components(const mesh::TriMesh& mesh, int* count = nullptr);

}  // namespace rfcorr::geodesic
