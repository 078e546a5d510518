#include "stage/registry.hpp"

#include <algorithm>
#include <stdexcept>

namespace rfcorr::stage {

const std::vector<StageInfo>& stages() {
  // One entry per stages/main_<name>.cpp; tests/stage/test_drift.cpp checks every main against its entry.
  static const std::vector<StageInfo> all = {
      {"spectrum", {"spectrum"}, {"mesh"}, {"spectrum", "operators"}},
      {"wks", {"wks"}, {"spectrum"}, {"wks"}},
      {"train", {"train"}, {"wks", "labelling", "forest"}, {"forest"}},
      {"predict", {"predict"}, {"forest", "wks"}, {"prediction"}},
      {"affinity", {"affinity"}, {"wks"}, {"prediction"}},
      {"fps", {"fps"}, {"mesh", "spectrum"}, {"fps"}},
      {"geodesics", {"geodesics"}, {"mesh", "spectrum", "fps", "vertex-list"}, {"geodesics"}},
      {"symmetry", {"symmetry"}, {"mesh", "spectrum", "symmetry", "vertex-list"}, {"symmetry"}},
      {"gtmatch", {"gtmatch", "geodesics"}, {"spectrum", "prediction", "fps", "vertex-list"}, {"matches"}},
      {"fmap",
       {"fmap", "geodesics"},
       {"spectrum", "prediction", "matches", "symmetry"},
       {"fmap"},
       {{"unsupervised", "map without training: the WKS descriptors' functional map with the orientation term",
         {"unsupervised"}, {"spectrum", "wks"}, {"map"}}}},
      {"refine",
       {"refine"},
       {"spectrum", "fmap", "map", "symmetry"},
       {"map"},
       {{"choose", "keep the map of a matching its confidence trusts most", {}, {"map", "spectrum"}, {"map"}}}},
      {"compose", {}, {"fmap", "map", "mesh", "spectrum"}, {"map"}},
      // Evaluates with its own geodesics (eval.method; the heat method at its defaults), not the
      // geodesics section of the matching stages.
      {"eval",
       {"eval"},
       {"fmap", "map", "text-map", "mesh", "spectrum", "truth", "correspondence", "symmetry", "vertex-list"},
       {"eval", "csv"},
       {{"combine", "pool evaluations into one curve per method (artifact, CSV, summary table, plot)", {"eval"},
         {"eval"}, {"eval-combined", "csv", "png"}}}},
      {"colorize", {}, {"mesh", "spectrum", "fmap", "map", "text-map"}, {"ply", "html"}},
      {"labels", {"labels"}, {"mesh", "spectrum", "correspondence"}, {"labelling"}},
      {"match",
       {"spectrum", "wks", "train", "predict", "fps", "gtmatch", "geodesics", "fmap", "refine", "symmetry", "labels"},
       {"mesh", "labelling", "correspondence", "symmetry"},
       {"map", "text-map", "spectrum", "wks", "forest", "symmetry", "labelling"}},
      {"plan",
       {},
       {"pipeline", "config", "mesh", "csv"},
       {"makefile", "config"},
       {{"summary", "write an experiment's summary (Markdown) from its curves table", {},
         {"pipeline", "csv", "config"}, {"summary"}}}},
  };
  return all;
}

const CommandInfo* StageInfo::find_command(const std::string& command) const {
  for (const auto& c : commands)
    if (c.name == command) return &c;
  return nullptr;
}

const StageInfo* find_stage(const std::string& name) {
  const std::string bare = name.rfind("rfcorr-", 0) == 0 ? name.substr(7) : name;
  for (const auto& s : stages())
    if (s.name == bare) return &s;
  return nullptr;
}

const StageInfo& stage_info(const std::string& name) {
  if (const StageInfo* s = find_stage(name)) return *s;
  throw std::logic_error("no stage '" + name + "' in the stage registry (common/stage/registry.cpp)");
}

const std::vector<std::string>& known_sections() {
  static const std::vector<std::string> sections = [] {
    std::vector<std::string> out;
    auto add = [&](const std::vector<std::string>& sections) {
      for (const auto& section : sections)
        if (std::find(out.begin(), out.end(), section) == out.end()) out.push_back(section);
    };
    for (const auto& s : stages()) {
      add(s.sections);
      for (const auto& c : s.commands) add(c.sections);
    }
    return out;
  }();
  return sections;
}

}  // namespace rfcorr::stage
