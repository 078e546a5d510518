#include "pipeline/validate.hpp"

#include <cctype>

#include "api/sections.hpp"
#include "pipeline/makefile.hpp"
#include "util/error.hpp"

namespace rfcorr::pipeline {
namespace {

std::string kind_name(const nlohmann::json& v) {
  if (v.is_boolean()) return "a bool";
  if (v.is_number_integer()) return "an integer";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "a list";
  if (v.is_object()) return "an object";
  return "null";
}

/// Whether `value` may stand where the default is `def` (an integer where a number is expected is fine).
bool same_kind(const nlohmann::json& def, const nlohmann::json& value) {
  if (def.is_boolean()) return value.is_boolean();
  if (def.is_number_integer()) return value.is_number_integer();
  if (def.is_number()) return value.is_number();
  if (def.is_string()) return value.is_string();
  if (def.is_array()) {
    if (!value.is_array()) return false;
    for (const auto& x : value) {
      if (!x.is_number() && !x.is_string() && !x.is_boolean()) return false;
      for (const auto& d : def)
        if (!same_kind(d, x)) return false;
    }
    return true;
  }
  return def.type() == value.type();
}

void check_config(const nlohmann::json& config, const nlohmann::json& defaults, const std::string& where) {
  if (!config.is_object()) throw UsageError(where + ": 'config' must be an object of sections, got " + config.dump());
  for (auto s = config.begin(); s != config.end(); ++s) {
    if (!s.key().empty() && s.key()[0] == '_') continue;
    if (!defaults.contains(s.key()) || !defaults[s.key()].is_object()) {
      std::string list;
      for (auto d = defaults.begin(); d != defaults.end(); ++d)
        if (d.value().is_object() && d.key()[0] != '_') list += (list.empty() ? "" : ", ") + d.key();
      throw UsageError(where + ": config: unknown section '" + s.key() + "' (the sections are: " + list + ")");
    }
    if (!s.value().is_object())
      throw UsageError(where + ": config: section '" + s.key() + "' must be an object, got " + s.value().dump());
    const nlohmann::json& known = defaults[s.key()];
    for (auto k = s.value().begin(); k != s.value().end(); ++k) {
      if (!k.key().empty() && k.key()[0] == '_') continue;
      if (!known.contains(k.key())) {
        std::string list;
        for (auto d = known.begin(); d != known.end(); ++d)
          if (d.key()[0] != '_') list += (list.empty() ? "" : ", ") + d.key();
        throw UsageError(where + ": config: unknown key '" + s.key() + "." + k.key() + "' (the keys of '" + s.key() +
                         "' are: " + list + ")");
      }
      if (!same_kind(known[k.key()], k.value()))
        throw UsageError(where + ": config: " + s.key() + "." + k.key() + " = " + k.value().dump() + " is " +
                         kind_name(k.value()) + ", the option takes " + kind_name(known[k.key()]) + " (default " +
                         known[k.key()].dump() + ")");
    }
  }
}

}  // namespace

bool is_plain_name(const std::string& name) {
  if (name.empty() || name[0] == '.' || name[0] == '-' || name.size() > 200) return false;
  for (unsigned char c : name)
    if (!(std::isalnum(c) || c == '.' || c == '_' || c == '-' || c == '+')) return false;
  return true;
}

void validate_plan(const Plan& plan, const nlohmann::json& defaults, const std::string& origin) {
  auto plain = [&](const std::string& name, const std::string& what) {
    if (!is_plain_name(name))
      throw UsageError(origin + ": " + what + " '" + name +
                       "' is not a plain name (letters, digits, '.', '_', '-', '+'; not starting with '.' or '-'): "
                       "it names files and folders under the results folder");
  };
  if (!plan.name.empty()) plain(plan.name, "the name");
  if (!defaults.empty()) check_config(plan.config, defaults, origin);
  // The values as the stages will read them (the config files write_config_files writes), checked by the
  // sections' own declarations: ranges, choices, sizes, bases and the rules between keys.
  api::check_config_values(plan.config, origin + ": config");
  for (const auto& s : plan.shapes) plain(s.name, "shape");
  for (const auto& r : plan.runs) {
    plain(r.id, "run id");
    if (!r.group.empty()) plain(r.group, "run '" + r.id + "': group");
    // Runs the protocol expands (per_class) carry no config of their own.
    if (!defaults.empty() && !r.config.is_null()) check_config(r.config, defaults, origin + ": run '" + r.id + "'");
    if (!r.config.is_object()) continue;
    nlohmann::json sections = nlohmann::json::object();
    for (auto it = r.config.begin(); it != r.config.end(); ++it)
      if (!it.key().empty() && it.key()[0] != '_') sections[it.key()] = run_section(plan, r, it.key());
    api::check_config_values(sections, origin + ": run '" + r.id + "': config");
  }
}

}  // namespace rfcorr::pipeline
