// The whole pipeline, end to end, on the embedded demo data (the README's command 1): plan, make, every stage
// for real, the summary; and its results against the recorded ones. With RFCORR_SLOW_TESTS=1 the same for
// tosca-quick on the shared TOSCA.
#include <catch2/catch.hpp>

#include <fstream>

#include "eval/colorize_html.hpp"
#include "golden.hpp"
#include "mesh/read.hpp"
#include "pipeline/summary.hpp"
#include "test_support.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

TEST_CASE("the demo runs end to end, regularisation beats the forest's labels, and its results are the recorded ones",
          "[e2e][golden]") {
  auto dir = test::scratch_dir("e2e_demo");
  auto pipeline = test::source_file("pipelines/demo.json");
  auto out = dir / "out";
  std::string plan = "'" + test::stage("plan").string() + "' --quiet --pipeline '" + pipeline.string() + "' --data '" +
                     test::source_file("data/demo").string() + "' --out '" + out.string() + "' --bin '" + RFCORR_BIN_DIR +
                     "' --defaults '" + test::source_file("configs/default.json").string() + "'";
  REQUIRE(std::system(plan.c_str()) == 0);
  std::string make = "make -s -j2 -f '" + (out / "plan.mk").string() + "' all > '" + (dir / "make.log").string() + "' 2>&1";
  INFO("see " << (dir / "make.log").string());
  REQUIRE(std::system(make.c_str()) == 0);
  REQUIRE(fs::exists(out / "summary.md"));
  REQUIRE(fs::exists(out / "curves.png"));
  auto rows = pipeline::read_curve_table((out / "table.csv").string());
  std::map<std::string, pipeline::CurveRow> plain, sym;
  for (const auto& r : rows) (r.errors == "plain" ? plain : sym)[r.curve] = r;
  for (std::string m : {"forest", "regularized", "zoomout", "wks"}) {
    INFO(m);
    REQUIRE(plain.count(m));
    REQUIRE(sym.count(m));
    CHECK(plain[m].evaluations == 3);  // centaur4, centaur5, wolf2
    CHECK(plain[m].vertices == 3000);  // eval.num_samples per test
    CHECK(sym[m].within_005 >= plain[m].within_005);  // symmetric errors are never larger
    CHECK(plain[m].within_010 >= plain[m].within_005);
  }
  // Regularisation makes the forest's pointwise labels consistent: fewer large errors.
  CHECK(plain["regularized"].mean < plain["forest"].mean);
  CHECK(sym["regularized"].within_010 >= sym["forest"].within_010);
  CHECK(sym["regularized"].within_010 >= 0.9);
  // The coloured pair of the export: wolf2 and the reference wolf0, as their spectra's meshes.
  for (const char* ply : {"wolf2.regularized.test.ply", "wolf2.regularized.reference.ply"}) {
    INFO(ply);
    REQUIRE(fs::exists(out / "export" / ply));
    CHECK(mesh::read_mesh((out / "export" / ply).string()).num_vertices() == 4344);
  }
  // Its viewer page, linked from the summary (where this build has three.js to inline).
  if (!eval::default_three_js_path().empty()) {
    REQUIRE(fs::exists(out / "export" / "wolf2.regularized.html"));
    CHECK_THAT(test::slurp(out / "export" / "wolf2.regularized.html"), Catch::Contains("<title>demo: wolf2 -&gt; wolf0 (regularized)</title>"));
    CHECK_THAT(test::slurp(out / "summary.md"), Catch::Contains("[wolf2, regularized](export/wolf2.regularized.html)"));
  } else {
    CHECK(!fs::exists(out / "export" / "wolf2.regularized.html"));
  }
  // A second make has nothing left to do.
  REQUIRE(std::system(("make -q -f '" + (out / "plan.mk").string() + "' all").c_str()) == 0);
  test::check_against_golden(out / "table.csv", test::source_file("tests/e2e/golden/demo.table.csv"));
}

TEST_CASE("tosca-quick's results are the recorded ones (with RFCORR_SLOW_TESTS=1)",
          "[e2e][golden][data][slow]") {
  const char* slow = std::getenv("RFCORR_SLOW_TESTS");
  if (!slow || std::string(slow) != "1") {
    std::cout << "RFCORR-SKIP: tosca-quick runs only with RFCORR_SLOW_TESTS=1 (7 to 20 minutes on 2 cores; "
                 "ctest -R tosca-quick)" << std::endl;
    return;
  }
  RFCORR_REQUIRE_DATA("tosca/wolf2.off");
  auto dir = test::scratch_dir("e2e_tosca_quick");
  auto out = dir / "out";
  std::string plan = "'" + test::stage("plan").string() + "' --quiet --pipeline '" +
                     test::source_file("pipelines/tosca-quick.json").string() + "' --data '" + test::data_file("").string() +
                     "' --out '" + out.string() + "' --bin '" + RFCORR_BIN_DIR + "' --defaults '" +
                     test::source_file("configs/default.json").string() + "'";
  REQUIRE(std::system(plan.c_str()) == 0);
  std::string make = "OMP_NUM_THREADS=1 make -s -j2 -f '" + (out / "plan.mk").string() + "' all > '" +
                     (dir / "make.log").string() + "' 2>&1";
  INFO("see " << (dir / "make.log").string());
  REQUIRE(std::system(make.c_str()) == 0);
  test::check_against_golden(out / "table.csv", test::source_file("tests/e2e/golden/tosca-quick.table.csv"));
}
