#pragma once
// Every config section bound to the options struct that declares it: the defaults of the whole configuration
// from the code's declarations. configs/default.json is this, printed by `rfcorr-plan --print-default-config`
// (a test fails when the checked-in copy differs), and the Python module's rfcorr.defaults() reads it.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rfcorr::api {

/// The declared defaults of one config section (key -> value).
/// @param[in] section  a section of stage::known_sections()
/// @throws UsageError naming the known sections for any other name
nlohmann::json section_defaults(const std::string& section);

/// The sections this module has a declaration for (sorted): the registry's known sections, when the two
/// agree (tests/stage/test_drift.cpp).
std::vector<std::string> declared_sections();

/// The defaults of every section, in the registry's order (stage::known_sections()), each section's keys in
/// declaration order, under a "_comment" that says where the file comes from.
nlohmann::ordered_json default_config();

/// default_config() as configs/default.json holds it: indented by two, lists of numbers on one line, a final
/// newline.
std::string default_config_text();

}  // namespace rfcorr::api
