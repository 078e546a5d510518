// The fps, geodesics, symmetry and eval stages end to end: their artifacts hold what the library computes,
// and bad input gets the documented exit code.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "spectral/mesh_input.hpp"
#include "geodesic/solver.hpp"
#include "io/artifact.hpp"
#include "sampling/fps.hpp"
#include "test_support.hpp"

using namespace rfcorr;

namespace {

int run(const std::string& command) {
  int status = std::system((command + " --quiet").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

}  // namespace

TEST_CASE("rfcorr-fps and rfcorr-geodesics write what the library computes", "[geodesic][stages][data]") {
  RFCORR_REQUIRE_DATA("tosca/wolf0.off");
  auto dir = test::scratch_dir("geodesic_stages");
  auto mesh_path = test::data_file("tosca/wolf0.off");
  auto fps = dir / "fps.h5", geo = dir / "geo.h5";
  REQUIRE(run(q(test::stage("fps")) + " --mesh " + q(mesh_path) + " --out " + q(fps) + " --set fps.num_samples=8") == 0);
  REQUIRE(run(q(test::stage("geodesics")) + " --mesh " + q(mesh_path) + " --sources " + q(fps) + " --out " + q(geo)) == 0);

  auto wolf = spectral::load_mesh(mesh_path.string());
  auto expected = sampling::farthest_points_euclidean(wolf, 8, 0);
  io::ArtifactReader f(fps.string(), "fps");
  Eigen::VectorXi samples = io::read_vector<int32_t>(f.root(), "samples");
  CHECK(std::vector<int>(samples.data(), samples.data() + samples.size()) == expected.samples);

  io::ArtifactReader g(geo.string(), "geodesics");
  auto d = io::read_matrix<float>(g.root(), "distances", 8, wolf.num_vertices());
  Eigen::MatrixXd lib = geodesic::distance_maps(wolf, expected.samples, geodesic::Method::kHeat);
  CHECK((d.cast<double>() - lib.transpose()).cwiseAbs().maxCoeff() < 1e-4 * lib.maxCoeff());
  CHECK(io::read_attr_string(g.root(), "method") == "heat");
  CHECK(io::read_vector<int64_t>(g.root(), "unreachable").sum() == 0);
}

TEST_CASE("rfcorr-geodesics rejects a source outside the mesh", "[geodesic][stages][data]") {
  RFCORR_REQUIRE_DATA("tosca/wolf0.off");
  auto dir = test::scratch_dir("geodesic_bad_source");
  std::ofstream(dir / "sources.txt") << "0\n4344\n";
  int code = run(q(test::stage("geodesics")) + " --mesh " + q(test::data_file("tosca/wolf0.off")) + " --sources " +
                 q(dir / "sources.txt") + " --out " + q(dir / "out.h5") + " 2>/dev/null");
  CHECK(code == 2);  // InputError
  CHECK_FALSE(std::filesystem::exists(dir / "out.h5"));
  code = run(q(test::stage("geodesics")) + " --mesh " + q(test::data_file("tosca/wolf0.off")) + " --sources " +
             q(dir / "sources.txt") + " --out " + q(dir / "out.h5") + " --set geodesics.method=fast 2>/dev/null");
  CHECK(code == 1);  // UsageError
}

TEST_CASE("rfcorr-symmetry and rfcorr-eval on TOPKIDS kid00 and a TOSCA pair", "[eval][symmetry][stages][data]") {
  RFCORR_REQUIRE_DATA("topkids_lowres/kid00.off");
  RFCORR_REQUIRE_DATA("tosca/wolf0.off");
  auto dir = test::scratch_dir("eval_stages");
  auto kid = test::data_file("topkids_lowres/kid00.off"), shipped = test::data_file("topkids_lowres/kid00_sym.txt");
  REQUIRE(run(q(test::stage("symmetry")) + " --mesh " + q(kid) + " --out " + q(dir / "sym.h5") + " --compare " + q(shipped)) == 0);
  io::ArtifactReader s((dir / "sym.h5").string(), "symmetry");
  CHECK(io::read_attr_double(s.root(), "compare_identical") == 1.0);
  CHECK(io::read_attr_double(s.root(), "mean_residual") < 1e-3);

  // A symmetric flip of kid00 onto itself: zero symmetry-aware error with our map, large plain error.
  Eigen::VectorXi sym = io::read_vector<int32_t>(s.root(), "symmetry");
  {
    std::ofstream map(dir / "flip.txt");
    for (Eigen::Index v = 0; v < sym.size(); ++v) map << sym[v] << "\n";
  }
  REQUIRE(run(q(test::stage("eval")) + " --map " + q(dir / "flip.txt") + " --target " + q(kid) + " --sym " + q(dir / "sym.h5") +
              " --out " + q(dir / "flip.h5") + " --csv " + q(dir / "flip") + " --set eval.num_samples=200 --set eval.label=flip") == 0);
  io::ArtifactReader e((dir / "flip.h5").string(), "eval");
  CHECK(io::read_attr_double(e.root(), "within_005_sym") == 1.0);
  CHECK(io::read_attr_double(e.root(), "within_005") < 0.5);
  CHECK(io::read_attr_int(e.root(), "sampled") == 1);
  CHECK(io::read_vector<int32_t>(e.root(), "vertices").size() == 200);
  std::ifstream curve(dir / "flip.curve.csv");
  std::string header;
  std::getline(curve, header);
  CHECK(header == "x,plain,symmetric");

  // Identity on a TOSCA shape, then both pooled and plotted.
  {
    std::ofstream map(dir / "id.txt");
    for (int v = 0; v < 4344; ++v) map << v << "\n";
  }
  auto wolf = test::data_file("tosca/wolf0.off");
  REQUIRE(run(q(test::stage("eval")) + " --map " + q(dir / "id.txt") + " --target " + q(wolf) + " --out " + q(dir / "id.h5") +
              " --set eval.num_samples=100") == 0);
  io::ArtifactReader id((dir / "id.h5").string(), "eval");
  CHECK(io::read_attr_double(id.root(), "mean") == 0.0);
  bool gnuplot = std::system("gnuplot --version > /dev/null 2>&1") == 0;
  std::string plot = gnuplot ? " --plot " + q(dir / "curves.png") : "";
  REQUIRE(run(q(test::stage("eval")) + " combine " + q(dir / "flip.h5") + " " + q(dir / "id.h5") + " --out " +
              q(dir / "all.h5") + " --csv " + q(dir / "all.csv") + plot) == 0);
  io::ArtifactReader all((dir / "all.h5").string(), "eval-combined");
  CHECK(io::read_attr_int(all.root(), "num_curves") == 2);
  std::ifstream csv(dir / "all.csv");
  std::getline(csv, header);
  CHECK(header == "x,flip plain,flip symmetric,id plain");
  if (gnuplot) CHECK(std::filesystem::file_size(dir / "curves.png") > 1000);
}

TEST_CASE("rfcorr-eval evaluates several maps in one call, one artifact each, and rejects counts that do not fit",
          "[eval][stages]") {
  auto dir = test::scratch_dir("eval_many_stage");
  const auto wolf = test::source_file("data/demo/wolf0.off");
  const int n = 4344;
  {
    std::ofstream id(dir / "id.txt"), far(dir / "far.txt");
    for (int v = 0; v < n; ++v) id << v << "\n", far << (v + n / 2) % n << "\n";
  }
  const std::string common = q(test::stage("eval")) + " --quiet --target " + q(wolf) + " --set eval.num_samples=50";
  REQUIRE(run(common + " --map " + q(dir / "id.txt") + " " + q(dir / "far.txt") + " --label same far --out " +
              q(dir / "a.h5") + " " + q(dir / "b.h5")) == 0);
  io::ArtifactReader a((dir / "a.h5").string(), "eval"), b((dir / "b.h5").string(), "eval");
  CHECK(io::read_attr_string(a.root(), "label") == "same");
  CHECK(io::read_attr_string(b.root(), "label") == "far");
  CHECK(io::read_attr_double(a.root(), "mean") == 0.0);
  CHECK(io::read_attr_double(b.root(), "mean") > 0.0);
  // The same vertices for both, and the far map alone gives what it gave together.
  CHECK(io::read_vector<int32_t>(a.root(), "vertices") == io::read_vector<int32_t>(b.root(), "vertices"));
  REQUIRE(run(common + " --map " + q(dir / "far.txt") + " --out " + q(dir / "c.h5")) == 0);
  io::ArtifactReader c((dir / "c.h5").string(), "eval");
  CHECK(io::read_attr_double(c.root(), "within_010") == io::read_attr_double(b.root(), "within_010"));
  CHECK(io::read_attr_double(c.root(), "mean") == Approx(io::read_attr_double(b.root(), "mean")).epsilon(1e-9));

  // Two maps, one output: a usage error that says what to fix, and nothing written.
  const auto err = dir / "err.txt";
  CHECK(run(common + " --map " + q(dir / "id.txt") + " " + q(dir / "far.txt") + " --out " + q(dir / "d.h5") + " 2> " +
            q(err)) == 1);
  CHECK(test::slurp(err).find("one --out per --map") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "d.h5"));
  CHECK(run(common + " --map " + q(dir / "id.txt") + " " + q(dir / "far.txt") + " --label one --out " + q(dir / "d.h5") +
            " " + q(dir / "e.h5") + " 2> " + q(err)) == 1);
  CHECK(test::slurp(err).find("--label") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "d.h5"));
}
