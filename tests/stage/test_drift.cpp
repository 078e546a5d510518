// The CI drift check (ctest -R drift): what the code says in one place must not disagree with what it says
// in another. The stage registry against the mains (their files, their --print-config sections, the
// artifact kinds they write), the documentation's relative links against the files, and the test names
// against ctest (a ';' splits a name and its halves run nothing). configs/default.json against the code's
// declarations is tests/api/test_sections.cpp ("drift: configs/default.json ...").
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "stage/registry.hpp"
#include "test_support.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {

/// The stage names of stages/main_<name>.cpp ("main_gtmatch.cpp" -> "gtmatch", as CMakeLists.txt names them).
std::map<std::string, fs::path> stage_mains() {
  std::map<std::string, fs::path> mains;
  for (const auto& e : fs::directory_iterator(test::source_file("stages"))) {
    const std::string file = e.path().filename().string();
    if (file.rfind("main_", 0) != 0 || e.path().extension() != ".cpp") continue;
    std::string name = e.path().stem().string().substr(5);
    std::replace(name.begin(), name.end(), '_', '-');
    mains[name] = e.path();
  }
  return mains;
}

std::set<std::string> matches_of(const std::string& text, const std::regex& re) {
  std::set<std::string> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
    out.insert((*it)[1].str());
  return out;
}

/// The relative link targets of a Markdown text ([text](target), ![alt](target), [label]: target), outside
/// code blocks and code spans, without their #fragment.
std::vector<std::string> relative_links(std::string text) {
  text = std::regex_replace(text, std::regex("```[\\s\\S]*?```"), "");
  text = std::regex_replace(text, std::regex("`[^`\\n]*`"), "");
  std::vector<std::string> out;
  static const std::regex inline_link(R"(\]\(\s*<?([^)\s>]+)>?(?:\s+"[^"]*")?\s*\))");
  static const std::regex reference(R"((?:^|\n)\s*\[[^\]]+\]:\s*<?([^\s>]+))");
  for (const auto* re : {&inline_link, &reference})
    for (auto it = std::sregex_iterator(text.begin(), text.end(), *re); it != std::sregex_iterator(); ++it) {
      std::string target = (*it)[1].str();
      if (target.empty() || target[0] == '#' || std::regex_search(target, std::regex("^[a-zA-Z][a-zA-Z0-9+.-]*:")))
        continue;  // an anchor of the same page, or a URL (https:, mailto:)
      out.push_back(target.substr(0, target.find('#')));
    }
  return out;
}

}  // namespace

TEST_CASE("drift: every stage has its main, and every main its registry entry", "[drift][stage]") {
  const auto mains = stage_mains();
  std::set<std::string> registered;
  for (const auto& s : stage::stages()) registered.insert(s.name);
  std::set<std::string> files;
  for (const auto& [name, path] : mains) files.insert(name);
  CHECK(files == registered);
  static const std::regex kinds(R"(provenance\(\s*"([a-z-]+)\")");
  for (const auto& [name, path] : mains) {
    INFO(path.string());
    const stage::StageInfo* info = stage::find_stage(name);
    if (!info) continue;
    const std::string source = test::slurp(path);
    // The command line is the registry's (its name, its sections: Cli checks them when it runs).
    CHECK(source.find("stage::stage_info(\"" + name + "\")") != std::string::npos);
    for (const auto& kind : matches_of(source, kinds)) {
      INFO("writes a '" << kind << "' artifact");
      bool registered = std::find(info->outputs.begin(), info->outputs.end(), kind) != info->outputs.end();
      for (const auto& c : info->commands)
        registered = registered || std::find(c.outputs.begin(), c.outputs.end(), kind) != c.outputs.end();
      CHECK(registered);
    }
    // Each of its other jobs is a command the main dispatches to (rfcorr-eval combine).
    for (const auto& c : info->commands) {
      INFO("command " << c.name);
      CHECK(source.find("stage::stage_info(\"" + name + "\"), \"" + c.name + "\"") != std::string::npos);
    }
  }
}

TEST_CASE("drift: every stage and each of its commands binds exactly the config sections the registry lists for it", "[drift][stage]") {
  if (!fs::is_directory(RFCORR_BIN_DIR)) {
    std::cout << "RFCORR-SKIP: no stage has been built yet\n";
    return;
  }
  const auto dir = test::scratch_dir("drift_sections");
  for (const auto& s : stage::stages()) {
    INFO(s.executable());
    const fs::path bin = fs::path(RFCORR_BIN_DIR) / s.executable();
    REQUIRE(fs::exists(bin));
    const fs::path out = dir / (s.name + ".json");
    // A section bound but not registered, or registered but not bound, is an internal error (exit 5).
    REQUIRE(test::run(test::q(bin) + " --print-config > " + test::q(out), dir / (s.name + ".err")) == 0);
    const auto printed = nlohmann::json::parse(test::slurp(out));
    std::set<std::string> bound;
    for (auto it = printed.begin(); it != printed.end(); ++it) bound.insert(it.key());
    CHECK(bound == std::set<std::string>(s.sections.begin(), s.sections.end()));
    for (const auto& c : s.commands) {
      INFO(s.executable() << " " << c.name);
      const fs::path command_out = dir / (s.name + "." + c.name + ".json");
      REQUIRE(test::run(test::q(bin) + " " + c.name + " --print-config > " + test::q(command_out),
                        dir / (s.name + "." + c.name + ".err")) == 0);
      const auto command_printed = nlohmann::json::parse(test::slurp(command_out));
      std::set<std::string> command_bound;
      for (auto it = command_printed.begin(); it != command_printed.end(); ++it) command_bound.insert(it.key());
      CHECK(command_bound == std::set<std::string>(c.sections.begin(), c.sections.end()));
    }
  }
}

TEST_CASE("drift: every relative link of README.md and docs/*.md names a file of the repository", "[drift][docs]") {
  std::vector<fs::path> pages = {test::source_file("README.md")};
  for (const auto& e : fs::directory_iterator(test::source_file("docs")))
    if (e.path().extension() == ".md") pages.push_back(e.path());
  int links = 0;
  for (const auto& page : pages) {
    for (const auto& target : relative_links(test::slurp(page))) {
      ++links;
      INFO(page.string() << " links to " << target);
      CHECK(fs::exists(page.parent_path() / target));
    }
  }
  CHECK(links > 40);  // the pages do link (a broken pattern would find none)
  // The pattern itself: inline links and images, reference definitions, titles and anchors; not code.
  CHECK(relative_links("[a](x.md#s) ![b](f/y.png \"t\") [c](https://e.org) [d](#top) `[e](no.md)`\n[r]: z.md\n") ==
        std::vector<std::string>{"x.md", "f/y.png", "z.md"});
}

TEST_CASE("drift: no test name holds a semicolon (ctest would split the name, and the halves run nothing)", "[drift][tests]") {
  const auto dir = test::scratch_dir("drift_names");
  const fs::path self = fs::read_symlink("/proc/self/exe");  // this test binary
  // Catch's exit code is the number of test cases listed.
  REQUIRE(test::run(test::q(self) + " --list-test-names-only > " + test::q(dir / "names.txt"), dir / "err.txt") >= 0);
  const std::string names = test::slurp(dir / "names.txt");
  CHECK(names.find("drift: no test name") != std::string::npos);
  std::istringstream lines(names);
  for (std::string line; std::getline(lines, line);) {
    INFO(line);
    CHECK(line.find(';') == std::string::npos);
  }
}
