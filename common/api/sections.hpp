#pragma once
// Every config section with the options struct that declares it, in one list: what needs all of them at once
// (rfcorr-plan's check of a pipeline's values, Python's defaults(), the tests of every declaration) binds
// these, so that a rule is written once, in the section's declare(), and holds everywhere. configs/default.json
// is default_config_text(), printed by `rfcorr-plan --print-default-config` (a test fails when the checked-in
// copy differs).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api/steps.hpp"
#include "config/options.hpp"
#include "correspondence/correspondence.hpp"
#include "eval/evaluate.hpp"
#include "fmap/descriptor_map.hpp"
#include "fmap/regularize.hpp"
#include "fmap/zoomout.hpp"
#include "forest/forest.hpp"
#include "geodesic/solver.hpp"
#include "match/descriptor_affinity.hpp"
#include "match/sparse_matching.hpp"
#include "sampling/fps.hpp"
#include "spectral/spectrum.hpp"
#include "symmetry/symmetry.hpp"
#include "wks/wks.hpp"

namespace rfcorr::api {

/// One options struct per config section, at its defaults; the sections in config::known_sections() order.
struct AllSections {
  spectral::SpectrumOptions spectrum;
  wks::WksOptions wks;
  TrainSection train;
  forest::PredictOptions predict;
  match::AffinityOptions affinity;
  sampling::FpsOptions fps;
  geodesic::GeodesicsOptions geodesics;
  symmetry::SymmetryOptions symmetry;
  match::SparseMatchingOptions gtmatch;
  fmap::RegularizeOptions fmap;
  fmap::UnsupervisedOptions unsupervised;
  fmap::ZoomOutOptions refine;
  eval::EvalOptions eval;
  correspondence::LabelsOptions labels;

  /// Calls f(section name, options struct) for each section.
  template <class F>
  void for_each_section(F&& f) {
    f("spectrum", spectrum);
    f("wks", wks);
    f("train", train);
    f("predict", predict);
    f("affinity", affinity);
    f("fps", fps);
    f("geodesics", geodesics);
    f("symmetry", symmetry);
    f("gtmatch", gtmatch);
    f("fmap", fmap);
    f("unsupervised", unsupervised);
    f("refine", refine);
    f("eval", eval);
    f("labels", labels);
  }
};

/// The declared defaults of one section.
/// @throws UsageError naming the sections when `section` is none of them
nlohmann::json section_defaults(const std::string& section);

/// Checks the values of config sections with their own declarations: each section named in `config` is
/// bound to a fresh options struct at its defaults, given the values (OptionSet::apply_json: unknown keys,
/// types, ranges, finiteness, choices, list sizes, bases) and its relations checked (k_start <= k_end...).
/// Keys starting with '_' are comments.
/// @param[in] config  {section: {key: value}}, e.g. the sections a stage will read
/// @param[in] origin  names the source in messages, e.g. "pipelines/demo.json: run 'cats'"
/// @throws UsageError "origin: section.key = value: rule", or "origin: unknown section ..."
void check_config_values(const nlohmann::json& config, const std::string& origin);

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
