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
  // The jobs that are not the stage's main one are commands of its executable.
  REQUIRE(stage::stage_info("eval").find_command("combine") != nullptr);
  CHECK(stage::stage_info("eval").find_command("combine")->sections == std::vector<std::string>{"eval"});
  REQUIRE(stage::stage_info("plan").find_command("summary") != nullptr);
  CHECK(stage::stage_info("plan").find_command("summary")->outputs == std::vector<std::string>{"summary"});
  CHECK(stage::stage_info("eval").find_command("summary") == nullptr);
  CHECK_THROWS_AS(stage::stage_info("nothing"), std::logic_error);
  const auto& known = stage::known_sections();
  CHECK(std::set<std::string>(known.begin(), known.end()).size() == known.size());
  std::set<std::string> used;
  for (const auto& s : stage::stages()) {
    used.insert(s.sections.begin(), s.sections.end());
    for (const auto& c : s.commands) used.insert(c.sections.begin(), c.sections.end());
  }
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

TEST_CASE("a stage's command has a command line of its own: name, sections, outputs, positional files", "[stage]") {
  Section eval;
  std::vector<std::string> files;
  std::string out;
  CHECK_THROWS_AS(stage::Cli(stage::stage_info("eval"), "nothing", "test"), std::logic_error);
  stage::Cli cli(stage::stage_info("eval"), "combine", "test");
  CHECK(cli.program() == "rfcorr-eval combine");
  cli.add_positional_paths("EVAL.h5", &files, "evaluations");
  CHECK_THROWS_AS(cli.add_positional_paths("MORE", &files, "a second list"), std::logic_error);
  cli.add_path("--out", &out, "output");
  cli.add_section("eval", &eval);
  // Words that are not options are the positional files, wherever they stand.
  CHECK(parses(cli, {"combine", "a.h5", "--out", "c.h5", "b.h5", "--set", "eval.k=3"}));
  CHECK(files == std::vector<std::string>{"a.h5", "b.h5"});
  CHECK(out == "c.h5");
  CHECK(eval.k == 3);
  CHECK(cli.provenance("eval-combined", files).stage == "rfcorr-eval combine");
  CHECK_THROWS_AS(cli.provenance("eval", files), std::logic_error);  // the main job's kind, not this command's
  CHECK_THAT(cli.help(), Catch::StartsWith("usage: rfcorr-eval combine EVAL.h5... --out FILE"));
  {
    std::vector<std::string> none;
    std::string o;
    Section e;
    stage::Cli missing(stage::stage_info("eval"), "combine", "test");
    missing.add_positional_paths("EVAL.h5", &none, "evaluations");
    missing.add_path("--out", &o, "output");
    missing.add_section("eval", &e);
    CHECK_THROWS_WITH(parses(missing, {"combine", "--out", "c.h5"}), Catch::Contains("missing EVAL.h5"));
  }
  {
    // The stage's main command line lists its commands and points a mode-style flag at its command.
    Section e;
    stage::Cli main(stage::stage_info("eval"), "test");
    main.add_section("eval", &e);
    CHECK_THAT(main.help(), Catch::Contains("rfcorr-eval combine"));
    CHECK_THROWS_WITH(parses(main, {"rfcorr-eval", "--combine", "a.h5"}),
                      Catch::Contains("--combine is the command `rfcorr-eval combine`"));
    CHECK_THROWS_WITH(parses(main, {"rfcorr-eval", "a.h5"}), Catch::Contains("unknown option 'a.h5'"));
  }
}
