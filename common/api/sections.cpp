#include "api/sections.hpp"

#include <algorithm>
#include <map>
#include <sstream>

#include "api/steps.hpp"
#include "correspondence/correspondence.hpp"
#include "eval/evaluate.hpp"
#include "fmap/regularize.hpp"
#include "fmap/zoomout.hpp"
#include "forest/forest.hpp"
#include "geodesic/solver.hpp"
#include "match/descriptor_affinity.hpp"
#include "match/sparse_matching.hpp"
#include "sampling/fps.hpp"
#include "spectral/spectrum.hpp"
#include "stage/registry.hpp"
#include "symmetry/symmetry.hpp"
#include "util/error.hpp"
#include "wks/wks.hpp"

namespace rfcorr::api {
namespace {

/// The declared defaults of `Options` bound as `section`, in declaration order.
template <class Options>
nlohmann::ordered_json defaults_of(const std::string& section) {
  Options options;
  const config::OptionSet set = config::bind(section, &options);
  const nlohmann::json values = set.defaults_json();
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& key : set.keys()) out[key] = nlohmann::ordered_json::parse(values.at(key).dump());
  return out;
}

using Defaults = nlohmann::ordered_json (*)(const std::string&);

// The options struct of every section: the one each stage binds it to (tests/stage/test_drift.cpp checks that
// this table and the registry name the same sections, and that every stage prints these defaults).
const std::map<std::string, Defaults>& declarations() {
  static const std::map<std::string, Defaults> table = {
      {"spectrum", &defaults_of<spectral::SpectrumOptions>},
      {"wks", &defaults_of<wks::WksOptions>},
      {"train", &defaults_of<TrainSection>},
      {"predict", &defaults_of<forest::PredictOptions>},
      {"affinity", &defaults_of<match::AffinityOptions>},
      {"fps", &defaults_of<sampling::FpsOptions>},
      {"geodesics", &defaults_of<geodesic::GeodesicsOptions>},
      {"symmetry", &defaults_of<symmetry::SymmetryOptions>},
      {"gtmatch", &defaults_of<match::SparseMatchingOptions>},
      {"fmap", &defaults_of<fmap::RegularizeOptions>},
      {"refine", &defaults_of<fmap::ZoomOutOptions>},
      {"eval", &defaults_of<eval::EvalOptions>},
      {"labels", &defaults_of<correspondence::LabelsOptions>},
  };
  return table;
}

nlohmann::ordered_json ordered_defaults(const std::string& section) {
  const auto& table = declarations();
  const auto it = table.find(section);
  const auto& known = stage::known_sections();
  if (it == table.end() || std::find(known.begin(), known.end(), section) == known.end()) {
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    throw UsageError("no config section '" + section + "' (the sections are: " + list + ")");
  }
  return it->second(section);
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

std::vector<std::string> declared_sections() {
  std::vector<std::string> out;
  for (const auto& [name, defaults] : declarations()) out.push_back(name);
  return out;
}

nlohmann::json section_defaults(const std::string& section) {
  return nlohmann::json::parse(ordered_defaults(section).dump());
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
