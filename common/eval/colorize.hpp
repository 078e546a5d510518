#pragma once
// Colour-coded correspondences (paper Fig. 1): the reference R gets a colour that varies smoothly with the
// position on its surface, and every vertex of the test shape M takes the colour of its image T(m) in R, so
// that a good map shows the same colour at the same body part of both shapes and a left/right flip shows up
// as swapped colours.
#include <vector>

#include "mesh/mesh.hpp"
#include "mesh/write.hpp"

namespace rfcorr::eval {

/// Colours from positions: each coordinate normalised to the bounding box of `V`, x -> red, y -> green,
/// z -> blue, 0..255. Linear, so nearby points get similar colours (a channel changes by at most
/// 255 |dp_axis| / extent_axis + 1) and points apart get different ones (two points d apart differ by about
/// 255 d / (sqrt(3) extent) levels in some channel), which is what tells a shape's left from its right. An
/// axis of zero extent gives 128.
/// @param[in] V  #V x 3 positions (finite)
/// @return #V x 3 RGB
mesh::VertexColors position_colors(const mesh::Vertices& V);

/// Colours pulled back through a point map T: M -> R.
/// @param[in] reference_colors  #R x 3 colours of the reference
/// @param[in] map               T: entry m is the vertex of R that vertex m of M is mapped to
/// @return #M x 3 colours, row m = reference_colors row map[m]
/// @throws InputError naming the entry when map[m] is not a vertex of R
mesh::VertexColors transfer_colors(const mesh::VertexColors& reference_colors, const std::vector<int>& map);

/// The colours of both shapes of a correspondence.
struct ColoredPair {
  mesh::VertexColors test;       ///< #M x 3: the colour of T(m)
  mesh::VertexColors reference;  ///< #R x 3: position_colors of R
};

/// Colours a correspondence T: M -> R for display side by side.
/// @param[in] test       the test shape M
/// @param[in] reference  the reference R
/// @param[in] map        T, one vertex of R per vertex of M
/// @return the colours of M and R
/// @throws InputError when the map does not have one entry per vertex of M or an entry is out of range
ColoredPair colorize_pair(const mesh::TriMesh& test, const mesh::TriMesh& reference, const std::vector<int>& map);

}  // namespace rfcorr::eval
