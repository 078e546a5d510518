#pragma once
// Writes a Plan as a Makefile: one rule per artifact, each depending on its inputs and on the config files of
// the sections its stage reads, so that make runs the stages file to file (in parallel with -j), resumes an
// interrupted run, and after a config change redoes only what depends on the changed section. Every stage
// writes its output under a temporary name and renames it on success, so an interrupted or failed rule never
// leaves a file that make would take for finished.
#include <nlohmann/json.hpp>
#include <map>
#include <string>
#include <vector>

#include "pipeline/plan.hpp"

namespace rfcorr::pipeline {

struct MakefileOptions {
  std::string bin_dir;   ///< folder of the rfcorr-* executables
  std::string out_dir;   ///< the experiment's results folder
  std::string pipeline;  ///< the pipeline file (recorded in the summary)
  /// Each export also writes its viewer page (rfcorr-colorize --html), which the summary links; off for a
  /// build without three.js (rfcorr-plan decides), whose exports are the PLY pairs alone.
  bool viewer_pages = true;
};

/// One stage call of a plan: the files it makes from the files it reads.
struct Rule {
  std::vector<std::string> targets;  ///< made together by one command
  std::vector<std::string> deps;     ///< its inputs, config-section files included
  /// Shell lines in make's syntax: $(BIN) is the executables' folder, $(LAUNCH) an optional launcher,
  /// $@ the first target, $(@D) its folder, $(filter %.eval.h5,$^) the evaluation inputs.
  std::vector<std::string> recipe;
  std::string stage;                 ///< the rfcorr stage it runs ("spectrum", ...); empty for the plan's own steps
  std::vector<std::string> shapes;   ///< the shapes it reads (meshes or shape artifacts), whose size sets its cost
  std::string run;                   ///< id of the run whose config it reads; empty for per-shape rules
};

/// The config section `name` as run `r` sees it: the plan's, updated by the run's overrides.
nlohmann::json run_section(const Plan& plan, const Run& r, const std::string& name);

/// What run `r`'s forest is trained on: its shapes, reference and train and labels sections, as text. Runs
/// with the same training share one forest, the first such run's.
std::string training_of(const Plan& plan, const Run& r);

/// The rules of a plan, in the order they were made, and the targets of `all`.
struct PlanRules {
  std::vector<std::string> all;
  std::vector<Rule> rules;
  /// Files the rules read that the plan itself writes (path -> content): the list of every evaluation the
  /// curves pool, which no command line could hold in a large experiment.
  std::map<std::string, std::string> files;
};

/// Expands a plan into its rules (what makefile() and snakefile() write).
PlanRules plan_rules(const Plan& plan, const MakefileOptions& options);

/// Writes one JSON file per config section (and per run with overrides) under out_dir/work/config, and the
/// files the rules read that the plan makes (PlanRules::files), each rewritten only when its content changes,
/// so that its time stamp tells make what changed.
void write_config_files(const Plan& plan, const MakefileOptions& options);

/// The Makefile text. Its default target `all` makes the summary, the curves and the plots.
std::string makefile(const Plan& plan, const MakefileOptions& options);

/// Writes `text` to `path` unless the file already holds exactly that (keeps the time stamp); atomically.
/// @return whether the file was (re)written
bool write_if_changed(const std::string& path, const std::string& text);

}  // namespace rfcorr::pipeline
