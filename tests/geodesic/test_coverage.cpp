// geodesic::covered_fraction against areas known in closed form on a sphere.
#include <catch2/catch.hpp>

#include <cmath>

#include "fmap/zoomout.hpp"
#include "geodesic/coverage.hpp"
#include "geodesic/shapes.hpp"

using namespace rfcorr;

TEST_CASE("the covered fraction: all of a sphere, a hemisphere, a cap, nothing", "[geodesic][coverage]") {
  const mesh::TriMesh sphere = test::icosphere(4);  // unit radius, 2,562 vertices
  const int n = sphere.num_vertices();
  std::vector<int> all(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) all[size_t(v)] = v;
  CHECK(geodesic::covered_fraction(sphere, all) == Approx(1.0));
  // Every second vertex still covers everything: the radius spans a few edges.
  std::vector<int> every_other;
  for (int v = 0; v < n; v += 2) every_other.push_back(v);
  CHECK(geodesic::covered_fraction(sphere, every_other) == Approx(1.0));

  // The upper hemisphere, with repeats and -1 entries: half the area, plus the band of the radius beyond the
  // equator (radius x sqrt(4 pi) in height, whose area on a unit sphere is 2 pi x height).
  std::vector<int> upper = {-1};
  for (int v = 0; v < n; ++v)
    if (sphere.V(v, 2) > 0) upper.push_back(v), upper.push_back(v);
  const double radius = 0.03, band = radius * std::sqrt(4 * M_PI) * 2 * M_PI / (4 * M_PI);
  const double half = geodesic::covered_fraction(sphere, upper, radius);
  CHECK(half > 0.5);
  CHECK(half < 0.5 + band + 0.02);

  // A polar cap above z = 0.8: its area fraction is (1 - 0.8) / 2.
  std::vector<int> cap;
  for (int v = 0; v < n; ++v)
    if (sphere.V(v, 2) > 0.8) cap.push_back(v);
  const double c = geodesic::covered_fraction(sphere, cap, 0.001);  // a radius below an edge: the vertices' own areas
  CHECK(c == Approx(0.1).margin(0.02));
  CHECK(geodesic::covered_fraction(sphere, {}) == 0);
  CHECK(geodesic::covered_fraction(sphere, {-1, n}) == 0);
  // A point cloud has no area: not measured.
  mesh::TriMesh cloud;
  cloud.V = sphere.V;
  CHECK(geodesic::covered_fraction(cloud, all) == -1);
  CHECK(fmap::image_share(all, &cloud) == 1.0);
}
