// The bounded JSON reader (config/json_file.hpp): nesting beyond the bound, numbers beyond a double, folders
// and broken files are usage errors naming the origin; everything within the bound reads as nlohmann does.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "config/json_file.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {
std::string nested(int depth) { return std::string(size_t(depth), '[') + std::string(size_t(depth), ']'); }
std::string message_of(const std::string& text) {
  try {
    config::parse_json(text, "c.json");
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("parse_json: nesting up to the bound reads, one level more is a usage error", "[config][json]") {
  CHECK(config::parse_json(nested(config::kMaxJsonDepth), "c.json") ==
        nlohmann::json::parse(nested(config::kMaxJsonDepth)));
  CHECK_THAT(message_of(nested(config::kMaxJsonDepth + 1)), Catch::Contains("c.json: JSON nested deeper than"));
  // The depth that crashed every stage: refused, not a stack overflow.
  CHECK_THAT(message_of(nested(100000)), Catch::Contains("nested deeper"));
  CHECK_THAT(message_of("{\"a\": " + nested(100000) + "}"), Catch::Contains("nested deeper"));
}

TEST_CASE("parse_json: library exceptions become usage errors naming the origin", "[config][json]") {
  CHECK_THAT(message_of("{\"wks\": {\"variance\": 1e400}}"), Catch::Contains("c.json: not valid JSON") &&
                                                                  Catch::Contains("1e400"));
  CHECK_THAT(message_of("{\"wks\": "), Catch::Contains("c.json: not valid JSON (byte"));
  CHECK_THAT(message_of(""), Catch::Contains("not valid JSON"));
  const nlohmann::json j = config::parse_json("{\"a\": [1, 2.5, \"x\"], \"b\": {\"c\": null}}", "c.json");
  CHECK(j == nlohmann::json::parse("{\"a\": [1, 2.5, \"x\"], \"b\": {\"c\": null}}"));
}

TEST_CASE("read_json_file: a folder is a usage error, a missing file an I/O error", "[config][json]") {
  const fs::path d = test::scratch_dir("json_file");
  fs::create_directories(d / "folder.json");
  CHECK_THROWS_AS(config::read_json_file((d / "folder.json").string(), "the config file"), UsageError);
  CHECK_THROWS_AS(config::read_json_file((d / "absent.json").string(), "the config file"), IoError);
  std::ofstream(d / "ok.json") << "{\"x\": 1}";
  CHECK(config::read_json_file((d / "ok.json").string(), "the config file")["x"] == 1);
}
