#pragma once
// Small synthetic meshes with known geodesics, shared by the geodesic, sampling, symmetry and eval tests.
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <utility>

#include "mesh/mesh.hpp"

namespace rfcorr::test {

/// The square [0, size]^2 in the plane z = 0 as a (k+1) x (k+1) grid, vertex (i, j) at index j * (k+1) + i,
/// each cell split along the diagonal from (i, j) to (i+1, j+1), faces wound counter-clockwise.
inline mesh::TriMesh grid_square(int k, double size = 1.0) {
  mesh::TriMesh m;
  m.V.resize((k + 1) * (k + 1), 3);
  for (int j = 0; j <= k; ++j)
    for (int i = 0; i <= k; ++i) m.V.row(j * (k + 1) + i) << size * i / k, size * j / k, 0.0;
  m.F.resize(2 * k * k, 3);
  int f = 0;
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) {
      int a = j * (k + 1) + i, b = a + 1, c = a + k + 2, d = a + k + 1;
      m.F.row(f++) << a, b, c;
      m.F.row(f++) << a, c, d;
    }
  return m;
}

/// The unit sphere: an icosahedron subdivided `levels` times, vertices projected onto the sphere.
inline mesh::TriMesh icosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9},
                                    {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2},
                                    {3, 2, 6}, {3, 6, 8}, {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10},
                                    {8, 6, 7}, {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = int(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> g;
    for (const auto& tri : f) {
      int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f.swap(g);
  }
  mesh::TriMesh m;
  m.V.resize(int(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.V.row(int(i)) = v[i].transpose();
  m.F.resize(int(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) m.F.row(int(i)) = f[i].transpose();
  return m;
}

/// Reverses the winding of every other face (the kind of inconsistency TOSCA files have).
inline mesh::TriMesh flip_every_other_face(mesh::TriMesh m) {
  for (int f = 0; f < m.num_faces(); f += 2) std::swap(m.F(f, 1), m.F(f, 2));
  return m;
}

/// Two meshes side by side as one soup (b's indices shifted), b moved by `offset`.
inline mesh::TriMesh disjoint_union(const mesh::TriMesh& a, const mesh::TriMesh& b, const Eigen::RowVector3d& offset) {
  mesh::TriMesh m;
  m.V.resize(a.num_vertices() + b.num_vertices(), 3);
  m.V << a.V, b.V.rowwise() + offset;
  m.F.resize(a.num_faces() + b.num_faces(), 3);
  m.F << a.F, (b.F.array() + a.num_vertices()).matrix();
  return m;
}

}  // namespace rfcorr::test
