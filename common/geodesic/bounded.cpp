#include "geodesic/bounded.hpp"

#include <CGAL/Surface_mesh_shortest_path.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <limits>
#include <queue>
#include <unordered_map>

#include "geodesic/internal.hpp"
#include "geodesic/point_index.hpp"
#include "geodesic/surface.hpp"
#include "mesh/neighbours.hpp"
#include "mesh/topology.hpp"

namespace rfcorr::geodesic {

namespace {
using ShortestPathTraits = CGAL::Surface_mesh_shortest_path_traits<Kernel, SurfaceMesh>;
using ShortestPath = CGAL::Surface_mesh_shortest_path<ShortestPathTraits>;
}  // namespace

struct BoundedExact::Impl {
  const mesh::TriMesh* mesh = nullptr;
  mesh::TriMesh copy;              // coincident vertices welded (solver.hpp): no crack for a path to cross
  std::vector<int> welded;         // input vertex -> vertex of `copy`; empty when nothing was welded
  int num_input_vertices = 0;
  std::unique_ptr<PointIndex> points;
  mesh::VertexFaceAdjacency around;
  std::vector<int> edge_offsets, edge_target;  // undirected edge graph, both directions
  std::vector<double> edge_length;
  std::vector<double> face_longest_side;
  double longest_side = 0;
  double mean_side = 0;

  // Dijkstra along edges from `source` until every target is settled or the frontier passes `limit`;
  // +inf for targets beyond.
  std::vector<double> graph_distances(int source, const std::vector<int>& targets, double limit) const;
  bool solve_on_piece(int source, const std::vector<int>& targets, const std::vector<double>& reach, int max_piece,
                      std::vector<double>& best, int* piece_vertices) const;
};

BoundedExact::BoundedExact(const mesh::TriMesh& input) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  const mesh::Welding welding = mesh::weld_coincident(input.V, mesh::kDefaultWeldTolerance);
  s.num_input_vertices = input.num_vertices();
  s.copy = welding.num_merged() > 0 ? mesh::apply_welding(input, welding) : input;
  if (welding.num_merged() > 0) s.welded = welding.welded;
  s.mesh = &s.copy;
  const mesh::TriMesh& mesh = s.copy;
  const int n = mesh.num_vertices();
  s.points = std::make_unique<PointIndex>(PointIndex::Points(mesh.V));
  s.around = mesh::vertex_face_adjacency(mesh);
  std::vector<std::vector<std::pair<int, double>>> adjacent(static_cast<size_t>(n));
  s.face_longest_side.resize(size_t(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    double longest = 0;
    for (int k = 0; k < 3; ++k) {
      int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      double l = (mesh.V.row(a) - mesh.V.row(b)).norm();
      longest = std::max(longest, l);
      if (a == b) continue;
      adjacent[size_t(a)].emplace_back(b, l);
      adjacent[size_t(b)].emplace_back(a, l);
    }
    s.face_longest_side[size_t(f)] = longest;
    for (int k = 0; k < 3; ++k) s.mean_side += (mesh.V.row(mesh.F(f, k)) - mesh.V.row(mesh.F(f, (k + 1) % 3))).norm();
    s.longest_side = std::max(s.longest_side, longest);
  }
  if (mesh.num_faces() > 0) s.mean_side /= 3.0 * mesh.num_faces();
  s.edge_offsets.assign(size_t(n) + 1, 0);
  for (int v = 0; v < n; ++v) {
    auto& list = adjacent[size_t(v)];
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end(),
                           [](const auto& x, const auto& y) { return x.first == y.first; }),
               list.end());
    s.edge_offsets[size_t(v) + 1] = s.edge_offsets[size_t(v)] + int(list.size());
  }
  for (int v = 0; v < n; ++v)
    for (const auto& [w, l] : adjacent[size_t(v)]) {
      s.edge_target.push_back(w);
      s.edge_length.push_back(l);
    }
}

BoundedExact::~BoundedExact() = default;

std::vector<double> BoundedExact::Impl::graph_distances(int source, const std::vector<int>& targets,
                                                        double limit) const {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> result(targets.size(), inf);
  // Sparse bookkeeping: only the vertices reached are touched.
  std::vector<std::pair<int, double>> touched;
  std::unordered_map<int, double> best;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  best[source] = 0;
  queue.push({0.0, source});
  size_t remaining = 0;
  std::unordered_map<int, std::vector<size_t>> wanted;
  for (size_t k = 0; k < targets.size(); ++k) {
    if (wanted[targets[k]].empty()) ++remaining;
    wanted[targets[k]].push_back(k);
  }
  while (!queue.empty() && remaining > 0) {
    auto [d, v] = queue.top();
    queue.pop();
    if (d > best[v]) continue;
    if (d > limit) break;
    auto it = wanted.find(v);
    if (it != wanted.end() && !it->second.empty()) {
      for (size_t k : it->second) result[k] = d;
      it->second.clear();
      --remaining;
    }
    for (int e = edge_offsets[size_t(v)]; e < edge_offsets[size_t(v) + 1]; ++e) {
      int w = edge_target[size_t(e)];
      double nd = d + edge_length[size_t(e)];
      auto b = best.find(w);
      if (b == best.end() || nd < b->second) {
        best[w] = nd;
        queue.push({nd, w});
      }
    }
  }
  return result;
}

// Exact distances from `source` to `targets` on the piece made of the focal ellipsoids |x-a| + |x-b_q| <=
// reach[q]. best[q] gets the piece distance (+inf when unreachable on the piece); it is the true distance
// whenever it is <= reach[q]. Returns false, solving nothing, when the piece would exceed max_piece vertices.
bool BoundedExact::Impl::solve_on_piece(int source, const std::vector<int>& targets, const std::vector<double>& reach,
                                        int max_piece, std::vector<double>& best, int* piece_vertices) const {
  const mesh::TriMesh& m = *mesh;
  const Eigen::RowVector3d a = m.V.row(source);
  best.assign(targets.size(), std::numeric_limits<double>::infinity());
  // A face that can meet an ellipsoid has all corners within r + 2 (its longest side) in the focal sum.
  // Candidates come from the ball around the midpoint that holds the ellipsoid.
  std::vector<int> faces;
  for (size_t q = 0; q < targets.size(); ++q) {
    const Eigen::RowVector3d b = m.V.row(targets[q]);
    const Eigen::RowVector3d mid = 0.5 * (a + b);
    for (int v : points->within(mid.data(), 0.5 * reach[q] + longest_side))
      for (int k = around.offsets[size_t(v)]; k < around.offsets[size_t(v) + 1]; ++k)
        faces.push_back(around.faces[size_t(k)]);
  }
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  std::unordered_map<int, int> local;
  std::vector<int> global;
  std::vector<Eigen::Vector3i> kept;
  for (int f : faces) {
    const double margin = 2 * face_longest_side[size_t(f)];
    bool inside = false;
    for (size_t q = 0; q < targets.size() && !inside; ++q) {
      const Eigen::RowVector3d b = m.V.row(targets[q]);
      inside = true;
      for (int k = 0; k < 3 && inside; ++k) {
        const Eigen::RowVector3d p = m.V.row(m.F(f, k));
        inside = (p - a).norm() + (p - b).norm() <= reach[q] + margin;
      }
    }
    if (!inside) continue;
    Eigen::Vector3i c;
    for (int k = 0; k < 3; ++k) {
      auto [it, added] = local.emplace(m.F(f, k), int(global.size()));
      if (added) global.push_back(m.F(f, k));
      c[k] = it->second;
    }
    kept.push_back(c);
  }
  if (piece_vertices) *piece_vertices = std::max(*piece_vertices, int(global.size()));
  if (max_piece > 0 && int(global.size()) > max_piece) return false;
  auto source_it = local.find(source);
  if (source_it == local.end()) return true;  // the source is on no face of the piece

  mesh::TriMesh piece;
  piece.V.resize(Eigen::Index(global.size()), 3);
  for (size_t i = 0; i < global.size(); ++i) piece.V.row(Eigen::Index(i)) = m.V.row(global[i]);
  piece.F.resize(Eigen::Index(kept.size()), 3);
  for (size_t f = 0; f < kept.size(); ++f) piece.F.row(Eigen::Index(f)) = kept[f].transpose();
  RepairedSurface surface = repair_surface(piece, true);
  const auto& starts = surface.copies[size_t(source_it->second)];
  if (starts.empty()) return true;
  ShortestPath path(surface.mesh);
  for (int c : starts) path.add_source_point(SurfaceMesh::Vertex_index(uint32_t(c)));
  path.build_sequence_tree();
  for (size_t q = 0; q < targets.size(); ++q) {
    auto lt = local.find(targets[q]);
    if (lt == local.end()) continue;  // outside the piece: farther than its reach
    for (int c : surface.copies[size_t(lt->second)]) {
      double d = CGAL::to_double(path.shortest_distance_to_source_points(SurfaceMesh::Vertex_index(uint32_t(c))).first);
      if (d >= 0) best[q] = std::min(best[q], d);
    }
  }
  return true;
}

std::vector<BoundedExact::Result> BoundedExact::distances(int input_source, const std::vector<int>& input_targets,
                                                          double bound, int max_piece_vertices, int* piece_vertices,
                                                          const std::vector<double>& hints) const {
  const Impl& s = *impl_;
  const mesh::TriMesh& m = *s.mesh;
  internal::check_sources({input_source}, s.num_input_vertices);
  internal::check_sources(input_targets, s.num_input_vertices);
  // On the welded mesh: a copy is its welded vertex.
  std::vector<int> welded_targets;
  if (!s.welded.empty())
    for (int t : input_targets) welded_targets.push_back(s.welded[size_t(t)]);
  const std::vector<int>& targets = s.welded.empty() ? input_targets : welded_targets;
  const int source = s.welded.empty() ? input_source : s.welded[size_t(input_source)];
  if (!hints.empty() && hints.size() != targets.size())
    throw std::invalid_argument("BoundedExact::distances: one hint per target");
  if (piece_vertices) *piece_vertices = 0;
  std::vector<Result> out(targets.size());
  const Eigen::RowVector3d a = m.V.row(source);
  std::vector<int> open;  // targets still to solve: within the bound by the Euclidean lower bound
  for (size_t k = 0; k < targets.size(); ++k) {
    if (targets[k] == source) {
      out[k] = {0.0, true};
    } else if ((m.V.row(targets[k]) - a).norm() <= bound) {
      open.push_back(int(k));
    }
  }
  if (open.empty()) return out;
  std::vector<int> open_targets;
  for (int k : open) open_targets.push_back(targets[size_t(k)]);
  // Dijkstra along edges: an upper bound, so reach = min(U, bound) always suffices for a target within it.
  std::vector<double> upper = s.graph_distances(source, open_targets, bound);
  std::vector<double> reach(open.size());
  for (size_t q = 0; q < open.size(); ++q) reach[q] = std::min(upper[q], bound);

  // With hints (approximate distances), first try the thinner ellipsoids they suggest; any piece distance
  // within the reach it was cut for is exact, so a wrong hint only costs the second attempt.
  std::vector<double> best;
  std::vector<char> done(open.size(), 0);
  if (!hints.empty()) {
    std::vector<double> tight(open.size());
    bool tighter = false;
    for (size_t q = 0; q < open.size(); ++q) {
      const double h = hints[size_t(open[q])];
      tight[q] = std::isfinite(h) && h > 0 ? std::min(reach[q], 1.02 * h + 2 * s.mean_side) : reach[q];
      tighter = tighter || tight[q] < reach[q];
    }
    if (tighter && s.solve_on_piece(source, open_targets, tight, max_piece_vertices, best, piece_vertices)) {
      for (size_t q = 0; q < open.size(); ++q)
        if (best[q] <= tight[q] * (1 + 1e-12)) {
          out[size_t(open[q])] = {best[q], true};
          done[q] = 1;
        } else if (tight[q] >= reach[q]) {
          done[q] = 1;  // its whole ellipsoid was in the piece: proved beyond the reach, as below
        }
    }
  }
  std::vector<int> rest_targets;
  std::vector<double> rest_reach;
  std::vector<size_t> rest;
  for (size_t q = 0; q < open.size(); ++q)
    if (!done[q]) {
      rest.push_back(q);
      rest_targets.push_back(open_targets[q]);
      rest_reach.push_back(reach[q]);
    }
  if (rest.empty()) return out;
  if (!s.solve_on_piece(source, rest_targets, rest_reach, max_piece_vertices, best, piece_vertices)) {
    for (size_t q : rest) out[size_t(open[q])].too_large = true;
    return out;
  }
  for (size_t r = 0; r < rest.size(); ++r) {
    // A piece distance within the reach is the true one (the shortest path lies in its ellipsoid); one beyond
    // it proves the true distance is beyond it too, and then reach = bound (U exceeded it).
    if (best[r] <= rest_reach[r] * (1 + 1e-12)) out[size_t(open[rest[r]])] = {best[r], true};
  }
  return out;
}

}  // namespace rfcorr::geodesic
