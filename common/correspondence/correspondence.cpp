#include "correspondence/correspondence.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <tuple>

#include "mesh/neighbours.hpp"
#include "sampling/index_list.hpp"
#include "util/error.hpp"

namespace rfcorr::correspondence {

namespace {

void check_base(int base) {
  if (base != 0 && base != 1) throw UsageError("correspondence index base must be 0 or 1, got " + std::to_string(base));
}

std::string range(int base, int count) {
  return std::to_string(base) + ".." + std::to_string(count - 1 + base);
}

}  // namespace

CommonPoints read_common_points(const std::string& path, int num_vertices, int base, long expected) {
  check_base(base);
  const sampling::IndexTable table = sampling::read_index_table(path);
  if (table.rows.empty()) throw InputError(path, "", "holds no common points");
  // A partial shape's file says which number marks an absent point; it must be the one below the base.
  bool absent_declared = false;
  for (const std::string& c : table.comments) {
    if (c.rfind("absent", 0) != 0) continue;
    const auto eq = c.find('=');
    const std::string value = eq == std::string::npos ? "" : c.substr(eq + 1);
    const std::string expected_value = std::to_string(base - 1);
    if (value.find_first_not_of(" \t") == std::string::npos ||
        value.substr(value.find_first_not_of(" \t")) != expected_value)
      throw InputError(path, "", "declares '# " + c + "', but read with base " + std::to_string(base) +
                                     " an absent point is marked '# absent = " + expected_value + "'");
    absent_declared = true;
  }
  CommonPoints points;
  points.reserve(table.rows.size());
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const std::string where = "line " + std::to_string(table.line[r]);
    if (table.rows[r].size() != 1)
      throw InputError(path, where, "has " + std::to_string(table.rows[r].size()) +
                                        " numbers; a common-point file has one vertex index per line");
    const long long v = table.rows[r][0] - base;
    if (absent_declared && v == -1) {
      points.push_back(-1);
      continue;
    }
    if (v < 0 || v >= num_vertices)
      throw InputError(path, where, "vertex " + std::to_string(table.rows[r][0]) + " is outside " +
                                        range(base, num_vertices) + " (the shape has " +
                                        std::to_string(num_vertices) + " vertices, base " + std::to_string(base) + ")");
    points.push_back(int(v));
  }
  if (expected >= 0 && long(points.size()) != expected)
    throw InputError(path, "", "has " + std::to_string(points.size()) + " common points where " +
                                   std::to_string(expected) + " are expected (one line per common point)");
  return points;
}

PointPairs read_vertex_pairs(const std::string& path, int num_source, int num_target, int base) {
  check_base(base);
  const sampling::IndexTable table = sampling::read_index_table(path);
  if (table.rows.empty()) throw InputError(path, "", "holds no vertex pairs");
  PointPairs pairs;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const std::string where = "line " + std::to_string(table.line[r]);
    if (table.rows[r].size() != 2)
      throw InputError(path, where, "has " + std::to_string(table.rows[r].size()) +
                                        " numbers; a pair file has 'source-vertex target-vertex' per line");
    const long long a = table.rows[r][0] - base, b = table.rows[r][1] - base;
    if (a < 0 || a >= num_source)
      throw InputError(path, where, "source vertex " + std::to_string(table.rows[r][0]) + " is outside " +
                                        range(base, num_source) + " (base " + std::to_string(base) + ")");
    if (b < 0 || b >= num_target)
      throw InputError(path, where, "target vertex " + std::to_string(table.rows[r][1]) + " is outside " +
                                        range(base, num_target) + " (base " + std::to_string(base) + ")");
    pairs.source.push_back(int(a));
    pairs.target.push_back(int(b));
    pairs.where.push_back(path + ": " + where);
  }
  return pairs;
}

PointPairs pair_common_points(const CommonPoints& a, const CommonPoints& b, const CommonPoints& b_mirror,
                              const std::string& a_name, const std::string& b_name, const std::string& b_mirror_name) {
  if (a.size() != b.size())
    throw InputError(a_name, "", "has " + std::to_string(a.size()) + " common points but " + b_name + " has " +
                                     std::to_string(b.size()) + ": line k of each must name the same point");
  if (!b_mirror.empty() && b_mirror.size() != b.size())
    throw InputError(b_mirror_name, "", "has " + std::to_string(b_mirror.size()) + " mirrored common points but " +
                                            b_name + " has " + std::to_string(b.size()));
  PointPairs pairs;
  pairs.where.reserve(a.size());
  for (size_t k = 0; k < a.size(); ++k) {
    if (a[k] < 0 || b[k] < 0) continue;  // absent from a partial shape
    pairs.source.push_back(a[k]);
    pairs.target.push_back(b[k]);
    if (!b_mirror.empty()) pairs.mirror.push_back(b_mirror[k]);
    pairs.where.push_back("common point " + std::to_string(k + 1));
  }
  if (pairs.source.empty())
    throw InputError(a_name, "", "shares no common point with " + b_name + " (every point is absent from one of them)");
  return pairs;
}

std::vector<int> labels_from_pairs(const PointPairs& pairs, int num_source) {
  std::vector<int> labels(size_t(num_source), -1);
  for (size_t k = 0; k < pairs.size(); ++k) {
    const int v = pairs.source[k];
    if (v < 0 || v >= num_source)
      throw InputError(pairs.where.empty() ? "point pairs" : pairs.where[k], "",
                       "source vertex " + std::to_string(v) + " is not a vertex of the labelled shape (" +
                           std::to_string(num_source) + " vertices)");
    if (labels[size_t(v)] < 0) labels[size_t(v)] = pairs.target[k];
  }
  return labels;
}

int fill_from_nearest(const mesh::TriMesh& mesh, std::vector<int>& labels) {
  const int n = mesh.num_vertices();
  if (int(labels.size()) != n)
    throw InputError("labelling", "", "has " + std::to_string(labels.size()) + " entries for a mesh of " +
                                          std::to_string(n) + " vertices");
  // Undirected edge graph (each face's three edges; duplicates are harmless to Dijkstra); a point cloud's
  // edges join each point to its nearest neighbours.
  std::vector<std::vector<std::pair<int, double>>> adj(static_cast<size_t>(n));
  auto join = [&](int i, int j) {
    const double w = (mesh.V.row(i) - mesh.V.row(j)).norm();
    adj[size_t(i)].emplace_back(j, w);
    adj[size_t(j)].emplace_back(i, w);
  };
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int e = 0; e < 3; ++e) join(mesh.F(f, e), mesh.F(f, (e + 1) % 3));
  if (mesh.num_faces() == 0) {
    const auto neighbours = mesh::nearest_neighbours(mesh.V, kPointCloudNeighbours);
    for (int i = 0; i < n; ++i)
      for (int j : neighbours[size_t(i)]) join(i, j);
  }
  // (distance, origin vertex, vertex): the origin breaks ties deterministically.
  using Item = std::tuple<double, int, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  std::vector<double> dist(size_t(n), std::numeric_limits<double>::infinity());
  std::vector<int> origin(size_t(n), -1);
  for (int v = 0; v < n; ++v)
    if (labels[size_t(v)] >= 0) {
      dist[size_t(v)] = 0;
      origin[size_t(v)] = v;
      queue.emplace(0.0, v, v);
    }
  while (!queue.empty()) {
    const auto [d, o, v] = queue.top();
    queue.pop();
    if (d > dist[size_t(v)] || (d == dist[size_t(v)] && o != origin[size_t(v)])) continue;
    for (const auto& [u, w] : adj[size_t(v)]) {
      const double nd = d + w;
      if (nd < dist[size_t(u)] || (nd == dist[size_t(u)] && o < origin[size_t(u)])) {
        dist[size_t(u)] = nd;
        origin[size_t(u)] = o;
        queue.emplace(nd, o, u);
      }
    }
  }
  int filled = 0;
  for (int v = 0; v < n; ++v)
    if (labels[size_t(v)] < 0 && origin[size_t(v)] >= 0) {
      labels[size_t(v)] = labels[size_t(origin[size_t(v)])];
      ++filled;
    }
  return filled;
}

}  // namespace rfcorr::correspondence

#include "fmap/nearest.hpp"

namespace rfcorr::correspondence {

std::vector<int> compose_through(const std::vector<int>& a_to_r, const std::vector<int>& b_to_r,
                                 const mesh::Vertices& reference) {
  const int nr = int(reference.rows());
  for (const auto* f : {&a_to_r, &b_to_r})
    for (size_t i = 0; i < f->size(); ++i)
      if ((*f)[i] < 0 || (*f)[i] >= nr)
        throw InputError(f == &a_to_r ? "map A -> R" : "map B -> R", "entry " + std::to_string(i),
                         "vertex " + std::to_string((*f)[i]) + " is not a vertex of the reference (" +
                             std::to_string(nr) + ")");
  if (b_to_r.empty()) throw InputError("map B -> R", "", "is empty");
  // The distinct images of B, each with the smallest vertex of B that has it.
  std::vector<int> first(size_t(nr), -1);
  for (size_t y = 0; y < b_to_r.size(); ++y)
    if (first[size_t(b_to_r[y])] < 0) first[size_t(b_to_r[y])] = int(y);
  std::vector<int> image;
  for (int r = 0; r < nr; ++r)
    if (first[size_t(r)] >= 0) image.push_back(r);
  fmap::RowMatrixXf targets(Eigen::Index(image.size()), 3), queries(Eigen::Index(a_to_r.size()), 3);
  for (size_t i = 0; i < image.size(); ++i) targets.row(Eigen::Index(i)) = reference.row(image[i]).cast<float>();
  for (size_t x = 0; x < a_to_r.size(); ++x) queries.row(Eigen::Index(x)) = reference.row(a_to_r[x]).cast<float>();
  const std::vector<int> nearest = fmap::NearestNeighbors(std::move(targets), fmap::NearestMethod::kKdTree).query(queries);
  std::vector<int> out(a_to_r.size());
  for (size_t x = 0; x < a_to_r.size(); ++x) out[x] = first[size_t(image[size_t(nearest[x])])];
  return out;
}

}  // namespace rfcorr::correspondence
