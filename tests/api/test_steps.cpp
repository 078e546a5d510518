#include <catch2/catch.hpp>

#include "api/chain.hpp"
#include "api/steps.hpp"
#include "discretise/variants.hpp"
#include "mesh/geometry.hpp"
#include "spectral/spectral_test_util.hpp"

using namespace rfcorr;

namespace {

spectral::Spectrum spectrum_of(const mesh::TriMesh& m, const std::string& name, int k = 10) {
  spectral::SpectrumOptions o;
  o.num_eigenpairs = k;
  return spectral::compute_spectrum(m, o, name);
}

// The faces of `m` whose corners all lie below the plane z = `height` (one piece on a sphere).
mesh::TriMesh cut_below(const mesh::TriMesh& m, double height) {
  std::vector<char> keep(size_t(m.num_faces()));
  for (int f = 0; f < m.num_faces(); ++f)
    keep[size_t(f)] = m.V(m.F(f, 0), 2) < height && m.V(m.F(f, 1), 2) < height && m.V(m.F(f, 2), 2) < height;
  return experiments::discretise::keep_largest_part(m, keep).mesh;
}

}  // namespace

TEST_CASE("a cut shape may be a part, a whole one and a point cloud are not", "[api]") {
  const spectral::Spectrum sphere = spectrum_of(test::icosphere(3), "sphere.off");
  double extra = -1;
  CHECK_FALSE(api::may_be_part(sphere, sphere, 0.1, &extra));
  CHECK(extra == 0);

  const spectral::Spectrum cap = spectrum_of(cut_below(test::icosphere(3), 0.5), "cut.off");
  CHECK(api::may_be_part(cap, sphere, 0.1, &extra));
  CHECK(extra == Approx(mesh::boundary_length(cap.mesh)));
  CHECK_FALSE(api::may_be_part(cap, sphere, extra + 0.01));

  // A point cloud is taken as whole, even one whose local triangles have a long boundary (here a real one:
  // the cloud of the same cap; on scanned clouds the local triangles leave such edges everywhere).
  const mesh::TriMesh points = test::fibonacci_sphere(1500);
  mesh::TriMesh cap_points;
  std::vector<int> kept;
  for (int v = 0; v < points.num_vertices(); ++v)
    if (points.V(v, 2) < 0.5) kept.push_back(v);
  cap_points.V.resize(Eigen::Index(kept.size()), 3);
  cap_points.N.resize(Eigen::Index(kept.size()), 3);
  for (size_t i = 0; i < kept.size(); ++i) {
    cap_points.V.row(Eigen::Index(i)) = points.V.row(kept[i]);
    cap_points.N.row(Eigen::Index(i)) = points.N.row(kept[i]);
  }
  const spectral::Spectrum cloud = spectrum_of(cap_points, "cap.ply");
  REQUIRE(cloud.point_cloud());
  CHECK(mesh::boundary_length(cloud.mesh) > 0.1);
  CHECK_FALSE(api::may_be_part(cloud, sphere, 0.1, &extra));
  CHECK(extra == 0);
  CHECK_FALSE(api::may_be_part(cap, cloud, 0.1));
}

TEST_CASE("ZoomOut is partial for a map that covers a part of a surface, never for a point cloud", "[api]") {
  // The map sends every vertex above z = 0 to the nearest vertex below it: its image is about half of the
  // shape, as a part's would be.
  auto onto_lower_part = [](const mesh::TriMesh& m) {
    std::vector<int> lower, map(size_t(m.num_vertices()));
    for (int v = 0; v < m.num_vertices(); ++v)
      if (m.V(v, 2) < 0) lower.push_back(v);
    for (int v = 0; v < m.num_vertices(); ++v) {
      int best = lower.front();
      for (int u : lower)
        if ((m.V.row(u) - m.V.row(v)).squaredNorm() < (m.V.row(best) - m.V.row(v)).squaredNorm()) best = u;
      map[size_t(v)] = best;
    }
    return map;
  };
  fmap::ZoomOutOptions o;
  o.k_start = 10;
  o.k_end = 20;
  o.num_samples = 0;
  const spectral::Spectrum sphere = spectrum_of(test::icosphere(3), "sphere.off", 30);
  const api::ZoomOutMap on_mesh = api::zoomout_map(sphere, sphere, onto_lower_part(sphere.mesh), o, nullptr);
  CHECK(on_mesh.C.cols() == 20);
  CHECK(on_mesh.C.rows() < 20);
  const spectral::Spectrum cloud = spectrum_of(test::fibonacci_sphere(1500), "cloud.ply", 30);
  REQUIRE(cloud.point_cloud());
  const api::ZoomOutMap on_cloud = api::zoomout_map(cloud, cloud, onto_lower_part(cloud.mesh), o, nullptr);
  CHECK(on_cloud.C.rows() == 20);
  CHECK(on_cloud.C.cols() == 20);
}

TEST_CASE("the descriptors use the spectrum's first wks.num_eigenpairs, however many it holds", "[api]") {
  const spectral::Spectrum more = spectrum_of(test::icosphere(3), "sphere.off", 60);
  spectral::Spectrum fewer = more;  // the same eigenpairs, cut to the first 30
  fewer.eigenvalues = more.eigenvalues.head(30).eval();
  fewer.eigenvectors = more.eigenvectors.leftCols(30).eval();
  wks::WksOptions o;
  o.k_values = {5, 9, 17};
  o.num_eigenpairs = 30;
  const wks::WksTable a = api::wks_table(more, o, "more.h5"), b = api::wks_table(fewer, o, "fewer.h5");
  CHECK(a.k_values == (Eigen::VectorXi(4) << 5, 9, 17, 29).finished());
  CHECK(a.k_values == b.k_values);
  CHECK(a.orientation_smoothing == b.orientation_smoothing);
  REQUIRE(a.values.rows() == b.values.rows());
  CHECK((a.values - b.values).cwiseAbs().maxCoeff() == 0.0f);

  // 0 = every eigenpair, and a count above the spectrum's takes them all: the standard WKS's k is then 59.
  o.num_eigenpairs = 0;
  CHECK(api::wks_table(more, o, "more.h5").k_values(3) == 59);
  o.num_eigenpairs = 100;
  const wks::WksTable all = api::wks_table(more, o, "more.h5");
  CHECK(all.k_values(3) == 59);
  CHECK((all.values - a.values).cwiseAbs().maxCoeff() > 0.0f);
}

TEST_CASE("refine_map refines again with the side decided vertex by vertex when the confidence is below 1, "
          "and keeps the map of higher confidence", "[api]") {
  std::vector<int> sym;
  const spectral::Spectrum s = spectrum_of(test::lopsided_sphere(3, sym), "lopsided.off", 40);
  std::vector<int> identity(sym.size()), limb(sym.size());
  for (size_t v = 0; v < sym.size(); ++v) identity[v] = int(v);
  // A "limb" on the mirror side: the lopsided end's cap mapped to its mirror image.
  const double top = 0.6 * s.mesh.V.col(1).maxCoeff();
  for (size_t v = 0; v < sym.size(); ++v) limb[v] = s.mesh.V(Eigen::Index(v), 1) > top ? sym[v] : int(v);
  auto count_right = [](const std::vector<int>& T) {
    int n = 0;
    for (size_t v = 0; v < T.size(); ++v) n += T[v] == int(v);
    return n;
  };
  fmap::ZoomOutOptions o;
  o.k_start = 10;
  o.k_end = 30;
  o.num_samples = 0;
  o.keep_input_within = 10;  // above the shape's size: one step at k_end from the input, which keeps the limb

  o.orientation_retry = false;
  const api::RefinedZoomOut global = api::refine_map(s, s, limb, o, &sym);
  CHECK_FALSE(global.retried);
  REQUIRE(global.confidence.value < 1);

  o.orientation_retry = true;
  const api::RefinedZoomOut retried = api::refine_map(s, s, limb, o, &sym);
  INFO("confidence " << global.confidence.value << " -> " << retried.confidence.value << "; right "
                     << count_right(global.zoomed.map) << " -> " << count_right(retried.zoomed.map) << " of "
                     << sym.size());
  CHECK(retried.retried);
  CHECK(retried.took_local);
  CHECK(retried.confidence.value > global.confidence.value);
  CHECK(count_right(retried.zoomed.map) > count_right(global.zoomed.map));
  fmap::ZoomOutOptions local = o;
  local.orientation.mode = fmap::OrientationMode::kLocal;
  CHECK(retried.zoomed.map == api::zoomout_map(s, s, limb, local, &sym).map);

  // A map the confidence trusts fully is not refined again, and without a symmetry map there is no side.
  const api::RefinedZoomOut right = api::refine_map(s, s, identity, o, &sym);
  CHECK(right.confidence.value == 1);
  CHECK_FALSE(right.retried);
  CHECK_FALSE(api::refine_map(s, s, limb, o, nullptr).retried);
}
