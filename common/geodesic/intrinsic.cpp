#include "geodesic/intrinsic.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "geodesic/surface.hpp"
#include "util/error.hpp"

namespace rfcorr::geodesic {

IntrinsicTriangulation intrinsic_from_mesh(const mesh::TriMesh& oriented) {
  IntrinsicTriangulation t;
  t.num_vertices = oriented.num_vertices();
  const int F = oriented.num_faces();
  t.tail.resize(size_t(3 * F));
  t.twin.assign(size_t(3 * F), -1);
  t.length.resize(size_t(3 * F));
  std::unordered_map<long long, int> directed;
  directed.reserve(size_t(3 * F));
  auto key = [&](int a, int b) { return (long long)a * t.num_vertices + b; };
  for (int f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) {
      int s = 3 * f + k, a = oriented.F(f, k), b = oriented.F(f, (k + 1) % 3);
      t.tail[size_t(s)] = a;
      t.length[size_t(s)] = (oriented.V.row(a) - oriented.V.row(b)).norm();
      if (!directed.emplace(key(a, b), s).second)
        throw std::logic_error("intrinsic_from_mesh: directed edge " + std::to_string(a) + "-" + std::to_string(b) +
                               " occurs twice (the mesh is not oriented or not manifold)");
    }
  for (const auto& [k, s] : directed) {
    int a = int(k / t.num_vertices), b = int(k % t.num_vertices);
    auto it = directed.find(key(b, a));
    if (it != directed.end()) t.twin[size_t(s)] = it->second;
  }
  return t;
}

IntrinsicTriangulation intrinsic_from_soup(const mesh::TriMesh& soup, SoupOrientation* report,
                                           std::vector<int>* kept_faces) {
  SoupOrientation r;
  const int n = soup.num_vertices();
  std::vector<Eigen::Vector3i> faces;
  std::vector<int> origin;
  for (int f = 0; f < soup.num_faces(); ++f) {
    Eigen::Vector3i c = soup.F.row(f).transpose();
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2] ||
        is_degenerate_triangle(soup.V.row(c[0]).transpose(), soup.V.row(c[1]).transpose(), soup.V.row(c[2]).transpose())) {
      ++r.dropped_faces;
      continue;
    }
    faces.push_back(c);
    origin.push_back(f);
  }
  const int F = int(faces.size());
  // Slots grouped by undirected edge.
  struct Use { long long key; int slot; };
  std::vector<Use> uses;
  uses.reserve(size_t(3 * F));
  for (int f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) {
      int a = faces[size_t(f)][k], b = faces[size_t(f)][(k + 1) % 3];
      uses.push_back({(long long)std::min(a, b) * n + std::max(a, b), 3 * f + k});
    }
  std::sort(uses.begin(), uses.end(), [](const Use& x, const Use& y) { return x.key < y.key || (x.key == y.key && x.slot < y.slot); });
  std::vector<int> partner(size_t(3 * F), -1);  // the other slot of a two-face edge
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    if (j - i == 2) {
      partner[size_t(uses[i].slot)] = uses[i + 1].slot;
      partner[size_t(uses[i + 1].slot)] = uses[i].slot;
    } else if (j - i > 2) {
      r.cut_edges += 1;
    }
    i = j;
  }
  // Breadth-first orientation: a face takes the orientation that makes its edge with an oriented neighbour
  // run the other way; an edge that still disagrees afterwards is cut.
  auto tail_of = [&](int slot, const std::vector<signed char>& flip) {
    const int f = slot / 3, k = slot % 3;
    return flip[size_t(f)] ? faces[size_t(f)][(k + 1) % 3] : faces[size_t(f)][k];
  };
  std::vector<signed char> flip(size_t(F), -1);
  std::vector<int> queue;
  for (int seed = 0; seed < F; ++seed) {
    if (flip[size_t(seed)] >= 0) continue;
    flip[size_t(seed)] = 0;
    queue.assign(1, seed);
    for (size_t head = 0; head < queue.size(); ++head) {
      const int f = queue[head];
      for (int k = 0; k < 3; ++k) {
        const int o = partner[size_t(3 * f + k)];
        if (o < 0) continue;
        const int g = o / 3;
        if (flip[size_t(g)] >= 0) continue;
        // Consistent when the two slots start at different vertices (they run opposite ways).
        flip[size_t(g)] = 0;
        if (tail_of(o, flip) == tail_of(3 * f + k, flip)) flip[size_t(g)] = 1;
        queue.push_back(g);
      }
    }
  }
  IntrinsicTriangulation t;
  t.num_vertices = n;
  t.tail.resize(size_t(3 * F));
  t.twin.assign(size_t(3 * F), -1);
  t.length.resize(size_t(3 * F));
  // A reversed face (a, b, c) becomes (a, c, b): the edge in old slot k sits in new slot (3 - k) % 3... map
  // each old slot to its new one.
  auto new_slot = [&](int slot) {
    const int f = slot / 3, k = slot % 3;
    if (!flip[size_t(f)]) return slot;
    // old edge k joins corners k, k+1; in (a, c, b) the edge a-b is slot 2, b-c slot 1, c-a slot 0.
    static const int moved[3] = {2, 1, 0};
    return 3 * f + moved[k];
  };
  for (int f = 0; f < F; ++f) {
    Eigen::Vector3i c = faces[size_t(f)];
    if (flip[size_t(f)]) {
      std::swap(c[1], c[2]);
      ++r.reversed_faces;
    }
    faces[size_t(f)] = c;
    for (int k = 0; k < 3; ++k) {
      t.tail[size_t(3 * f + k)] = c[k];
      t.length[size_t(3 * f + k)] = (soup.V.row(c[k]) - soup.V.row(c[(k + 1) % 3])).norm();
    }
  }
  for (int s = 0; s < 3 * F; ++s) {
    const int o = partner[size_t(s)];
    if (o < 0 || o < s) continue;
    const int a = new_slot(s), b = new_slot(o);
    // After reorientation the two half-edges must run opposite ways; otherwise the edge is cut.
    if (t.tail[size_t(a)] == t.tail[size_t(b)]) {
      ++r.cut_edges;
      continue;
    }
    t.twin[size_t(a)] = b;
    t.twin[size_t(b)] = a;
  }
  if (report) *report = r;
  if (kept_faces) *kept_faces = origin;
  return t;
}

}  // namespace rfcorr::geodesic
