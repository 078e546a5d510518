#include "mesh/topology.hpp"

#include <numeric>

namespace rfcorr::mesh {
namespace {

int find_root(std::vector<int>& parent, int v) {
  while (parent[v] != v) {
    parent[v] = parent[parent[v]];  // path halving keeps the trees shallow
    v = parent[v];
  }
  return v;
}

void unite(std::vector<int>& parent, int a, int b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a == b) return;
  if (a < b) std::swap(a, b);
  parent[a] = b;  // the smaller index stays root: deterministic, whatever the face order
}

}  // namespace

int connected_components(const TriMesh& mesh, Eigen::VectorXi& component) {
  const int n = mesh.num_vertices();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> used(n, 0);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int c = 0; c < 3; ++c) used[mesh.F(f, c)] = 1;
    unite(parent, mesh.F(f, 0), mesh.F(f, 1));
    unite(parent, mesh.F(f, 0), mesh.F(f, 2));
  }
  component.setConstant(n, -1);
  int count = 0;
  std::vector<int> id_of_root(n, -1);
  for (int v = 0; v < n; ++v) {
    if (!used[v]) continue;
    const int r = find_root(parent, v);
    if (id_of_root[r] < 0) id_of_root[r] = count++;
    component(v) = id_of_root[r];
  }
  return count;
}

VertexFaceAdjacency vertex_face_adjacency(const TriMesh& mesh) {
  const int n = mesh.num_vertices();
  VertexFaceAdjacency adj;
  adj.offsets.assign(n + 1, 0);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) ++adj.offsets[mesh.F(f, c) + 1];
  std::partial_sum(adj.offsets.begin(), adj.offsets.end(), adj.offsets.begin());
  adj.faces.resize(adj.offsets[n]);
  std::vector<int> fill(adj.offsets.begin(), adj.offsets.end() - 1);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) adj.faces[fill[mesh.F(f, c)]++] = f;
  return adj;
}

}  // namespace rfcorr::mesh
