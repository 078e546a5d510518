#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "mesh/stretch.hpp"
#include "pipeline/makefile.hpp"
#include "pipeline/plan.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {
// A fake dataset: empty files are enough for planning.
fs::path fake_dataset(const std::string& name, const std::map<std::string, int>& classes) {
  auto dir = test::scratch_dir(name) / "tosca";
  fs::create_directories(dir);
  for (const auto& [klass, count] : classes)
    for (int i = 0; i < count; ++i) std::ofstream(dir / (klass + std::to_string(i) + ".off")) << "OFF\n";
  fs::create_directories(dir / "archives");
  return dir.parent_path();
}
}  // namespace

TEST_CASE("class names drop the trailing digits", "[pipeline]") {
  CHECK(pipeline::class_of("cat10") == "cat");
  CHECK(pipeline::class_of("michael0") == "michael");
  CHECK(pipeline::class_of("123") == "123");
}

TEST_CASE("leave-one-out: every test of a big enough class gets 6 other shapes of its class, seeded", "[pipeline]") {
  auto data = fake_dataset("plan_loo", {{"cat", 11}, {"wolf", 3}, {"dog", 9}});
  nlohmann::json p = {{"name", "tosca"}, {"dataset", "tosca"}, {"protocol", "leave_one_out"}, {"train_count", 6},
                      {"seed", 7}, {"methods", {"forest", "regularized"}}};
  auto plan = pipeline::make_plan(p, data.string(), nlohmann::json::object());
  CHECK(plan.runs.size() == 20);  // 11 cats + 9 dogs; wolf has fewer than 7 shapes
  std::set<std::string> tests;
  for (const auto& r : plan.runs) {
    REQUIRE(r.tests.size() == 1);
    tests.insert(r.tests[0]);
    CHECK(r.train.size() == 6);
    std::set<std::string> train(r.train.begin(), r.train.end());
    CHECK(train.size() == 6);
    CHECK_FALSE(train.count(r.tests[0]));
    for (const auto& t : r.train) CHECK(pipeline::class_of(t) == pipeline::class_of(r.tests[0]));
    CHECK(r.reference == r.train[0]);
  }
  CHECK(tests.size() == 20);
  auto again = pipeline::make_plan(p, data.string(), nlohmann::json::object());
  for (size_t i = 0; i < plan.runs.size(); ++i) CHECK(again.runs[i].train == plan.runs[i].train);
  p["seed"] = 8;
  auto other = pipeline::make_plan(p, data.string(), nlohmann::json::object());
  int differ = 0;
  for (size_t i = 0; i < plan.runs.size(); ++i) differ += other.runs[i].train != plan.runs[i].train;
  CHECK(differ > 10);
}

TEST_CASE("per-class and sweep protocols, and the natural order of shape names", "[pipeline]") {
  auto data = fake_dataset("plan_quick", {{"cat", 11}, {"dog", 9}});
  nlohmann::json p = {{"name", "q"}, {"dataset", "tosca"}, {"protocol", "per_class"}, {"train_count", 6}};
  auto plan = pipeline::make_plan(p, data.string(), nlohmann::json::object());
  REQUIRE(plan.runs.size() == 2);
  CHECK(plan.runs[0].id == "cat");
  CHECK(plan.runs[0].train == std::vector<std::string>{"cat0", "cat1", "cat2", "cat3", "cat4", "cat5"});
  CHECK(plan.runs[0].tests == std::vector<std::string>{"cat6", "cat7", "cat8", "cat9", "cat10"});
  nlohmann::json s = {{"name", "s"}, {"dataset", "tosca"}, {"protocol", "train_count_sweep"}, {"test", "cat0"},
                      {"counts", {1, 3, 10}}};
  auto sweep = pipeline::make_plan(s, data.string(), nlohmann::json::object());
  REQUIRE(sweep.runs.size() == 3);
  CHECK(sweep.runs[0].train.size() == 1);
  CHECK(sweep.runs[2].train.size() == 10);
  // nested: the first shapes of a larger set are the smaller set
  CHECK(std::equal(sweep.runs[1].train.begin(), sweep.runs[1].train.end(), sweep.runs[2].train.begin()));
  s["counts"] = {11};
  CHECK_THROWS_AS(pipeline::make_plan(s, data.string(), nlohmann::json::object()), UsageError);
}

TEST_CASE("the protocols that make their runs plan with the real defaults (their runs have no overrides)", "[pipeline]") {
  // rfcorr-plan validates every run's config against configs/default.json; the protocols' runs carry none.
  auto data = fake_dataset("plan_protocol_defaults", {{"cat", 8}});
  std::ifstream in(test::source_file("configs/default.json"));
  const nlohmann::json defaults = nlohmann::json::parse(in);
  for (const nlohmann::json& p : {nlohmann::json{{"protocol", "per_class"}, {"train_count", 6}},
                                  nlohmann::json{{"protocol", "leave_one_out"}, {"train_count", 6}},
                                  nlohmann::json{{"protocol", "train_count_sweep"}, {"test", "cat0"}, {"counts", {1, 3}}}}) {
    nlohmann::json q = p;
    q["name"] = "q";
    q["dataset"] = "tosca";
    INFO(q.dump());
    pipeline::Plan plan;
    REQUIRE_NOTHROW(plan = pipeline::make_plan(q, data.string(), defaults));
    REQUIRE(!plan.runs.empty());
    for (const auto& r : plan.runs) CHECK(r.config == nlohmann::json::object());
    CHECK(plan.config["train"]["num_trees"] == defaults["train"]["num_trees"]);
  }
}

TEST_CASE("malformed pipelines are rejected with what to fix", "[pipeline]") {
  auto data = fake_dataset("plan_bad", {{"cat", 3}});
  auto message = [&](const nlohmann::json& p) {
    try {
      pipeline::make_plan(p, data.string(), nlohmann::json::object());
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK_THAT(message({{"name", "x"}, {"protocl", "explicit"}}), Catch::Contains("unknown key 'protocl'"));
  CHECK_THAT(message({{"name", "x"}, {"methods", {"forest", "magic"}}, {"runs", nlohmann::json::array()}}),
             Catch::Contains("unknown method 'magic'"));
  CHECK_THAT(message({{"name", "x"}, {"dataset", "tosca"}, {"runs", {{{"id", "a"}, {"train", {"cat0", "cat9"}}}}}}),
             Catch::Contains("no shape named 'cat9'"));
  CHECK_THAT(message({{"name", "x"}, {"dataset", "tosca"}, {"runs", {{{"id", "a"}, {"train", {"cat0"}}, {"reference", "cat1"}}}}}),
             Catch::Contains("not a training shape"));
  CHECK_THAT(message({{"name", "x"}, {"protocol", "leave_one_out"}}), Catch::Contains("no runs"));
}

namespace {
struct MakeRule {
  std::vector<std::string> targets, deps;
  bool grouped = false;
  std::string recipe;
};

// The rules of a generated Makefile, by target (a grouped rule under each of its targets).
std::map<std::string, MakeRule> parse_rules(const std::string& text) {
  std::map<std::string, MakeRule> rules;
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> current;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '\t') {
      for (const auto& t : current) rules[t].recipe += line.substr(1) + "\n";
      continue;
    }
    const size_t colon = line.find(':');
    if (colon == std::string::npos || line.find(":=") != std::string::npos) {
      current.clear();
      continue;
    }
    MakeRule r;
    r.grouped = colon > 0 && line[colon - 1] == '&';
    std::istringstream targets(line.substr(0, r.grouped ? colon - 1 : colon)), deps(line.substr(colon + 1));
    for (std::string w; targets >> w;) r.targets.push_back(w);
    for (std::string w; deps >> w;) r.deps.push_back(w);
    current = r.targets;
    for (const auto& t : r.targets) rules[t] = r;
  }
  return rules;
}

// The value after `flag` in a command line.
std::string argument(const std::string& command, const std::string& flag) {
  std::istringstream in(command);
  for (std::string w; in >> w;)
    if (w == flag && in >> w) return w;
  return "";
}

// The values after `flag` in a command line, up to the next option.
std::vector<std::string> arguments(const std::string& command, const std::string& flag) {
  std::istringstream in(command);
  std::vector<std::string> values;
  bool on = false;
  for (std::string w; in >> w;) {
    if (w.rfind("--", 0) == 0) {
      on = w == flag;
      continue;
    }
    if (on) values.push_back(w);
  }
  return values;
}

// The value of `flag` that belongs to output `out` of a command writing several (--out A B C).
std::string argument_for(const std::string& command, const std::string& flag, const std::string& out) {
  const auto outs = arguments(command, "--out"), values = arguments(command, flag);
  const auto at = std::find(outs.begin(), outs.end(), out);
  if (at == outs.end()) return "";
  if (values.size() == 1) return values[0];
  const size_t i = size_t(at - outs.begin());
  return i < values.size() ? values[i] : "";
}
}  // namespace

TEST_CASE("an export colours the map its method's evaluation reads, as part of all", "[pipeline]") {
  auto data = fake_dataset("plan_export", {{"cat", 4}});
  nlohmann::json p = {{"name", "x"},
                      {"dataset", "tosca"},
                      {"runs", {{{"id", "a"}, {"train", {"cat0", "cat1"}}, {"tests", {"cat2", "cat3"}}}}},
                      {"methods", {"forest", "regularized", "zoomout", "wks"}},
                      {"export",
                       {{{"run", "a"}, {"test", "cat2"}, {"method", "regularized"}},
                        {{"run", "a"}, {"test", "cat3"}, {"method", "forest"}},
                        {{"run", "a"}, {"test", "cat2"}, {"method", "zoomout"}},
                        {{"run", "a"}, {"test", "cat3"}, {"method", "wks"}}}}};
  auto plan = pipeline::make_plan(p, data.string(), nlohmann::json::object());
  REQUIRE(plan.exports.size() == 4);
  CHECK(plan.exports[1].test == "cat3");
  CHECK(plan.exports[1].method == pipeline::Method::kForest);
  auto rules = parse_rules(pipeline::makefile(plan, {"BIN", "OUT", "p.json"}));
  const auto& all = rules.at("all").deps;
  const std::map<std::string, std::string> stage_of = {
      {"regularized", "rfcorr-fmap"}, {"forest", "rfcorr-fmap"}, {"zoomout", "rfcorr-refine"}, {"wks", "rfcorr-fmap"}};
  for (const auto& e : plan.exports) {
    INFO(e.test + " " + pipeline::method_name(e.method));
    const std::string stem = "OUT/export/" + e.test + "." + pipeline::method_name(e.method);
    REQUIRE(rules.count(stem + ".test.ply"));
    const auto& rule = rules.at(stem + ".test.ply");
    CHECK(rule.grouped);
    CHECK(rule.targets == std::vector<std::string>{stem + ".test.ply", stem + ".reference.ply", stem + ".html"});
    for (const auto& file : rule.targets) CHECK(std::count(all.begin(), all.end(), file) == 1);
    CHECK_THAT(rule.recipe, Catch::Contains("rfcorr-colorize"));
    CHECK(argument(rule.recipe, "--html") == stem + ".html");
    CHECK_THAT(rule.recipe, Catch::Contains("--title 'x: " + e.test + " -> cat0 (" + pipeline::method_name(e.method) + ")'"));
    // The same map artifact and dataset as the method's evaluation, made by the method's stage.
    const std::string eval_file = "OUT/work/runs/a/" + e.test + "." + pipeline::method_name(e.method) + ".eval.h5";
    const auto& eval = rules.at(eval_file);
    const std::string map = argument_for(eval.recipe, "--map", eval_file);
    CHECK(argument(rule.recipe, "--map") == map);
    CHECK(argument(rule.recipe, "--map-dataset") == argument_for(eval.recipe, "--map-dataset", eval_file));
    CHECK(argument_for(eval.recipe, "--label", eval_file) == pipeline::method_name(e.method));
    CHECK(std::count(rule.deps.begin(), rule.deps.end(), map) == 1);
    REQUIRE(rules.count(map));
    CHECK_THAT(rules.at(map).recipe, Catch::Contains(stage_of.at(pipeline::method_name(e.method))));
    // M and R: the test's spectrum and the run's reference's.
    for (const auto& [flag, shape] : {std::pair{"--test", e.test}, std::pair{"--reference", std::string("cat0")}}) {
      const std::string spectrum = "OUT/work/shapes/" + shape + ".spectrum.h5";
      CHECK(argument(rule.recipe, flag) == spectrum);
      CHECK(std::count(rule.deps.begin(), rule.deps.end(), spectrum) == 1);
    }
    CHECK(argument(rule.recipe, "--out-test") == stem + ".test.ply");
    CHECK(argument(rule.recipe, "--out-reference") == stem + ".reference.ply");
  }
  CHECK(argument(rules.at("OUT/export/cat3.forest.test.ply").recipe, "--map-dataset") == "map_forest");
  CHECK(argument(rules.at("OUT/export/cat2.zoomout.test.ply").recipe, "--map") == "OUT/work/runs/a/cat2.zoomout.h5");
  // The summary links the pages, so it is told that they exist.
  CHECK_THAT(rules.at("OUT/summary.md").recipe, Catch::Contains(" --viewer-pages "));

  // A build without three.js exports the PLY pairs alone, and the summary does not link pages.
  pipeline::MakefileOptions no_viewer{"BIN", "OUT", "p.json"};
  no_viewer.viewer_pages = false;
  const auto plain = parse_rules(pipeline::makefile(plan, no_viewer));
  const auto& pair = plain.at("OUT/export/cat2.regularized.test.ply");
  CHECK(pair.targets == std::vector<std::string>{"OUT/export/cat2.regularized.test.ply", "OUT/export/cat2.regularized.reference.ply"});
  CHECK(pair.recipe.find("--html") == std::string::npos);
  CHECK(plain.count("OUT/export/cat2.regularized.html") == 0);
  CHECK(plain.at("OUT/summary.md").recipe.find("--viewer-pages") == std::string::npos);
  // Nor does a plan without exports.
  auto q = p;
  q.erase("export");
  const auto none = parse_rules(pipeline::makefile(pipeline::make_plan(q, data.string(), nlohmann::json::object()), {"BIN", "OUT", "p.json"}));
  CHECK(none.at("OUT/summary.md").recipe.find("--viewer-pages") == std::string::npos);

  auto message = [&](const nlohmann::json& exports) {
    auto q = p;
    q["export"] = exports;
    try {
      pipeline::make_plan(q, data.string(), nlohmann::json::object());
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  using nlohmann::json;
  CHECK_THAT(message(json::array({{{"run", "b"}, {"test", "cat2"}}})), Catch::Contains("no run called 'b'"));
  CHECK_THAT(message(json::array({{{"run", "a"}, {"test", "cat1"}}})), Catch::Contains("'cat1' is not a test shape of run 'a'"));
  CHECK_THAT(message(json::array({{{"run", "a"}, {"test", "cat2"}, {"method", "magic"}}})),
             Catch::Contains("method 'magic' is not among"));
  CHECK_THAT(message(json::array({{{"run", "a"}, {"test", "cat2"}}, {{"run", "a"}, {"test", "cat2"}, {"method", "regularized"}}})),
             Catch::Contains("exported twice"));
  CHECK_THAT(message(json::array({{{"run", "a"}, {"test", "cat2"}, {"shape", "x"}}})), Catch::Contains("unknown key 'shape'"));
  CHECK_THAT(message(json::object({{"run", "a"}})), Catch::Contains("export: must be a list of"));
  CHECK(message(json::array()) == "(no error)");
}

TEST_CASE("the methods of one matching are evaluated by one command, each map to its own artifact", "[pipeline]") {
  auto data = fake_dataset("plan_eval_group", {{"cat", 4}});
  nlohmann::json p = {{"name", "x"},
                      {"dataset", "tosca"},
                      {"runs", {{{"id", "a"}, {"train", {"cat0", "cat1"}}, {"tests", {"cat2", "cat3"}}}}},
                      {"methods", {"forest", "regularized", "zoomout", "wks"}}};
  auto plan = pipeline::make_plan(p, data.string(), nlohmann::json::object());
  auto rules = parse_rules(pipeline::makefile(plan, {"BIN", "OUT", "p.json"}));
  const std::map<std::string, std::pair<std::string, std::string>> expected = {
      {"forest", {".fmap.h5", "map_forest"}},
      {"regularized", {".fmap.h5", "map"}},
      {"zoomout", {".zoomout.h5", "map"}},
      {"wks", {".wks.fmap.h5", "map"}}};
  for (const std::string test : {"cat2", "cat3"}) {
    INFO(test);
    const std::string first = "OUT/work/runs/a/" + test + ".forest.eval.h5";
    REQUIRE(rules.count(first));
    const MakeRule& rule = rules.at(first);
    CHECK(rule.grouped);
    CHECK(rule.targets.size() == 4);
    CHECK(std::count(rule.recipe.begin(), rule.recipe.end(), '\n') == 2);  // mkdir and one rfcorr-eval
    CHECK(arguments(rule.recipe, "--out") == rule.targets);
    for (const auto& [method, file] : expected) {
      const std::string out = "OUT/work/runs/a/" + test + "." + method + ".eval.h5";
      CHECK(std::count(rule.targets.begin(), rule.targets.end(), out) == 1);
      const std::string map = argument_for(rule.recipe, "--map", out);
      CHECK(map == "OUT/work/runs/a/" + test + file.first);
      CHECK(argument_for(rule.recipe, "--map-dataset", out) == file.second);
      CHECK(argument_for(rule.recipe, "--label", out) == method);
      CHECK(std::count(rule.deps.begin(), rule.deps.end(), map) == 1);  // each map once, also when shared
    }
    CHECK(argument(rule.recipe, "--target") == "OUT/work/shapes/cat0.spectrum.h5");
  }
}

TEST_CASE("the TOSCA pipelines of pipelines/ plan against the shipped defaults", "[pipeline]") {
  // Runs that a protocol expands carry no config of their own; validating them against configs/default.json
  // once rejected every per_class pipeline.
  auto data = fake_dataset("plan_shipped",
                           {{"cat", 11}, {"centaur", 6}, {"david", 7}, {"dog", 9}, {"horse", 8}, {"michael", 20},
                            {"victoria", 12}, {"wolf", 3}, {"gorilla", 4}});
  std::ifstream d(test::source_file("configs/default.json"));
  const nlohmann::json defaults = nlohmann::json::parse(d);
  for (const std::string name : {"tosca", "tosca-quick", "cats", "sensitivity"}) {
    INFO(name);
    std::ifstream in(test::source_file("pipelines/" + name + ".json"));
    const nlohmann::json p = nlohmann::json::parse(in);
    pipeline::Plan plan;
    REQUIRE_NOTHROW(plan = pipeline::make_plan(p, data.string(), defaults));
    CHECK(!plan.runs.empty());
  }
}

TEST_CASE("runs of one training share its forest, runs of another training have their own", "[pipeline]") {
  auto data = fake_dataset("plan_shared_forest", {{"cat", 6}});
  nlohmann::json p = {{"name", "x"},
                      {"dataset", "tosca"},
                      {"runs",
                       {{{"id", "a"}, {"group", "a"}, {"train", {"cat0", "cat1"}}, {"tests", {"cat2"}}},
                        {{"id", "b"}, {"group", "b"}, {"train", {"cat0", "cat1"}}, {"tests", {"cat3"}}},
                        {{"id", "c"}, {"train", {"cat0", "cat1"}}, {"tests", {"cat4"}}, {"config", {{"train", {{"num_trees", 3}}}}}},
                        {{"id", "d"}, {"train", {"cat1", "cat0"}}, {"reference", "cat1"}, {"tests", {"cat5"}}}}}};
  auto plan = pipeline::make_plan(p, data.string(), nlohmann::json::object());
  const pipeline::PlanRules rules = pipeline::plan_rules(plan, {"BIN", "OUT", "p.json"});
  std::set<std::string> forests;
  std::map<std::string, std::string> forest_of_prediction;
  for (const auto& r : rules.rules) {
    if (r.stage == "train") forests.insert(r.targets.front());
    if (r.stage == "predict") forest_of_prediction[r.targets.front()] = r.deps.front();
  }
  // b trains as a does; c has other training options, d another reference.
  CHECK(forests == std::set<std::string>{"OUT/work/runs/a/forest.h5", "OUT/work/runs/c/forest.h5", "OUT/work/runs/d/forest.h5"});
  CHECK(forest_of_prediction.at("OUT/work/runs/a/cat2.pred.h5") == "OUT/work/runs/a/forest.h5");
  CHECK(forest_of_prediction.at("OUT/work/runs/b/cat3.pred.h5") == "OUT/work/runs/a/forest.h5");
  CHECK(forest_of_prediction.at("OUT/work/runs/c/cat4.pred.h5") == "OUT/work/runs/c/forest.h5");
  CHECK(forest_of_prediction.at("OUT/work/runs/d/cat5.pred.h5") == "OUT/work/runs/d/forest.h5");
  // Each run's evaluations still make their own curves.
  std::set<std::string> labels;
  for (const auto& r : rules.rules)
    if (r.stage == "eval")
      for (const auto& label : arguments(r.recipe.back(), "--label")) labels.insert(label);
  CHECK(labels.count("a/regularized"));
  CHECK(labels.count("b/regularized"));

  // --runs: the runs kept in the plan's order, without their forest's first run if that is left out.
  pipeline::keep_runs(plan, {"d", "b"});
  REQUIRE(plan.runs.size() == 2);
  CHECK(plan.runs[0].id == "b");
  CHECK(plan.runs[1].id == "d");
  int trains = 0;
  for (const auto& r : pipeline::plan_rules(plan, {"BIN", "OUT", "p.json"}).rules)
    if (r.stage == "train") {
      ++trains;
      CHECK(r.targets.front() != "OUT/work/runs/a/forest.h5");
    }
  CHECK(trains == 2);
  CHECK_THROWS_WITH(pipeline::keep_runs(plan, {"a"}), Catch::Contains("no run called 'a' (the runs: b, d)"));
}

TEST_CASE("train.augment: each training shape's stretched copies are spectra of the shape's own mesh, trained "
          "on with its labels, and runs that draw the same copy share it", "[pipeline]") {
  auto data = fake_dataset("plan_augment", {{"cat", 4}});
  std::ifstream in(test::source_file("configs/default.json"));
  const nlohmann::json defaults = nlohmann::json::parse(in);
  nlohmann::json p = {{"name", "aug"}, {"dataset", "tosca"}, {"protocol", "explicit"}, {"methods", {"forest", "regularized"}},
                      {"runs", {{{"id", "plain"}, {"train", {"cat0", "cat1"}}, {"reference", "cat0"}, {"tests", {"cat2"}}},
                                {{"id", "a"}, {"train", {"cat0", "cat1"}}, {"reference", "cat0"}, {"tests", {"cat2"}},
                                 {"config", {{"train", {{"augment", 2}}}}}},
                                {{"id", "b"}, {"train", {"cat0", "cat1", "cat3"}}, {"reference", "cat0"}, {"tests", {"cat2"}},
                                 {"config", {{"train", {{"augment", 2}}}}}}}}};
  const auto plan = pipeline::make_plan(p, data.string(), defaults);
  const auto rules = pipeline::plan_rules(plan, {"BIN", "/out", "aug.json"});
  std::map<std::string, std::string> stretched;  // copy spectrum -> its command
  std::map<std::string, std::string> train;      // run -> its training command
  for (const auto& r : rules.rules) {
    const std::string& line = r.recipe.back();
    if (line.find("rfcorr-spectrum") != std::string::npos && line.find("--stretch") != std::string::npos)
      stretched[r.targets.front()] = line;
    if (line.find("rfcorr-train") != std::string::npos) train[r.run] = line;
  }
  // Two copies of each of cat0, cat1, cat3 (run b's draws of cat0 and cat1 are run a's: shared, not repeated).
  CHECK(stretched.size() == 6);
  for (const auto& [target, line] : stretched) {
    INFO(line);
    const std::string shape = target.substr(target.rfind('/') + 1, 4);  // catN
    CHECK(line.find("--mesh " + (data / "tosca" / (shape + ".off")).string()) != std::string::npos);
    const auto at = line.find("--stretch ") + 10;
    const auto factors = mesh::parse_stretch(line.substr(at, line.find(' ', at) - at), "plan");
    CHECK((factors == mesh::stretch_factors(1, shape, 1, 1.2, 1.08) || factors == mesh::stretch_factors(1, shape, 2, 1.2, 1.08)));
  }
  auto count = [](const std::string& s, const std::string& what) {
    size_t n = 0;
    for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
    return n;
  };
  CHECK(count(train["plain"], ".wks.h5") == 2);
  CHECK(count(train["a"], ".wks.h5") == 6);
  CHECK(count(train["b"], ".wks.h5") == 9);
  CHECK(count(train["a"], "/augment/cat1.stretch") == 2);
}
