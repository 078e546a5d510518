// faust_r-subjects in small (pipelines/faust_r-subjects-quick.json): a forest of one labelled person, pairs of
// unseen people matched directly; every pair completes with valid maps, beside the unsupervised map and the
// map the confidence trusts more.
#include <catch2/catch.hpp>

#include <map>

#include "fmap/map_io.hpp"
#include "io/artifact.hpp"
#include "io/hdf5.hpp"
#include "pipeline/summary.hpp"
#include "test_support.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

TEST_CASE("faust_r-subjects in small: one labelled person, every pair of unseen people completed, the chosen map "
          "one of the ZoomOut and unsupervised maps", "[e2e][data]") {
  RFCORR_REQUIRE_DATA("faust_r/corres/tr_reg_097.sym.vts");
  auto dir = test::scratch_dir("e2e_subjects");
  INFO("see " << dir.string());
  const fs::path out = dir / "out";
  const std::string plan = test::q(test::stage("plan")) + " --quiet --pipeline " +
                           test::q(test::source_file("pipelines/faust_r-subjects-quick.json")) + " --data " +
                           test::q(test::data_file("")) + " --out " + test::q(out) + " --bin " + test::q(RFCORR_BIN_DIR) +
                           " --defaults " + test::q(test::source_file("configs/default.json"));
  REQUIRE(test::run(plan, dir / "plan.log") == 0);
  REQUIRE(test::run("make -s -j2 -f " + test::q(out / "plan.mk") + " all > " + test::q(dir / "make.log"), dir / "make.log.err") == 0);
  std::map<std::string, pipeline::CurveRow> rows;
  for (const auto& r : pipeline::read_curve_table((out / "table.csv").string())) rows[r.curve + " " + r.errors] = r;
  for (const std::string method : {"forest", "regularized", "zoomout", "unsupervised", "chosen"}) {
    const std::string key = "subjects1/" + method + " plain";
    INFO(key);
    REQUIRE(rows.count(key));
    CHECK(rows[key].evaluations == 6);  // every pair of the four shapes
    CHECK(rows[key].vertices == 1800);
  }
  // Per pair, the chosen map is the ZoomOut map or the unsupervised one, as its record says, and never the one
  // of the lower confidence beyond the tie.
  const fs::path runs = out / "work" / "runs" / "subjects1";
  int pairs = 0;
  for (const auto& entry : fs::directory_iterator(runs)) {
    const std::string name = entry.path().filename().string();
    if (name.size() < 11 || name.compare(name.size() - 10, 10, ".chosen.h5") != 0) continue;
    ++pairs;
    const std::string stem = name.substr(0, name.size() - 10);
    io::ArtifactReader in(entry.path().string(), "");
    const std::string kept = io::read_attr_string(in.root(), "chosen");
    REQUIRE((kept == "zoomout" || kept == "unsupervised"));
    const fs::path zoomout = runs / (stem + ".zoomout.h5"), unsupervised = out / "work" / "unsupervised" / (stem + ".unsupervised.h5");
    REQUIRE(fs::exists(unsupervised));
    const auto chosen_map = fmap::read_point_map(entry.path().string(), "map");
    CHECK(chosen_map == fmap::read_point_map((kept == "zoomout" ? zoomout : unsupervised).string(), "map"));
    fmap::MapConfidence cz, cu;
    REQUIRE(fmap::read_map_confidence(zoomout.string(), "map", cz));
    REQUIRE(fmap::read_map_confidence(unsupervised.string(), "map", cu));
    const auto& k = kept == "zoomout" ? cz : cu;
    CHECK(k.value >= std::max(cz.value, cu.value) - 0.05);
  }
  CHECK(pairs == 6);
  REQUIRE(std::system(("make -q -f " + test::q(out / "plan.mk") + " all").c_str()) == 0);
}
