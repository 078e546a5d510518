#include "geodesic/surface.hpp"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <Eigen/Geometry>
#include <array>

#include "util/error.hpp"

namespace rfcorr::geodesic {

namespace {

// Records which soup vertex every added point copies, and which polygons were reversed.
struct RepairVisitor : CGAL::Polygon_mesh_processing::Default_orientation_visitor {
  std::vector<int>* duplicate_of = nullptr;  // index: new point - initial count
  int* reversed = nullptr;
  size_t initial_points = 0;
  void duplicated_vertex(std::size_t original, std::size_t copy) {
    // Copies are appended in order, and copies of copies do not occur (CGAL duplicates vertices of the
    // initial soup only); resolve chains anyway so that the map always ends at a soup vertex.
    size_t k = copy - initial_points;
    if (duplicate_of->size() <= k) duplicate_of->resize(k + 1, -1);
    int o = int(original);
    while (size_t(o) >= initial_points) o = (*duplicate_of)[size_t(o) - initial_points];
    (*duplicate_of)[k] = o;
  }
  void polygon_orientation_reversed(std::size_t) { ++*reversed; }
};

}  // namespace

bool is_degenerate_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  double twice_area = (b - a).cross(c - a).norm();
  double longest2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return !(twice_area > 1e-12 * longest2);
}

RepairedSurface repair_surface(const mesh::TriMesh& soup, bool drop_zero_area) {
  const int n = soup.num_vertices();
  RepairedSurface out;
  std::vector<Point3> points;
  points.reserve(size_t(n));
  for (int i = 0; i < n; ++i) points.emplace_back(soup.V(i, 0), soup.V(i, 1), soup.V(i, 2));

  std::vector<std::array<std::size_t, 3>> polygons;
  polygons.reserve(size_t(soup.num_faces()));
  for (int f = 0; f < soup.num_faces(); ++f) {
    int a = soup.F(f, 0), b = soup.F(f, 1), c = soup.F(f, 2);
    for (int v : {a, b, c})
      if (v < 0 || v >= n)
        throw InputError("mesh", "face " + std::to_string(f),
                         "vertex index " + std::to_string(v) + " is outside 0.." + std::to_string(n - 1));
    bool degenerate = a == b || b == c || a == c;
    if (!degenerate && drop_zero_area)
      degenerate = is_degenerate_triangle(soup.V.row(a).transpose(), soup.V.row(b).transpose(),
                                          soup.V.row(c).transpose());
    if (degenerate) {
      ++out.num_dropped_faces;
      continue;
    }
    polygons.push_back({size_t(a), size_t(b), size_t(c)});
    out.face_original.push_back(f);
  }

  std::vector<int> duplicate_of;
  RepairVisitor visitor;
  visitor.duplicate_of = &duplicate_of;
  visitor.reversed = &out.num_reversed_faces;
  visitor.initial_points = points.size();
  namespace PMP = CGAL::Polygon_mesh_processing;
  PMP::orient_polygon_soup(points, polygons, CGAL::parameters::visitor(visitor));
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons))
    throw std::logic_error("repair_surface: the reoriented soup is still not a polygon mesh");
  PMP::polygon_soup_to_polygon_mesh(points, polygons, out.mesh);
  if (out.mesh.number_of_vertices() != points.size() || out.mesh.number_of_faces() != polygons.size())
    throw std::logic_error("repair_surface: the half-edge mesh lost vertices or faces");

  out.oriented.V.resize(Eigen::Index(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i)
    out.oriented.V.row(Eigen::Index(i)) << points[i].x(), points[i].y(), points[i].z();
  out.oriented.F.resize(Eigen::Index(polygons.size()), 3);
  for (size_t f = 0; f < polygons.size(); ++f)
    for (int k = 0; k < 3; ++k) out.oriented.F(Eigen::Index(f), k) = int(polygons[f][size_t(k)]);

  out.original.resize(points.size());
  out.copies.assign(size_t(n), {});
  for (size_t i = 0; i < points.size(); ++i) {
    int o = i < size_t(n) ? int(i) : duplicate_of.at(i - size_t(n));
    out.original[i] = o;
  }
  // Isolated vertices (no kept face) are in the mesh too but have no surface: no copy serves them.
  std::vector<char> used(points.size(), 0);
  for (const auto& p : polygons)
    for (auto v : p) used[v] = 1;
  for (size_t i = 0; i < points.size(); ++i)
    if (used[i]) out.copies[size_t(out.original[i])].push_back(int(i));
  for (const auto& c : out.copies)
    if (c.size() > 1) ++out.num_split_vertices;
  return out;
}

}  // namespace rfcorr::geodesic
