#pragma once
// The correspondence viewer: one self-contained HTML page with the test shape M and the reference R side by
// side, coloured as the PLY export colours them (colorize.hpp: R by position, each vertex of M in the colour
// of its image, paper Fig. 1), rotatable (drag; both shapes turn together), zoomable (wheel), and a hover
// that marks a vertex and its image (on M: m and T(m); on R: r and the vertices of M mapped to it). three.js
// is inlined, so the page opens offline from a file.
#include <string>
#include <vector>

#include "eval/colorize.hpp"
#include "mesh/mesh.hpp"

namespace rfcorr::eval {

/// The three.js build (CommonJS): the environment's RFCORR_THREE_JS, else an installed copy
/// (PREFIX/share/rfcorr/three.cjs beside PREFIX/bin of the running executable), else the one configured at
/// build time (CMake RFCORR_THREE_JS); empty when there is none.
std::string default_three_js_path();

/// The page's HTML.
/// @param[in] test, reference  the shapes M and R
/// @param[in] map       T: M -> R, one vertex of R per vertex of M
/// @param[in] colors    colorize_pair(test, reference, map)
/// @param[in] three_js  the source of three.js's CommonJS build
/// @param[in] title     the page's title
std::string viewer_page(const mesh::TriMesh& test, const mesh::TriMesh& reference, const std::vector<int>& map,
                        const ColoredPair& colors, const std::string& three_js, const std::string& title);

/// Colours the pair and writes the page to `path` (under a temporary name, renamed when complete).
/// @param[in] three_js_path  three.js's CommonJS build (empty: default_three_js_path())
/// @throws InputError for a map that does not fit the shapes, IoError when three.js is missing or the page
///         cannot be written
void write_viewer_page(const std::string& path, const mesh::TriMesh& test, const mesh::TriMesh& reference,
                       const std::vector<int>& map, const std::string& title, const std::string& three_js_path = "");

}  // namespace rfcorr::eval
