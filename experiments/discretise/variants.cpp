#include "discretise/variants.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_ratio_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numeric>
#include <queue>
#include <random>
#include <stdexcept>

#include "io/output.hpp"
#include "mesh/geometry.hpp"
#include "mesh/orient.hpp"
#include "mesh/topology.hpp"
#include "mesh/validate.hpp"
#include "tools/dataset_tools.hpp"
#include "util/error.hpp"
#include "util/random.hpp"

namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMS = CGAL::Surface_mesh_simplification;

namespace rfcorr::experiments::discretise {
namespace {

// Uniform in [0, 1) from the generator's bits, so that a seed gives the same draws with every standard library.
using util::uniform01;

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

// --- marching cubes: each cube's triangles from its level lines on its faces ----------------------------------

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

// The 6 faces as corners, and for each cube edge the faces it lies on.
struct CubeFaces {
  std::array<std::array<int, 4>, 6> corners;
  std::array<std::array<int, 2>, 12> faces_of_edge;
};

const CubeFaces& cube_faces_and_edges() {
  static const CubeFaces cf = [] {
    CubeFaces c;
    c.corners = cube_faces();
    std::array<int, 12> n{};
    for (int f = 0; f < 6; ++f)
      for (int i = 0; i < 4; ++i) {
        const int e = edge_between(c.corners[size_t(f)][size_t(i)], c.corners[size_t(f)][size_t((i + 1) % 4)]);
        c.faces_of_edge[size_t(e)][size_t(n[size_t(e)]++)] = f;
      }
    return c;
  }();
  return cf;
}

bool share_a_face(int e1, int e2) {
  const auto& fe = cube_faces_and_edges().faces_of_edge;
  for (int f : fe[size_t(e1)])
    if (f == fe[size_t(e2)][0] || f == fe[size_t(e2)][1]) return true;
  return false;
}

// The triangles (triples of cube edges, facing outside) of one cube, from its 8 corner values, inside where
// negative. On each face the level line runs between the face's crossings, leaving the inside on its left seen
// from outside the cube; where two diagonal corners of a face are inside, the bilinear interpolant's saddle
// decides whether they are joined across the face or each cut off (the asymptotic decider), which depends on
// the face's four values alone, so both cubes of a face draw the same line and the surface closes. Each closed
// line becomes a fan, its apex chosen so that no diagonal of the fan joins two vertices of one cube face (the
// neighbouring cube could draw the same diagonal, and the edge would have four faces); a line with no such
// apex (it crosses one face twice) becomes a fan about an added vertex at its centre, inside the cube.
struct CubeSurface {
  /// Triangles facing outside; an index below 12 is the vertex on that cube edge, 12 + c the centre of
  /// centres[c] (the mean of the vertices on those edges).
  std::vector<std::array<int, 3>> triangles;
  std::vector<std::vector<int>> centres;
};

void cube_triangles(const std::array<double, 8>& value, CubeSurface& out) {
  const CubeFaces& cf = cube_faces_and_edges();
  auto inside = [&](int c) { return value[size_t(c)] < 0; };
  std::array<int, 12> next;
  next.fill(-1);
  for (const auto& f : cf.corners) {
    // Diagonal inside corners joined when the saddle value is negative: (a c - b d) / (a + c - b - d) < 0 with
    // a, c the inside values (the denominator is negative), i.e. a c > b d; the products are the same in
    // both cubes of the face.
    bool join = false;
    if (inside(f[0]) == inside(f[2]) && inside(f[1]) == inside(f[3]) && inside(f[0]) != inside(f[1])) {
      const int in = inside(f[0]) ? 0 : 1;
      join = value[size_t(f[size_t(in)])] * value[size_t(f[size_t(in + 2)])] >
             value[size_t(f[size_t(in + 1)])] * value[size_t(f[size_t((in + 3) % 4)])];
    }
    for (int i = 0; i < 4; ++i) {
      const int p = f[size_t(i)], q = f[size_t((i + 1) % 4)];
      if (!(inside(p) && !inside(q))) continue;
      // From where the walk (counter-clockwise from outside) leaves the inside to where it enters it again:
      // backwards cuts off the inside corner, forwards cuts off the outside one (joining the inside).
      for (int step = 1; step < 4; ++step) {
        const int j = join ? (i + step) % 4 : (i + 4 - step) % 4;
        const int r = f[size_t(j)], t = f[size_t((j + 1) % 4)];
        if (!inside(r) && inside(t)) {
          next[size_t(edge_between(p, q))] = edge_between(r, t);
          break;
        }
      }
    }
  }
  std::array<char, 12> used{};
  for (int start = 0; start < 12; ++start) {
    if (next[size_t(start)] < 0 || used[size_t(start)]) continue;
    std::vector<int> loop;
    for (int e = start; !used[size_t(e)]; e = next[size_t(e)]) {
      if (next[size_t(e)] < 0) throw std::logic_error("marching cubes: an open level line in a cube");
      used[size_t(e)] = 1;
      loop.push_back(e);
    }
    const size_t n = loop.size();
    int apex = -1;
    for (size_t a = 0; a < n && apex < 0; ++a) {
      bool clean = true;
      for (size_t k = 2; k + 1 < n && clean; ++k) clean = !share_a_face(loop[a], loop[(a + k) % n]);
      if (clean) apex = int(a);
    }
    // The loop runs counter-clockwise about the inside seen from outside the cube, so its fan faces the
    // inside: reversed, it faces the outside.
    if (apex >= 0) {
      const size_t a = size_t(apex);
      for (size_t k = 1; k + 1 < n; ++k) out.triangles.push_back({loop[a], loop[(a + k + 1) % n], loop[(a + k) % n]});
    } else {
      const int centre = 12 + int(out.centres.size());
      out.centres.push_back(loop);
      for (size_t k = 0; k < n; ++k) out.triangles.push_back({centre, loop[(k + 1) % n], loop[k]});
    }
  }
}

using Triangle = Kernel::Triangle_3;
using TriangleTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>>>;

// The mesh's triangles of non-zero area, for an AABB tree.
std::vector<Triangle> triangles_of(const mesh::TriMesh& m) {
  std::vector<Triangle> triangles;
  triangles.reserve(size_t(m.num_faces()));
  auto point = [&](int v) { return Point(m.V(v, 0), m.V(v, 1), m.V(v, 2)); };
  for (int f = 0; f < m.num_faces(); ++f) {
    const Triangle t(point(m.F(f, 0)), point(m.F(f, 1)), point(m.F(f, 2)));
    if (!t.is_degenerate()) triangles.push_back(t);
  }
  return triangles;
}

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
  auto percent = [&](const std::string& prefix) -> double {
    const std::string digits = name.substr(prefix.size());
    if (digits.size() != 2 || !std::all_of(digits.begin(), digits.end(), ::isdigit) || digits == "00")
      throw UsageError("variant '" + name + "': " + prefix + " takes the area in percent, two digits, e.g. " + prefix +
                       (prefix == "cut" ? "60" : "20"));
    return std::stoi(digits) / 100.0;
  };
  if (name.rfind("cut", 0) == 0) return {name, Variant::Kind::kCut, percent("cut")};
  if (name.rfind("holes", 0) == 0) return {name, Variant::Kind::kHoles, percent("holes")};
  if (name.rfind("decim", 0) == 0) {
    const double r = tenths("decim");
    if (r >= 1) throw UsageError("variant '" + name + "': a decimation keeps less than 10 tenths of the vertices");
    return {name, Variant::Kind::kDecimate, r};
  }
  throw UsageError("unknown variant '" + name + "' (isoNN, uneven, decimNN, mc, cloud, cutNN, holesNN)");
}

mesh::TriMesh isotropic(const mesh::TriMesh& m, double ratio, unsigned iterations, const std::string& file) {
  const SurfaceMesh input = to_surface_mesh(m, file);
  const double wanted = ratio * double(m.num_vertices());
  // The count is a step function of the length (edges split above 4/3 of it, collapsed below 4/5): a corrected
  // length until within 3%, bisected (geometrically) once the wanted count is bracketed; the nearest pass kept.
  double edge = mean_edge_length(input) / std::sqrt(ratio), too_short = 0, too_long = 0;
  mesh::TriMesh best;
  for (int pass = 0; pass < 6; ++pass) {
    mesh::TriMesh out = remesh_once(input, edge, iterations);
    const double error = double(out.num_vertices()) / wanted;
    if (best.num_vertices() == 0 || std::abs(error - 1) < std::abs(best.num_vertices() / wanted - 1)) best = std::move(out);
    if (std::abs(error - 1) < 0.03) break;
    (error > 1 ? too_short : too_long) = edge;
    edge = too_short > 0 && too_long > 0 ? std::sqrt(too_short * too_long) : edge * std::sqrt(error);
  }
  return oriented(std::move(best));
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
  // about factor each in density rather than one jump of factor^2. Both project onto the input's surface
  // (the second would otherwise project onto the first's).
  const std::vector<Triangle> triangles = triangles_of(m);
  TriangleTree surface(triangles.cbegin(), triangles.cend());
  surface.accelerate_distance_queries();
  auto onto_input = [&](SurfaceMesh::Vertex_index v) { return surface.closest_point(sm.point(v)); };
  for (const auto& [r, length] : {std::pair{radius, edge / std::sqrt(o.factor)}, std::pair{radius / 2, edge / o.factor}}) {
    PMP::isotropic_remeshing(near(r), length, sm,
                             CGAL::parameters::number_of_iterations(o.iterations).projection_functor(onto_input));
    sm.collect_garbage();
  }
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
  const std::vector<Triangle> triangles = triangles_of(m);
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
  std::array<double, 8> value;
  CubeSurface surface;
  std::vector<int> ids;
  for (int k = 0; k + 1 < g.nz; ++k)
    for (int j = 0; j + 1 < g.ny; ++j)
      for (int i = 0; i + 1 < g.nx; ++i) {
        int in = 0;
        for (int c = 0; c < 8; ++c) {
          value[size_t(c)] = g.at(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2 & 1));
          in += value[size_t(c)] < 0;
        }
        if (in == 0 || in == 8) continue;
        surface.triangles.clear();
        surface.centres.clear();
        cube_triangles(value, surface);
        ids.assign(12 + surface.centres.size(), -1);
        for (const auto& tri : surface.triangles)
          for (int v : tri)
            if (v < 12 && ids[size_t(v)] < 0) ids[size_t(v)] = vertex(i, j, k, v);
        for (size_t c = 0; c < surface.centres.size(); ++c) {
          Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
          for (int e : surface.centres[c]) centre += vertices[size_t(ids[size_t(e)])];
          ids[12 + c] = int(vertices.size());
          vertices.push_back(centre / double(surface.centres[c].size()));
        }
        for (const auto& tri : surface.triangles) faces.push_back({ids[size_t(tri[0])], ids[size_t(tri[1])], ids[size_t(tri[2])]});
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

Part keep_largest_part(const mesh::TriMesh& m, const std::vector<char>& keep) {
  const Eigen::VectorXd area = mesh::face_areas(m);
  const double total = area.sum();
  mesh::TriMesh kept;
  kept.V = m.V;
  std::vector<int> faces;
  for (int f = 0; f < m.num_faces(); ++f)
    if (keep[size_t(f)]) faces.push_back(f);
  kept.F.resize(Eigen::Index(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i) kept.F.row(Eigen::Index(i)) = m.F.row(faces[i]);
  Eigen::VectorXi component;
  const int count = mesh::connected_components(kept, component);
  std::vector<double> component_area(size_t(std::max(count, 1)), 0.0);
  for (size_t i = 0; i < faces.size(); ++i) component_area[size_t(component(kept.F(Eigen::Index(i), 0)))] += area(faces[i]);
  const int largest = int(std::max_element(component_area.begin(), component_area.end()) - component_area.begin());
  Part part;
  part.new_index.assign(size_t(m.num_vertices()), -1);
  std::vector<int> old_of_new;
  std::vector<Eigen::RowVector3i> rows;
  double kept_area = 0;
  for (size_t i = 0; i < faces.size(); ++i) {
    const Eigen::RowVector3i f = kept.F.row(Eigen::Index(i));
    if (count == 0 || component(f(0)) != largest) continue;
    Eigen::RowVector3i g;
    for (int c = 0; c < 3; ++c) {
      int& n = part.new_index[size_t(f(c))];
      if (n < 0) {
        n = int(old_of_new.size());
        old_of_new.push_back(f(c));
      }
      g(c) = n;
    }
    rows.push_back(g);
    kept_area += area(faces[i]);
  }
  part.mesh.V.resize(Eigen::Index(old_of_new.size()), 3);
  for (size_t v = 0; v < old_of_new.size(); ++v) part.mesh.V.row(Eigen::Index(v)) = m.V.row(old_of_new[v]);
  part.mesh.F.resize(Eigen::Index(rows.size()), 3);
  for (size_t f = 0; f < rows.size(); ++f) part.mesh.F.row(Eigen::Index(f)) = rows[f];
  part.kept_area = total > 0 ? kept_area / total : 0;
  return part;
}

Part plane_cut(const mesh::TriMesh& m, double keep, uint64_t seed, const std::string& file) {
  if (!(keep > 0 && keep < 1)) throw UsageError("a cut keeps a fraction of the area in (0, 1)");
  const Eigen::VectorXd area = mesh::face_areas(m);
  const double total = area.sum();
  std::mt19937_64 rng(seed);
  Part best;
  bool have = false;
  for (int attempt = 0; attempt < 21; ++attempt) {
    // A uniform direction: normalised Gaussian coordinates (Box-Muller on the generator's own bits).
    Eigen::Vector3d n;
    for (int c = 0; c < 3; ++c) {
      const double u1 = std::max(uniform01(rng), 1e-300), u2 = uniform01(rng);
      n(c) = std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
    }
    if (!(n.norm() > 1e-12)) continue;
    n.normalize();
    // Faces sorted by their centroid's height along n; keep the top `keep` of the area.
    std::vector<std::pair<double, int>> height(size_t(m.num_faces()));
    for (int f = 0; f < m.num_faces(); ++f) height[size_t(f)] = {centroid(m, f).dot(n.transpose()), f};
    std::sort(height.begin(), height.end(), std::greater<>());
    std::vector<char> flag(size_t(m.num_faces()), 0);
    double sum = 0;
    for (const auto& [h, f] : height) {
      if (sum >= keep * total) break;
      flag[size_t(f)] = 1;
      sum += area(f);
    }
    Part part = keep_largest_part(m, flag);
    if (!have || std::abs(part.kept_area - keep) < std::abs(best.kept_area - keep)) best = std::move(part), have = true;
    if (best.kept_area >= 0.9 * keep) break;
  }
  if (!have || best.mesh.num_faces() < 4) throw NumericalError(file + ": no plane cut keeps a part of the shape");
  return best;
}

Part geodesic_holes(const mesh::TriMesh& m, double remove, int holes, uint64_t seed, const std::string& file) {
  if (!(remove > 0 && remove < 1)) throw UsageError("holes remove a fraction of the area in (0, 1)");
  if (holes < 1) throw UsageError("at least one hole");
  const Eigen::VectorXd area = mesh::face_areas(m);
  const double total = area.sum();
  const int n = m.num_vertices();
  std::vector<std::vector<std::pair<int, double>>> adj(static_cast<size_t>(n));
  for (int f = 0; f < m.num_faces(); ++f)
    for (int e = 0; e < 3; ++e) {
      const int i = m.F(f, e), j = m.F(f, (e + 1) % 3);
      const double w = (m.V.row(i) - m.V.row(j)).norm();
      adj[size_t(i)].emplace_back(j, w);
      adj[size_t(j)].emplace_back(i, w);
    }
  auto distances_from = [&](int source) {
    std::vector<double> d(size_t(n), INFINITY);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    d[size_t(source)] = 0;
    queue.push({0, source});
    while (!queue.empty()) {
      const auto [dist, v] = queue.top();
      queue.pop();
      if (dist > d[size_t(v)]) continue;
      for (const auto& [w, length] : adj[size_t(v)])
        if (dist + length < d[size_t(w)]) d[size_t(w)] = dist + length, queue.push({dist + length, w});
    }
    return d;
  };
  // Centres drawn by area (a face by its area, its first vertex), each at least a disc's diameter from the
  // others where 50 draws allow it; the radius of a disc of the area wanted on a flat surface sets "far".
  const double radius_guess = std::sqrt(remove * total / holes / M_PI);
  std::mt19937_64 rng(seed);
  std::vector<double> cumulative(size_t(m.num_faces()));
  std::partial_sum(area.data(), area.data() + area.size(), cumulative.begin());
  std::vector<std::vector<double>> from;
  for (int h = 0; h < holes; ++h) {
    int centre = -1;
    for (int draw = 0; draw < 50; ++draw) {
      const double u = uniform01(rng) * total;
      const int f = int(std::lower_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
      const int v = m.F(std::min(f, m.num_faces() - 1), 0);
      bool far = true;
      for (const auto& d : from) far = far && d[size_t(v)] > 2 * radius_guess;
      centre = v;
      if (far) break;
    }
    from.push_back(distances_from(centre));
  }
  std::vector<double> nearest(size_t(n), INFINITY);
  for (const auto& d : from)
    for (int v = 0; v < n; ++v) nearest[size_t(v)] = std::min(nearest[size_t(v)], d[size_t(v)]);
  auto removed_faces = [&](double r) {
    std::vector<char> keep(size_t(m.num_faces()), 1);
    for (int f = 0; f < m.num_faces(); ++f)
      keep[size_t(f)] = !(nearest[size_t(m.F(f, 0))] < r && nearest[size_t(m.F(f, 1))] < r && nearest[size_t(m.F(f, 2))] < r);
    return keep;
  };
  auto removed_area = [&](double r) {
    const auto keep = removed_faces(r);
    double a = 0;
    for (int f = 0; f < m.num_faces(); ++f) a += keep[size_t(f)] ? 0 : area(f);
    return a / total;
  };
  double lo = 0, hi = radius_guess;
  for (int k = 0; k < 60 && removed_area(hi) < remove; ++k) hi *= 1.5;
  for (int k = 0; k < 50; ++k) {
    const double mid = 0.5 * (lo + hi);
    (removed_area(mid) < remove ? lo : hi) = mid;
  }
  Part part = keep_largest_part(m, removed_faces(hi));
  if (part.mesh.num_faces() < 4) throw NumericalError(file + ": the holes left nothing of the shape");
  return part;
}

}  // namespace rfcorr::experiments::discretise
