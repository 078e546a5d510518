// rfcorr-spectrum then rfcorr-wks, run as built, on a mesh the test writes; and what a failing run leaves.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mesh/write.hpp"
#include "spectral/spectrum.hpp"
#include "spectral_test_util.hpp"
#include "test_support.hpp"
#include "wks/wks_io.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {

using test::q;
using test::run;
using test::slurp;

}  // namespace

TEST_CASE("rfcorr-spectrum then rfcorr-wks on an icosphere: artifacts read back with their invariants",
          "[spectral][wks][stages]") {
  const fs::path dir = test::scratch_dir("stage_pipeline");
  const fs::path mesh_path = dir / "sphere.off", spectrum_path = dir / "sphere.spectrum.h5",
                 wks_path = dir / "sphere.wks.h5", err = dir / "err.txt";
  mesh::TriMesh sphere = test::icosphere(3);  // 642 vertices
  sphere.V *= 5;
  mesh::write_off(mesh_path.string(), sphere);

  REQUIRE(run(q(test::stage("spectrum")) + " --mesh " + q(mesh_path) + " --out " + q(spectrum_path) +
                  " --set spectrum.num_eigenpairs=20",
              err) == 0);
  const spectral::Spectrum s = spectral::read_spectrum(spectrum_path.string());
  REQUIRE(s.num_eigenpairs() == 20);
  CHECK(s.mass.sum() == Approx(1).epsilon(1e-9));
  CHECK(s.scale == Approx(1 / std::sqrt(s.area)).epsilon(1e-12));
  CHECK((s.mesh.V / s.scale - sphere.V).cwiseAbs().maxCoeff() < 1e-5);  // the OFF file keeps ~6 digits
  CHECK(std::abs(s.eigenvalues(0)) < 1e-8);
  for (int i = 1; i <= 3; ++i) CHECK(s.eigenvalues(i) == Approx(8 * M_PI).epsilon(0.01));  // l = 1: 4 pi 1 2
  const Eigen::MatrixXd G = s.eigenvectors.transpose() * s.mass.asDiagonal() * s.eigenvectors;
  CHECK((G - Eigen::MatrixXd::Identity(20, 20)).cwiseAbs().maxCoeff() < 1e-6);

  REQUIRE(run(q(test::stage("wks")) + " --spectrum " + q(spectrum_path) + " --out " + q(wks_path) +
                  " --set 'wks.k_values=[4,9]' --set wks.num_energies=25 --set 'wks.log_energy_range=[]'",
              err) == 0);
  const wks::WksTable t = wks::read_wks_table(wks_path.string());
  CHECK(t.k_values == Eigen::Vector3i(4, 9, 19));
  REQUIRE(t.num_wks_features() == 75);
  CHECK(t.num_orientation_features() == 28);  // every pair of the 8 default orientation energies
  REQUIRE(t.num_vertices() == 642);
  CHECK(t.energies(0) == Approx(s.eigenvalues(1)));  // Aubry's per-shape recipe, asked for with the empty range
  // The default form is paper Eq. 5 as written: a feature integrates to its sum of weights (1 per energy
  // once divided by it, Aubry's form).
  CHECK(t.normalisation == wks::Normalisation::kNone);
  REQUIRE(t.weight_sums.size() == t.num_wks_features());
  for (int f = 0; f < t.num_wks_features(); ++f)
    CHECK(double(t.values.row(f).cast<double>().dot(s.mass.transpose())) == Approx(t.weight_sums(f)).epsilon(1e-5));
}

TEST_CASE("a failing stage exits with the bad-input code, names the file and leaves no output", "[spectral][stages]") {
  const fs::path dir = test::scratch_dir("stage_failure");
  const fs::path bad = dir / "bad.off", out = dir / "bad.spectrum.h5", err = dir / "err.txt";
  mesh::TriMesh sphere = test::icosphere(2);
  mesh::write_off(bad.string(), sphere);
  {
    // Replace the first coordinate line's x by nan.
    std::string text = slurp(bad);
    const size_t line = text.find('\n', text.find('\n') + 1) + 1;
    text.replace(line, text.find(' ', line) - line, "nan");
    std::ofstream(bad) << text;
  }
  CHECK(run(q(test::stage("spectrum")) + " --mesh " + q(bad) + " --out " + q(out), err) == 2);
  CHECK_THAT(slurp(err), Catch::Contains(bad.string()));
  CHECK_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(dir))
    CHECK_THAT(e.path().filename().string(), !Catch::Contains(".h5"));  // no temporary file either

  // Too few vertices for k: also bad input, naming the file.
  const fs::path small = dir / "small.off";
  mesh::write_off(small.string(), test::icosphere(0));
  CHECK(run(q(test::stage("spectrum")) + " --mesh " + q(small) + " --out " + q(out), err) == 2);
  CHECK_THAT(slurp(err), Catch::Contains(small.string()) && Catch::Contains("too few"));
  CHECK_FALSE(fs::exists(out));

  // A mesh given where a spectrum is expected.
  const fs::path wks_out = dir / "x.wks.h5";
  CHECK(run(q(test::stage("wks")) + " --spectrum " + q(small) + " --out " + q(wks_out), err) == 2);
  CHECK_THAT(slurp(err), Catch::Contains(small.string()));
  CHECK_FALSE(fs::exists(wks_out));
}
