#include "api/sections.hpp"

#include "util/error.hpp"

namespace rfcorr::api {

namespace {
std::string section_list() {
  std::string list;
  AllSections all;
  all.for_each_section([&](const char* name, auto&) { list += (list.empty() ? "" : ", ") + std::string(name); });
  return list;
}
}  // namespace

nlohmann::json section_defaults(const std::string& section) {
  AllSections all;
  nlohmann::json j;
  bool found = false;
  all.for_each_section([&](const char* name, auto& options) {
    if (section != name) return;
    j = config::bind(name, &options).defaults_json();
    found = true;
  });
  if (!found) throw UsageError("no config section '" + section + "' (the sections are: " + section_list() + ")");
  return j;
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

}  // namespace rfcorr::api
