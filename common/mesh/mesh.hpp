#pragma once
// The triangle mesh every stage works on: vertex positions and 0-based triangle indices.
#include <Eigen/Core>
#include <string>

namespace rfcorr::mesh {

using Vertices = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// A triangle soup with shared vertices. Face orientation is whatever the file had; nothing here assumes a
/// manifold or a consistent orientation (the geodesic module repairs a copy when it needs a half-edge mesh).
/// Without faces it is a point cloud (docs/mesh-input.md), whose normals the readers keep when the file has
/// them.
struct TriMesh {
  Vertices V;  ///< #V x 3 positions
  Faces F;     ///< #F x 3 vertex indices, 0-based
  Vertices N;  ///< a point cloud's normals as the file gave them (#V x 3), or empty
  int num_vertices() const { return int(V.rows()); }
  int num_faces() const { return int(F.rows()); }
  bool is_point_cloud() const { return F.rows() == 0 && V.rows() > 0; }
};

}  // namespace rfcorr::mesh
