#include <catch2/catch.hpp>

#include <fstream>

#include "eval/output.hpp"
#include "pipeline/summary.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;

TEST_CASE("the summary counts flipped and mirrored matchings beside plain and symmetric figures",
          "[pipeline][eval]") {
  // Four matchings of 10 vertices: right (plain = symmetric), one region mirrored (3 of 10), mostly mirrored
  // (8 of 10), and a poor but unmirrored one (plain = symmetric, both bad).
  auto make = [](const std::string& path, int mirrored_vertices, double base) {
    eval::StoredEval e{path, "regularized", {}, {}};
    for (int i = 0; i < 10; ++i) {
      e.error_sym.push_back(base);
      e.error.push_back(i < mirrored_vertices ? 0.4 : base);
    }
    return e;
  };
  std::vector<eval::StoredEval> evals = {make("a", 0, 0.01), make("b", 3, 0.01), make("c", 8, 0.01), make("d", 0, 0.2)};
  evals.push_back({"e", "wks", {0.01, 0.4}, {}});  // no symmetry map: no flip count
  const auto curves = eval::combine(evals, 0.25, 6);
  REQUIRE(curves.size() == 2);
  CHECK(curves[0].flipped == 2);
  CHECK(curves[0].mirrored == 1);
  CHECK(curves[0].summary.within_005 == Approx(19.0 / 40));
  CHECK(curves[0].summary_sym.within_005 == Approx(30.0 / 40));

  const auto dir = test::scratch_dir("summary_flips");
  const std::string table = (dir / "table.csv").string();
  eval::write_combined_table(table, curves);
  const auto rows = pipeline::read_curve_table(table);
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].curve == "regularized");
  CHECK(rows[0].errors == "plain");
  CHECK(rows[0].flipped == 2);
  CHECK(rows[0].mirrored == 1);
  CHECK(rows[1].errors == "symmetric");
  CHECK(rows[2].curve == "wks");
  CHECK(rows[2].flipped == -1);

  const std::string md = (dir / "summary.md").string();
  pipeline::write_summary(nlohmann::json{{"name", "flips"}}, "p.json", table, md);
  const std::string text = test::slurp(md);
  CHECK_THAT(text, Catch::Contains("flipped / mirrored"));
  CHECK_THAT(text, Catch::Contains("| regularized | plain | 4 | 40 |"));
  CHECK_THAT(text, Catch::Contains("| 2 / 1 |"));
  CHECK_THAT(text, Catch::Contains("| regularized | symmetric | 4 | 40 |"));

  // A table from before the flip counts still reads.
  std::ofstream(dir / "old.csv") << "curve,errors,evaluations,vertices,mean,within_0.05,within_0.10,auc\n"
                                    "regularized,symmetric,2,10,0.01,0.9,1,0.2\n";
  const auto old = pipeline::read_curve_table((dir / "old.csv").string());
  REQUIRE(old.size() == 1);
  CHECK(old[0].flipped == -1);
  std::ofstream(dir / "bad.csv") << "curve,errors,evaluations,vertices,mean,within_0.05,within_0.10,auc,flipped,mirrored\n"
                                    "regularized,plain,2,10,0.01,0.9,1,0.2\n";
  CHECK_THROWS_AS(pipeline::read_curve_table((dir / "bad.csv").string()), InputError);
}

TEST_CASE("the summary counts failed matchings and those the map's confidence flagged", "[pipeline][eval]") {
  // Four matchings of 10 vertices: good and not flagged, good but flagged, failed and flagged, failed and not;
  // and a curve whose maps carry no confidence (the forest's labels).
  auto make = [](const std::string& label, int right, int flagged) {
    eval::StoredEval e{label, label, {}, {}};
    for (int i = 0; i < 10; ++i) e.error.push_back(i < right ? 0.01 : 0.3);
    e.map_flagged = flagged;
    return e;
  };
  const std::vector<eval::StoredEval> evals = {make("zoomout", 9, 0), make("zoomout", 6, 1), make("zoomout", 2, 1),
                                               make("zoomout", 4, 0), make("forest", 3, -1)};
  const auto curves = eval::combine(evals, 0.25, 6);
  REQUIRE(curves.size() == 2);
  CHECK(curves[0].failed == 2);
  CHECK(curves[0].flagged == 2);
  CHECK(curves[0].failed_flagged == 1);
  CHECK(curves[1].failed == 1);
  CHECK(curves[1].flagged == -1);

  const auto dir = test::scratch_dir("summary_confidence");
  const std::string table = (dir / "table.csv").string();
  eval::write_combined_table(table, curves);
  const auto rows = pipeline::read_curve_table(table);
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].failed == 2);
  CHECK(rows[0].flagged == 2);
  CHECK(rows[0].failed_flagged == 1);
  CHECK(rows[1].failed == 1);
  CHECK(rows[1].flagged == -1);
  const std::string md = (dir / "summary.md").string();
  pipeline::write_summary(nlohmann::json{{"name", "confidence"}}, "p.json", table, md);
  const std::string text = test::slurp(md);
  CHECK_THAT(text, Catch::Contains("failed / flagged / both"));
  CHECK_THAT(text, Catch::Contains("| 2 / 2 / 1 |"));
}

TEST_CASE("the summary links the viewer page of every export, relative to itself", "[pipeline]") {
  const auto dir = test::scratch_dir("summary_pages");
  std::ofstream(dir / "table.csv") << "curve,errors,evaluations,vertices,mean,within_0.05,within_0.10,auc\n"
                                      "regularized,symmetric,2,10,0.01,0.9,1,0.2\n";
  const nlohmann::json pipeline = {
      {"name", "pages"},
      {"export", {{{"run", "wolf"}, {"test", "wolf2"}, {"method", "regularized"}}, {{"run", "cats"}, {"test", "cat3"}, {"method", "zoomout"}}}}};
  const std::string md = (dir / "summary.md").string(), table = (dir / "table.csv").string();
  pipeline::write_summary(pipeline, "p.json", table, md, nlohmann::json::object(), true);
  const std::string text = test::slurp(md);
  CHECK_THAT(text, Catch::Contains("- [wolf2, regularized](export/wolf2.regularized.html): `export/wolf2.regularized.test.ply` and "
                                   "`export/wolf2.regularized.reference.ply` (run wolf)\n"));
  CHECK_THAT(text, Catch::Contains("- [cat3, zoomout](export/cat3.zoomout.html): "));
  // Without the pages (a build without three.js) the PLY pairs alone, and no link.
  pipeline::write_summary(pipeline, "p.json", table, md, nlohmann::json::object(), false);
  const std::string plain = test::slurp(md);
  CHECK_THAT(plain, Catch::Contains("- `export/wolf2.regularized.test.ply` and `export/wolf2.regularized.reference.ply` (run wolf)\n"));
  CHECK(plain.find(".html") == std::string::npos);
}
