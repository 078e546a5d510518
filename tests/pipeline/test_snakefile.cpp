// The Snakefile is the Makefile's rules for Snakemake: the same outputs, inputs and commands, each stage
// call with threads and resources; run by Snakemake on the embedded wolves it gives make's results.
#include <catch2/catch.hpp>

#include <fstream>
#include <set>

#include "eval/colorize_html.hpp"
#include "pipeline/makefile.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/resources.hpp"
#include "pipeline/snakefile.hpp"
#include "test_support.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {

const char* kWolves = R"({"name": "wolf", "protocol": "explicit",
    "runs": [{"id": "wolf", "train": ["wolf0", "wolf1"], "reference": "wolf0", "tests": ["wolf2"]}],
    "methods": ["forest", "regularized", "zoomout", "wks"], "symmetry": true,
    "export": [{"run": "wolf", "test": "wolf2", "method": "regularized"}]})";

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

bool on_path(const std::string& program) { return std::system(("command -v " + program + " > /dev/null 2>&1").c_str()) == 0; }

}  // namespace

TEST_CASE("the Snakefile holds every rule of the Makefile with its inputs, command and resources", "[pipeline][snakemake]") {
  const pipeline::Plan plan = pipeline::make_plan(nlohmann::json::parse(kWolves), test::source_file("data/demo").string(),
                                                  read_json(test::source_file("configs/default.json")));
  const pipeline::MakefileOptions o{"BIN", "OUT", "wolf.json"};
  const pipeline::PlanRules rules = pipeline::plan_rules(plan, o);
  const auto vertices = pipeline::shape_vertices(plan);
  CHECK(vertices.at("wolf0") == 4344);
  const std::string snake = pipeline::snakefile(plan, o, vertices);
  const std::string make = pipeline::makefile(plan, o);

  // Every rule once, in both files, with the same outputs and inputs.
  std::set<std::string> outputs;
  for (const auto& r : rules.rules) {
    std::string targets, deps;
    for (const auto& t : r.targets) targets += (targets.empty() ? "" : ", ") + ("\"" + t + "\"");
    for (const auto& d : r.deps) deps += (deps.empty() ? "" : ", ") + ("\"" + d + "\"");
    INFO(targets);
    CHECK(snake.find("    output: " + targets + "\n") != std::string::npos);
    CHECK(snake.find("    input: " + deps + "\n") != std::string::npos);
    CHECK(make.find(r.targets.front()) != std::string::npos);
    for (const auto& t : r.targets) CHECK(outputs.insert(t).second);
  }
  std::ptrdiff_t n_rules = 0;
  for (std::size_t at = snake.find("\nrule "); at != std::string::npos; at = snake.find("\nrule ", at + 1)) ++n_rules;
  CHECK(n_rules == std::ptrdiff_t(rules.rules.size()) + 1);  // and `all`, the first rule: the default target
  CHECK(snake.find("\nrule all:\n") < snake.find("\nrule spectrum_0:\n"));

  // Stage rules carry threads and resources from the model at the size of the shapes they read; the plan's
  // own steps run locally. A config section is an input of the rules of its stages.
  const auto spectrum = pipeline::estimate_resources("spectrum", {4.344, 4.344});
  CHECK(snake.find("resources: mem_mb=" + std::to_string(spectrum.mem_mb) + ", runtime=" + std::to_string(spectrum.runtime_min)) !=
        std::string::npos);
  const auto train = pipeline::estimate_resources("train", {2 * 4.344, 2 * 4.344 * plan.config["train"]["num_trees"].get<int>()});
  CHECK(snake.find("resources: mem_mb=" + std::to_string(train.mem_mb) + ", runtime=" + std::to_string(train.runtime_min)) !=
        std::string::npos);
  CHECK(snake.find("\"OUT/work/config/geodesics.json\"") != std::string::npos);
  CHECK(snake.find("localrules: all, table_0, summary_0\n") != std::string::npos);
  CHECK(snake.find("$(") == std::string::npos);  // no make syntax left
  // The pooled evaluations come from the list file the plan writes (a command line cannot hold thousands).
  CHECK(snake.find("BIN/rfcorr-eval combine --quiet --config OUT/work/config/eval.json --list OUT/work/evaluations.txt") !=
        std::string::npos);
  CHECK(snake.find("\"OUT/work/evaluations.txt\"") != std::string::npos);  // an input of the table's rule
  // A bigger shape asks for more memory, never less than the model's peak.
  CHECK(pipeline::estimate_resources("gtmatch", {50, 50}).mem_mb > pipeline::estimate_resources("gtmatch", {5, 5}).mem_mb);
  const auto& cost = pipeline::stage_cost("gtmatch");
  CHECK(pipeline::estimate_resources("gtmatch", {50, 50}).mem_mb >= cost.base_mb + 50 * cost.mb_per_kvertex);
  CHECK(pipeline::stage_cost("no-such-stage").mb_per_kvertex >= cost.mb_per_kvertex);
}

TEST_CASE("Snakemake runs the plan of the embedded wolves to make's curves, and then has nothing to do",
          "[pipeline][snakemake][e2e]") {
  if (!on_path("snakemake")) {
    std::cout << "RFCORR-SKIP: snakemake is not installed (scripts/install-deps.sh installs it)\n";
    return;
  }
  const fs::path dir = test::scratch_dir("snakemake_wolf");
  std::ofstream(dir / "wolf.json") << kWolves;
  auto plan = [&](const fs::path& out, const std::string& format) {
    return test::q(test::stage("plan")) + " --quiet --pipeline " + test::q(dir / "wolf.json") + " --data " +
           test::q(test::source_file("data/demo")) + " --out " + test::q(out) + " --bin " + test::q(RFCORR_BIN_DIR) +
           " --defaults " + test::q(test::source_file("configs/default.json")) + " --format " + format;
  };
  const fs::path by_make = dir / "make", by_snakemake = dir / "snakemake";
  REQUIRE(std::system((plan(by_make, "make") + " && OMP_NUM_THREADS=1 make -s -j2 -f " + test::q(by_make / "plan.mk") +
                       " all > " + test::q(dir / "make.log") + " 2>&1").c_str()) == 0);
  // Snakemake keeps its state in .snakemake of the folder it runs in.
  const std::string snakemake = "cd " + test::q(dir) + " && snakemake -s " + test::q(by_snakemake / "Snakefile") + " --cores 2";
  INFO("see " << (dir / "snakemake.log").string());
  REQUIRE(std::system((plan(by_snakemake, "snakemake") + " && " + snakemake + " --quiet > " + test::q(dir / "snakemake.log") +
                       " 2>&1").c_str()) == 0);
  CHECK(test::slurp(by_snakemake / "table.csv") == test::slurp(by_make / "table.csv"));
  CHECK(test::slurp(by_snakemake / "curves.csv") == test::slurp(by_make / "curves.csv"));
  REQUIRE(fs::exists(by_snakemake / "export" / "wolf2.regularized.test.ply"));
  CHECK(test::slurp(by_snakemake / "summary.md") == test::slurp(by_make / "summary.md"));
  if (!eval::default_three_js_path().empty())
    CHECK(test::slurp(by_snakemake / "export" / "wolf2.regularized.html") == test::slurp(by_make / "export" / "wolf2.regularized.html"));
  // Up to date: a dry run schedules nothing.
  REQUIRE(std::system((snakemake + " -n > " + test::q(dir / "dry.log") + " 2>&1").c_str()) == 0);
  CHECK_THAT(test::slurp(dir / "dry.log"), Catch::Contains("Nothing to be done"));
}

TEST_CASE("train.pieces splits each forest into calls on ranges of trees and one merge", "[pipeline][pieces]") {
  nlohmann::json pipeline = nlohmann::json::parse(kWolves);
  pipeline["config"] = {{"train", {{"pieces", 3}, {"num_trees", 5}}}};
  const pipeline::Plan plan = pipeline::make_plan(pipeline, test::source_file("data/demo").string(),
                                                  read_json(test::source_file("configs/default.json")));
  const pipeline::PlanRules rules = pipeline::plan_rules(plan, {"BIN", "OUT", "wolf.json"});
  std::vector<std::string> ranges;
  std::string merge;
  for (const auto& r : rules.rules) {
    if (r.stage != "train") continue;
    const std::string& line = r.recipe.back();
    if (line.find(" --trees ") != std::string::npos) {
      ranges.push_back(line.substr(line.find(" --trees ") + 9, 3));
      CHECK(r.targets.front().find("forest.piece") != std::string::npos);
      CHECK(r.shapes == std::vector<std::string>{"wolf0", "wolf1"});
    } else {
      merge = line;
      CHECK(r.targets.front() == "OUT/work/runs/wolf/forest.h5");
    }
  }
  CHECK(ranges == std::vector<std::string>{"0:2", "2:2", "4:1"});
  CHECK_THAT(merge, Catch::Contains("--merge OUT/work/runs/wolf/forest.piece0.h5 OUT/work/runs/wolf/forest.piece1.h5 "
                                    "OUT/work/runs/wolf/forest.piece2.h5 --out $@"));
  // One piece (the default) is one call, as before.
  pipeline["config"] = {{"train", {{"pieces", 1}}}};
  const auto one = pipeline::plan_rules(pipeline::make_plan(pipeline, test::source_file("data/demo").string(),
                                                            read_json(test::source_file("configs/default.json"))),
                                        {"BIN", "OUT", "wolf.json"});
  int train_rules = 0;
  for (const auto& r : one.rules) train_rules += r.stage == "train";
  CHECK(train_rules == 1);
}
