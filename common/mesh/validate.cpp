#include "mesh/validate.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "mesh/topology.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

namespace rfcorr::mesh {
namespace {

enum FaceStatus : char { kValid, kOutOfRange, kRepeated };

void note(ElementList& list, int index, int max_listed) {
  ++list.count;
  if (int(list.first.size()) < max_listed) list.first.push_back(index);
}

void note(EdgeList& list, std::uint64_t key, int max_listed) {
  ++list.count;
  if (int(list.first.size()) < max_listed) list.first.emplace_back(int(key >> 32), int(key & 0xffffffffu));
}

/// A directed edge a->b of a face, keyed by its undirected vertex pair.
struct HalfEdge {
  std::uint64_t key;  ///< (min(a,b) << 32) | max(a,b)
  bool forward;       ///< a < b
  bool operator<(const HalfEdge& o) const { return key < o.key || (key == o.key && forward < o.forward); }
};

void check_edges(const TriMesh& mesh, const std::vector<char>& status, MeshReport& r, int max_listed) {
  std::vector<HalfEdge> half;
  half.reserve(3 * size_t(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (status[f] != kValid) continue;
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t a = std::uint32_t(mesh.F(f, c)), b = std::uint32_t(mesh.F(f, (c + 1) % 3));
      half.push_back({(std::uint64_t(std::min(a, b)) << 32) | std::max(a, b), a < b});
    }
  }
  std::sort(half.begin(), half.end());
  for (size_t i = 0; i < half.size();) {
    size_t j = i;
    while (j < half.size() && half[j].key == half[i].key) ++j;
    const size_t faces = j - i;
    if (faces == 1) {
      note(r.boundary_edges, half[i].key, max_listed);
    } else if (faces > 2) {
      note(r.nonmanifold_edges, half[i].key, max_listed);
    } else if (half[i].forward == half[i + 1].forward) {
      note(r.inconsistent_edges, half[i].key, max_listed);
    }
    i = j;
  }
}

/// Counts the fans of faces around each vertex: corners (f, c) at vertex v are joined when their faces share
/// an edge v-x. A vertex with more than one fan is a bowtie.
void check_fans(const TriMesh& mesh, const std::vector<char>& status, MeshReport& r, int max_listed) {
  const int m = mesh.num_faces();
  std::vector<int> parent(3 * size_t(m));
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = int(i);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  struct Wedge {
    int v, x, corner;
    bool operator<(const Wedge& o) const { return v < o.v || (v == o.v && (x < o.x || (x == o.x && corner < o.corner))); }
  };
  std::vector<Wedge> wedges;
  wedges.reserve(6 * size_t(m));
  for (int f = 0; f < m; ++f) {
    if (status[f] != kValid) continue;
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.F(f, c);
      wedges.push_back({v, mesh.F(f, (c + 1) % 3), 3 * f + c});
      wedges.push_back({v, mesh.F(f, (c + 2) % 3), 3 * f + c});
    }
  }
  std::sort(wedges.begin(), wedges.end());
  for (size_t i = 1; i < wedges.size(); ++i)
    if (wedges[i].v == wedges[i - 1].v && wedges[i].x == wedges[i - 1].x)
      parent[find(wedges[i].corner)] = find(wedges[i - 1].corner);
  for (size_t i = 0; i < wedges.size();) {
    size_t j = i;
    int root = find(wedges[i].corner);
    bool several = false;
    while (j < wedges.size() && wedges[j].v == wedges[i].v) {
      several = several || find(wedges[j].corner) != root;
      ++j;
    }
    if (several) note(r.nonmanifold_vertices, wedges[i].v, max_listed);
    i = j;
  }
}

void check_duplicates(const TriMesh& mesh, const std::vector<char>& status, MeshReport& r, int max_listed) {
  std::vector<std::pair<std::array<int, 3>, int>> sorted;  // (sorted corners, face)
  sorted.reserve(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (status[f] == kOutOfRange) continue;
    std::array<int, 3> t = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    std::sort(t.begin(), t.end());
    sorted.push_back({t, f});
  }
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> duplicates;
  for (size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i].first == sorted[i - 1].first) duplicates.push_back(sorted[i].second);
  std::sort(duplicates.begin(), duplicates.end());
  for (int f : duplicates) note(r.duplicate_faces, f, max_listed);
}

std::string list_text(const ElementList& l) {
  std::string s = " (first:";
  for (size_t i = 0; i < l.first.size(); ++i) s += (i ? ", " : " ") + std::to_string(l.first[i]);
  return s + (l.count > (long long)l.first.size() ? ", ...)" : ")");
}

std::string list_text(const EdgeList& l) {
  std::string s = " (first:";
  for (size_t i = 0; i < l.first.size(); ++i)
    s += (i ? ", " : " ") + std::to_string(l.first[i].first) + "-" + std::to_string(l.first[i].second);
  return s + (l.count > (long long)l.first.size() ? ", ...)" : ")");
}

struct Finding {
  bool error;
  std::string text;
};

std::vector<Finding> findings(const MeshReport& r) {
  std::vector<Finding> out;
  auto count = [](long long n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
  };
  if (r.nonfinite_vertices.count)
    out.push_back({true, count(r.nonfinite_vertices.count, "vertex", "vertices") +
                             " with a non-finite coordinate" + list_text(r.nonfinite_vertices)});
  if (r.invalid_faces.count)
    out.push_back({true, count(r.invalid_faces.count, "face", "faces") + " with a vertex index outside 0.." +
                             std::to_string(r.num_vertices - 1) + list_text(r.invalid_faces)});
  if (r.overflow_faces.count)
    out.push_back({true, count(r.overflow_faces.count, "face", "faces") +
                             " whose area overflows double precision (coordinates too large; rescale the mesh)" +
                             list_text(r.overflow_faces)});
  if (r.num_faces == 0)
    out.push_back({true, r.num_vertices > 0 ? "no faces (a point cloud: rfcorr-spectrum accepts it, and the stages "
                                              "after it read the points' local triangles from its spectrum "
                                              "artifact: give them that)"
                                            : "no faces"});
  if (r.repeated_index_faces.count)
    out.push_back({false, count(r.repeated_index_faces.count, "face", "faces") +
                              " naming a vertex twice (degenerate)" + list_text(r.repeated_index_faces)});
  if (r.zero_area_faces.count)
    out.push_back({false, count(r.zero_area_faces.count, "face", "faces") + " of zero area (degenerate)" +
                              list_text(r.zero_area_faces)});
  if (r.duplicate_faces.count)
    out.push_back({false, count(r.duplicate_faces.count, "face", "faces") +
                              " repeating the vertices of an earlier face" + list_text(r.duplicate_faces)});
  if (r.unreferenced_vertices.count)
    out.push_back({false, count(r.unreferenced_vertices.count, "vertex", "vertices") + " used by no face" +
                              list_text(r.unreferenced_vertices)});
  if (r.nonmanifold_edges.count)
    out.push_back({false, count(r.nonmanifold_edges.count, "edge", "edges") +
                              " shared by more than two faces (non-manifold)" + list_text(r.nonmanifold_edges)});
  if (r.nonmanifold_vertices.count)
    out.push_back({false, count(r.nonmanifold_vertices.count, "vertex", "vertices") +
                              " where fans of faces sharing no edge meet (bowtie, non-manifold)" +
                              list_text(r.nonmanifold_vertices)});
  if (r.boundary_edges.count)
    out.push_back({false, count(r.boundary_edges.count, "boundary edge", "boundary edges") +
                              list_text(r.boundary_edges)});
  if (r.inconsistent_edges.count)
    out.push_back({false, count(r.inconsistent_edges.count, "edge", "edges") +
                              " traversed twice in the same direction (the two faces' orientations disagree)" +
                              list_text(r.inconsistent_edges)});
  if (r.num_components > 1)
    out.push_back({false, std::to_string(r.num_components) + " connected components"});
  return out;
}

}  // namespace

MeshReport validate_mesh(const TriMesh& mesh, const ValidateOptions& options) {
  const int max_listed = options.max_listed;
  MeshReport r;
  r.num_vertices = mesh.num_vertices();
  r.num_faces = mesh.num_faces();
  const int n = r.num_vertices;

  std::vector<char> finite(n);
  for (int v = 0; v < n; ++v) {
    finite[v] = mesh.V.row(v).allFinite();
    if (!finite[v]) note(r.nonfinite_vertices, v, max_listed);
  }

  std::vector<char> status(r.num_faces, kValid);
  for (int f = 0; f < r.num_faces; ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    if (std::min({a, b, c}) < 0 || std::max({a, b, c}) >= n) {
      status[f] = kOutOfRange;
      note(r.invalid_faces, f, max_listed);
    } else if (a == b || b == c || a == c) {
      status[f] = kRepeated;
      note(r.repeated_index_faces, f, max_listed);
    }
  }

  // Zero area is judged against the mean so that the test does not depend on the mesh's units.
  std::vector<double> area(r.num_faces, 0.0);
  double total = 0;
  long long measured = 0;
  for (int f = 0; f < r.num_faces; ++f) {
    if (status[f] != kValid || !finite[mesh.F(f, 0)] || !finite[mesh.F(f, 1)] || !finite[mesh.F(f, 2)]) continue;
    const Eigen::RowVector3d a = mesh.V.row(mesh.F(f, 0));
    area[f] = 0.5 * (mesh.V.row(mesh.F(f, 1)) - a).cross(mesh.V.row(mesh.F(f, 2)) - a).norm();
    if (!std::isfinite(area[f])) {
      note(r.overflow_faces, f, max_listed);
      area[f] = 0;
      continue;
    }
    total += area[f];
    ++measured;
  }
  const double threshold = measured ? options.zero_area_relative * total / double(measured) : 0.0;
  for (int f = 0; f < r.num_faces; ++f) {
    if (status[f] != kValid || !finite[mesh.F(f, 0)] || !finite[mesh.F(f, 1)] || !finite[mesh.F(f, 2)]) continue;
    if (area[f] <= threshold && r.overflow_faces.count == 0) note(r.zero_area_faces, f, max_listed);
  }

  std::vector<char> used(n, 0);
  TriMesh in_range;  // the faces the topology checks may look at
  in_range.F.resize(r.num_faces - r.invalid_faces.count, 3);
  for (int f = 0, k = 0; f < r.num_faces; ++f) {
    if (status[f] == kOutOfRange) continue;
    in_range.F.row(k++) = mesh.F.row(f);
    for (int c = 0; c < 3; ++c) used[mesh.F(f, c)] = 1;
  }
  for (int v = 0; v < n; ++v)
    if (!used[v]) note(r.unreferenced_vertices, v, max_listed);

  check_duplicates(mesh, status, r, max_listed);
  check_edges(mesh, status, r, max_listed);
  check_fans(mesh, status, r, max_listed);

  in_range.V.resize(n, 3);  // connected_components only needs the vertex count
  Eigen::VectorXi component;
  r.num_components = connected_components(in_range, component);
  return r;
}

bool is_usable(const MeshReport& report) {
  return report.nonfinite_vertices.count == 0 && report.invalid_faces.count == 0 && report.overflow_faces.count == 0 &&
         report.num_faces > 0;
}

std::vector<std::string> describe(const MeshReport& report) {
  std::vector<std::string> lines;
  for (const Finding& f : findings(report)) lines.push_back((f.error ? "error: " : "warning: ") + f.text);
  return lines;
}

MeshReport check_mesh(const TriMesh& mesh, const std::string& name, const ValidateOptions& options) {
  MeshReport report = validate_mesh(mesh, options);
  std::string errors;
  for (const Finding& f : findings(report)) {
    if (f.error) {
      errors += (errors.empty() ? "" : "; ") + f.text;
    } else {
      log::warn(name + ": " + f.text);
    }
  }
  if (!errors.empty()) throw InputError(name, "", "unusable mesh: " + errors);
  return report;
}

}  // namespace rfcorr::mesh
