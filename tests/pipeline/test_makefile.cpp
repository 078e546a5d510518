#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "pipeline/makefile.hpp"
#include "pipeline/plan.hpp"
#include "test_support.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {
// Stand-ins for the stages: each writes its --out (or --table, or --out-test, --out-reference and --html) and
// logs its call; rfcorr-plan is the real one.
fs::path fake_bin(const fs::path& dir) {
  auto bin = dir / "bin";
  fs::create_directories(bin);
  const char* script =
      "#!/bin/sh\n"
      "out=''; csv=''; pair=''; prev=''; in_out=''\n"
      "for a in \"$@\"; do case \"$a\" in --*) in_out='';; *) [ -n \"$in_out\" ] && out=\"$out $a\";; esac\n"
      "  [ \"$a\" = --out ] && in_out=1; [ \"$prev\" = --table ] && csv=$a;\n"
      "  case \"$prev\" in --out-test|--out-reference|--html) pair=\"$pair $a\";; esac; prev=$a; done\n"
      "echo \"$(basename $0) $out\" >> \"$(dirname $0)/calls.log\"\n"
      "[ -n \"$FAIL\" ] && case \"$out\" in *$FAIL*) exit 3;; esac\n"
      "if [ -n \"$pair\" ]; then for f in $pair; do echo done > \"$f\"; done; exit 0; fi\n"
      "if [ -n \"$csv\" ]; then\n"
      "  printf 'curve,errors,evaluations,vertices,mean,within_0.05,within_0.10,auc\\nregularized,symmetric,2,10,0.01,0.9,1,0.2\\n' > $csv\n"
      "  exit 0\n"
      "fi\n"
      "for f in $out; do echo done > \"$f.tmp\" && mv \"$f.tmp\" \"$f\"; done\n";
  for (std::string stage : {"spectrum", "wks", "train", "predict", "fps", "symmetry", "gtmatch", "fmap", "refine", "eval", "affinity", "colorize"}) {
    auto p = bin / ("rfcorr-" + stage);
    std::ofstream(p) << script;
    fs::permissions(p, fs::perms::owner_all);
  }
  fs::create_symlink(test::stage("plan"), bin / "rfcorr-plan");
  return bin;
}

int count_calls(const fs::path& bin, const std::string& stage) {
  std::ifstream in(bin / "calls.log");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.rfind("rfcorr-" + stage + " ", 0) == 0;
  return n;
}

int run(const std::string& cmd) { return std::system(cmd.c_str()); }
}  // namespace

TEST_CASE("the generated Makefile runs everything once, resumes, and redoes only what a config change affects",
          "[pipeline]") {
  if (!fs::exists(test::stage("plan"))) {
    std::cout << "RFCORR-SKIP: rfcorr-plan is not built\n";
    return;
  }
  auto dir = test::scratch_dir("makefile");
  auto data = dir / "data";
  fs::create_directories(data);
  for (int i = 0; i < 4; ++i) std::ofstream(data / ("cat" + std::to_string(i) + ".off")) << "OFF\n";
  auto bin = fake_bin(dir);
  auto pipeline_file = (dir / "p.json").string();
  nlohmann::json p = {{"name", "t"},
                      {"protocol", "explicit"},
                      {"runs", {{{"id", "a"}, {"train", {"cat0", "cat1"}}, {"tests", {"cat2", "cat3"}}}}},
                      {"methods", {"forest", "regularized", "zoomout"}},
                      {"export", nlohmann::json::array({{{"run", "a"}, {"test", "cat3"}, {"method", "regularized"}}})}};
  std::ofstream(pipeline_file) << p.dump();
  nlohmann::json defaults = {{"fps", {{"num_samples", 50}}}, {"spectrum", {{"num_eigenpairs", 100}}}};
  auto out = dir / "out";
  auto plan_and_make = [&](const std::string& env = "") {
    auto plan = pipeline::make_plan(nlohmann::json::parse(std::ifstream(pipeline_file)), data.string(), defaults);
    pipeline::MakefileOptions o{bin.string(), out.string(), pipeline_file};
    pipeline::write_config_files(plan, o);
    pipeline::write_if_changed((out / "plan.mk").string(), pipeline::makefile(plan, o));
    return run(env + " make -s -f '" + (out / "plan.mk").string() + "' all > /dev/null 2>&1");
  };

  REQUIRE(plan_and_make() == 0);
  CHECK(fs::exists(out / "summary.md"));
  CHECK(count_calls(bin, "spectrum") == 4);
  CHECK(count_calls(bin, "train") == 1);
  CHECK(count_calls(bin, "fps") == 2);  // tests only
  CHECK(count_calls(bin, "eval") == 2 + 1);  // one per test for its 3 methods, and the combine
  CHECK(count_calls(bin, "symmetry") == 1);
  CHECK(count_calls(bin, "colorize") == 1);  // one call makes the pair and the viewer page
  CHECK(fs::exists(out / "export" / "cat3.regularized.test.ply"));
  CHECK(fs::exists(out / "export" / "cat3.regularized.reference.ply"));
  CHECK(fs::exists(out / "export" / "cat3.regularized.html"));

  // Up to date: nothing runs again.
  fs::remove(bin / "calls.log");
  REQUIRE(plan_and_make() == 0);
  CHECK_FALSE(fs::exists(bin / "calls.log"));

  // A changed fps section redoes the samples and what depends on them, nothing upstream.
  defaults["fps"]["num_samples"] = 20;
  REQUIRE(plan_and_make() == 0);
  CHECK(count_calls(bin, "fps") == 2);
  CHECK(count_calls(bin, "gtmatch") == 2);
  CHECK(count_calls(bin, "fmap") == 2);
  CHECK(count_calls(bin, "refine") == 2);
  CHECK(count_calls(bin, "colorize") == 1);
  CHECK(count_calls(bin, "spectrum") == 0);
  CHECK(count_calls(bin, "train") == 0);
  CHECK(count_calls(bin, "predict") == 0);

  // A failing stage leaves no artifact; the next run resumes with exactly what is missing.
  fs::remove(bin / "calls.log");
  defaults["fps"]["num_samples"] = 30;
  CHECK(plan_and_make("FAIL=cat3.fmap") != 0);
  // The previous result stays (nothing already written is lost), older than its new inputs, so make redoes it.
  auto fmap3 = out / "work" / "runs" / "a" / "cat3.fmap.h5";
  REQUIRE(fs::exists(fmap3));
  CHECK(fs::last_write_time(fmap3) < fs::last_write_time(out / "work" / "runs" / "a" / "cat3.matches.h5"));
  CHECK_FALSE(fs::exists(fmap3.string() + ".tmp"));
  fs::remove(bin / "calls.log");
  REQUIRE(plan_and_make() == 0);
  CHECK(fs::exists(fmap3));
  CHECK(count_calls(bin, "fps") == 0);   // done before the failure
  CHECK(count_calls(bin, "fmap") >= 1);  // the failed one, and whatever make had not reached
  CHECK(count_calls(bin, "spectrum") == 0);
}

TEST_CASE("rfcorr-plan from another folder: a folder as --pipeline is a usage error, --set reaches every run",
          "[pipeline]") {
  auto dir = test::scratch_dir("plan_cli");
  fs::create_directories(dir / "demo");
  const std::string plan = "cd " + test::q(dir) + " && " + test::q(test::stage("plan")) + " --bin " +
                           test::q(test::stage("plan").parent_path()) + " --data " +
                           test::q(test::source_file("data/demo")) + " --out out";
  const auto err = dir / "err.txt";
  CHECK(test::run(plan + " --pipeline demo", err) == 1);
  CHECK_THAT(test::slurp(err), Catch::Contains("demo: is a folder, not the pipeline (a JSON file)"));
  const std::string demo = " --pipeline " + test::q(test::source_file("pipelines/demo.json"));
  CHECK(test::run(plan + demo + " --set train.num_treez=3", err) == 1);
  CHECK_THAT(test::slurp(err), Catch::Contains("--set train.num_treez=3: unknown key 'train.num_treez'"));
  CHECK(test::run(plan + demo + " --set train.features_per_node", err) == 1);
  CHECK_THAT(test::slurp(err), Catch::Contains("expected section.key=value"));
  // Outside the checkout the defaults are the compiled-in ones; the setting lands in the train section's file.
  REQUIRE(test::run(plan + demo + " --quiet --set train.num_trees=3", err) == 0);
  const auto train = nlohmann::json::parse(test::slurp(dir / "out/work/config/train.json"));
  CHECK(train["train"]["num_trees"] == 3);
}
