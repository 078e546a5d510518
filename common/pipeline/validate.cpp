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

enum class Kind { kString, kBool, kCount, kStringList, kCountList, kObject, kRuns, kExports, kCorrespondence, kPairs };

struct Key {
  const char* name;
  Kind kind;
};

const Key kPipelineKeys[] = {
    {"name", Kind::kString},         {"description", Kind::kString},   {"dataset", Kind::kString},
    {"classes", Kind::kStringList},  {"protocol", Kind::kString},      {"train_count", Kind::kCount},
    {"min_class_size", Kind::kCount}, {"seed", Kind::kCount},          {"methods", Kind::kStringList},
    {"symmetry", Kind::kBool},       {"config", Kind::kObject},        {"runs", Kind::kRuns},
    {"counts", Kind::kCountList},    {"test", Kind::kString},          {"class", Kind::kString},
    {"report", Kind::kObject},       {"max_tests", Kind::kCount},      {"symmetry_shape", Kind::kString},
    {"export", Kind::kExports},      {"correspondence", Kind::kCorrespondence}};
const Key kRunKeys[] = {{"id", Kind::kString},           {"train", Kind::kStringList}, {"reference", Kind::kString},
                        {"tests", Kind::kStringList},    {"pairs", Kind::kPairs},      {"pair_matching", Kind::kString},
                        {"group", Kind::kString},        {"config", Kind::kObject}};
const Key kExportKeys[] = {{"run", Kind::kString}, {"test", Kind::kString}, {"method", Kind::kString}};
const Key kCorrespondenceKeys[] = {{"kind", Kind::kString}, {"points", Kind::kString}, {"sym", Kind::kString},
                                   {"pairs", Kind::kString}, {"base", Kind::kCount}};

const char* expected(Kind k) {
  switch (k) {
    case Kind::kString: return "a string";
    case Kind::kBool: return "true or false";
    case Kind::kCount: return "a non-negative integer";
    case Kind::kStringList: return "a list of strings";
    case Kind::kCountList: return "a list of non-negative integers";
    case Kind::kObject: return "an object";
    case Kind::kRuns: return "a list of runs ({\"id\", \"train\", \"tests\", ...})";
    case Kind::kExports: return "a list of {\"run\", \"test\", \"method\"}";
    case Kind::kCorrespondence: return "\"identity\" or an object (docs/correspondence.md)";
    case Kind::kPairs: return "[[M, N], ...] or {\"all\": [shapes]}";
  }
  return "";
}

std::string shown(const nlohmann::json& v) {
  std::string s = v.dump();
  return s.size() > 60 ? s.substr(0, 60) + "..." : s;
}

bool is_count(const nlohmann::json& v) { return v.is_number_unsigned() || (v.is_number_integer() && v.get<int64_t>() >= 0); }

bool all_of(const nlohmann::json& v, bool (*fits)(const nlohmann::json&)) {
  if (!v.is_array()) return false;
  for (const auto& x : v)
    if (!fits(x)) return false;
  return true;
}

class SchemaCheck {
 public:
  explicit SchemaCheck(std::string file) : file_(std::move(file)) {}

  template <size_t N>
  void object(const nlohmann::json& v, const std::string& path, const Key (&keys)[N], const std::string& what) {
    if (!v.is_object()) fail(path, what + " must be a JSON object, got " + shown(v));
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (!it.key().empty() && it.key()[0] == '_') continue;
      const Key* key = nullptr;
      for (const Key& k : keys)
        if (it.key() == k.name) key = &k;
      if (!key) {
        std::string list;
        for (const Key& k : keys) list += (list.empty() ? "" : ", ") + std::string(k.name);
        fail(path, "unknown key '" + it.key() + "' (" + what + " has the keys: " + list + ")");
      }
      value(it.value(), join(path, it.key()), key->kind);
    }
  }

 private:
  static std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
  static std::string at(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
    throw UsageError((file_.empty() ? "pipeline" : file_) + ": " + (path.empty() ? "" : path + ": ") + problem);
  }

  void value(const nlohmann::json& v, const std::string& path, Kind kind) {
    bool fits = true;
    switch (kind) {
      case Kind::kString: fits = v.is_string(); break;
      case Kind::kBool: fits = v.is_boolean(); break;
      case Kind::kCount: fits = is_count(v); break;
      case Kind::kStringList: fits = all_of(v, [](const nlohmann::json& x) { return x.is_string(); }); break;
      case Kind::kCountList: fits = all_of(v, is_count); break;
      case Kind::kObject: fits = v.is_object(); break;
      case Kind::kRuns:
        if (!(fits = v.is_array())) break;
        for (size_t i = 0; i < v.size(); ++i) object(v[i], at(path, i), kRunKeys, "a run");
        break;
      case Kind::kExports:
        if (!(fits = v.is_array())) break;
        for (size_t i = 0; i < v.size(); ++i) object(v[i], at(path, i), kExportKeys, "an export");
        break;
      case Kind::kCorrespondence:
        if (v.is_string()) break;
        object(v, path, kCorrespondenceKeys, "a correspondence");
        break;
      case Kind::kPairs:
        if (v.is_object()) {
          fits = v.size() == 1 && v.contains("all") && v["all"].is_array();
          if (fits)
            for (size_t i = 0; i < v["all"].size(); ++i)
              if (!v["all"][i].is_string()) fail(at(path + ".all", i), "must be a shape name (a string), got " + shown(v["all"][i]));
          break;
        }
        if (!(fits = v.is_array())) break;
        for (size_t i = 0; i < v.size(); ++i)
          if (!(v[i].is_array() && v[i].size() == 2 && v[i][0].is_string() && v[i][1].is_string()))
            fail(at(path, i), "a pair is [M, N] (two shape names), got " + shown(v[i]));
        break;
    }
    if (!fits) {
      // Point at the element of a list that is wrong, where one is.
      if ((kind == Kind::kStringList || kind == Kind::kCountList) && v.is_array())
        for (size_t i = 0; i < v.size(); ++i)
          if (kind == Kind::kStringList ? !v[i].is_string() : !is_count(v[i]))
            fail(at(path, i), std::string("must be ") + (kind == Kind::kStringList ? "a string" : "a non-negative integer") +
                                  ", got " + shown(v[i]));
      fail(path, std::string("must be ") + expected(kind) + ", got " + shown(v));
    }
  }

  std::string file_;
};

}  // namespace

void check_pipeline_schema(const nlohmann::json& pipeline, const std::string& file) {
  SchemaCheck(file).object(pipeline, "", kPipelineKeys, "a pipeline");
}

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
