#include "config/json_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "util/error.hpp"

namespace rfcorr::config {
namespace {

struct TooDeep {};

/// The library's message without its "[json.exception.parse_error.101] " prefix.
std::string library_message(const nlohmann::json::exception& e) {
  const std::string what = e.what();
  const auto pos = what.find("] ");
  return pos == std::string::npos ? what : what.substr(pos + 2);
}

}  // namespace

nlohmann::json parse_json(const std::string& text, const std::string& origin) {
  // The callback sees each object and array as it opens, before anything deeper is built.
  const nlohmann::json::parser_callback_t bound = [](int depth, nlohmann::json::parse_event_t event,
                                                     nlohmann::json&) {
    if ((event == nlohmann::json::parse_event_t::object_start || event == nlohmann::json::parse_event_t::array_start) &&
        depth >= kMaxJsonDepth)
      throw TooDeep{};
    return true;
  };
  try {
    return nlohmann::json::parse(text, bound);
  } catch (const TooDeep&) {
    throw UsageError(origin + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                     " levels (objects and lists within each other): not a config this program reads");
  } catch (const nlohmann::json::parse_error& e) {
    throw UsageError(origin + ": not valid JSON (byte " + std::to_string(e.byte) + ": " + library_message(e) + ")");
  } catch (const nlohmann::json::exception& e) {
    // e.g. out_of_range 406 for a number beyond the range of a double (1e400)
    throw UsageError(origin + ": not valid JSON: " + library_message(e));
  }
}

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    throw IoError(path + ": cannot open " + what + ": " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw UsageError(path + ": is a folder, not " + what + " (a JSON file)");
  if (!S_ISREG(st.st_mode)) throw UsageError(path + ": is not a regular file (" + what + " is a JSON file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open " + what + ": " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw IoError(path + ": cannot read " + what);
  return parse_json(text.str(), path);
}

}  // namespace rfcorr::config
