// faust_r-partial in small (pipelines/faust_r-partial-quick.json): rfcorr-discretise-dataset cuts and holes
// FAUST_r shapes, the parts' common points checked against the shapes' own; then forests without and with
// parts in training map the parts to the whole reference, evaluated where the parts have common points.
#include <catch2/catch.hpp>

#include "correspondence/correspondence.hpp"
#include "mesh/geometry.hpp"
#include "mesh/read.hpp"
#include "pipeline/summary.hpp"
#include "test_support.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {

int make_parts(const fs::path& dir, const std::string& shapes, const std::string& variants, const std::string& table) {
  const fs::path tool = fs::path(RFCORR_EXPERIMENTS_DIR) / "rfcorr-discretise-dataset";
  return test::run(test::q(tool) + " --input " + test::q(test::data_file("faust_r")) + " --out " +
                       test::q(dir / "data" / "faust_r_discretised") + " --shapes " + shapes + " --variants " + variants +
                       " --table " + table,
                   dir / ("dataset." + table + ".log"));
}

}  // namespace

TEST_CASE("faust_r-partial in small: parts with exact common points, mapped to the whole reference by forests "
          "without and with parts in training", "[e2e][data]") {
  RFCORR_REQUIRE_DATA("faust_r/corres/tr_reg_081.sym.vts");
  auto dir = test::scratch_dir("e2e_partial");
  INFO("see " << dir.string());
  REQUIRE(make_parts(dir, "tr_reg_000", "cut55", "a.csv") == 0);
  REQUIRE(make_parts(dir, "tr_reg_011", "cut75", "b.csv") == 0);
  REQUIRE(make_parts(dir, "tr_reg_022", "holes15", "c.csv") == 0);
  REQUIRE(make_parts(dir, "tr_reg_080..tr_reg_081", "cut60,holes10", "parts.csv") == 0);
  const fs::path data = dir / "data" / "faust_r_discretised";
  CHECK(fs::exists(data / "parts.csv"));
  CHECK_FALSE(fs::exists(data / "variants.csv"));

  // A part's common point is its own vertex at the original's vertex of that point, or absent with it.
  for (const std::string stem : {"tr_reg_080.cut60", "tr_reg_081.holes10"}) {
    INFO(stem);
    const std::string name = stem.substr(0, stem.find('.'));
    const mesh::TriMesh orig = mesh::read_mesh(test::data_file("faust_r/" + name + ".off").string());
    const mesh::TriMesh part = mesh::read_mesh((data / (stem + ".off")).string());
    const auto original = correspondence::read_common_points(test::data_file("faust_r/corres/" + name + ".vts").string(),
                                                             orig.num_vertices(), 1);
    const auto points = correspondence::read_common_points((data / "corres" / (stem + ".vts")).string(),
                                                           part.num_vertices(), 1, long(original.size()));
    long absent = 0;
    for (size_t k = 0; k < points.size(); ++k) {
      if (points[k] < 0) {
        ++absent;
        continue;
      }
      REQUIRE(part.V.row(points[k]) == orig.V.row(original[k]));
    }
    const double kept = mesh::surface_area(part) / mesh::surface_area(orig);
    CHECK(kept < 0.92);
    CHECK(kept > 0.5);
    // The common points are spread over the shape: about the removed share of them is absent.
    CHECK(std::abs(double(absent) / double(points.size()) - (1 - kept)) < 0.15);
  }

  const fs::path out = dir / "out";
  const std::string plan = test::q(test::stage("plan")) + " --quiet --pipeline " +
                           test::q(test::source_file("pipelines/faust_r-partial-quick.json")) + " --data " +
                           test::q(dir / "data") + " --out " + test::q(out) + " --bin " + test::q(RFCORR_BIN_DIR) +
                           " --defaults " + test::q(test::source_file("configs/default.json"));
  REQUIRE(test::run(plan, dir / "plan.log") == 0);
  REQUIRE(test::run("make -s -j2 -f " + test::q(out / "plan.mk") + " all > " + test::q(dir / "make.log"), dir / "make.log.err") == 0);
  std::map<std::string, pipeline::CurveRow> rows;
  for (const auto& r : pipeline::read_curve_table((out / "table.csv").string())) rows[r.curve + " " + r.errors] = r;
  for (const std::string run : {"orig", "parts", "orig-trained", "parts-trained"})
    for (const std::string method : {"forest", "regularized", "zoomout"}) {
      const std::string key = run + "/" + method + " plain";
      INFO(key);
      REQUIRE(rows.count(key));
      CHECK(rows[key].evaluations == 2);
      CHECK(rows[key].vertices == 600);
      REQUIRE(rows[key].covered_truth >= 0);
      // The whole shapes' truth covers the whole reference, the parts' visibly less.
      if (run.rfind("orig", 0) == 0) CHECK(rows[key].covered_truth > 0.95);
      else CHECK(rows[key].covered_truth < 0.9);
    }
  // The whole shapes' maps cover the reference; the refinement (partial ZoomOut, keeping the input where it
  // moved it little) improves on the forest's labels of the parts.
  for (const std::string run : {"orig", "orig-trained"}) CHECK(rows[run + "/zoomout plain"].covered > 0.95);
  for (const std::string run : {"parts", "parts-trained"})
    CHECK(rows[run + "/zoomout plain"].within_005 > rows[run + "/forest plain"].within_005);
  const std::string summary = test::slurp(out / "summary.md");
  CHECK(summary.find("covered / truth's") != std::string::npos);
}
