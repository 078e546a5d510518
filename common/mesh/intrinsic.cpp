#include "mesh/intrinsic.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>

#include "util/error.hpp"

namespace rfcorr::mesh {

namespace {

inline int next_slot(int s) { return s - s % 3 + (s % 3 + 1) % 3; }
inline int prev_slot(int s) { return s - s % 3 + (s % 3 + 2) % 3; }

// Position of the apex of a triangle over its base [0, base] on the x axis, at distances `left` from the
// origin and `right` from (base, 0), on the side `sign` (+1 above, -1 below).
Eigen::Vector2d apex(double base, double left, double right, double sign) {
  double x = (base * base + left * left - right * right) / (2 * base);
  double y2 = left * left - x * x;
  return {x, sign * std::sqrt(std::max(0.0, y2))};
}

}  // namespace

double area_from_lengths(double a, double b, double c) {
  if (a < b) std::swap(a, b);
  if (a < c) std::swap(a, c);
  if (b < c) std::swap(b, c);
  double p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return p > 0 ? 0.25 * std::sqrt(p) : 0.0;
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

long default_max_flips(const IntrinsicTriangulation& t) { return 100L * long(t.tail.size()) + 1000; }

std::vector<double> side_lengths(const TriMesh& soup) {
  std::vector<double> lengths(size_t(3 * soup.num_faces()));
  for (int f = 0; f < soup.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      lengths[size_t(3 * f + k)] = (soup.V.row(soup.F(f, k)) - soup.V.row(soup.F(f, (k + 1) % 3))).norm();
  return lengths;
}

double mollify_lengths(std::vector<double>& lengths, double margin) {
  double epsilon = 0;
  for (size_t f = 0; f + 2 < lengths.size(); f += 3)
    for (int k = 0; k < 3; ++k)
      epsilon = std::max(epsilon, lengths[f + size_t(k)] - lengths[f + size_t((k + 1) % 3)] -
                                      lengths[f + size_t((k + 2) % 3)] + margin);
  if (epsilon > 0)
    for (double& l : lengths) l += epsilon;
  return epsilon;
}

IntrinsicTriangulation tufted_cover(const TriMesh& soup, const std::vector<double>& lengths,
                                    TuftedCoverReport* report) {
  TuftedCoverReport r;
  const int F = soup.num_faces(), n = soup.num_vertices();
  IntrinsicTriangulation t;
  t.num_vertices = n;
  t.tail.resize(size_t(6 * F));
  t.twin.assign(size_t(6 * F), -1);
  t.length.resize(size_t(6 * F));
  // Back face F + f is (a, c, b) for front (a, b, c): its slot 2 - k runs along front side k the other way.
  auto other_copy = [F](int s) { return s < 3 * F ? 3 * (F + s / 3) + 2 - s % 3 : 3 * (s / 3 - F) + 2 - s % 3; };
  for (int f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) {
      const int s = 3 * f + k, b = other_copy(s);
      t.tail[size_t(s)] = soup.F(f, k);
      t.tail[size_t(b)] = soup.F(f, (k + 1) % 3);
      t.length[size_t(s)] = t.length[size_t(b)] = lengths[size_t(s)];
    }
  auto head = [&](int s) { return t.tail[size_t(next_slot(s))]; };
  // Whether a slot runs along its edge from the smaller vertex to the larger; a loop (a face naming a vertex
  // twice) has no direction, and its front and back copies stand for the two.
  auto forward = [&](int s) {
    const int u = t.tail[size_t(s)], v = head(s);
    return u != v ? u < v : s < 3 * F;
  };
  auto glue = [&](int a, int b) {
    t.twin[size_t(a)] = b;
    t.twin[size_t(b)] = a;
  };
  // The front slots grouped by undirected edge.
  std::vector<std::pair<long long, int>> uses;
  uses.reserve(size_t(3 * F));
  for (int s = 0; s < 3 * F; ++s) {
    const int u = t.tail[size_t(s)], v = head(s);
    uses.emplace_back((long long)std::min(u, v) * n + std::max(u, v), s);
  }
  std::sort(uses.begin(), uses.end());
  std::vector<std::pair<double, int>> around;
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    while (j < uses.size() && uses[j].first == uses[i].first) ++j;
    around.clear();
    for (size_t q = i; q < j; ++q) around.emplace_back(0.0, uses[q].second);
    if (around.size() == 1) ++r.boundary_edges;
    if (around.size() > 2) {
      // Sheets that meet at a non-manifold edge are glued to their angular neighbours, so that the cover
      // stays close to the surface (Sharp and Crane, Fig. 6); without a direction the order stays arbitrary.
      ++r.nonmanifold_edges;
      const int u = int(uses[i].first / n), v = int(uses[i].first % n);
      const Eigen::Vector3d pu = soup.V.row(u).transpose(), edge = soup.V.row(v).transpose() - pu;
      if (edge.norm() > 0) {
        const Eigen::Vector3d b0 = edge.unitOrthogonal(), b1 = edge.normalized().cross(b0);
        for (auto& [angle, s] : around) {
          const Eigen::Vector3d out = soup.V.row(t.tail[size_t(prev_slot(s))]).transpose() - pu;
          angle = std::atan2(b1.dot(out), b0.dot(out));
        }
        std::sort(around.begin(), around.end());
      }
    }
    // Walk around the edge: each face's copy that runs against the current half-edge is glued to it, and
    // the walk goes on from that face's other copy. It ends on the first face's other copy.
    int current = around[0].second;
    if (!forward(current)) current = other_copy(current);
    for (size_t q = 0; q < around.size(); ++q) {
      int next = around[(q + 1) % around.size()].second;
      if (forward(next) == forward(current)) next = other_copy(next);
      glue(current, next);
      current = other_copy(next);
    }
    i = j;
  }
  if (report) *report = r;
  return t;
}

}  // namespace rfcorr::mesh
