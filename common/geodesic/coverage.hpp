#pragma once
// How much of the target a map reaches: a map from a part of a shape onto a whole one covers only the part's
// image, and a map that piles a whole shape onto a few regions covers little. Beside the errors at the
// evaluation points, this says whether the map's image is where the truth's is, in extent.
#include <vector>

#include "mesh/mesh.hpp"

namespace rfcorr::geodesic {

/// Fraction of the target's area within `radius` x sqrt(Area) (Euclidean) of an image vertex: each target
/// vertex counts a third of the area of its faces when some vertex of `image` lies that near it.
/// @param[in] target  the mesh N
/// @param[in] image   vertices of N (repeats and -1 entries are ignored)
/// @param[in] radius  in units of sqrt(Area(N)); a few edge lengths, so that a map onto every second vertex of a
///                    region covers all of it
/// @return in [0, 1]; 0 for an empty image; -1 for a point cloud (no faces: no area to measure)
double covered_fraction(const mesh::TriMesh& target, const std::vector<int>& image, double radius = 0.03);

}  // namespace rfcorr::geodesic
