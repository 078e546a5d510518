#pragma once
// Whole-pipeline checks that rfcorr-plan runs before it writes anything, so that a mistake in an experiment
// description fails at once with its place named rather than inside make, hours later.
#include <nlohmann/json.hpp>
#include <string>

#include "pipeline/plan.hpp"

namespace rfcorr::pipeline {

/// True for a name that can be a folder or file name under the results folder as it is: letters, digits and
/// `.`, `_`, `-`, `+`, not starting with `.` or `-` (so no `/`, no `..`, no spaces or make/shell characters).
bool is_plain_name(const std::string& name);

/// Checks the shape of a pipeline description before anything reads it (pipelines/README.md): the top level
/// and every run, export and correspondence is an object with known keys (keys starting with `_` are
/// comments), and every value has its type (names are strings, shape lists are lists of strings, counts are
/// non-negative integers, `config` and `report` are objects, pairs are [M, N] or {"all": [...]}).
/// @param[in] pipeline  the parsed description
/// @param[in] file      its file, which every message names first with the JSON path (`p.json: runs[0].trian`)
/// @throws UsageError for the first key or value that does not fit
void check_pipeline_schema(const nlohmann::json& pipeline, const std::string& file);

/// Checks an expanded pipeline. Throws UsageError naming `origin` and the place for:
/// - a config section or key (in the pipeline's `config` or a run's `config`) that configs/default.json does
///   not have, or a value of another JSON type than the default's (a number for a number, an integer for an
///   integer option, a list of numbers for a list...);
/// - a value its section's declaration refuses (api::check_config_values: a range, a choice, a list size, an
///   index base, a rule between keys such as refine.k_start <= k_end), as the stages would read it: the
///   pipeline's config over the defaults, and each run's config over that;
/// - a run id, a run's group or a shape name that is not a plain name (is_plain_name): run ids become folders
///   under runs/, and `w/../..` would write outside them.
/// @param[in] plan      from make_plan
/// @param[in] defaults  configs/default.json (every section and key with its default value)
/// @param[in] origin    e.g. "pipeline demo", for messages
void validate_plan(const Plan& plan, const nlohmann::json& defaults, const std::string& origin);

}  // namespace rfcorr::pipeline
