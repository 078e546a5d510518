#include "mesh/neighbours.hpp"

#include <algorithm>
#include <nanoflann.hpp>
#include <numeric>
#include <utility>

#include "util/parallel.hpp"

namespace rfcorr::mesh {

namespace {

struct Adaptor {
  const Vertices* points;
  size_t kdtree_get_point_count() const { return size_t(points->rows()); }
  double kdtree_get_pt(size_t i, size_t d) const { return (*points)(Eigen::Index(i), Eigen::Index(d)); }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>, Adaptor, 3, size_t>;

int root_of(std::vector<int>& parent, int v) {
  while (parent[size_t(v)] != v) v = parent[size_t(v)] = parent[size_t(parent[size_t(v)])];
  return v;
}

}  // namespace

std::vector<std::vector<int>> nearest_neighbours(const Vertices& points, int k) {
  const int n = int(points.rows());
  std::vector<std::vector<int>> out(static_cast<size_t>(n));
  if (n == 0) return out;
  Adaptor adaptor{&points};
  Tree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  // The point itself is among the results (distance 0), hence k + 1; each query is independent, so the
  // result does not depend on the thread count.
  const size_t wanted = size_t(std::min(k + 1, n));
  util::ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 256)
  for (int i = 0; i < n; ++i) errors.run([&, i] {
    std::vector<size_t> index(wanted);
    std::vector<double> d2(wanted);
    nanoflann::KNNResultSet<double, size_t> result(wanted);
    result.init(index.data(), d2.data());
    const Eigen::Vector3d q = points.row(i).transpose();
    tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
    std::vector<std::pair<double, int>> found;
    for (size_t r = 0; r < result.size(); ++r)
      if (int(index[r]) != i) found.emplace_back(d2[r], int(index[r]));
    std::sort(found.begin(), found.end());
    if (int(found.size()) > k) found.resize(size_t(k));
    auto& row = out[size_t(i)];
    for (const auto& f : found) row.push_back(f.second);
  });
  errors.rethrow();
  return out;
}

Welding weld_coincident(const Vertices& points, double relative_tolerance) {
  const int n = int(points.rows());
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  if (n > 1 && relative_tolerance > 0) {
    const Eigen::RowVector3d extent = points.colwise().maxCoeff() - points.colwise().minCoeff();
    const double radius = relative_tolerance * extent.norm();
    // A sweep along the longest axis: only points that close on that axis can be that close, which at any
    // tolerance far below the spacing is a point's next one or none (a kd-tree radius search per point cost
    // 10x more, measured at 52K vertices).
    int axis = 0;
    extent.maxCoeff(&axis);
    std::vector<std::pair<double, int>> order(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) order[size_t(i)] = {points(i, axis), i};
    std::sort(order.begin(), order.end());
    for (int a = 0; a < n; ++a) {
      const int i = order[size_t(a)].second;
      for (int b = a + 1; b < n && order[size_t(b)].first - order[size_t(a)].first < radius; ++b) {
        const int j = order[size_t(b)].second;
        if ((points.row(i) - points.row(j)).squaredNorm() < radius * radius) {
          const int ri = root_of(parent, i), rj = root_of(parent, j);
          if (ri != rj) parent[size_t(std::max(ri, rj))] = std::min(ri, rj);
        }
      }
    }
  }
  Welding w;
  w.welded.assign(size_t(n), -1);
  for (int i = 0; i < n; ++i) {
    const int root = root_of(parent, i);
    if (root == i) {
      w.welded[size_t(i)] = w.num_welded++;
      w.group_size.push_back(0);
    } else {
      w.welded[size_t(i)] = w.welded[size_t(root)];  // the root has the smaller index, so it is numbered
    }
    ++w.group_size[size_t(w.welded[size_t(i)])];
  }
  return w;
}

TriMesh apply_welding(const TriMesh& mesh, const Welding& welding) {
  TriMesh out;
  out.V.resize(welding.num_welded, 3);
  for (int i = mesh.num_vertices() - 1; i >= 0; --i) out.V.row(welding.welded[size_t(i)]) = mesh.V.row(i);
  out.F.resize(mesh.num_faces(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) out.F(f, c) = welding.welded[size_t(mesh.F(f, c))];
  return out;
}

}  // namespace rfcorr::mesh
