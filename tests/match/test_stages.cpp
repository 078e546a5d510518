// rfcorr-gtmatch and rfcorr-fmap run as built: matching without a reference (paper Sec. 3.2) on two wolf poses
// the forest never saw, and bad inputs.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fmap/map_io.hpp"
#include "io/artifact.hpp"
#include "io/hdf5.hpp"
#include "spectral/spectrum.hpp"
#include "test_support.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;
using test::q;
using test::run;

namespace {
// Spectra, WKS tables and predictions of the three demo wolves, with a forest trained on wolf0 only.
// Each test case gets its own folder: ctest runs the cases of this file side by side.
struct WolfArtifacts {
  explicit WolfArtifacts(const std::string& name) : dir(test::scratch_dir("match_stages/" + name)) { make(); }
  fs::path dir;
  fs::path err = dir / "err.txt";
  fs::path spectrum(int i) const { return dir / ("wolf" + std::to_string(i) + ".spectrum.h5"); }
  fs::path wks(int i) const { return dir / ("wolf" + std::to_string(i) + ".wks.h5"); }
  fs::path pred(int i) const { return dir / ("wolf" + std::to_string(i) + ".pred.h5"); }
  fs::path forest = dir / "forest.h5", fps = dir / "wolf1.fps.h5";

  void make() {
    for (int i = 0; i < 3; ++i) {
      const fs::path mesh = test::source_file("data/demo/wolf" + std::to_string(i) + ".off");
      REQUIRE(run(q(test::stage("spectrum")) + " --quiet --mesh " + q(mesh) + " --out " + q(spectrum(i)), err) == 0);
      REQUIRE(run(q(test::stage("wks")) + " --quiet --spectrum " + q(spectrum(i)) + " --out " + q(wks(i)), err) == 0);
    }
    REQUIRE(run(q(test::stage("train")) + " --quiet --wks " + q(wks(0)) + " --set train.num_trees=8 --out " + q(forest), err) == 0);
    for (int i = 1; i < 3; ++i)
      REQUIRE(run(q(test::stage("predict")) + " --quiet --forest " + q(forest) + " --wks " + q(wks(i)) + " --out " + q(pred(i)), err) == 0);
    REQUIRE(run(q(test::stage("fps")) + " --quiet --mesh " + q(spectrum(1)) + " --out " + q(fps), err) == 0);
  }
  std::string gtmatch(const fs::path& samples, const fs::path& out) const {
    return q(test::stage("gtmatch")) + " --quiet --test " + q(spectrum(1)) + " --reference " + q(spectrum(2)) +
           " --prediction " + q(pred(1)) + " --reference-prediction " + q(pred(2)) + " --samples " + q(samples) +
           " --out " + q(out);
  }
  std::string fmap(const fs::path& matches, const fs::path& out) const {
    return q(test::stage("fmap")) + " --quiet --test " + q(spectrum(1)) + " --reference " + q(spectrum(2)) +
           " --prediction " + q(pred(1)) + " --reference-prediction " + q(pred(2)) + " --matches " + q(matches) +
           " --out " + q(out);
  }
};

// Fraction of wolf1's vertices mapped within `radius` (unit-area units) of their true image on wolf2 (the
// poses share their vertex order).
double fraction_within(const fs::path& fmap_file, const std::string& dataset, const spectral::Spectrum& wolf2,
                       double radius) {
  io::ArtifactReader in(fmap_file.string(), "");
  Eigen::VectorXi map = io::read_vector<int32_t>(in.root(), dataset, wolf2.num_vertices());
  int close = 0;
  for (int v = 0; v < map.size(); ++v) close += (wolf2.mesh.V.row(map[v]) - wolf2.mesh.V.row(v)).norm() <= radius;
  return double(close) / double(map.size());
}
}  // namespace

TEST_CASE("matching without a reference: two unseen wolf poses, far better than chance", "[match][stages]") {
  WolfArtifacts a("reference_free");
  const fs::path matches = a.dir / "matches.h5", fmap = a.dir / "fmap.h5";
  REQUIRE(run(a.gtmatch(a.fps, matches), a.err) == 0);
  REQUIRE(run(a.fmap(matches, fmap), a.err) == 0);
  const auto wolf2 = spectral::read_spectrum(a.spectrum(2).string());
  // Chance: a uniformly random vertex lies within 0.1 of a point for ~3% of a unit-area surface.
  const double regularised = fraction_within(fmap, "map", wolf2, 0.1);
  const double forest = fraction_within(fmap, "map_forest", wolf2, 0.1);
  INFO("within 0.1: regularised " << regularised << ", forest " << forest);
  CHECK(regularised >= 0.6);
  CHECK(regularised > forest);
}

TEST_CASE("gtmatch and fmap reject inputs that do not fit, naming the file", "[match][stages]") {
  WolfArtifacts a("bad_inputs");
  // Samples of another shape: a vertex index beyond wolf1's.
  const fs::path bad_samples = a.dir / "bad.fps.txt";
  std::ofstream(bad_samples) << "0\n1000000\n";
  const fs::path matches = a.dir / "matches.h5";
  CHECK(run(a.gtmatch(bad_samples, matches), a.err) == 2);
  CHECK(test::slurp(a.err).find("bad.fps.txt") != std::string::npos);
  CHECK_FALSE(fs::exists(matches));
  // A prediction file that is not there.
  const std::string mismatched = q(test::stage("fmap")) + " --quiet --test " + q(a.spectrum(1)) + " --reference " +
                                 q(a.spectrum(2)) + " --prediction " + q(a.dir / "missing.pred.h5") + " --out " +
                                 q(a.dir / "fmap.h5");
  CHECK(run(mismatched, a.err) != 0);
  CHECK(test::slurp(a.err).find("missing.pred.h5") != std::string::npos);
  CHECK_FALSE(fs::exists(a.dir / "fmap.h5"));
}

TEST_CASE("the stages' process tuning (huge pages, one OpenBLAS thread, re-execution) changes no result",
          "[match][stages]") {
  WolfArtifacts a("tuning");
  const fs::path tuned = a.dir / "tuned.h5", plain = a.dir / "plain.h5";
  const fs::path tuned_fmap = a.dir / "tuned.fmap.h5", plain_fmap = a.dir / "plain.fmap.h5";
  // The heat solves of both stages go through CHOLMOD's supernodal solves, i.e. through BLAS.
  REQUIRE(run(a.gtmatch(a.fps, tuned), a.err) == 0);
  REQUIRE(run(a.fmap(tuned, tuned_fmap), a.err) == 0);
  REQUIRE(run("RFCORR_NO_TUNING=1 " + a.gtmatch(a.fps, plain), a.err) == 0);
  REQUIRE(run("RFCORR_NO_TUNING=1 " + a.fmap(tuned, plain_fmap), a.err) == 0);
  io::ArtifactReader t(tuned.string(), ""), p(plain.string(), "");
  for (const char* name : {"p", "q"})
    CHECK(io::read_vector<int32_t>(t.root(), name, -1) == io::read_vector<int32_t>(p.root(), name, -1));
  CHECK(io::read_vector<double>(t.root(), "weight", -1) == io::read_vector<double>(p.root(), "weight", -1));
  io::ArtifactReader tf(tuned_fmap.string(), ""), pf(plain_fmap.string(), "");
  for (const char* name : {"map", "map_forest"})
    CHECK(io::read_vector<int32_t>(tf.root(), name, -1) == io::read_vector<int32_t>(pf.root(), name, -1));
}

TEST_CASE("fmap.pred_map=false skips C_pred's point map and changes nothing else", "[match][stages]") {
  WolfArtifacts a("pred_map");
  const fs::path matches = a.dir / "matches.h5", with = a.dir / "with.fmap.h5", without = a.dir / "without.fmap.h5";
  REQUIRE(run(a.gtmatch(a.fps, matches), a.err) == 0);
  REQUIRE(run(a.fmap(matches, with), a.err) == 0);
  REQUIRE(run(a.fmap(matches, without) + " --set fmap.pred_map=false", a.err) == 0);
  io::ArtifactReader w(with.string(), "fmap"), wo(without.string(), "fmap");
  CHECK(w.root().has("map_pred"));
  CHECK_FALSE(wo.root().has("map_pred"));
  for (const char* name : {"map", "map_forest"})
    CHECK(io::read_vector<int32_t>(w.root(), name, -1) == io::read_vector<int32_t>(wo.root(), name, -1));
  CHECK(io::read_matrix<double>(w.root(), "C") == io::read_matrix<double>(wo.root(), "C"));
}

TEST_CASE("rfcorr-affinity compares Aubry's per-energy WKS whatever the tables' normalisation", "[match][stages]") {
  WolfArtifacts a("affinity_normalisation");  // its tables are unnormalised (wks.normalisation = none)
  auto affinity = [&](const fs::path& test, const fs::path& reference, const fs::path& out) {
    return q(test::stage("affinity")) + " --quiet --test " + q(test) + " --reference " + q(reference) + " --out " + q(out);
  };
  fs::path per_energy[3];
  for (int i : {1, 2}) {
    per_energy[i] = a.dir / ("wolf" + std::to_string(i) + ".per_energy.wks.h5");
    REQUIRE(run(q(test::stage("wks")) + " --quiet --spectrum " + q(a.spectrum(i)) +
                    " --set wks.normalisation=per_energy --out " + q(per_energy[i]), a.err) == 0);
  }
  const fs::path from_none = a.dir / "none.affinity.h5", from_per_energy = a.dir / "per_energy.affinity.h5";
  REQUIRE(run(affinity(a.wks(1), a.wks(2), from_none), a.err) == 0);
  REQUIRE(run(affinity(per_energy[1], per_energy[2], from_per_energy), a.err) == 0);
  io::ArtifactReader n(from_none.string(), "prediction"), p(from_per_energy.string(), "prediction");
  const io::CsrMatrix xn = io::read_csr(n.root(), "X"), xp = io::read_csr(p.root(), "X");
  REQUIRE(xn.indptr == xp.indptr);
  // The same descriptors up to float rounding (divided here, computed divided there): neighbours may swap
  // only where two distances tie to rounding.
  std::int64_t same = 0;
  for (std::size_t i = 0; i < xn.indices.size(); ++i) same += xn.indices[i] == xp.indices[i];
  CHECK(double(same) >= 0.995 * double(xn.indices.size()));
}

TEST_CASE("rfcorr-fmap unsupervised maps two unseen wolf poses without training, and rfcorr-refine choose keeps the "
          "map its confidence trusts more", "[match][stages]") {
  WolfArtifacts a("unsupervised");
  const fs::path start = a.dir / "u.start.h5", refined = a.dir / "u.h5", mirrored = a.dir / "mirror.h5";
  REQUIRE(run(q(test::stage("fmap")) + " unsupervised --quiet --test " + q(a.spectrum(1)) + " --reference " +
                  q(a.spectrum(2)) + " --test-wks " + q(a.wks(1)) + " --reference-wks " + q(a.wks(2)) + " --out " + q(start),
              a.err) == 0);
  REQUIRE(run(q(test::stage("refine")) + " --quiet --test " + q(a.spectrum(1)) + " --reference " + q(a.spectrum(2)) +
                  " --map " + q(start) + " --out " + q(refined), a.err) == 0);
  const auto wolf2 = spectral::read_spectrum(a.spectrum(2).string());
  const double before = fraction_within(start, "map", wolf2, 0.1), after = fraction_within(refined, "map", wolf2, 0.1);
  INFO("within 0.1: unsupervised " << before << ", after ZoomOut " << after);
  CHECK(before > 0.3);  // chance: ~3%
  CHECK(after > 0.6);

  // A mirrored copy of the refined map (wolf2's symmetry through its vertex order is not known here: map every
  // vertex to the image of its mirror on wolf1, found by the symmetry stage).
  const fs::path sym1 = a.dir / "wolf1.sym.h5";
  REQUIRE(run(q(test::stage("symmetry")) + " --quiet --mesh " + q(a.spectrum(1)) + " --out " + q(sym1), a.err) == 0);
  io::ArtifactReader s(sym1.string(), "");
  const Eigen::VectorXi mirror = io::read_vector<int32_t>(s.root(), "symmetry", wolf2.num_vertices());
  Eigen::VectorXi good;
  {
    io::ArtifactReader in(refined.string(), "");
    good = io::read_vector<int32_t>(in.root(), "map", wolf2.num_vertices());
  }
  const fs::path raw = a.dir / "mirror.raw.h5";  // the mirrored map without a confidence
  {
    std::vector<int> m(size_t(good.size()));
    for (int v = 0; v < good.size(); ++v) m[size_t(v)] = good[mirror[v]];
    io::ArtifactWriter w(raw.string(), io::Provenance{"map", "rfcorr-test", nlohmann::json::object(), {}});
    fmap::write_point_map(w.root(), "map", m);
    w.commit();
  }
  // Its confidence through rfcorr-refine keeping the input (one last step at k_end, which keeps its side).
  REQUIRE(run(q(test::stage("refine")) + " --quiet --test " + q(a.spectrum(1)) + " --reference " + q(a.spectrum(2)) +
                  " --map " + q(raw) + " --set refine.keep_input_within=100 --out " + q(mirrored),
              a.err) == 0);
  const fs::path chosen = a.dir / "chosen.h5";
  const std::string choose = q(test::stage("refine")) + " choose --quiet --reference " + q(a.spectrum(2)) + " --map " +
                             q(mirrored) + " " + q(refined) + " --label mirrored right --out " + q(chosen);
  REQUIRE(run(choose, a.err) == 0);
  io::ArtifactReader c(chosen.string(), "");
  CHECK(io::read_attr_string(c.root(), "chosen") == "right");
  CHECK(io::read_vector<int32_t>(c.root(), "map", wolf2.num_vertices()) == good);
  // Labels that do not fit the maps, and a map without a confidence, are refused before anything is written.
  const fs::path none = a.dir / "none.h5";
  CHECK(run(q(test::stage("refine")) + " choose --quiet --reference " + q(a.spectrum(2)) + " --map " + q(refined) +
                " --label a b --out " + q(none), a.err) != 0);
  CHECK(test::slurp(a.err).find("--label: 2 labels for 1 maps") != std::string::npos);
  CHECK(run(q(test::stage("refine")) + " choose --quiet --reference " + q(a.spectrum(2)) + " --map " + q(raw) +
                " --out " + q(none), a.err) != 0);
  CHECK(test::slurp(a.err).find("mirror.raw.h5") != std::string::npos);
  CHECK_FALSE(fs::exists(none));
}
