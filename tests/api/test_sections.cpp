#include <catch2/catch.hpp>

#include <algorithm>

#include "api/sections.hpp"
#include "stage/registry.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;

TEST_CASE("every registered config section has its declaration, and only those", "[api][config]") {
  std::vector<std::string> known = stage::known_sections();
  std::sort(known.begin(), known.end());
  CHECK(api::declared_sections() == known);
  for (const auto& section : stage::known_sections()) {
    INFO(section);
    CHECK_FALSE(api::section_defaults(section).empty());
  }
  try {
    api::section_defaults("wsk");
    FAIL("no error for an unknown section");
  } catch (const UsageError& e) {
    CHECK_THAT(e.what(), Catch::Contains("'wsk'") && Catch::Contains("spectrum, wks, train"));
  }
}

TEST_CASE("drift: configs/default.json is the code's declarations as rfcorr-plan --print-default-config prints them",
          "[api][config][drift]") {
  const std::string generated = api::default_config_text();
  INFO("regenerate it: build/bin/rfcorr-plan --print-default-config > configs/default.json");
  CHECK(test::slurp(test::source_file("configs/default.json")) == generated);
  // Sections in the registry's order, keys in declaration order, every value the declared default.
  const auto j = nlohmann::ordered_json::parse(generated);
  std::vector<std::string> sections;
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key()[0] != '_') sections.push_back(it.key());
  CHECK(sections == stage::known_sections());
  CHECK(j["spectrum"].begin().key() == "num_eigenpairs");
  CHECK(nlohmann::json::parse(j["gtmatch"].dump()) == api::section_defaults("gtmatch"));
  if (!std::filesystem::exists(test::stage("plan"))) {
    std::cout << "RFCORR-SKIP: rfcorr-plan is not built\n";
    return;
  }
  const auto dir = test::scratch_dir("default_config");
  REQUIRE(test::run(test::q(test::stage("plan")) + " --print-default-config > " + test::q(dir / "printed.json"),
                    dir / "err.txt") == 0);
  CHECK(test::slurp(dir / "printed.json") == generated);
}
