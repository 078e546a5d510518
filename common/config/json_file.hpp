#pragma once
// Reading JSON written by users (config files, pipelines, `--set` values, the config an artifact records):
// every failure is a UsageError naming the file and the place, never an exception of the JSON library (which
// the stages would report as an internal error), and the nesting depth is bounded, because the library's
// recursion over a value nested 100,000 deep overflows the stack.
#include <nlohmann/json.hpp>
#include <string>

namespace rfcorr::config {

/// The deepest nesting accepted: far beyond any config (3 levels) or pipeline (6).
constexpr int kMaxJsonDepth = 100;

/// Parses JSON text.
/// @param[in] text    the JSON
/// @param[in] origin  what it is, for messages (a file name, "--set wks.k_values")
/// @throws UsageError "ORIGIN: not valid JSON (byte N: ...)", "nested deeper than 100 levels", a number too
///         large for a double (1e400)
nlohmann::json parse_json(const std::string& text, const std::string& origin);

/// Reads and parses a JSON file.
/// @param[in] path  the file
/// @param[in] what  what the file is, for messages (e.g. "the config file")
/// @throws UsageError when `path` is a folder or not valid JSON (parse_json); IoError when it cannot be read
nlohmann::json read_json_file(const std::string& path, const std::string& what);

}  // namespace rfcorr::config
