#include "discretise/variants.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_ratio_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numeric>
#include <random>
#include <stdexcept>

#include "io/output.hpp"
#include "mesh/geometry.hpp"
#include "mesh/orient.hpp"
#include "mesh/validate.hpp"
#include "tools/dataset_tools.hpp"
#include "util/error.hpp"

namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMS = CGAL::Surface_mesh_simplification;

namespace rfcorr::experiments::discretise {
namespace {

// Uniform in [0, 1) from the generator's bits, so that a seed gives the same draws with every standard library.
double uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * (1.0 / 9007199254740992.0); }

mesh::TriMesh oriented(mesh::TriMesh m) {
  mesh::orient_faces(m);
  return m;
}

mesh::TriMesh remesh_once(const SurfaceMesh& input, double edge, unsigned iterations) {
  SurfaceMesh sm = input;
  PMP::isotropic_remeshing(faces(sm), edge, sm, CGAL::parameters::number_of_iterations(iterations));
  sm.collect_garbage();
  return to_trimesh(sm);
}

Eigen::RowVector3d centroid(const mesh::TriMesh& m, int f) {
  return (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3.0;
}

double distance_to_nearest(const Eigen::RowVector3d& p, const std::vector<Eigen::RowVector3d>& centres) {
  double best = INFINITY;
  for (const auto& c : centres) best = std::min(best, (p - c).norm());
  return best;
}

// Vertices per unit area over the faces whose centroid satisfies `in`: each face counts a third of its area
// for each of its vertices, so the density is (vertices whose faces all lie there) / (their area), near enough.
template <class In>
double density(const mesh::TriMesh& m, In in) {
  const Eigen::VectorXd area = mesh::face_areas(m);
  double a = 0;
  std::vector<char> seen(size_t(m.num_vertices()), 0);
  long count = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    if (!in(centroid(m, f))) continue;
    a += area(f);
    for (int k = 0; k < 3; ++k)
      if (!seen[size_t(m.F(f, k))]) seen[size_t(m.F(f, k))] = 1, ++count;
  }
  return a > 0 ? double(count) / a : 0;
}

// --- marching cubes: the case table, derived from the cube's faces -------------------------------------------

// Corner c of the unit cube is (c & 1, c >> 1 & 1, c >> 2 & 1).
Eigen::Vector3d corner(int c) { return Eigen::Vector3d(c & 1, (c >> 1) & 1, (c >> 2) & 1); }

struct CubeEdge {
  int a, b, axis;  ///< corners (a has bit `axis` clear, b = a with it set)
};

const std::array<CubeEdge, 12>& cube_edges() {
  static const std::array<CubeEdge, 12> edges = [] {
    std::array<CubeEdge, 12> e{};
    int n = 0;
    for (int axis = 0; axis < 3; ++axis)
      for (int c = 0; c < 8; ++c)
        if (!(c >> axis & 1)) e[size_t(n++)] = {c, c | 1 << axis, axis};
    return e;
  }();
  return edges;
}

int edge_between(int a, int b) {
  const auto& edges = cube_edges();
  for (int e = 0; e < 12; ++e)
    if ((edges[size_t(e)].a == a && edges[size_t(e)].b == b) || (edges[size_t(e)].a == b && edges[size_t(e)].b == a))
      return e;
  throw std::logic_error("corners " + std::to_string(a) + " and " + std::to_string(b) + " share no cube edge");
}

// The 6 faces, each as its 4 corners counter-clockwise seen from outside the cube.
std::array<std::array<int, 4>, 6> cube_faces() {
  std::array<std::array<int, 4>, 6> faces{};
  int n = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      std::array<int, 4> f{};
      int k = 0;
      for (int c = 0; c < 8; ++c)
        if ((c >> axis & 1) == side) f[size_t(k++)] = c;
      // (u, v, axis) is right-handed; seen from outside, counter-clockwise in (u, v) on the far side (normal
      // +axis), clockwise on the near side.
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      auto angle = [&](int c) { return std::atan2(corner(c)(v) - 0.5, corner(c)(u) - 0.5); };
      std::sort(f.begin(), f.end(), [&](int a, int b) { return side ? angle(a) < angle(b) : angle(a) > angle(b); });
      faces[size_t(n++)] = f;
    }
  return faces;
}

// For every inside-mask (bit c: corner c inside), its triangles as triples of cube edges, facing outside.
using CaseTable = std::array<std::vector<std::array<int, 3>>, 256>;

const CaseTable& case_table() {
  static const CaseTable table = [] {
    CaseTable t;
    const auto faces = cube_faces();
    const auto& edges = cube_edges();
    for (int mask = 1; mask < 255; ++mask) {
      auto inside = [&](int c) { return (mask >> c & 1) != 0; };
      // On each face: from every crossing where the walk (counter-clockwise from outside) leaves the inside,
      // back to the crossing where it entered it; this cuts off each inside corner of an ambiguous face on its
      // own and leaves the inside on the segment's left seen from outside.
      std::array<int, 12> next;
      next.fill(-1);
      for (const auto& f : faces)
        for (int i = 0; i < 4; ++i) {
          const int p = f[size_t(i)], q = f[size_t((i + 1) % 4)];
          if (!(inside(p) && !inside(q))) continue;
          for (int back = 1; back < 4; ++back) {
            const int j = (i + 4 - back) % 4;
            const int r = f[size_t(j)], s = f[size_t((j + 1) % 4)];
            if (!inside(r) && inside(s)) {
              next[size_t(edge_between(p, q))] = edge_between(r, s);
              break;
            }
          }
        }
      std::array<char, 12> used{};
      for (int start = 0; start < 12; ++start) {
        if (next[size_t(start)] < 0 || used[size_t(start)]) continue;
        std::vector<int> loop;
        for (int e = start; !used[size_t(e)]; e = next[size_t(e)]) {
          if (e < 0) throw std::logic_error("marching cubes table: an open level line in case " + std::to_string(mask));
          used[size_t(e)] = 1;
          loop.push_back(e);
        }
        // The loop runs counter-clockwise about the inside seen from outside the cube, so its fan faces the
        // inside: reversed, it faces the outside. Checked: the fan's area vector points along the crossing
        // edges from their inside corner to their outside one.
        Eigen::Vector3d normal = Eigen::Vector3d::Zero(), along = Eigen::Vector3d::Zero();
        auto mid = [&](int e) { return 0.5 * (corner(edges[size_t(e)].a) + corner(edges[size_t(e)].b)); };
        for (size_t k = 1; k + 1 < loop.size(); ++k) {
          t[size_t(mask)].push_back({loop[0], loop[k + 1], loop[k]});
          normal += (mid(loop[k + 1]) - mid(loop[0])).cross(mid(loop[k]) - mid(loop[0]));
        }
        for (int e : loop) {
          const auto& ce = edges[size_t(e)];
          along += inside(ce.a) ? corner(ce.b) - corner(ce.a) : corner(ce.a) - corner(ce.b);
        }
        if (!(normal.dot(along) > 0))
          throw std::logic_error("marching cubes table: case " + std::to_string(mask) + " faces the inside");
      }
    }
    return t;
  }();
  return table;
}

using Triangle = Kernel::Triangle_3;
using TriangleTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>>>;

}  // namespace

Variant parse_variant(const std::string& name) {
  auto tenths = [&](const std::string& prefix) -> double {
    const std::string digits = name.substr(prefix.size());
    if (digits.empty() || digits.size() > 3 || !std::all_of(digits.begin(), digits.end(), ::isdigit) || std::stoi(digits) == 0)
      throw UsageError("variant '" + name + "': " + prefix + " takes the vertex ratio in tenths, e.g. " + prefix +
                       (prefix == "iso" ? "13" : "04"));
    return std::stoi(digits) / 10.0;
  };
  if (name == "uneven") return {name, Variant::Kind::kUneven, 1};
  if (name == "mc") return {name, Variant::Kind::kMarchingCubes, 1};
  if (name == "cloud") return {name, Variant::Kind::kCloud, 1};
  if (name.rfind("iso", 0) == 0) return {name, Variant::Kind::kIsotropic, tenths("iso")};
  if (name.rfind("decim", 0) == 0) {
    const double r = tenths("decim");
    if (r >= 1) throw UsageError("variant '" + name + "': a decimation keeps less than 10 tenths of the vertices");
    return {name, Variant::Kind::kDecimate, r};
  }
  throw UsageError("unknown variant '" + name + "' (isoNN, uneven, decimNN, mc, cloud)");
}

mesh::TriMesh isotropic(const mesh::TriMesh& m, double ratio, unsigned iterations, const std::string& file) {
  const SurfaceMesh input = to_surface_mesh(m, file);
  const double wanted = ratio * double(m.num_vertices());
  double edge = mean_edge_length(input) / std::sqrt(ratio);
  mesh::TriMesh out;
  for (int pass = 0; pass < 3; ++pass) {
    out = remesh_once(input, edge, iterations);
    const double error = double(out.num_vertices()) / wanted;
    if (std::abs(error - 1) < 0.03) break;
    edge *= std::sqrt(error);
  }
  return oriented(std::move(out));
}

mesh::TriMesh uneven(const mesh::TriMesh& m, const UnevenOptions& o, uint64_t seed, const std::string& file,
                     UnevenReport* report) {
  SurfaceMesh sm = to_surface_mesh(m, file);
  const double edge = mean_edge_length(sm), radius = o.radius * std::sqrt(mesh::surface_area(m));
  std::mt19937_64 rng(seed);
  std::vector<int> seeds;
  std::vector<Eigen::RowVector3d> centres;
  for (int s = 0; s < o.seeds; ++s) {
    seeds.push_back(int(rng() % uint64_t(m.num_faces())));
    centres.push_back(centroid(m, seeds.back()));
  }
  auto near = [&](double r) {
    std::vector<SurfaceMesh::Face_index> chosen;
    for (auto f : sm.faces()) {
      Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
      for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
        const Point& p = sm.point(v);
        c += Eigen::RowVector3d(p.x(), p.y(), p.z()) / 3.0;
      }
      if (distance_to_nearest(c, centres) <= r) chosen.push_back(f);
    }
    return chosen;
  };
  // Outer regions first at the intermediate length, then their inner halves at the finest: two steps of
  // about factor each in density rather than one jump of factor^2.
  PMP::isotropic_remeshing(near(radius), edge / std::sqrt(o.factor), sm, CGAL::parameters::number_of_iterations(o.iterations));
  sm.collect_garbage();
  PMP::isotropic_remeshing(near(radius / 2), edge / o.factor, sm, CGAL::parameters::number_of_iterations(o.iterations));
  sm.collect_garbage();
  mesh::TriMesh out = oriented(to_trimesh(sm));
  if (report) {
    report->seed_faces = seeds;
    report->inner_density = density(out, [&](const Eigen::RowVector3d& c) { return distance_to_nearest(c, centres) <= radius / 2; });
    report->outer_density = density(out, [&](const Eigen::RowVector3d& c) { return distance_to_nearest(c, centres) > radius; });
  }
  return out;
}

mesh::TriMesh decimate(const mesh::TriMesh& m, double ratio, const std::string& file) {
  SurfaceMesh sm = to_surface_mesh(m, file);
  SMS::Count_ratio_stop_predicate<SurfaceMesh> stop(ratio);
  SMS::edge_collapse(sm, stop);
  sm.collect_garbage();
  return oriented(to_trimesh(sm));
}

Grid signed_distance_grid(const mesh::TriMesh& m, double h, const MarchingCubesOptions& o, MarchingCubesReport* report) {
  const Eigen::RowVector3d lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
  Grid g;
  g.h = h;
  // Off round coordinates, so that no grid line runs exactly through a vertex or an edge of the mesh.
  const Eigen::Vector3d shift(0.3183098862, 0.2718281828, 0.1618033989);
  g.origin = lo.transpose() - (2 * Eigen::Vector3d::Ones() + shift) * h;
  g.nx = int(std::ceil((hi(0) - g.origin(0)) / h)) + 3;
  g.ny = int(std::ceil((hi(1) - g.origin(1)) / h)) + 3;
  g.nz = int(std::ceil((hi(2) - g.origin(2)) / h)) + 3;
  if (double(g.nx) * g.ny * g.nz > 2e8) throw UsageError("marching cubes: a grid of more than 2e8 points (spacing too small)");
  g.values.assign(size_t(g.nx) * size_t(g.ny) * size_t(g.nz), 0.0);

  // The winding number along each grid line parallel to x: +1 where the line enters through a triangle facing
  // -x (its outward normal), -1 where it leaves through one facing +x. In the (y, z) projection the normal's x
  // component is the triangle's signed area.
  std::vector<std::vector<std::pair<double, int>>> crossings(size_t(g.ny) * size_t(g.nz));
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::RowVector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    auto cross2 = [](double uy, double uz, double vy, double vz) { return uy * vz - uz * vy; };
    const double s = cross2(b(1) - a(1), b(2) - a(2), c(1) - a(1), c(2) - a(2));
    if (s == 0) continue;  // parallel to x: no line crosses it
    const int j0 = std::max(0, int(std::ceil((std::min({a(1), b(1), c(1)}) - g.origin(1)) / h)));
    const int j1 = std::min(g.ny - 1, int(std::floor((std::max({a(1), b(1), c(1)}) - g.origin(1)) / h)));
    const int k0 = std::max(0, int(std::ceil((std::min({a(2), b(2), c(2)}) - g.origin(2)) / h)));
    const int k1 = std::min(g.nz - 1, int(std::floor((std::max({a(2), b(2), c(2)}) - g.origin(2)) / h)));
    for (int k = k0; k <= k1; ++k)
      for (int j = j0; j <= j1; ++j) {
        const double y = g.origin(1) + h * j, z = g.origin(2) + h * k;
        const double wa = cross2(c(1) - b(1), c(2) - b(2), y - b(1), z - b(2)) / s;
        const double wb = cross2(a(1) - c(1), a(2) - c(2), y - c(1), z - c(2)) / s;
        const double wc = cross2(b(1) - a(1), b(2) - a(2), y - a(1), z - a(2)) / s;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        crossings[size_t(k) * size_t(g.ny) + size_t(j)].push_back({wa * a(0) + wb * b(0) + wc * c(0), s < 0 ? 1 : -1});
      }
  }
  std::vector<char> inside(g.values.size(), 0);
  long unbalanced = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j) {
      auto& line = crossings[size_t(k) * size_t(g.ny) + size_t(j)];
      std::sort(line.begin(), line.end());
      int winding = 0;
      size_t next = 0;
      for (int i = 0; i < g.nx; ++i) {
        const double x = g.origin(0) + h * i;
        while (next < line.size() && line[next].first < x) winding += line[next++].second;
        inside[(size_t(k) * size_t(g.ny) + size_t(j)) * size_t(g.nx) + size_t(i)] = winding > 0;
      }
      while (next < line.size()) winding += line[next++].second;
      unbalanced += winding != 0;
    }

  // Distances where marching cubes reads them: at the ends of grid edges whose ends lie on different sides
  // (every such point is within one spacing of the surface); elsewhere the clamped value.
  std::vector<Triangle> triangles;
  triangles.reserve(size_t(m.num_faces()));
  auto point = [&](int v) { return Point(m.V(v, 0), m.V(v, 1), m.V(v, 2)); };
  for (int f = 0; f < m.num_faces(); ++f) {
    const Triangle t(point(m.F(f, 0)), point(m.F(f, 1)), point(m.F(f, 2)));
    if (!t.is_degenerate()) triangles.push_back(t);
  }
  TriangleTree tree(triangles.cbegin(), triangles.cend());
  // Built before the parallel loop: the queries only read the tree then.
  tree.build();
  tree.accelerate_distance_queries();
  (void)tree.squared_distance(Point(g.origin(0), g.origin(1), g.origin(2)));
  const double clamp = o.truncation * h, step = o.quantum * h;
  auto index = [&](int i, int j, int k) { return (size_t(k) * size_t(g.ny) + size_t(j)) * size_t(g.nx) + size_t(i); };
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const size_t at = index(i, j, k);
        const bool in = inside[at];
        bool near = false;
        const int di[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const auto& d : di) {
          const int a = i + d[0], b = j + d[1], c = k + d[2];
          if (a >= 0 && b >= 0 && c >= 0 && a < g.nx && b < g.ny && c < g.nz && bool(inside[index(a, b, c)]) != in) near = true;
        }
        double value = clamp;
        if (near) {
          const Eigen::Vector3d p = g.point(i, j, k);
          value = std::min(clamp, std::sqrt(tree.squared_distance(Point(p(0), p(1), p(2)))));
          if (step > 0) value = std::round(value / step) * step;
        }
        g.values[at] = in ? -value : value;
      }
  if (report) {
    report->h = h;
    report->nx = g.nx, report->ny = g.ny, report->nz = g.nz;
    report->zero_points = long(std::count(g.values.begin(), g.values.end(), 0.0));
    report->unbalanced_lines = unbalanced;
  }
  return g;
}

mesh::TriMesh marching_cubes(const Grid& g) {
  if (g.nx < 2 || g.ny < 2 || g.nz < 2) throw std::logic_error("marching cubes: a grid needs 2 points along each axis");
  const CaseTable& table = case_table();
  const auto& edges = cube_edges();
  std::vector<int> vertex_of(3 * g.values.size(), -1);  // per grid point and axis: the vertex on that grid edge
  std::vector<Eigen::RowVector3d> vertices;
  std::vector<std::array<int, 3>> faces;
  auto vertex = [&](int i, int j, int k, int e) {
    const CubeEdge& ce = edges[size_t(e)];
    const int a = i + (ce.a & 1), b = j + (ce.a >> 1 & 1), c = k + (ce.a >> 2 & 1);
    int& id = vertex_of[3 * ((size_t(c) * size_t(g.ny) + size_t(b)) * size_t(g.nx) + size_t(a)) + size_t(ce.axis)];
    if (id < 0) {
      const int a1 = a + (ce.axis == 0), b1 = b + (ce.axis == 1), c1 = c + (ce.axis == 2);
      const double v0 = g.at(a, b, c), v1 = g.at(a1, b1, c1);
      const double t = -v0 / (v1 - v0);  // exactly 0 or 1 when an end holds exactly 0
      id = int(vertices.size());
      vertices.push_back(((1 - t) * g.point(a, b, c) + t * g.point(a1, b1, c1)).transpose());
    }
    return id;
  };
  for (int k = 0; k + 1 < g.nz; ++k)
    for (int j = 0; j + 1 < g.ny; ++j)
      for (int i = 0; i + 1 < g.nx; ++i) {
        int mask = 0;
        for (int c = 0; c < 8; ++c)
          if (g.at(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2 & 1)) < 0) mask |= 1 << c;
        for (const auto& tri : table[size_t(mask)])
          faces.push_back({vertex(i, j, k, tri[0]), vertex(i, j, k, tri[1]), vertex(i, j, k, tri[2])});
      }
  mesh::TriMesh out;
  out.V.resize(long(vertices.size()), 3);
  for (size_t v = 0; v < vertices.size(); ++v) out.V.row(long(v)) = vertices[v];
  out.F.resize(long(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) out.F.row(long(f)) << faces[f][0], faces[f][1], faces[f][2];
  return out;
}

mesh::TriMesh marching_cubes_variant(const mesh::TriMesh& input, const MarchingCubesOptions& o, const std::string& file,
                                     MarchingCubesReport* report) {
  const mesh::TriMesh m = oriented(input);
  if (!(o.target_vertices > 0)) throw UsageError("marching cubes: the vertex target must be positive");
  // A surface of area A crosses about 1.5 A / h^2 grid edges (the mean of |nx| + |ny| + |nz| is 1.5).
  double h = std::sqrt(1.5 * mesh::surface_area(m) / o.target_vertices);
  mesh::TriMesh out;
  MarchingCubesReport r;
  for (int pass = 0; pass < 3; ++pass) {
    out = marching_cubes(signed_distance_grid(m, h, o, &r));
    const double error = double(out.num_vertices()) / o.target_vertices;
    if (std::abs(error - 1) < 0.05) break;
    h *= std::sqrt(error);
  }
  if (out.num_faces() == 0) throw InputError(file, "", "marching cubes found no surface (is the mesh closed?)");
  if (report) *report = r;
  return out;
}

PointCloud sample_cloud(const mesh::TriMesh& input, int n, uint64_t seed) {
  const mesh::TriMesh m = oriented(input);
  const Eigen::VectorXd area = mesh::face_areas(m);
  std::vector<double> cumulative(size_t(m.num_faces()));
  std::partial_sum(area.data(), area.data() + area.size(), cumulative.begin());
  mesh::Vertices vertex_normal = mesh::Vertices::Zero(m.num_vertices(), 3);
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::RowVector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const Eigen::RowVector3d w = (b - a).cross(c - a);  // twice the area along the normal: area-weighted
    for (int k = 0; k < 3; ++k) vertex_normal.row(m.F(f, k)) += w;
  }
  vertex_normal.rowwise().normalize();
  std::mt19937_64 rng(seed);
  PointCloud cloud;
  cloud.points.resize(n, 3);
  cloud.normals.resize(n, 3);
  for (int s = 0; s < n; ++s) {
    const double pick = uniform01(rng) * cumulative.back();
    const int f = int(std::min<size_t>(size_t(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin()),
                                       cumulative.size() - 1));
    const double r1 = std::sqrt(uniform01(rng)), r2 = uniform01(rng);
    const double wa = 1 - r1, wb = r1 * (1 - r2), wc = r1 * r2;
    const Eigen::RowVector3d p = wa * m.V.row(m.F(f, 0)) + wb * m.V.row(m.F(f, 1)) + wc * m.V.row(m.F(f, 2));
    const Eigen::RowVector3d nrm = (wa * vertex_normal.row(m.F(f, 0)) + wb * vertex_normal.row(m.F(f, 1)) +
                                    wc * vertex_normal.row(m.F(f, 2))).normalized();
    cloud.points.row(s) = p.cast<float>().cast<double>();
    cloud.normals.row(s) = nrm.cast<float>().cast<double>();
  }
  return cloud;
}

void write_cloud_ply(const std::string& path, const PointCloud& cloud) {
  static_assert(sizeof(float) == 4, "PLY float is 4 bytes");
  const uint32_t probe = 1;
  if (*reinterpret_cast<const unsigned char*>(&probe) != 1) throw std::logic_error("write_cloud_ply: not a little-endian machine");
  io::OutputFile file(path);
  {
    std::ofstream out(file.temp(), std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(path + ": cannot write the file");
    out << "ply\nformat binary_little_endian 1.0\n"
        << "comment area-uniform surface samples with unit outward normals (rfcorr-discretise-dataset)\n"
        << "element vertex " << cloud.points.rows() << "\n"
        << "property float x\nproperty float y\nproperty float z\n"
        << "property float nx\nproperty float ny\nproperty float nz\nend_header\n";
    for (long v = 0; v < cloud.points.rows(); ++v) {
      const float row[6] = {float(cloud.points(v, 0)), float(cloud.points(v, 1)), float(cloud.points(v, 2)),
                            float(cloud.normals(v, 0)), float(cloud.normals(v, 1)), float(cloud.normals(v, 2))};
      out.write(reinterpret_cast<const char*>(row), sizeof row);
    }
    out.flush();
    if (!out) throw IoError(path + ": write error (disk full?)");
  }
  file.complete();
}

Degeneracies count_degeneracies(const mesh::TriMesh& m) {
  Degeneracies d;
  std::vector<int> order(size_t(m.num_vertices()));
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](int a, int b) {
    for (int c = 0; c < 3; ++c)
      if (m.V(a, c) != m.V(b, c)) return m.V(a, c) < m.V(b, c);
    return false;
  };
  std::sort(order.begin(), order.end(), less);
  for (size_t k = 1; k < order.size(); ++k) d.duplicate_vertices += !less(order[k - 1], order[k]);
  if (m.num_faces() == 0) return d;
  const mesh::MeshReport r = mesh::validate_mesh(m);
  d.zero_area_faces = long(r.zero_area_faces.count);
  d.repeated_index_faces = long(r.repeated_index_faces.count);
  d.boundary_edges = long(r.boundary_edges.count);
  d.nonmanifold_edges = long(r.nonmanifold_edges.count);
  d.components = r.num_components;
  return d;
}

}  // namespace rfcorr::experiments::discretise
