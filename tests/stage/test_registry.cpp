#include <catch2/catch.hpp>

#include <set>

#include "stage/cli.hpp"
#include "stage/registry.hpp"

using namespace rfcorr;

namespace {
struct Section {
  int k = 1;
  void declare(config::OptionSet& s) { s.add("k", &k, "k"); }
};

bool parses(stage::Cli& cli, std::vector<std::string> words) {
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  return cli.parse(int(argv.size()), argv.data());
}
}  // namespace

TEST_CASE("the stage registry: unique names, executables, sections each once in order of first use", "[stage]") {
  std::set<std::string> names;
  for (const auto& s : stage::stages()) {
    INFO(s.name);
    CHECK(names.insert(s.name).second);
    CHECK(s.executable() == "rfcorr-" + s.name);
    CHECK(stage::find_stage(s.name) == &s);
    CHECK(stage::find_stage(s.executable()) == &s);
    CHECK(std::set<std::string>(s.sections.begin(), s.sections.end()).size() == s.sections.size());
  }
  CHECK(stage::find_stage("rfcorr-nothing") == nullptr);
  CHECK_THROWS_AS(stage::stage_info("nothing"), std::logic_error);
  const auto& known = stage::known_sections();
  CHECK(std::set<std::string>(known.begin(), known.end()).size() == known.size());
  std::set<std::string> used;
  for (const auto& s : stage::stages()) used.insert(s.sections.begin(), s.sections.end());
  CHECK(std::set<std::string>(known.begin(), known.end()) == used);
  // Evaluation computes its own geodesics (eval.method), so a change to the matching's geodesics section does
  // not redo it; the matching stages read both.
  CHECK(stage::stage_info("eval").sections == std::vector<std::string>{"eval"});
  CHECK(stage::stage_info("gtmatch").sections == std::vector<std::string>{"gtmatch", "geodesics"});
}

TEST_CASE("a registered stage's command line binds exactly its registered sections and output kinds", "[stage]") {
  Section a, b;
  {
    stage::Cli cli(stage::stage_info("gtmatch"), "test");
    CHECK(cli.program() == "rfcorr-gtmatch");
    CHECK_THROWS_AS(cli.add_section("spectrum", &a), std::logic_error);
    cli.add_section("gtmatch", &a);
    CHECK_THROWS_AS(parses(cli, {"rfcorr-gtmatch", "--print-config"}), std::logic_error);  // geodesics unbound
    cli.add_section("geodesics", &b);
    CHECK_FALSE(parses(cli, {"rfcorr-gtmatch", "--print-config"}));
    CHECK(cli.provenance("matches", {}).stage == "rfcorr-gtmatch");
    CHECK_THROWS_AS(cli.provenance("fmap", {}), std::logic_error);
  }
  {
    // An action runs instead of the stage, without the required files.
    stage::Cli cli(stage::stage_info("compose"), "test");
    std::string file;
    bool ran = false;
    cli.add_path("--map", &file, "required");
    cli.add_action("--do-it", "an action", [&] { ran = true; });
    CHECK_FALSE(parses(cli, {"rfcorr-compose", "--do-it"}));
    CHECK(ran);
    CHECK_THAT(cli.help(), Catch::Contains("--do-it") && Catch::Contains("an action"));
  }
}
