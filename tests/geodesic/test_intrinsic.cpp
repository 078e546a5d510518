#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "geodesic/heat.hpp"
#include "geodesic/intrinsic.hpp"
#include "geodesic/shapes.hpp"

using namespace rfcorr;

namespace {

int next_slot(int s) { return s - s % 3 + (s % 3 + 1) % 3; }

double triangle_area(double a, double b, double c) {
  double s = 0.5 * (a + b + c);
  return std::sqrt(std::max(0.0, s * (s - a) * (s - b) * (s - c)));
}

double total_area(const geodesic::IntrinsicTriangulation& t) {
  double sum = 0;
  for (int f = 0; f < t.num_faces(); ++f) sum += triangle_area(t.length[3 * f], t.length[3 * f + 1], t.length[3 * f + 2]);
  return sum;
}

// Structural invariants of a valid half-edge triangulation.
void check_connectivity(const geodesic::IntrinsicTriangulation& t) {
  for (int s = 0; s < int(t.tail.size()); ++s) {
    int o = t.twin[s];
    if (o < 0) continue;
    REQUIRE(t.twin[o] == s);
    CHECK(t.tail[o] == t.tail[next_slot(s)]);
    CHECK(t.tail[s] == t.tail[next_slot(o)]);
    CHECK(t.length[o] == t.length[s]);
  }
}

// A flat grid whose triangles get long and thin: x stretched by 8, vertices jittered.
mesh::TriMesh skinny_grid() {
  auto m = test::grid_square(12);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  for (int v = 0; v < m.num_vertices(); ++v) {
    bool on_border = m.V(v, 0) == 0 || m.V(v, 0) == 1 || m.V(v, 1) == 0 || m.V(v, 1) == 1;
    if (!on_border) m.V.row(v) += Eigen::RowVector3d(jitter(rng), jitter(rng), 0);
    m.V(v, 0) *= 8;
  }
  return m;
}

}  // namespace

TEST_CASE("a flip replaces a quad's diagonal by the other one", "[geodesic][intrinsic]") {
  // Kite with a long horizontal diagonal: the angles opposite it are obtuse, so it is not Delaunay.
  mesh::TriMesh quad;
  quad.V.resize(4, 3);
  quad.V << 0, 0, 0, 4, 0, 0, 2, 0.5, 0, 2, -0.5, 0;
  quad.F.resize(2, 3);
  quad.F << 0, 1, 2, 1, 0, 3;
  auto t = geodesic::intrinsic_from_mesh(quad);
  CHECK_FALSE(geodesic::is_delaunay_edge(t, 0));
  CHECK(geodesic::flip_to_delaunay(t, 10) == 1);
  check_connectivity(t);
  int diagonal = -1;
  for (int s = 0; s < 6; ++s)
    if (t.twin[s] >= 0) diagonal = s;
  REQUIRE(diagonal >= 0);
  CHECK(t.length[diagonal] == Approx(1.0));
  CHECK(total_area(t) == Approx(2.0));
}

TEST_CASE("flipping reaches a Delaunay triangulation of the same surface", "[geodesic][intrinsic]") {
  auto m = skinny_grid();
  auto t = geodesic::intrinsic_from_mesh(m);
  const double area_before = total_area(t);
  int bad_before = 0;
  for (int s = 0; s < int(t.tail.size()); ++s)
    if (!geodesic::is_delaunay_edge(t, s)) ++bad_before;
  REQUIRE(bad_before > 0);
  long flips = geodesic::flip_to_delaunay(t, 100000);
  CHECK(flips > 0);
  check_connectivity(t);
  for (int s = 0; s < int(t.tail.size()); ++s) CHECK(geodesic::is_delaunay_edge(t, s, 1e-9));
  CHECK(total_area(t) == Approx(area_before).epsilon(1e-12));
  // A flat surface stays flat: the angles around every interior vertex still sum to 2 pi.
  std::vector<double> angle_sum(size_t(t.num_vertices), 0.0);
  for (int f = 0; f < t.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      int s = 3 * f + k;  // the angle at the corner opposite slot s
      double a = t.length[s], b = t.length[next_slot(s)], c = t.length[next_slot(next_slot(s))];
      angle_sum[size_t(t.tail[next_slot(next_slot(s))])] += std::acos(std::clamp((b * b + c * c - a * a) / (2 * b * c), -1.0, 1.0));
    }
  for (int v = 0; v < m.num_vertices(); ++v) {
    bool on_border = m.V(v, 0) == 0 || m.V(v, 0) == 8 || m.V(v, 1) == 0 || m.V(v, 1) == 1;
    if (!on_border) CHECK(angle_sum[size_t(v)] == Approx(2 * M_PI).epsilon(1e-9));
  }
}

TEST_CASE("the heat method on skinny triangles is better on the intrinsic Delaunay triangulation", "[geodesic][intrinsic]") {
  // Flat domain: the true distances are Euclidean. Obtuse triangles make the direct cotangent Laplacian lose
  // its maximum principle; the intrinsic Delaunay one keeps it.
  auto m = skinny_grid();
  const int source = 6 * 13 + 6;  // the middle of the grid
  auto error = [&](bool idt) {
    geodesic::HeatOptions options;
    options.intrinsic_delaunay = idt;
    Eigen::VectorXd d = geodesic::HeatSolver(m, options).distance(source);
    double sum = 0;
    for (int v = 0; v < m.num_vertices(); ++v) sum += std::abs(d[v] - (m.V.row(v) - m.V.row(source)).norm());
    return sum / m.num_vertices();
  };
  double direct = error(false), intrinsic = error(true);
  INFO("mean error direct " << direct << ", intrinsic Delaunay " << intrinsic);
  CHECK(intrinsic < 0.2 * direct);
  CHECK(intrinsic < 0.05 * 8);
}

TEST_CASE("a soup is reoriented for flipping without splitting vertices", "[geodesic][intrinsic]") {
  auto sphere = test::icosphere(2);
  auto scrambled = test::flip_every_other_face(sphere);
  geodesic::SoupOrientation report;
  std::vector<int> kept;
  auto t = geodesic::intrinsic_from_soup(scrambled, &report, &kept);
  CHECK(report.cut_edges == 0);
  CHECK(report.dropped_faces == 0);
  // Breadth-first from face 0 keeps face 0's winding, so the flipped half must be turned back.
  CHECK(report.reversed_faces == scrambled.num_faces() / 2);
  CHECK(t.num_vertices == sphere.num_vertices());
  CHECK(int(kept.size()) == sphere.num_faces());
  check_connectivity(t);
  for (int s = 0; s < int(t.tail.size()); ++s) CHECK(t.twin[s] >= 0);  // closed surface
}

TEST_CASE("edges that cannot be oriented or have three faces get no twin", "[geodesic][intrinsic]") {
  // A Moebius strip of 8 quads (16 triangles): not orientable, so one edge must be cut.
  mesh::TriMesh strip;
  const int segments = 8;
  strip.V.resize(2 * segments, 3);
  for (int i = 0; i < segments; ++i) {
    double a = 2 * M_PI * i / segments, twist = 0.5 * a;
    for (int side = 0; side < 2; ++side) {
      double w = side ? 0.3 : -0.3;
      strip.V.row(2 * i + side) << (1 + w * std::cos(twist)) * std::cos(a), (1 + w * std::cos(twist)) * std::sin(a),
          w * std::sin(twist);
    }
  }
  strip.F.resize(2 * segments, 3);
  for (int i = 0; i < segments; ++i) {
    int a = 2 * i, b = 2 * i + 1, c = 2 * ((i + 1) % segments), d = c + 1;
    if (i == segments - 1) std::swap(c, d);  // the half twist closes the strip onto its other side
    strip.F.row(2 * i) << a, b, d;
    strip.F.row(2 * i + 1) << a, d, c;
  }
  geodesic::SoupOrientation report;
  auto t = geodesic::intrinsic_from_soup(strip, &report);
  CHECK(report.cut_edges >= 1);
  check_connectivity(t);
  // Three triangles on one edge: that edge is cut, the rest stays connected.
  mesh::TriMesh fan;
  fan.V.resize(5, 3);
  fan.V << 0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1;
  fan.F.resize(3, 3);
  fan.F << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  auto u = geodesic::intrinsic_from_soup(fan, &report);
  CHECK(report.cut_edges == 1);
  for (int s = 0; s < 9; ++s) CHECK(u.twin[s] == -1);
}
