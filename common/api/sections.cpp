#include "api/sections.hpp"

#include <algorithm>
#include <sstream>

#include "stage/registry.hpp"
#include "util/error.hpp"

namespace rfcorr::api {

namespace {
std::string section_list() {
  std::string list;
  for (const auto& k : stage::known_sections()) list += (list.empty() ? "" : ", ") + k;
  return list;
}

/// The declared defaults of one section in declaration order, or null when no struct declares it.
nlohmann::ordered_json ordered_defaults(const std::string& section) {
  const auto& known = stage::known_sections();
  nlohmann::ordered_json out;
  if (std::find(known.begin(), known.end(), section) == known.end()) return out;
  AllSections all;
  all.for_each_section([&](const char* name, auto& options) {
    if (section != name) return;
    const config::OptionSet set = config::bind(name, &options);
    const nlohmann::json values = set.defaults_json();
    out = nlohmann::ordered_json::object();
    for (const auto& key : set.keys()) out[key] = nlohmann::ordered_json::parse(values.at(key).dump());
  });
  return out;
}

void write_value(std::ostream& out, const nlohmann::ordered_json& v, int indent) {
  const std::string pad(size_t(indent + 2), ' ');
  if (v.is_object()) {
    if (v.empty()) {
      out << "{}";
      return;
    }
    out << "{\n";
    bool first = true;
    for (auto it = v.begin(); it != v.end(); ++it) {
      out << (first ? "" : ",\n") << pad << nlohmann::ordered_json(it.key()).dump() << ": ";
      write_value(out, it.value(), indent + 2);
      first = false;
    }
    out << "\n" << std::string(size_t(indent), ' ') << "}";
  } else if (v.is_array()) {
    // Lists of options are short lists of numbers: one line each.
    out << "[";
    for (size_t i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v[i].dump();
    out << "]";
  } else {
    out << v.dump();
  }
}
}  // namespace

nlohmann::json section_defaults(const std::string& section) {
  const nlohmann::ordered_json defaults = ordered_defaults(section);
  if (defaults.is_null())
    throw UsageError("no config section '" + section + "' (the sections are: " + section_list() + ")");
  return nlohmann::json::parse(defaults.dump());
}

void check_config_values(const nlohmann::json& config, const std::string& origin) {
  if (!config.is_object()) throw UsageError(origin + ": a config is a JSON object of sections, got " + config.dump());
  for (auto it = config.begin(); it != config.end(); ++it) {
    if (!it.key().empty() && it.key()[0] == '_') continue;
    AllSections all;  // fresh defaults for every section: one section's values never leak into another's check
    bool found = false;
    all.for_each_section([&](const char* name, auto& options) {
      if (it.key() != name) return;
      found = true;
      config::OptionSet set = config::bind(name, &options);
      set.apply_json(it.value(), origin);
      set.check_relations(origin);
    });
    if (!found)
      throw UsageError(origin + ": unknown section '" + it.key() + "' (the sections are: " + section_list() + ")");
  }
}

std::vector<std::string> declared_sections() {
  std::vector<std::string> out;
  AllSections all;
  all.for_each_section([&](const char* name, auto&) { out.push_back(name); });
  std::sort(out.begin(), out.end());
  return out;
}

nlohmann::ordered_json default_config() {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["_comment"] =
      "Defaults of every stage, one section per config section, keys = the options. Generated from the options' "
      "declarations by `rfcorr-plan --print-default-config > configs/default.json` (edit the code, not this "
      "file; a test fails when they differ). Each stage prints its own with --print-config.";
  for (const auto& section : stage::known_sections()) j[section] = ordered_defaults(section);
  return j;
}

std::string default_config_text() {
  std::ostringstream out;
  write_value(out, default_config(), 0);
  out << "\n";
  return out.str();
}

}  // namespace rfcorr::api
