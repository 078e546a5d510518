#include "tools/dataset_tools.hpp"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "mesh/orient.hpp"
#include "pipeline/makefile.hpp"
#include "util/error.hpp"

namespace PMP = CGAL::Polygon_mesh_processing;
namespace fs = std::filesystem;

namespace rfcorr::experiments {

uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

double parse_double(const std::string& flag, const std::string& text) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw UsageError(flag + ": '" + text + "' is not a number");
}

uint64_t parse_unsigned(const std::string& flag, const std::string& text) {
  try {
    size_t used = 0;
    if (!text.empty() && text[0] != '-') {
      const uint64_t v = std::stoull(text, &used);
      if (used == text.size()) return v;
    }
  } catch (const std::exception&) {
  }
  throw UsageError(flag + ": '" + text + "' is not a number");
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    if (end > start) items.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return items;
}

SurfaceMesh to_surface_mesh(mesh::TriMesh m, const std::string& file) {
  mesh::orient_faces(m);
  std::vector<Point> points(size_t(m.num_vertices()));
  for (int v = 0; v < m.num_vertices(); ++v) points[size_t(v)] = Point(m.V(v, 0), m.V(v, 1), m.V(v, 2));
  std::vector<std::array<size_t, 3>> faces;
  faces.reserve(size_t(m.num_faces()));
  for (int f = 0; f < m.num_faces(); ++f) {
    const size_t a = size_t(m.F(f, 0)), b = size_t(m.F(f, 1)), c = size_t(m.F(f, 2));
    if (a == b || b == c || a == c) continue;  // a face with a repeated vertex has no surface to remesh
    faces.push_back({a, b, c});
  }
  if (!PMP::is_polygon_soup_a_polygon_mesh(faces)) {
    PMP::orient_polygon_soup(points, faces);
    if (!PMP::is_polygon_soup_a_polygon_mesh(faces))
      throw InputError(file, "", "CGAL could not make its triangles a polygon mesh (non-manifold beyond repair)");
  }
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, faces, sm);
  return sm;
}

mesh::TriMesh to_trimesh(const SurfaceMesh& sm) {
  mesh::TriMesh m;
  std::map<SurfaceMesh::Vertex_index, int> index;
  m.V.resize(long(sm.number_of_vertices()), 3);
  int n = 0;
  for (auto v : sm.vertices()) {
    const Point& p = sm.point(v);
    m.V.row(n) << p.x(), p.y(), p.z();
    index[v] = n++;
  }
  m.F.resize(long(sm.number_of_faces()), 3);
  int f = 0;
  for (auto face : sm.faces()) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(face), sm)) {
      if (k == 3) throw std::logic_error("a face with more than 3 vertices");
      m.F(f, k++) = index.at(v);
    }
    if (k != 3) throw std::logic_error("a face with fewer than 3 vertices");
    ++f;
  }
  return m;
}

double mean_edge_length(const SurfaceMesh& sm) {
  double sum = 0;
  long count = 0;
  for (auto e : sm.edges()) {
    sum += std::sqrt(CGAL::squared_distance(sm.point(sm.source(sm.halfedge(e))), sm.point(sm.target(sm.halfedge(e)))));
    ++count;
  }
  return sum / double(std::max(1L, count));
}

void write_indices(const std::string& path, const std::vector<int>& idx, bool declare_absent) {
  std::string text = declare_absent ? "# absent = 0\n" : "";
  for (int i : idx) text += std::to_string(i + 1) + '\n';
  pipeline::write_if_changed(path, text);
}

bool write_if_changed(const std::string& path, const std::function<void(const std::string&)>& write) {
  const std::string candidate = path + ".candidate";
  write(candidate);
  auto bytes = [](const std::string& file, std::string& content) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return false;
    std::ostringstream s;
    s << in.rdbuf();
    content = s.str();
    return true;
  };
  std::string now, before;
  std::error_code ec;
  if (bytes(candidate, now) && bytes(path, before) && now == before) {
    fs::remove(candidate, ec);
    return false;
  }
  fs::rename(candidate, path, ec);
  if (ec) throw IoError(path + ": cannot move " + candidate + " into place: " + ec.message());
  return true;
}

}  // namespace rfcorr::experiments
