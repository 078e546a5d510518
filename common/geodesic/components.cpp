#include "geodesic/components.hpp"

#include <numeric>

namespace rfcorr::geodesic {

std::vector<int> vertex_components(const mesh::TriMesh& mesh, int* count) {
  const int n = mesh.num_vertices();
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[size_t(v)] != v) {
      parent[size_t(v)] = parent[size_t(parent[size_t(v)])];
      v = parent[size_t(v)];
    }
    return v;
  };
  auto unite = [&](int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[size_t(std::max(a, b))] = std::min(a, b);
  };
  for (int f = 0; f < mesh.num_faces(); ++f) {
    unite(mesh.F(f, 0), mesh.F(f, 1));
    unite(mesh.F(f, 0), mesh.F(f, 2));
  }
  std::vector<int> label(size_t(n), -1), root_label(size_t(n), -1);
  int next = 0;
  for (int v = 0; v < n; ++v) {
    int r = find(v);
    if (root_label[size_t(r)] < 0) root_label[size_t(r)] = next++;
    label[size_t(v)] = root_label[size_t(r)];
  }
  if (count) *count = next;
  return label;
}

}  // namespace rfcorr::geodesic
