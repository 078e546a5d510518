#include "config/options.hpp"

#include <cmath>
#include <sstream>

#include "config/json_file.hpp"
#include "util/error.hpp"

namespace rfcorr::config {

bool OptionSet::has(const std::string& key) const { return find(key) != nullptr; }

std::vector<std::string> OptionSet::keys() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back(e.key);
  return out;
}

const OptionSet::Entry* OptionSet::find(const std::string& key) const {
  for (const auto& e : entries_)
    if (e.key == key) return &e;
  return nullptr;
}

nlohmann::json OptionSet::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& e : entries_) j[e.key] = e.get();
  return j;
}

nlohmann::json OptionSet::defaults_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& e : entries_) j[e.key] = e.default_value;
  return j;
}

namespace {

/// The numbers of a value: itself, or the elements of a list.
std::vector<double> numbers_of(const nlohmann::json& v) {
  std::vector<double> out;
  if (v.is_number()) out.push_back(v.get<double>());
  if (v.is_array())
    for (const auto& x : v)
      if (x.is_number()) out.push_back(x.get<double>());
  return out;
}

std::string shortest(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace

OptionSet::Checks& OptionSet::Checks::rule(std::function<std::string(const nlohmann::json&)> rule) {
  set_->entries_[index_].checks.push_back(std::move(rule));
  return *this;
}

#define RFCORR_BOUND(name, op, words)                                                               \
  OptionSet::Checks& OptionSet::Checks::name(double bound) {                                        \
    set_->entries_[index_].rules.push_back(std::string(words) + " " + shortest(bound));             \
    return rule([bound](const nlohmann::json& v) -> std::string {                                   \
      for (double x : numbers_of(v))                                                                \
        if (!(x op bound)) return "must be " + std::string(words) + " " + shortest(bound);          \
      return "";                                                                                    \
    });                                                                                             \
  }
RFCORR_BOUND(at_least, >=, ">=")
RFCORR_BOUND(above, >, ">")
RFCORR_BOUND(at_most, <=, "<=")
RFCORR_BOUND(below, <, "<")
#undef RFCORR_BOUND

OptionSet::Checks& OptionSet::Checks::one_of(const std::vector<std::string>& choices) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : " | ") + c;
  set_->entries_[index_].rules.push_back(list);
  return rule([choices, list](const nlohmann::json& v) -> std::string {
    if (!v.is_string()) return "";
    for (const auto& c : choices)
      if (v.get<std::string>() == c) return "";
    return "must be one of " + list;
  });
}

OptionSet::Checks& OptionSet::Checks::base() {
  set_->entries_[index_].rules.push_back("0 or 1");
  return rule([](const nlohmann::json& v) -> std::string {
    for (double x : numbers_of(v))
      if (x != 0 && x != 1) return "must be 0 or 1 (an index base)";
    return "";
  });
}

OptionSet::Checks& OptionSet::Checks::sizes(const std::vector<size_t>& allowed) {
  std::string list;
  for (size_t n : allowed) list += (list.empty() ? "" : " or ") + std::to_string(n);
  set_->entries_[index_].rules.push_back(list + " values");
  return rule([allowed, list](const nlohmann::json& v) -> std::string {
    if (!v.is_array()) return "";
    for (size_t n : allowed)
      if (v.size() == n) return "";
    return "must hold " + list + " values, got " + std::to_string(v.size());
  });
}

OptionSet::Checks& OptionSet::Checks::ascending() {
  set_->entries_[index_].rules.push_back("ascending");
  return rule([](const nlohmann::json& v) -> std::string {
    const auto x = numbers_of(v);
    for (size_t i = 1; i < x.size(); ++i)
      if (!(x[i] > x[i - 1])) return "must be strictly ascending";
    return "";
  });
}

std::string OptionSet::violation(const Entry& e, const nlohmann::json& value) const {
  for (double x : numbers_of(value))
    if (!std::isfinite(x)) return "must be finite";
  for (const auto& check : e.checks) {
    std::string why = check(value);
    if (!why.empty()) return why;
  }
  return "";
}

void OptionSet::relation(const std::string& description, std::function<std::string()> rule) {
  relations_.push_back({description, std::move(rule)});
}

void OptionSet::check_relations(const std::string& origin) const {
  for (const auto& r : relations_) {
    const std::string why = r.rule();
    if (!why.empty()) throw UsageError(origin + ": " + section_ + ": " + why);
  }
}

std::string OptionSet::check_defaults() const {
  for (const auto& e : entries_) {
    std::string why = violation(e, e.default_value);
    if (!why.empty()) return section_ + "." + e.key + " = " + e.default_value.dump() + ": " + why;
  }
  for (const auto& r : relations_) {
    std::string why = r.rule();
    if (!why.empty()) return section_ + ": " + why;
  }
  return "";
}

void OptionSet::validate(const std::string& origin) const {
  for (const auto& e : entries_) {
    const nlohmann::json value = e.get();
    const std::string why = violation(e, value);
    if (!why.empty()) throw UsageError(origin + ": " + section_ + "." + e.key + " = " + value.dump() + ": " + why);
  }
  check_relations(origin);
}

void OptionSet::set_checked(const Entry& e, const nlohmann::json& value, const std::string& origin) const {
  if (e.fits(value)) {
    const std::string why = violation(e, value);
    if (!why.empty())
      throw UsageError(origin + ": " + section_ + "." + e.key + " = " + value.dump() + ": " + why);
  }
  try {
    e.set(value);
  } catch (const nlohmann::json::exception& ex) {
    std::string what = ex.what();
    auto pos = what.find("] ");
    throw UsageError(origin + ": " + section_ + "." + e.key + ": " +
                     (pos == std::string::npos ? what : what.substr(pos + 2)) + " (the option is a " + e.type +
                     ")");
  }
}

void OptionSet::apply_json(const nlohmann::json& values, const std::string& origin) {
  if (!values.is_object())
    throw UsageError(origin + ": section '" + section_ + "' must be a JSON object, got " + values.dump());
  for (auto it = values.begin(); it != values.end(); ++it) {
    if (!it.key().empty() && it.key()[0] == '_') continue;  // "_comment" keys document a config file
    const Entry* e = find(it.key());
    if (!e) {
      std::string known;
      for (const auto& x : entries_) known += (known.empty() ? "" : ", ") + x.key;
      throw UsageError(origin + ": unknown key '" + section_ + "." + it.key() + "' (the keys of '" + section_ +
                       "' are: " + known + ")");
    }
    set_checked(*e, it.value(), origin);
  }
}

void OptionSet::apply_text(const std::string& key, const std::string& text, const std::string& origin) {
  const Entry* e = find(key);
  if (!e) {
    std::string known;
    for (const auto& x : entries_) known += (known.empty() ? "" : ", ") + x.key;
    throw UsageError(origin + ": unknown key '" + section_ + "." + key + "' (the keys of '" + section_ +
                     "' are: " + known + ")");
  }
  nlohmann::json value;
  if (e->type == "string") {
    value = text;
  } else {
    try {
      value = parse_json(text, origin);
    } catch (const UsageError& why) {
      const std::string shown = text.size() > 60 ? text.substr(0, 60) + "..." : text;
      const bool deep = std::string(why.what()).find("nested deeper") != std::string::npos;
      throw UsageError(origin + ": " + section_ + "." + key + ": cannot read '" + shown + "' as a " + e->type +
                       (deep ? " (nested deeper than " + std::to_string(kMaxJsonDepth) + " levels)" : ""));
    }
  }
  set_checked(*e, value, origin);
}

std::string OptionSet::help() const {
  std::ostringstream out;
  for (const auto& e : entries_) {
    std::string lhs = "  " + section_ + "." + e.key + " = " + e.default_value.dump();
    out << lhs;
    if (lhs.size() < 40) out << std::string(40 - lhs.size(), ' ');
    else out << "\n" << std::string(40, ' ');
    out << e.help << " (" << e.type;
    for (const auto& r : e.rules) out << "; " << r;
    out << ")\n";
  }
  for (const auto& r : relations_) out << "  and " << r.description << "\n";
  return out.str();
}

}  // namespace rfcorr::config
