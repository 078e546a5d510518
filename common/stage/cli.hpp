#pragma once
// The command line every stage shares: its files (--mesh, --out, ...), its config sections (from --config
// FILE and --set section.key=value, printed by --print-config and --help from the Options declarations), and
// --quiet, --threads. Stages stay thin: declare, parse, read, call the library, write.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/options.hpp"
#include "io/artifact.hpp"
#include "io/output.hpp"
#include "stage/registry.hpp"

namespace rfcorr::stage {

class Cli {
 public:
  /// The command line of a registered stage (stage/registry.hpp): its executable name comes from the
  /// registry, add_section accepts exactly the stage's registered sections (parse() fails when one is left
  /// unbound) and provenance() only its registered output kinds; a mismatch is a programming error
  /// (std::logic_error, exit 5), which tests/stage/test_drift.cpp finds by running every stage.
  /// @param[in] stage    e.g. stage_info("spectrum")
  /// @param[in] summary  one paragraph for --help
  Cli(const StageInfo& stage, std::string summary);
  /// The command line of one of a registered stage's other jobs (StageInfo::commands), run as
  /// `rfcorr-<stage> <command> ...`: its program name is "rfcorr-<stage> <command>", and it binds the
  /// command's registered sections and writes its output kinds. A command the registry does not list is a
  /// programming error (std::logic_error). The stage's main() hands it argv from the command's word on.
  /// @param[in] stage    e.g. stage_info("eval")
  /// @param[in] command  e.g. "combine"
  /// @param[in] summary  one paragraph for --help
  Cli(const StageInfo& stage, const std::string& command, std::string summary);
  /// The command line of a program outside the registry (tests): nothing is checked against it.
  /// @param[in] program  executable name, e.g. "rfcorr-toy"
  Cli(std::string program, std::string summary);

  /// A file option `--flag FILE`. Required ones missing are a usage error. A flag whose name starts with
  /// `--out` is taken as an output (see add_output) for the check that no output is also an input.
  void add_path(const std::string& flag, std::string* value, const std::string& help, bool required = true);
  /// An output file option: before the stage's body runs, it is refused when it names a folder, a device, a
  /// FIFO or a socket, or the same file as another file option (io/output.hpp, docs/reliability.md).
  void add_output(const std::string& flag, std::string* value, const std::string& help, bool required = true);
  /// A file-list option `--flag A B C` (or repeated `--flag A --flag B`).
  void add_paths(const std::string& flag, std::vector<std::string>* values, const std::string& help,
                 bool required = true);
  /// The input files named without a flag (`rfcorr-eval combine A.h5 B.h5 --out C.h5`): every word that is
  /// not an option or an option's value. At most one such list per command line; `name` is how --help shows it.
  void add_positional_paths(const std::string& name, std::vector<std::string>* values, const std::string& help,
                            bool required = true);
  /// A list of plain values `--flag A B C` (or repeated), outside the config.
  void add_values(const std::string& flag, std::vector<std::string>* values, const std::string& help,
                  bool required = false);
  /// A plain value option outside the config (e.g. `--label-file`), kept as text.
  void add_value(const std::string& flag, std::string* value, const std::string& help, bool required = false);

  /// A switch `--flag` without a value.
  void add_flag(const std::string& flag, bool* value, const std::string& help);

  /// Binds a config section to an Options struct with `void declare(config::OptionSet&)`.
  template <class Options>
  void add_section(const std::string& name, Options* options) {
    check_registered_section(name);
    sections_.push_back(std::make_unique<config::OptionSet>(config::bind(name, options)));
  }

  /// A switch `--flag` that runs `action` instead of the stage (as --help does): parse() then returns false
  /// without asking for the required files.
  void add_action(const std::string& flag, const std::string& help, std::function<void()> action);

  /// Parses the command line. Returns false when the stage has nothing more to do (--help or --print-config
  /// printed). Throws UsageError on a bad command line or config.
  bool parse(int argc, char** argv);

  /// The resolved values of the bound sections: {section: {key: value}}.
  nlohmann::json resolved_config() const;
  /// Every file named on the command line, as (flag, path).
  std::vector<std::pair<std::string, std::string>> paths() const;
  /// The same, each marked as an output (add_output, or a flag starting with --out) or an input.
  std::vector<io::CallPath> call_paths() const;
  /// Checks the files before the body runs: inputs that are FIFOs or devices (InputError), outputs that are
  /// not regular files or that are also another file option of the call (UsageError).
  void check_paths() const;
  /// Checks an output whose name the call derives (rfcorr-eval --csv PREFIX writes PREFIX.errors.csv...) as
  /// check_paths checks a declared one: UsageError when it names a folder, a device, a FIFO or a socket, or
  /// the same file as one of the call's inputs; IoError when its folder is missing.
  /// @param[in] path  the derived name
  /// @param[in] flag  the option it derives from, for the message
  void check_output(const std::string& path, const std::string& flag) const;
  /// Provenance for an artifact of `kind` made from `inputs`.
  io::Provenance provenance(const std::string& kind, const std::vector<std::string>& inputs) const;
  const std::string& program() const { return program_; }
  std::string help() const;

 private:
  struct FileOption {
    std::string flag, help;
    std::string* value = nullptr;
    std::vector<std::string>* values = nullptr;
    bool required = false, seen = false, is_path = true;
    bool seen_value = false;  // a single-value option already has its value
    bool* flag_value = nullptr;
    bool positional = false;
    int output = 0;  // 0 input, 1 output by its name (--out...), 2 declared output (add_output)
  };
  FileOption* find_option(const std::string& flag);
  config::OptionSet* find_section(const std::string& name);
  void apply_config_file(const std::string& path);
  void check_registered_section(const std::string& name) const;

  std::string program_, summary_;
  const StageInfo* stage_ = nullptr;      // null outside the registry
  const CommandInfo* command_ = nullptr;  // null for the stage's main job
  const std::vector<std::string>& registered_sections() const;
  const std::vector<std::string>& registered_outputs() const;
  struct Action {
    std::string flag, help;
    std::function<void()> run;
  };
  std::vector<Action> actions_;
  std::vector<FileOption> files_;
  std::vector<std::unique_ptr<config::OptionSet>> sections_;
};

/// Runs a stage's body: sets the program name for messages, checks the files (Cli::check_paths), runs the body
/// inside an io::OutputTransaction (every output is renamed into place only after the body returned; on an
/// error or SIGINT/SIGTERM/SIGHUP the temporaries are removed and nothing is replaced), maps rfcorr errors to
/// their exit codes with a one-line message, and catches everything else as an internal error.
/// @return the process exit code
int run(Cli& cli, int argc, char** argv, const std::function<void()>& body);

/// Gives the process the runtime settings that only the environment can set, unless the user set them:
/// - glibc's malloc on transparent huge pages, from the heap rather than from separate mappings, keeping
///   freed memory for reuse (GLIBC_TUNABLES=glibc.malloc.hugetlb=1:mmap_threshold=4e9:trim_threshold=4e9).
///   The stages allocate and free blocks of tens of MB per batch of sources; on this VM a first touch of a
///   4 KB page costs about 10 us. rfcorr-gtmatch at 52K vertices, one thread: 93K page faults and 4.7 s of
///   CPU as glibc comes, 2.7K faults and 4.3 s with all three, 260K faults and 8.6 s with huge pages but the
///   default mmap threshold (separate mappings get no huge pages); before the heat solver handed its
///   distances over by blocks, 164K faults and 6.2 s against 4.9 s.
/// - OpenBLAS on one thread (OPENBLAS_NUM_THREADS=1): the library parallelises with OpenMP, and OpenBLAS's
///   own threads inside CHOLMOD's solves spun in sched_yield against those workers (gtmatch 8.5 s of CPU
///   against 5.3 s for the same result).
/// - with passive_openmp_wait, idle OpenMP workers sleep at once instead of spinning (OMP_WAIT_POLICY=passive,
///   unless OMP_WAIT_POLICY or GOMP_SPINCOUNT is set). Measured on the eigensolver, about a thousand short
///   parallel regions per run (bench/spectrum/README.md): on a loaded machine spinning workers take the cores
///   the busy thread needs (5x slower with libgomp's default spin, 1.4x with a spin 10x shorter), while
///   sleeping keeps two threads as fast as one; on an idle machine it costs about 12%.
/// The dynamic loader, libgomp and OpenBLAS read these before main(), so the program re-executes itself once
/// with them set: every stage's main() calls this first (not run(), which tests call in-process). Results do
/// not depend on any of it. If the re-execution fails the program carries on as it is. RFCORR_NO_TUNING=1
/// turns it off.
void tune_process(char** argv, bool passive_openmp_wait = false);

}  // namespace rfcorr::stage
