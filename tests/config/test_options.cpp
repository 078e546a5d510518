#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "config/options.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

namespace {
struct ToyOptions {
  int count = 7;
  double rate = 0.5;
  bool flag = false;
  std::string method = "heat";
  uint64_t seed = 42;
  std::vector<int> ks = {10, 20};
  void declare(rfcorr::config::OptionSet& s) {
    s.add("count", &count, "how many");
    s.add("rate", &rate, "how fast");
    s.add("flag", &flag, "on or off");
    s.add("method", &method, "which one");
    s.add("seed", &seed, "random seed");
    s.add("ks", &ks, "a list");
  }
};

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const rfcorr::UsageError& e) {
    return e.what();
  }
  return "(no UsageError thrown)";
}
}  // namespace

TEST_CASE("an option set records the code's defaults and reports current values", "[config]") {
  ToyOptions o;
  auto set = rfcorr::config::bind("toy", &o);
  o.count = 9;
  CHECK(set.defaults_json()["count"] == 7);
  CHECK(set.to_json()["count"] == 9);
  CHECK(set.to_json()["method"] == "heat");
  CHECK(set.to_json()["ks"] == nlohmann::json({10, 20}));
}

TEST_CASE("config values of the declared types are applied", "[config]") {
  ToyOptions o;
  auto set = rfcorr::config::bind("toy", &o);
  set.apply_json({{"count", 3}, {"rate", 2}, {"flag", true}, {"method", "exact"}, {"ks", {1, 2, 3}}, {"_comment", "x"}},
                 "file.json");
  CHECK(o.count == 3);
  CHECK(o.rate == 2.0);
  CHECK(o.flag);
  CHECK(o.method == "exact");
  CHECK(o.ks == std::vector<int>{1, 2, 3});
  set.apply_text("rate", "1e-3", "--set");
  CHECK(o.rate == Approx(1e-3));
  set.apply_text("method", "12", "--set");  // string options take the text as it is
  CHECK(o.method == "12");
  set.apply_text("seed", "18446744073709551615", "--set");
  CHECK(o.seed == 18446744073709551615ull);
}

TEST_CASE("unknown keys and mistyped values are usage errors naming origin, section and key", "[config]") {
  ToyOptions o;
  auto set = rfcorr::config::bind("toy", &o);
  auto m = message_of([&] { set.apply_json({{"cuont", 3}}, "my.json"); });
  CHECK_THAT(m, Catch::Contains("my.json") && Catch::Contains("toy.cuont") && Catch::Contains("count"));
  m = message_of([&] { set.apply_json({{"count", "three"}}, "my.json"); });
  CHECK_THAT(m, Catch::Contains("toy.count") && Catch::Contains("int"));
  m = message_of([&] { set.apply_json({{"count", 3.5}}, "my.json"); });
  CHECK_THAT(m, Catch::Contains("toy.count"));
  m = message_of([&] { set.apply_json({{"seed", -1}}, "my.json"); });
  CHECK_THAT(m, Catch::Contains("toy.seed"));
  m = message_of([&] { set.apply_json({{"count", 1LL << 40}}, "my.json"); });
  CHECK_THAT(m, Catch::Contains("out of range"));
  m = message_of([&] { set.apply_text("flag", "maybe", "--set"); });
  CHECK_THAT(m, Catch::Contains("toy.flag") && Catch::Contains("maybe"));
  m = message_of([&] { set.apply_json(nlohmann::json::array(), "my.json"); });
  CHECK_THAT(m, Catch::Contains("must be a JSON object"));
  CHECK(o.count == 7);  // nothing half-applied by the failures above
}

TEST_CASE("configs/default.json names only known sections", "[config]") {
  std::ifstream in(rfcorr::test::source_file("configs/default.json"));
  REQUIRE(in);
  auto j = nlohmann::json::parse(in);
  const auto& known = rfcorr::config::known_sections();
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key()[0] == '_') continue;
    INFO("section " << it.key());
    CHECK(std::find(known.begin(), known.end(), it.key()) != known.end());
  }
}

TEST_CASE("every stage prints the defaults configs/default.json holds for its sections", "[config][stages]") {
  std::ifstream in(rfcorr::test::source_file("configs/default.json"));
  auto defaults = nlohmann::json::parse(in);
  auto dir = rfcorr::test::scratch_dir("print_config");
  int stages = 0;
  if (!std::filesystem::is_directory(RFCORR_BIN_DIR)) {
    std::cout << "RFCORR-SKIP: no stage has been built yet\n";
    return;
  }
  for (const auto& entry : std::filesystem::directory_iterator(RFCORR_BIN_DIR)) {
    std::string name = entry.path().filename().string();
    if (name.rfind("rfcorr-", 0) != 0) continue;
    ++stages;
    auto out = dir / (name + ".json");
    std::string cmd = "'" + entry.path().string() + "' --print-config > '" + out.string() + "'";
    INFO(cmd);
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::ifstream printed_in(out);
    auto printed = nlohmann::json::parse(printed_in);
    for (auto it = printed.begin(); it != printed.end(); ++it) {
      INFO("stage " << name << ", section " << it.key());
      REQUIRE(defaults.contains(it.key()));
      CHECK(defaults[it.key()] == it.value());
    }
  }
  std::cout << "checked " << stages << " stages\n";
}
