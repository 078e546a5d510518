#pragma once
// Meshes with known spectra for the spectral and WKS tests, and a dense eigensolver as the brute-force peer.
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>
#include <map>
#include <random>
#include <utility>

#include "mesh/mesh.hpp"
#include "spectral/laplacian.hpp"

namespace rfcorr::test {

/// The icosahedron subdivided `level` times (each triangle into four), projected onto the unit sphere:
/// 10 * 4^level + 2 vertices, outward-oriented.
inline mesh::TriMesh icosphere(int level) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::RowVector3d> V = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                       {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::RowVector3i> F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      V.push_back((V[a] + V[b]) / 2);
      return midpoint[key] = int(V.size()) - 1;
    };
    std::vector<Eigen::RowVector3i> next;
    for (const auto& f : F) {
      const int a = mid(f(0), f(1)), b = mid(f(1), f(2)), c = mid(f(2), f(0));
      next.push_back({f(0), a, c});
      next.push_back({f(1), b, a});
      next.push_back({f(2), c, b});
      next.push_back({a, b, c});
    }
    F = next;
  }
  mesh::TriMesh m;
  m.V.resize(Eigen::Index(V.size()), 3);
  m.F.resize(Eigen::Index(F.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) m.V.row(Eigen::Index(i)) = V[i].normalized();
  for (size_t i = 0; i < F.size(); ++i) m.F.row(Eigen::Index(i)) = F[i];
  return m;
}

/// Moves each vertex radially by a factor in [1 - amplitude, 1 + amplitude] (seeded), which breaks every
/// symmetry and so every multiple eigenvalue.
inline mesh::TriMesh perturbed(mesh::TriMesh m, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(1 - amplitude, 1 + amplitude);
  for (int i = 0; i < m.num_vertices(); ++i) m.V.row(i) *= u(rng);
  return m;
}

/// Two copies of a mesh side by side, disjoint: two connected components.
inline mesh::TriMesh two_copies(const mesh::TriMesh& m, double offset) {
  mesh::TriMesh r;
  const int n = m.num_vertices(), f = m.num_faces();
  r.V.resize(2 * n, 3);
  r.F.resize(2 * f, 3);
  r.V.topRows(n) = m.V;
  r.V.bottomRows(n) = m.V.rowwise() + Eigen::RowVector3d(offset, 0, 0);
  r.F.topRows(f) = m.F;
  r.F.bottomRows(f) = m.F.array() + n;
  return r;
}

/// A rotation (from a seeded random unit quaternion), a translation and a uniform scale applied to the
/// positions.
inline mesh::TriMesh rigidly_moved(mesh::TriMesh m, double scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::RowVector3d t(g(rng), g(rng), g(rng));
  m.V = ((m.V * R.transpose()) * scale).rowwise() + t;
  return m;
}

/// The mesh with its vertices renumbered: new vertex i is old vertex perm[i].
inline mesh::TriMesh renumbered(const mesh::TriMesh& m, const Eigen::VectorXi& perm) {
  Eigen::VectorXi inverse(perm.size());
  for (Eigen::Index i = 0; i < perm.size(); ++i) inverse(perm(i)) = int(i);
  mesh::TriMesh r;
  r.V.resize(m.V.rows(), 3);
  for (Eigen::Index i = 0; i < perm.size(); ++i) r.V.row(i) = m.V.row(perm(i));
  r.F = m.F;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) r.F(f, c) = inverse(m.F(f, c));
  return r;
}

/// A seeded random permutation of 0..n-1.
inline Eigen::VectorXi random_permutation(int n, unsigned seed) {
  Eigen::VectorXi p = Eigen::VectorXi::LinSpaced(n, 0, n - 1);
  std::mt19937 rng(seed);
  std::shuffle(p.data(), p.data() + n, rng);
  return p;
}

/// Every eigenpair of W phi = lambda A phi by a dense solver: the brute-force peer for small meshes.
inline Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense_eigenpairs(const spectral::SparseMatrix& W,
                                                                                   const Eigen::VectorXd& mass) {
  const Eigen::MatrixXd Wd(W), Ad(mass.asDiagonal());
  return Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(Wd, Ad);
}

}  // namespace rfcorr::test
