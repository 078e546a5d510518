// Every stage that walks the mesh, on a point cloud and on a degenerate mesh (zero-area faces, cracks of
// duplicate vertices): it works, and its result is checked against a closed form or a peer, or it refuses with
// a message naming the file and what to use instead.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "eval/output.hpp"
#include "io/artifact.hpp"
#include "mesh/write.hpp"
#include "spectral/spectrum.hpp"
#include "spectral_test_util.hpp"
#include "test_support.hpp"

using namespace rfcorr;
using test::q;

namespace {

const int kPoints = 1500;

/// A point cloud of the unit sphere as a PLY file with normals (x y z nx ny nz, no face element).
void write_cloud(const std::filesystem::path& path) {
  const mesh::TriMesh cloud = test::fibonacci_sphere(kPoints);
  std::ofstream out(path);
  out << "ply\nformat ascii 1.0\nelement vertex " << kPoints
      << "\nproperty double x\nproperty double y\nproperty double z\nproperty double nx\nproperty double ny\n"
         "property double nz\nend_header\n";
  out.precision(17);
  for (int i = 0; i < kPoints; ++i) out << cloud.V.row(i) << " " << cloud.N.row(i) << "\n";
}

/// Runs a stage quietly with its stderr in `err`; the exit code.
int stage(const std::string& name, const std::string& args, const std::filesystem::path& err) {
  return test::run(q(test::stage(name)) + " " + args + " --quiet", err);
}

/// Great-circle distance on the unit-area sphere (radius 1 / sqrt(4 pi)).
double great_circle(const Eigen::RowVector3d& a, const Eigen::RowVector3d& b) {
  const double r = 1 / std::sqrt(4 * M_PI);
  return r * std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

}  // namespace

TEST_CASE("stages on a point cloud: each works (checked against the sphere) or refuses naming the heat method",
          "[spectral][robust][stages][point-cloud]") {
  const auto dir = test::scratch_dir("robust_stages_cloud");
  const auto err = dir / "err.txt";
  write_cloud(dir / "cloud.ply");
  const std::string spec = q(dir / "cloud.h5");
  REQUIRE(stage("spectrum", "--mesh " + q(dir / "cloud.ply") + " --out " + spec + " --set spectrum.num_eigenpairs=60", err) == 0);
  const spectral::Spectrum s = spectral::read_spectrum((dir / "cloud.h5").string());
  CHECK(s.point_cloud());
  CHECK(spectral::is_point_cloud_artifact((dir / "cloud.h5").string()));
  CHECK(s.eigenvalues(1) == Approx(8 * M_PI).epsilon(0.03));

  // WKS with its orientation rows: per-face gradients on the local triangles, all finite.
  REQUIRE(stage("wks", "--spectrum " + spec + " --out " + q(dir / "wks.h5") + " --set 'wks.k_values=[5,9,17,30,54]'", err) == 0);
  {
    io::ArtifactReader w((dir / "wks.h5").string(), "wks");
    const Eigen::MatrixXf values = io::read_matrix<float>(w.root(), "values");
    CHECK(values.allFinite());
    CHECK(values.cols() == kPoints);
  }

  // FPS, Euclidean and geodesic (heat); exact CGAL geodesics refuse.
  REQUIRE(stage("fps", "--mesh " + spec + " --out " + q(dir / "fps.h5") + " --set fps.num_samples=6", err) == 0);
  REQUIRE(stage("fps", "--mesh " + spec + " --out " + q(dir / "fpsg.h5") +
                           " --set fps.num_samples=6 --set fps.metric=geodesic", err) == 0);
  CHECK(stage("fps", "--mesh " + spec + " --out " + q(dir / "fpse.h5") +
                         " --set fps.metric=geodesic --set fps.geodesic_method=exact", err) == 2);
  CHECK_THAT(test::slurp(err), Catch::Contains("cloud.h5") && Catch::Contains("fps.geodesic_method = heat"));
  CHECK_FALSE(std::filesystem::exists(dir / "fpse.h5"));

  // Heat geodesics on the local triangles against the great circles.
  REQUIRE(stage("geodesics", "--mesh " + spec + " --sources " + q(dir / "fps.h5") + " --out " + q(dir / "geo.h5"), err) == 0);
  {
    io::ArtifactReader g((dir / "geo.h5").string(), "geodesics");
    const Eigen::MatrixXf d = io::read_matrix<float>(g.root(), "distances", 6, kPoints);
    const Eigen::VectorXi sources = io::read_vector<int32_t>(g.root(), "sources");
    double worst = 0;
    for (int j = 0; j < 6; ++j)
      for (int v = 0; v < kPoints; ++v)
        worst = std::max(worst, std::abs(d(j, v) - great_circle(s.mesh.V.row(sources[j]), s.mesh.V.row(v))));
    // The sphere's diameter is pi r = 0.886: within 5% of it everywhere.
    CHECK(worst < 0.05 * M_PI / std::sqrt(4 * M_PI));
  }
  CHECK(stage("geodesics", "--mesh " + spec + " --sources " + q(dir / "fps.h5") + " --out " + q(dir / "geoe.h5") +
                               " --set geodesics.method=exact", err) == 2);
  CHECK_THAT(test::slurp(err), Catch::Contains("cloud.h5") && Catch::Contains("geodesics.method = heat"));

  // Symmetry: the sphere is its own mirror image.
  REQUIRE(stage("symmetry", "--mesh " + spec + " --out " + q(dir / "sym.h5"), err) == 0);
  {
    io::ArtifactReader y((dir / "sym.h5").string(), "symmetry");
    CHECK(io::read_attr_double(y.root(), "mean_residual") < 0.01);
  }

  // Eval of the map sending each point to its nearest other point: errors of the order of the spacing.
  {
    std::ofstream map(dir / "near.txt");
    for (int v = 0; v < kPoints; ++v) {
      int best = -1;
      double best_d = 1e9;
      for (int u = 0; u < kPoints; ++u)
        if (u != v && (s.mesh.V.row(u) - s.mesh.V.row(v)).norm() < best_d) best = u, best_d = (s.mesh.V.row(u) - s.mesh.V.row(v)).norm();
      map << best << "\n";
    }
  }
  REQUIRE(stage("eval", "--map " + q(dir / "near.txt") + " --target " + spec + " --out " + q(dir / "eval.h5") +
                            " --set eval.method=heat --set eval.num_samples=0", err) == 0);
  {
    const eval::StoredEval e = eval::read_eval((dir / "eval.h5").string());
    const double spacing = std::sqrt(1.0 / kPoints);  // unit area over the points
    double mean = 0;
    for (double x : e.error) mean += x / double(e.error.size());
    CHECK(mean > 0.3 * spacing);
    CHECK(mean < 2 * spacing);
  }
  CHECK(stage("eval", "--map " + q(dir / "near.txt") + " --target " + spec + " --out " + q(dir / "evale.h5"), err) == 2);
  CHECK_THAT(test::slurp(err), Catch::Contains("cloud.h5") && Catch::Contains("eval.method = heat"));

  // Colours by position on the local triangles.
  REQUIRE(stage("colorize", "--test " + spec + " --reference " + spec + " --map " + q(dir / "near.txt") +
                                " --out-test " + q(dir / "t.ply") + " --out-reference " + q(dir / "r.ply"), err) == 0);
  CHECK(std::filesystem::file_size(dir / "t.ply") > 0);

  // A bare point cloud given to a stage after the spectrum: told to give its spectrum artifact.
  CHECK(stage("fps", "--mesh " + q(dir / "cloud.ply") + " --out " + q(dir / "fpsb.h5"), err) == 2);
  CHECK_THAT(test::slurp(err), Catch::Contains("cloud.ply") && Catch::Contains("point cloud"));
}

TEST_CASE("stages on a mesh with zero-area faces and cracks of duplicate vertices", "[spectral][robust][stages]") {
  const auto dir = test::scratch_dir("robust_stages_degenerate");
  const auto err = dir / "err.txt";
  const mesh::TriMesh clean = test::perturbed(test::icosphere(3), 0.05, 4);
  // Midpoints on no face of any area are left out: no geodesic solver reaches them (docs/geodesics.md).
  const mesh::TriMesh broken = test::damaged(clean, 7, 25, false);
  mesh::write_off((dir / "broken.off").string(), broken);
  mesh::write_off((dir / "clean.off").string(), clean);
  const std::string spec = q(dir / "broken.h5");
  // The cotangent Laplacian refuses it and names the option; the robust one takes it, and so does auto (the
  // default), with the same eigenvalues.
  CHECK(stage("spectrum", "--mesh " + q(dir / "broken.off") + " --out " + spec +
                  " --set spectrum.num_eigenpairs=20 --set spectrum.laplacian=cotangent", err) == 2);
  CHECK_THAT(test::slurp(err), Catch::Contains("broken.off") && Catch::Contains("spectrum.laplacian = robust"));
  REQUIRE(stage("spectrum", "--mesh " + q(dir / "broken.off") + " --out " + q(dir / "auto.h5") +
                                " --set spectrum.num_eigenpairs=20", err) == 0);
  REQUIRE(stage("spectrum", "--mesh " + q(dir / "broken.off") + " --out " + q(dir / "robust20.h5") +
                                " --set spectrum.num_eigenpairs=20 --set spectrum.laplacian=robust", err) == 0);
  {
    const spectral::Spectrum a = spectral::read_spectrum((dir / "auto.h5").string());
    const spectral::Spectrum r = spectral::read_spectrum((dir / "robust20.h5").string());
    CHECK(a.laplacian == "robust");
    CHECK((a.eigenvalues - r.eigenvalues).cwiseAbs().maxCoeff() == 0);
  }
  REQUIRE(stage("spectrum", "--mesh " + q(dir / "broken.off") + " --out " + spec +
                                " --set spectrum.num_eigenpairs=60 --set spectrum.laplacian=robust", err) == 0);
  REQUIRE(stage("spectrum", "--mesh " + q(dir / "clean.off") + " --out " + q(dir / "clean.h5") +
                                " --set spectrum.num_eigenpairs=60 --set spectrum.laplacian=robust", err) == 0);
  REQUIRE(stage("wks", "--spectrum " + spec + " --out " + q(dir / "wks.h5") + " --set 'wks.k_values=[5,9,17,30,54]'", err) == 0);
  {
    io::ArtifactReader w((dir / "wks.h5").string(), "wks");
    CHECK(io::read_matrix<float>(w.root(), "values").allFinite());  // orientation rows included
  }
  // Geodesics across the cracks: every copy is reached, and the distances on the clean vertices are the
  // clean mesh's (heat and exact; the zero-area faces carry no distance).
  std::ofstream(dir / "sources.txt") << "1\n100\n300\n";
  for (const std::string method : {"heat", "exact"}) {
    INFO(method);
    REQUIRE(stage("geodesics", "--mesh " + spec + " --sources " + q(dir / "sources.txt") + " --out " +
                                   q(dir / ("b" + method + ".h5")) + " --set geodesics.method=" + method, err) == 0);
    REQUIRE(stage("geodesics", "--mesh " + q(dir / "clean.h5") + " --sources " + q(dir / "sources.txt") + " --out " +
                                   q(dir / ("c" + method + ".h5")) + " --set geodesics.method=" + method, err) == 0);
    io::ArtifactReader b((dir / ("b" + method + ".h5")).string(), "geodesics");
    io::ArtifactReader c((dir / ("c" + method + ".h5")).string(), "geodesics");
    const Eigen::MatrixXf db = io::read_matrix<float>(b.root(), "distances", 3, broken.num_vertices());
    const Eigen::MatrixXf dc = io::read_matrix<float>(c.root(), "distances", 3, clean.num_vertices());
    CHECK(io::read_vector<int64_t>(b.root(), "unreachable").sum() == 0);
    CHECK(db.allFinite());
    // The same surface once welded, the zero-area faces left out: exact distances equal up to the unit-area
    // scales, which differ by the mollification (1e-5 of the mean edge on every length of the broken mesh);
    // the heat method's time step h^2 also counts the degenerate faces' sides in the mean h (measured 2.6e-4 of
    // the diameter).
    const double tolerance = (method == "exact" ? 1e-4 : 1e-3) * dc.maxCoeff();
    CHECK((db.leftCols(clean.num_vertices()) - dc).cwiseAbs().maxCoeff() <= tolerance);
  }
  REQUIRE(stage("fps", "--mesh " + spec + " --out " + q(dir / "fps.h5") + " --set fps.num_samples=8 --set fps.metric=geodesic", err) == 0);
  // Eval of the identity on the broken mesh: no error anywhere.
  {
    std::ofstream map(dir / "id.txt");
    for (int v = 0; v < broken.num_vertices(); ++v) map << v << "\n";
  }
  REQUIRE(stage("eval", "--map " + q(dir / "id.txt") + " --target " + spec + " --out " + q(dir / "eval.h5") +
                            " --set eval.num_samples=0", err) == 0);
  const eval::StoredEval e = eval::read_eval((dir / "eval.h5").string());
  CHECK(*std::max_element(e.error.begin(), e.error.end()) == 0);
  REQUIRE(stage("symmetry", "--mesh " + spec + " --out " + q(dir / "sym.h5"), err) == 0);
}
