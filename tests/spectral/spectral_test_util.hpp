#pragma once
// Meshes with known spectra for the spectral and WKS tests, and a dense eigensolver as the brute-force peer.
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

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

/// A planar n x n grid of the unit square, each cell split into two triangles, vertices jittered (seeded).
inline mesh::TriMesh jittered_grid(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  mesh::TriMesh m;
  m.V.resize((n + 1) * (n + 1), 3);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const bool inner = i > 0 && i < n && j > 0 && j < n;
      m.V.row(i * (n + 1) + j) << (j + (inner ? u(rng) : 0)) / n, (i + (inner ? u(rng) : 0)) / n, 0;
    }
  m.F.resize(2 * n * n, 3);
  int f = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j, b = a + 1, c = a + n + 1, d = c + 1;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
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

/// Marching-cubes-like damage to a clean mesh, keeping its vertices first and in order: around every
/// `split_every`-th vertex each face but the first gets its own coincident copy of the vertex (cracks that
/// share no face), and every `zero_every`-th face gets three zero-area neighbours on its first edge (a, b):
/// (a, b, a copy of a) with two coincident corners, (a, a, b) naming a vertex twice, and, with `midpoints`,
/// (a, b, m) with m a new vertex at the midpoint of ab (three collinear corners, a non-manifold edge; m is on
/// no face of any area).
inline mesh::TriMesh damaged(const mesh::TriMesh& clean, int split_every, int zero_every, bool midpoints = true) {
  std::vector<Eigen::RowVector3d> V;
  for (int v = 0; v < clean.num_vertices(); ++v) V.push_back(clean.V.row(v));
  std::vector<Eigen::RowVector3i> F;
  for (int f = 0; f < clean.num_faces(); ++f) F.push_back(clean.F.row(f));
  std::vector<char> seen(size_t(clean.num_vertices()), 0);
  for (auto& face : F)
    for (int c = 0; c < 3; ++c) {
      const int v = face(c);
      if (v % split_every != 0) continue;
      if (!seen[size_t(v)]) {
        seen[size_t(v)] = 1;
        continue;
      }
      V.push_back(clean.V.row(v));
      face(c) = int(V.size()) - 1;
    }
  for (int f = 0; f < clean.num_faces(); f += zero_every) {
    const int a = clean.F(f, 0), b = clean.F(f, 1);
    V.push_back(clean.V.row(a));
    F.emplace_back(a, b, int(V.size()) - 1);
    F.emplace_back(a, a, b);
    if (!midpoints) continue;
    V.push_back((clean.V.row(a) + clean.V.row(b)) / 2);
    F.emplace_back(a, b, int(V.size()) - 1);
  }
  mesh::TriMesh m;
  m.V.resize(Eigen::Index(V.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) m.V.row(Eigen::Index(i)) = V[i];
  m.F.resize(Eigen::Index(F.size()), 3);
  for (size_t i = 0; i < F.size(); ++i) m.F.row(Eigen::Index(i)) = F[i];
  return m;
}

/// An icosphere deformed so that x -> -x is its only symmetry: sym(v) is the vertex at the mirror position.
inline mesh::TriMesh lopsided_sphere(int level, std::vector<int>& sym) {
  mesh::TriMesh m = test::icosphere(level);
  for (int v = 0; v < m.num_vertices(); ++v) {
    const Eigen::RowVector3d p = m.V.row(v);
    m.V.row(v) = p.cwiseProduct(Eigen::RowVector3d(1.0, 1.6, 0.8)) * (1 + 0.25 * p.y() + 0.15 * p.z() * p.z() + 0.1 * p.x() * p.x());
  }
  sym.assign(size_t(m.num_vertices()), -1);
  for (int v = 0; v < m.num_vertices(); ++v) {
    Eigen::RowVector3d q = m.V.row(v);
    q.x() *= -1;
    Eigen::Index best;
    (m.V.rowwise() - q).rowwise().squaredNorm().minCoeff(&best);
    sym[size_t(v)] = int(best);
  }
  return m;
}

/// n points evenly spread on the unit sphere (the Fibonacci lattice), with their normals.
inline mesh::TriMesh fibonacci_sphere(int n) {
  mesh::TriMesh m;
  m.V.resize(n, 3);
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z);
    m.V.row(i) << r * std::cos(golden * i), r * std::sin(golden * i), z;
  }
  m.N = m.V;
  return m;
}

/// Every eigenpair of W phi = lambda A phi by a dense solver: the brute-force peer for small meshes.
inline Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense_eigenpairs(const spectral::SparseMatrix& W,
                                                                                   const Eigen::VectorXd& mass) {
  const Eigen::MatrixXd Wd(W), Ad(mass.asDiagonal());
  return Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(Wd, Ad);
}

}  // namespace rfcorr::test
