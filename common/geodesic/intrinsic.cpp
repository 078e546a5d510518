#include "geodesic/intrinsic.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "geodesic/surface.hpp"
#include "util/error.hpp"

namespace rfcorr::geodesic {

namespace {

inline int next_slot(int s) { return s - s % 3 + (s % 3 + 1) % 3; }
inline int prev_slot(int s) { return s - s % 3 + (s % 3 + 2) % 3; }

// Area of a triangle from its side lengths (Kahan's stable form of Heron's formula); 0 when rounding breaks
// the triangle inequality.
double area_from_lengths(double a, double b, double c) {
  if (a < b) std::swap(a, b);
  if (a < c) std::swap(a, c);
  if (b < c) std::swap(b, c);
  double p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return p > 0 ? 0.25 * std::sqrt(p) : 0.0;
}

// Position of the apex of a triangle over its base [0, base] on the x axis, at distances `left` from the
// origin and `right` from (base, 0), on the side `sign` (+1 above, -1 below).
Eigen::Vector2d apex(double base, double left, double right, double sign) {
  double x = (base * base + left * left - right * right) / (2 * base);
  double y2 = left * left - x * x;
  return {x, sign * std::sqrt(std::max(0.0, y2))};
}

}  // namespace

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

double opposite_cotangent(const IntrinsicTriangulation& t, int slot) {
  double a = t.length[size_t(slot)], b = t.length[size_t(next_slot(slot))], c = t.length[size_t(prev_slot(slot))];
  double area = area_from_lengths(a, b, c);
  double num = b * b + c * c - a * a;
  if (!(area > 0)) return num >= 0 ? 1e30 : -1e30;  // a flat triangle: the angle is 0 or pi
  return num / (4 * area);
}

bool is_delaunay_edge(const IntrinsicTriangulation& t, int slot, double tolerance) {
  int other = t.twin[size_t(slot)];
  if (other < 0) return true;
  return opposite_cotangent(t, slot) + opposite_cotangent(t, other) >= -tolerance;
}

long flip_to_delaunay(IntrinsicTriangulation& t, long max_flips) {
  std::vector<int> stack;
  stack.reserve(t.tail.size());
  for (int s = 0; s < int(t.tail.size()); ++s)
    if (t.twin[size_t(s)] > s) stack.push_back(s);
  long flips = 0;
  while (!stack.empty()) {
    const int h = stack.back();
    stack.pop_back();
    const int o = t.twin[size_t(h)];
    if (o < 0 || o / 3 == h / 3 || is_delaunay_edge(t, h)) continue;
    if (flips >= max_flips)
      throw NumericalError("intrinsic Delaunay flips did not finish within " + std::to_string(max_flips) + " flips");
    // Face of h: i -> j -> k, face of o: j -> i -> l. The new edge joins k and l.
    const int h1 = next_slot(h), h2 = prev_slot(h), o1 = next_slot(o), o2 = prev_slot(o);
    const int k = t.tail[size_t(h2)], l = t.tail[size_t(o2)];
    const double lij = t.length[size_t(h)], ljk = t.length[size_t(h1)], lki = t.length[size_t(h2)];
    const double lil = t.length[size_t(o1)], llj = t.length[size_t(o2)];
    // Unfold both triangles into the plane across i-j to measure the new diagonal.
    Eigen::Vector2d pk = apex(lij, lki, ljk, 1.0), pl = apex(lij, lil, llj, -1.0);
    const double lkl = (pk - pl).norm();
    if (!(lkl > 0) || !std::isfinite(lkl)) continue;  // cannot happen for a non-Delaunay edge; be safe
    // Old contents of the six slots, moved to their new places: face of h becomes k -> l -> j, face of o
    // becomes l -> k -> i.
    struct Slot { int tail, twin; double length; };
    const int old_slots[6] = {h, h1, h2, o, o1, o2};
    Slot old[6];
    for (int q = 0; q < 6; ++q)
      old[q] = {t.tail[size_t(old_slots[q])], t.twin[size_t(old_slots[q])], t.length[size_t(old_slots[q])]};
    // where[q]: the new slot of the half-edge that was in old_slots[q] (h and o become the new edge).
    const int where[6] = {h, h2, o1, o, o2, h1};
    auto moved = [&](int s) {
      for (int q = 0; q < 6; ++q)
        if (old_slots[q] == s) return where[q];
      return s;
    };
    // New face of h: h = k -> l, h1 = l -> j (old o2), h2 = j -> k (old h1).
    // New face of o: o = l -> k, o1 = k -> i (old h2), o2 = i -> l (old o1).
    t.tail[size_t(h)] = k, t.twin[size_t(h)] = o, t.length[size_t(h)] = lkl;
    t.tail[size_t(o)] = l, t.twin[size_t(o)] = h, t.length[size_t(o)] = lkl;
    for (int q : {1, 2, 4, 5}) {
      const int dest = where[q];
      t.tail[size_t(dest)] = old[q].tail;
      t.length[size_t(dest)] = old[q].length;
      const int tw = old[q].twin < 0 ? -1 : moved(old[q].twin);
      t.twin[size_t(dest)] = tw;
      if (tw >= 0) t.twin[size_t(tw)] = dest;
    }
    ++flips;
    for (int s : {h1, h2, o1, o2}) stack.push_back(s);
  }
  return flips;
}

}  // namespace rfcorr::geodesic
