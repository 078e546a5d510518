#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "config/options.hpp"
#include "stage/registry.hpp"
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
  const auto& known = rfcorr::stage::known_sections();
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

#include <set>

#include "api/sections.hpp"
#include "eval/evaluate.hpp"
#include "fmap/regularize.hpp"
#include "fmap/zoomout.hpp"
#include "forest/forest.hpp"
#include "geodesic/solver.hpp"
#include "match/sparse_matching.hpp"
#include "sampling/fps.hpp"
#include "spectral/spectrum.hpp"
#include "symmetry/symmetry.hpp"
#include "wks/wks.hpp"

namespace {
struct Checked {
  int count = 3;
  double rate = 0.5;
  int base = 0;
  std::string method = "heat";
  std::vector<double> range = {1, 2};
  void declare(rfcorr::config::OptionSet& s) {
    s.add("count", &count, "how many").at_least(1).at_most(10);
    s.add("rate", &rate, "how fast").above(0).below(1);
    s.add("base", &base, "index base").base();
    s.add("method", &method, "which one").one_of({"heat", "exact"});
    s.add("range", &range, "a range").sizes({0, 2}).ascending().at_least(-5);
  }
};
}  // namespace

TEST_CASE("declared checks refuse values when they are read, naming option, value and rule", "[config]") {
  Checked o;
  auto set = rfcorr::config::bind("toy", &o);
  CHECK(set.check_defaults().empty());
  auto msg = [&](const std::string& key, const std::string& text) {
    return message_of([&] { set.apply_text(key, text, "--set"); });
  };
  CHECK_THAT(msg("count", "0"), Catch::Contains("toy.count = 0: must be >= 1"));
  CHECK_THAT(msg("count", "11"), Catch::Contains("must be <= 10"));
  CHECK_THAT(msg("rate", "0"), Catch::Contains("toy.rate = 0: must be > 0"));
  CHECK_THAT(msg("rate", "1"), Catch::Contains("must be < 1"));
  CHECK_THAT(msg("rate", "nan"), Catch::Contains("toy.rate"));  // not JSON: cannot be read as a number
  CHECK_THAT(msg("base", "2"), Catch::Contains("must be 0 or 1"));
  CHECK_THAT(msg("method", "fast"), Catch::Contains("must be one of heat | exact"));
  CHECK_THAT(msg("range", "[1,2,3]"), Catch::Contains("must hold 0 or 2 values"));
  CHECK_THAT(msg("range", "[3,1]"), Catch::Contains("ascending"));
  CHECK_THAT(msg("range", "[-9,1]"), Catch::Contains("must be >= -5"));
  CHECK_THAT(message_of([&] { set.apply_json(nlohmann::json{{"rate", INFINITY}}, "f.json"); }),
             Catch::Contains("f.json: toy.rate = ") && Catch::Contains("must be finite"));
  // Nothing was changed by the refused values; accepted ones apply.
  CHECK(o.count == 3);
  CHECK(o.rate == 0.5);
  set.apply_text("count", "10", "--set");
  set.apply_text("range", "[]", "--set");
  set.apply_text("base", "1", "--set");
  CHECK(o.count == 10);
  CHECK(o.range.empty());
  CHECK(o.base == 1);
  CHECK_THAT(set.help(), Catch::Contains(">= 1; <= 10"));
}

TEST_CASE("every stage option's default passes its own declared checks", "[config]") {
  rfcorr::api::AllSections all;
  int sections = 0;
  all.for_each_section([&](const char* name, auto& options) {
    INFO(name);
    CHECK(rfcorr::config::bind(name, &options).check_defaults() == "");
    ++sections;
  });
  CHECK(sections == int(rfcorr::stage::known_sections().size()));
}

TEST_CASE("the list of all sections is the list of known sections, with configs/default.json's defaults",
          "[config]") {
  std::vector<std::string> names;
  rfcorr::api::AllSections all;
  all.for_each_section([&](const char* name, auto&) { names.push_back(name); });
  CHECK(names == rfcorr::stage::known_sections());
  std::ifstream in(rfcorr::test::source_file("configs/default.json"));
  auto defaults = nlohmann::json::parse(in);
  for (const auto& name : names) {
    INFO("section " << name);
    REQUIRE(defaults.contains(name));
    nlohmann::json file = defaults[name];
    for (auto it = file.begin(); it != file.end();)
      it = it.key()[0] == '_' ? file.erase(it) : std::next(it);
    CHECK(rfcorr::api::section_defaults(name) == file);
  }
  CHECK_THAT(message_of([] { rfcorr::api::section_defaults("wsk"); }), Catch::Contains("no config section 'wsk'"));
}

TEST_CASE("a rule between keys is checked once every value is read", "[config]") {
  rfcorr::fmap::ZoomOutOptions o;
  auto set = rfcorr::config::bind("refine", &o);
  // k_start above the default k_end on the way to a consistent pair: no error until the end.
  set.apply_text("k_start", "150", "--set");
  CHECK_THAT(message_of([&] { set.check_relations("--set"); }),
             Catch::Contains("--set: refine: k_start = 150 must be at most k_end = 100"));
  set.apply_text("k_end", "160", "--set");
  CHECK_NOTHROW(set.check_relations("--set"));
  CHECK_THAT(set.help(), Catch::Contains("and k_start <= k_end"));
  rfcorr::spectral::SpectrumOptions sp;
  auto spectrum = rfcorr::config::bind("spectrum", &sp);
  spectrum.apply_text("ncv", "100", "--set");  // = num_eigenpairs: cannot hold them
  CHECK_THAT(message_of([&] { spectrum.check_relations("f.json"); }), Catch::Contains("ncv = 100 must exceed"));
  spectrum.apply_text("ncv", "0", "--set");
  CHECK_NOTHROW(spectrum.check_relations("f.json"));
}

TEST_CASE("check_config_values refuses what each section's declaration refuses, naming origin, key and rule",
          "[config]") {
  using rfcorr::api::check_config_values;
  auto msg = [](const nlohmann::json& config) {
    return message_of([&] { check_config_values(config, "p.json: config"); });
  };
  // One value out of range, or a choice that does not exist, per section.
  const std::vector<std::pair<nlohmann::json, std::string>> bad = {
      {{{"spectrum", {{"ncv", 5}}}}, "p.json: config: spectrum: ncv = 5 must exceed num_eigenpairs = 100"},
      {{{"wks", {{"variance", 0}}}}, "p.json: config: wks.variance = 0: must be > 0"},
      {{{"train", {{"num_labels", -1}}}}, "train.num_labels = -1: must be >= 0"},
      {{{"predict", {{"min_probability", 1.5}}}}, "predict.min_probability = 1.5: must be <= 1"},
      {{{"affinity", {{"neighbours", 0}}}}, "affinity.neighbours = 0: must be >= 1"},
      {{{"fps", {{"metric", "manhattan"}}}}, "fps.metric = \"manhattan\": must be one of euclidean | geodesic"},
      {{{"geodesics", {{"heat_time_factor", 0}}}}, "geodesics.heat_time_factor = 0: must be > 0"},
      {{{"symmetry", {{"trim", 0}}}}, "symmetry.trim = 0: must be > 0"},
      {{{"gtmatch", {{"distortion_scale", -1}}}}, "gtmatch.distortion_scale = -1: must be > 0"},
      {{{"fmap", {{"match_weight", -1}}}}, "fmap.match_weight = -1: must be >= 0"},
      {{{"fmap", {{"orientation", "sideways"}}}}, "fmap.orientation = \"sideways\": must be one of none | global | local"},
      {{{"fmap", {{"nearest", "fast"}}}}, "must be one of auto | kdtree | brute | prefix | approx | surface"},
      {{{"fmap", {{"landmark_width", 0}}}}, "fmap.landmark_width = 0: must be > 0"},
      {{{"fmap", {{"orientation_eigenpairs", 0}}}}, "fmap.orientation_eigenpairs = 0: must be >= 1"},
      {{{"unsupervised", {{"eigenpairs", 1}}}}, "unsupervised.eigenpairs = 1: must be >= 2"},
      {{{"refine", {{"step", 0}}}}, "refine.step = 0: must be >= 1"},
      {{{"refine", {{"k_start", 30}, {"k_end", 20}}}}, "refine: k_start = 30 must be at most k_end = 20"},
      {{{"refine", {{"final_nearest", "close"}}}}, "must be one of surface | exact"},
      {{{"refine", {{"orientation_at", "never"}}}}, "must be one of before | after | both"},
      {{{"refine", {{"orientation_smoothing", 0}}}}, "refine.orientation_smoothing = 0: must be >= 1"},
      {{{"eval", {{"curve_points", 1}}}}, "eval.curve_points = 1: must be >= 2"},
      {{{"eval", {{"method", "guess"}}}}, "must be one of exact | heat"},
      {{{"eval", {{"heat_skip_margin", -0.01}}}}, "eval.heat_skip_margin = -0.01: must be >= 0"},
      {{{"eval", {{"curve_max", 0}}}}, "eval.curve_max = 0: must be > 0"},
      {{{"labels", {{"base", 2}}}}, "labels.base = 2: must be 0 or 1"},
      {{{"labels", {{"uncovered", "drop"}}}}, "must be one of nearest | exclude"},
      {{{"wsk", nlohmann::json::object()}}, "unknown section 'wsk'"},
      {{{"eval", {{"curve_pts", 3}}}}, "unknown key 'eval.curve_pts'"},
  };
  std::set<std::string> sections;
  for (const auto& [config, fragment] : bad) {
    INFO(config.dump());
    CHECK_THAT(msg(config), Catch::Contains(fragment));
    sections.insert(config.begin().key());
  }
  CHECK(sections.size() == rfcorr::stage::known_sections().size() + 1);  // every section, and a misspelt one
  // What the declarations accept passes, defaults and comments included.
  nlohmann::json good = {{"refine", {{"k_start", 10}, {"k_end", 10}, {"_comment", "x"}}},
                         {"fmap", {{"match_weight", 0}, {"nearest", "prefix"}}},
                         {"eval", {{"exact_max", 0.1}}},
                         {"_comment", "sections of every stage"}};
  CHECK_NOTHROW(check_config_values(good, "p.json"));
}

namespace {
struct CheckedOptions {
  int k = 10;
  double tolerance = 0.1;
  int ncv = 0;
  void declare(rfcorr::config::OptionSet& s) {
    s.add("k", &k, "count").at_least(2);
    s.add("tolerance", &tolerance, "small").above(0).below(1);
    s.add("ncv", &ncv, "subspace").at_least(0);
    s.relation("ncv = 0 or ncv > k", [this]() -> std::string {
      return ncv == 0 || ncv > k ? "" : "ncv = " + std::to_string(ncv) + " must exceed k = " + std::to_string(k);
    });
  }
};
}  // namespace

TEST_CASE("config::validate runs the declared checks and relations on values set in code", "[config]") {
  CheckedOptions o;
  CHECK_NOTHROW(rfcorr::config::validate("toy", o, "a call"));
  o.k = 1;  // what no config file or --set could give, set by a caller of the library
  CHECK(message_of([&] { rfcorr::config::validate("toy", o, "a call"); }) == "a call: toy.k = 1: must be >= 2");
  o.k = 10;
  o.tolerance = 1.0;
  CHECK_THAT(message_of([&] { rfcorr::config::validate("toy", o, "a call"); }),
             Catch::StartsWith("a call: toy.tolerance = 1.0: "));
  o.tolerance = std::nan("");
  CHECK_THAT(message_of([&] { rfcorr::config::validate("toy", o, "a call"); }), Catch::Contains("must be finite"));
  o.tolerance = 0.1;
  o.ncv = 5;  // each value is in range, the relation between them is not
  CHECK(message_of([&] { rfcorr::config::validate("toy", o, "a call"); }) == "a call: toy: ncv = 5 must exceed k = 10");
  CHECK(o.ncv == 5);  // validation reads the values, it does not change them
}
