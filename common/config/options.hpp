#pragma once
// Options declared once, COLMAP-style: a stage's Options struct binds each field with its name and help in a
// `declare(OptionSet&)` method; the same declaration then serves the config file (configs/default.json,
// one section per stage), `--set section.key=value`, `--print-config` and `--help`, and the default printed is
// always the value the code initialises the field with.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace rfcorr::config {

/// The names of an enum's values, declared once beside the enum (e.g. `{{"exact", Method::kExact}, ...}`):
/// the option that holds it (OptionSet::add_enum), its messages and what artifacts record all use them.
template <class E>
using EnumNames = std::vector<std::pair<std::string, E>>;

/// "a | b | c": the names, for help and messages.
template <class E>
std::string enum_choices(const EnumNames<E>& names) {
  std::string list;
  for (const auto& [name, value] : names) list += (list.empty() ? "" : " | ") + name;
  return list;
}

/// The name of `value`; std::logic_error for a value the table lacks (a programming error).
template <class E>
const std::string& enum_name(const EnumNames<E>& names, E value) {
  for (const auto& [name, v] : names)
    if (v == value) return name;
  throw std::logic_error("enum value without a name");
}

/// The value called `name`, or std::invalid_argument "'name': must be one of a | b".
template <class E>
E parse_enum(const EnumNames<E>& names, const std::string& name) {
  for (const auto& [n, value] : names)
    if (n == name) return value;
  throw std::invalid_argument("'" + name + "': must be one of " + enum_choices(names));
}

/// The options of one config section, bound to the fields of an Options struct.
class OptionSet {
 public:
  /// @param[in] section  name of the section in the config file (e.g. "spectrum")
  explicit OptionSet(std::string section) : section_(std::move(section)) {}

  /// The checks of one option, declared with it: `s.add("tolerance", &tolerance, "...").above(0).below(1)`.
  /// A value that fails one is a UsageError when the config file or --set is read, naming the option, the
  /// value and the rule. Number options (and the numbers of lists) must always be finite.
  class Checks {
   public:
    Checks(OptionSet* set, size_t index) : set_(set), index_(index) {}
    Checks& at_least(double lo);  ///< value >= lo (each element of a list)
    Checks& above(double lo);     ///< value > lo
    Checks& at_most(double hi);   ///< value <= hi
    Checks& below(double hi);     ///< value < hi
    Checks& one_of(const std::vector<std::string>& choices);  ///< a string among `choices`
    Checks& base();               ///< an index base: 0 or 1
    Checks& sizes(const std::vector<size_t>& allowed);  ///< a list of one of these lengths
    Checks& ascending();          ///< a list in strictly increasing order
    /// Any other rule: `rule` returns an empty string when the value is fine, else what is wrong with it.
    Checks& rule(std::function<std::string(const nlohmann::json&)> rule);

   private:
    OptionSet* set_;
    size_t index_;
  };

  /// Binds `key` to `*field`; the field's current value is recorded as the default.
  /// Supported types: bool, int, int64_t, uint64_t, double, std::string, std::vector<int>, std::vector<double>.
  /// @return the option's checks, to chain its rules to
  template <class T>
  Checks add(const std::string& key, T* field, const std::string& help);

  /// Binds `key` to an enum `*field` by the names of its values: the config holds the name (a string), which is
  /// parsed when the config file or --set is read (a UsageError listing the accepted names otherwise), so
  /// the code compares enum values, never strings. The field's current value is the default.
  template <class E>
  Checks add_enum(const std::string& key, E* field, const EnumNames<E>& names, const std::string& help);

  /// A rule between options of the section (e.g. k_start <= k_end), which no single value can be checked
  /// for: `rule` reads the bound fields and returns an empty string when they agree, else what is wrong
  /// (naming the keys). Checked by check_relations once every value is read, not value by value, so that
  /// `--set refine.k_start=30 --set refine.k_end=40` may pass through k_start > k_end on the way.
  /// @param[in] description  the rule for --help, e.g. "k_start <= k_end"
  void relation(const std::string& description, std::function<std::string()> rule);

  /// Runs the relations on the current values: a UsageError "origin: section: what is wrong" for the first
  /// that fails. Cli::parse calls it after the config files and --set, the pipeline check after a section's
  /// values, Python after the keywords.
  void check_relations(const std::string& origin) const;

  /// Every default against its own checks, and the relations on the current values (the defaults, for a set
  /// just bound): the empty string, or the first that fails (a test runs it over every stage's options).
  std::string check_defaults() const;

  /// Every current value against its declared checks, then the relations: a UsageError "origin:
  /// section.key = value: what is wrong" for the first that fails. What a library call runs on options
  /// that came from code rather than from a config file or --set (config::validate below).
  void validate(const std::string& origin) const;

  const std::string& section() const { return section_; }
  bool has(const std::string& key) const;
  /// The keys in declaration order.
  std::vector<std::string> keys() const;

  /// The current values, as a JSON object (key -> value).
  nlohmann::json to_json() const;
  /// The declared defaults, as a JSON object.
  nlohmann::json defaults_json() const;

  /// Sets every key of a JSON object; an unknown key or a value of the wrong type is a UsageError naming
  /// `origin` (e.g. the config file), the section and the key.
  void apply_json(const nlohmann::json& values, const std::string& origin);

  /// Sets one key from command-line text: parsed as JSON where it is JSON (numbers, true/false, [1,2]),
  /// otherwise taken as a string.
  void apply_text(const std::string& key, const std::string& text, const std::string& origin);

  /// Help lines: "  section.key = default   help".
  std::string help() const;

 private:
  struct Entry {
    std::string key, type, help;
    nlohmann::json default_value;
    std::function<nlohmann::json()> get;
    std::function<void(const nlohmann::json&)> set;  // throws nlohmann::json::exception on a type mismatch
    std::function<bool(const nlohmann::json&)> fits;  // the value has the option's type
    std::vector<std::function<std::string(const nlohmann::json&)>> checks;  // "" or what is wrong
    std::vector<std::string> rules;  // for --help
  };
  std::string violation(const Entry& e, const nlohmann::json& value) const;
  const Entry* find(const std::string& key) const;
  void set_checked(const Entry& e, const nlohmann::json& value, const std::string& origin) const;

  std::string section_;
  std::vector<Entry> entries_;
  struct Relation {
    std::string description;
    std::function<std::string()> rule;
  };
  std::vector<Relation> relations_;
};

/// Builds the OptionSet of an Options struct that has `void declare(OptionSet&)`.
template <class Options>
OptionSet bind(const std::string& section, Options* options) {
  OptionSet set(section);
  options->declare(set);
  return set;
}

/// Runs the checks `Options::declare` declares on the values of `options` (OptionSet::validate): the rules
/// of an option are written once, in its declaration, and hold for every front (config file, --set, Python
/// keywords, a caller of the library).
/// @param[in] section  the section's name, for the message
/// @param[in] options  the values to check
/// @param[in] origin   who passed them (a function's name), for the message
template <class Options>
void validate(const std::string& section, const Options& options, const std::string& origin) {
  Options copy = options;  // bind() needs a pointer to fields; the checks only read them
  bind(section, &copy).validate(origin);
}

// ---- implementation of the template -------------------------------------------------------------------

namespace detail {
template <class T> struct TypeName;
template <> struct TypeName<bool> { static constexpr const char* value = "bool"; };
template <> struct TypeName<int> { static constexpr const char* value = "int"; };
template <> struct TypeName<int64_t> { static constexpr const char* value = "int"; };
template <> struct TypeName<uint64_t> { static constexpr const char* value = "uint"; };
template <> struct TypeName<double> { static constexpr const char* value = "number"; };
template <> struct TypeName<std::string> { static constexpr const char* value = "string"; };
template <> struct TypeName<std::vector<int>> { static constexpr const char* value = "int list"; };
template <> struct TypeName<std::vector<double>> { static constexpr const char* value = "number list"; };

// nlohmann converts freely between numbers (3.7 -> int 3, -1 -> uint); a config value must have the type the
// option declares, so check the JSON kind first.
template <class T>
bool kind_fits(const nlohmann::json& v) {
  if constexpr (std::is_same_v<T, bool>) return v.is_boolean();
  else if constexpr (std::is_same_v<T, double>) return v.is_number();
  else if constexpr (std::is_same_v<T, uint64_t>) return v.is_number_unsigned();
  else if constexpr (std::is_integral_v<T>) return v.is_number_integer();
  else if constexpr (std::is_same_v<T, std::string>) return v.is_string();
  else if constexpr (std::is_same_v<T, std::vector<int>>) {
    if (!v.is_array()) return false;
    for (const auto& x : v) if (!x.is_number_integer()) return false;
    return true;
  } else {
    if (!v.is_array()) return false;
    for (const auto& x : v) if (!x.is_number()) return false;
    return true;
  }
}
}  // namespace detail

template <class T>
OptionSet::Checks OptionSet::add(const std::string& key, T* field, const std::string& help) {
  Entry e;
  e.key = key;
  e.type = detail::TypeName<T>::value;
  e.help = help;
  e.default_value = *field;
  e.get = [field]() { return nlohmann::json(*field); };
  e.fits = [](const nlohmann::json& v) { return detail::kind_fits<T>(v); };
  e.set = [field, key](const nlohmann::json& v) {
    if (!detail::kind_fits<T>(v))
      throw nlohmann::json::type_error::create(302, std::string("expected ") + detail::TypeName<T>::value +
                                                        ", got " + v.dump(), nullptr);
    if constexpr (std::is_same_v<T, int>) {
      auto x = v.get<int64_t>();
      if (x < INT32_MIN || x > INT32_MAX)
        throw nlohmann::json::type_error::create(302, "integer out of range: " + v.dump(), nullptr);
    }
    *field = v.get<T>();
  };
  entries_.push_back(std::move(e));
  return Checks(this, entries_.size() - 1);
}

template <class E>
OptionSet::Checks OptionSet::add_enum(const std::string& key, E* field, const EnumNames<E>& names,
                                      const std::string& help) {
  Entry e;
  e.key = key;
  e.type = "string";
  e.help = help;
  e.default_value = enum_name(names, *field);
  e.get = [field, names]() { return nlohmann::json(enum_name(names, *field)); };
  e.fits = [](const nlohmann::json& v) { return v.is_string(); };
  e.set = [field, names](const nlohmann::json& v) {
    if (!v.is_string()) throw nlohmann::json::type_error::create(302, "expected string, got " + v.dump(), nullptr);
    try {
      *field = parse_enum(names, v.get<std::string>());
    } catch (const std::invalid_argument& ex) {
      throw nlohmann::json::type_error::create(302, ex.what(), nullptr);
    }
  };
  entries_.push_back(std::move(e));
  std::vector<std::string> choices;
  for (const auto& [name, value] : names) choices.push_back(name);
  return Checks(this, entries_.size() - 1).one_of(choices);
}

}  // namespace rfcorr::config
