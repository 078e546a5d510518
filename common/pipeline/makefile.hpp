#pragma once
// Writes a Plan as a Makefile: one rule per artifact, each depending on its inputs and on the config files of
// the sections its stage reads, so that make runs the stages file to file (in parallel with -j), resumes an
// interrupted run, and after a config change redoes only what depends on the changed section. Every stage
// writes its output under a temporary name and renames it on success, so an interrupted or failed rule never
// leaves a file that make would take for finished.
#include <string>

#include "pipeline/plan.hpp"

namespace rfcorr::pipeline {

struct MakefileOptions {
  std::string bin_dir;   ///< folder of the rfcorr-* executables
  std::string out_dir;   ///< the experiment's results folder
  std::string pipeline;  ///< the pipeline file (recorded in the summary)
};

/// Writes one JSON file per config section (and per run with overrides) under out_dir/work/config, each
/// rewritten only when its content changes, so that its time stamp tells make what changed.
void write_config_files(const Plan& plan, const MakefileOptions& options);

/// The Makefile text. Its default target `all` makes the summary, the curves and the plots.
std::string makefile(const Plan& plan, const MakefileOptions& options);

/// Writes `text` to `path` unless the file already holds exactly that (keeps the time stamp); atomically.
/// @return whether the file was (re)written
bool write_if_changed(const std::string& path, const std::string& text);

}  // namespace rfcorr::pipeline
