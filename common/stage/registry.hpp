#pragma once
// The stages of the design in one place: each stage's name (its executable is rfcorr-<name>, its rules in a
// plan run it), the config sections it reads and the kinds of file it reads and writes. Everything that
// needs to know which stage reads which section takes it from here: stage::Cli (a registered stage binds
// exactly its sections), the config files' known sections (a section no stage reads is rejected), and the
// plan writer (a rule depends on the config files of its stage's sections). tests/stage/test_drift.cpp checks
// the mains against it.
//
// Kinds: artifact kinds (HDF5, docs/artifacts.md: "spectrum", "wks", ...) and plain files ("mesh", "labelling",
// "correspondence", "truth", "text-map", "ply", "html", "csv", "png", "pipeline", "config", "makefile",
// "summary").
#include <string>
#include <vector>

namespace rfcorr::stage {

/// A second job of a stage's executable, run as `rfcorr-<stage> <name> ...` with a command line of its own
/// (rfcorr-eval combine, rfcorr-plan summary): one command per job, one executable per stage.
struct CommandInfo {
  std::string name;                   ///< e.g. "combine"
  std::string summary;                ///< one line for the stage's --help
  std::vector<std::string> sections;  ///< config sections its command line binds
  std::vector<std::string> inputs;    ///< kinds of the files it reads
  std::vector<std::string> outputs;   ///< kinds of the files it writes
};

/// One stage of the pipeline design.
struct StageInfo {
  std::string name;                   ///< e.g. "gtmatch"
  std::vector<std::string> sections;  ///< config sections its command line binds, in binding order
  std::vector<std::string> inputs;    ///< kinds of the files it reads
  std::vector<std::string> outputs;   ///< kinds of the files its main job writes (an artifact's provenance kind among them)
  std::vector<CommandInfo> commands = {};  ///< its other jobs, each a command of the same executable
  std::string executable() const { return "rfcorr-" + name; }
  /// The command `name` of this stage; null if none.
  const CommandInfo* find_command(const std::string& command) const;
};

/// Every stage, in the order of the pipeline.
const std::vector<StageInfo>& stages();

/// The stage called `name` ("gtmatch") or run by the executable `name` ("rfcorr-gtmatch"); null if none.
const StageInfo* find_stage(const std::string& name);

/// The stage called `name`; std::logic_error when there is none (a programming error: the plan writer and
/// the mains only name registered stages).
const StageInfo& stage_info(const std::string& name);

/// Every config section some stage reads, each once, in the order of first use along the pipeline: the
/// sections a config file may hold (configs/default.json lists them in this order).
const std::vector<std::string>& known_sections();

}  // namespace rfcorr::stage
