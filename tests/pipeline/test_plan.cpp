#include <catch2/catch.hpp>

#include <fstream>
#include <set>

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

TEST_CASE("per-class and sweep protocols; natural order of shape names", "[pipeline]") {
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
