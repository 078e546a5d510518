#include "eval/colorize.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "util/error.hpp"

namespace rfcorr::eval {

mesh::VertexColors position_colors(const mesh::Vertices& V) {
  mesh::VertexColors colors(V.rows(), 3);
  if (V.rows() == 0) return colors;
  const Eigen::RowVector3d lo = V.colwise().minCoeff(), extent = V.colwise().maxCoeff() - lo;
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double t = extent[c] > 0 ? (V(i, c) - lo[c]) / extent[c] : 0.5;
      colors(i, c) = std::uint8_t(std::lround(255 * std::clamp(t, 0.0, 1.0)));
    }
  return colors;
}

mesh::VertexColors transfer_colors(const mesh::VertexColors& reference_colors, const std::vector<int>& map) {
  const Eigen::Index n = reference_colors.rows();
  mesh::VertexColors colors(Eigen::Index(map.size()), 3);
  for (size_t m = 0; m < map.size(); ++m) {
    if (map[m] < 0 || map[m] >= n)
      throw InputError("point map", "entry " + std::to_string(m),
                       "vertex " + std::to_string(map[m]) + " is outside 0.." + std::to_string(n - 1) + " of the reference");
    colors.row(Eigen::Index(m)) = reference_colors.row(map[m]);
  }
  return colors;
}

ColoredPair colorize_pair(const mesh::TriMesh& test, const mesh::TriMesh& reference, const std::vector<int>& map) {
  if (int(map.size()) != test.num_vertices())
    throw InputError("point map", "", "has " + std::to_string(map.size()) + " entries, but the test shape has " +
                                          std::to_string(test.num_vertices()) + " vertices");
  ColoredPair pair;
  pair.reference = position_colors(reference.V);
  pair.test = transfer_colors(pair.reference, map);
  return pair;
}

}  // namespace rfcorr::eval
