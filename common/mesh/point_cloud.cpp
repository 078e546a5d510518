#include "mesh/point_cloud.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <queue>
#include <tuple>

#include "mesh/neighbours.hpp"
#include "util/parallel.hpp"

namespace rfcorr::mesh {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, CGAL::Triangulation_data_structure_2<VertexBase>>;

// The direction of least spread of a point's neighbourhood (its centre included).
Eigen::Vector3d pca_normal(const Vertices& points, int i, const std::vector<int>& neighbours) {
  Eigen::Vector3d mean = points.row(i).transpose();
  for (int j : neighbours) mean += points.row(j).transpose();
  mean /= double(neighbours.size() + 1);
  Eigen::Matrix3d covariance = (points.row(i).transpose() - mean) * (points.row(i).transpose() - mean).transpose();
  for (int j : neighbours) {
    const Eigen::Vector3d d = points.row(j).transpose() - mean;
    covariance += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  return eigen.eigenvectors().col(0);  // eigenvalues ascending
}

// PCA gives each normal an arbitrary sign. The signs are made to agree along the neighbour graph, the most
// parallel pairs first (Prim's order on 1 - |n_i . n_j|, Hoppe et al. 1992), from the lowest point of each
// part; then all are turned together so that they point away from the centroid on the whole.
void orient_normals(const Vertices& points, const std::vector<std::vector<int>>& neighbours, Vertices& normals) {
  const int n = int(points.rows());
  std::vector<char> done(size_t(n), 0);
  using Item = std::tuple<double, int, int>;  // (1 - |dot|, point, the oriented point it joins)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int seed = 0; seed < n; ++seed) {
    if (done[size_t(seed)]) continue;
    queue.emplace(0.0, seed, seed);
    while (!queue.empty()) {
      const auto [cost, v, from] = queue.top();
      queue.pop();
      if (done[size_t(v)]) continue;
      done[size_t(v)] = 1;
      if (normals.row(v).dot(normals.row(from)) < 0) normals.row(v) *= -1;
      for (int w : neighbours[size_t(v)])
        if (!done[size_t(w)]) queue.emplace(1 - std::abs(normals.row(v).dot(normals.row(w))), w, v);
    }
  }
  const Eigen::RowVector3d centroid = points.colwise().mean();
  if ((normals.array() * (points.rowwise() - centroid).array()).sum() < 0) normals *= -1;
}

// The triangles of the planar Delaunay triangulation of the point and its neighbours that touch the point,
// counter-clockwise about `normal`.
std::vector<std::array<int, 3>> triangles_at(const Vertices& points, int i, const std::vector<int>& neighbours,
                                             const Eigen::Vector3d& normal) {
  const Eigen::Vector3d b0 = normal.unitOrthogonal(), b1 = normal.cross(b0);
  const Eigen::Vector3d centre = points.row(i).transpose();
  Delaunay dt;
  Delaunay::Vertex_handle middle = dt.insert(Delaunay::Point(0, 0));
  middle->info() = i;
  for (int j : neighbours) {
    const Eigen::Vector3d d = points.row(j).transpose() - centre;
    const std::size_t before = dt.number_of_vertices();
    Delaunay::Vertex_handle v = dt.insert(Delaunay::Point(b0.dot(d), b1.dot(d)));
    // A neighbour straight above or below another point (or the centre) projects onto it: the first stays.
    if (dt.number_of_vertices() > before) v->info() = j;
  }
  std::vector<std::array<int, 3>> out;
  if (dt.dimension() < 2) return out;
  Delaunay::Face_circulator face = dt.incident_faces(middle), first = face;
  do {
    if (!dt.is_infinite(face)) {
      const int c = face->index(middle);
      out.push_back({i, face->vertex(Delaunay::ccw(c))->info(), face->vertex(Delaunay::cw(c))->info()});
    }
  } while (++face != first);
  // The circulator starts at an arbitrary face: start at the smallest triangle so that the order is fixed.
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

LocalTriangulation local_triangulations(const Vertices& points, const Vertices& normals, int k) {
  const int n = int(points.rows());
  const std::vector<std::vector<int>> neighbours = nearest_neighbours(points, k);
  LocalTriangulation out;
  out.normals.resize(n, 3);
  if (normals.rows() == n) {
    // A zero normal in the file says nothing: that point gets its neighbourhood's, turned to agree with them.
    for (int i = 0; i < n; ++i) {
      const double length = normals.row(i).norm();
      if (length > 0) {
        out.normals.row(i) = normals.row(i) / length;
        continue;
      }
      Eigen::Vector3d pca = pca_normal(points, i, neighbours[size_t(i)]), mean = Eigen::Vector3d::Zero();
      for (int j : neighbours[size_t(i)]) mean += normals.row(j).transpose();
      out.normals.row(i) = (pca.dot(mean) < 0 ? -pca : pca).transpose();
    }
  } else {
    for (int i = 0; i < n; ++i) out.normals.row(i) = pca_normal(points, i, neighbours[size_t(i)]).transpose();
    orient_normals(points, neighbours, out.normals);
  }
  std::vector<std::vector<std::array<int, 3>>> per_point(static_cast<size_t>(n));
  util::ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 64)
  for (int i = 0; i < n; ++i) errors.run([&, i] {
    per_point[size_t(i)] = triangles_at(points, i, neighbours[size_t(i)], out.normals.row(i).transpose());
  });
  errors.rethrow();
  size_t total = 0;
  for (const auto& t : per_point) {
    total += t.size();
    out.points_without_triangles += t.empty();
  }
  out.triangles.resize(Eigen::Index(total), 3);
  Eigen::Index row = 0;
  for (const auto& t : per_point)
    for (const auto& tri : t) out.triangles.row(row++) << tri[0], tri[1], tri[2];
  return out;
}

Faces unique_triangles(const Faces& triangles) {
  std::vector<std::pair<std::array<int, 3>, int>> keyed;
  keyed.reserve(size_t(triangles.rows()));
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    std::array<int, 3> key = {triangles(f, 0), triangles(f, 1), triangles(f, 2)};
    std::sort(key.begin(), key.end());
    keyed.emplace_back(key, int(f));
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<int> kept;
  for (size_t q = 0; q < keyed.size(); ++q)
    if (q == 0 || keyed[q].first != keyed[q - 1].first) kept.push_back(keyed[q].second);
  std::sort(kept.begin(), kept.end());
  Faces out(Eigen::Index(kept.size()), 3);
  for (size_t q = 0; q < kept.size(); ++q) out.row(Eigen::Index(q)) = triangles.row(kept[q]);
  return out;
}

}  // namespace rfcorr::mesh
