#pragma once
// The output-commit discipline every file a stage writes goes through (HDF5 artifacts, CSV, PNG, PLY, OFF,
// text): docs/reliability.md states the guarantees and the tests that check them.
//
// - An output is written to a temporary `NAME.tmp.PID.N` in the destination folder (so that the final rename
//   stays on one file system and is atomic) and is renamed to NAME only when it is complete. A NAME too long
//   for that within NAME_MAX is shortened to a prefix and a hash of the whole name (temporary_stem).
// - Every file written anywhere outside common/io goes through OutputFile, TextOutput or write_file (a drift
//   test in tests/reliability fails on any other way of opening a file for writing).
// - Inside a stage call (an OutputTransaction, opened by stage::run), a complete output waits: every output of
//   the call is renamed, in the order they were completed, only after the call's body returned. A call that
//   fails (an error, an exception, a full disk) renames nothing: each previous file stays as it was and the
//   call's temporaries are removed. SIGINT, SIGTERM and SIGHUP remove them too, then end the process with the
//   signal's default action. SIGXFSZ (a file-size limit) is ignored meanwhile, so that such a write fails
//   with EFBIG and is reported like a full disk.
// - Temporaries of processes that no longer run (killed with SIGKILL, a crash, a power cut) are removed by the
//   next call that writes the same output name.
// - An output path is refused (UsageError) when it names a folder, a device, a FIFO or a socket, when it is
//   also an input (or another output) of the same call, including through a symlink or a hard link. An
//   output that is a symlink is written through: its target is replaced and the link stays.
#include <cstdint>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace rfcorr::io {

/// One output file being written. Write to temp(), then complete(); destroying an uncompleted output removes
/// its temporary.
class OutputFile {
 public:
  /// Checks `path` (see above), removes stale temporaries of it, and claims a temporary beside its target.
  /// @param[in] path  the final name as the user gave it
  explicit OutputFile(const std::string& path);
  ~OutputFile();
  OutputFile(OutputFile&& o) noexcept;
  OutputFile& operator=(OutputFile&&) = delete;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// The name the user gave.
  const std::string& path() const { return path_; }
  /// The temporary to write.
  const std::string& temp() const { return temp_; }
  /// The temporary holds the whole output: renamed now, or with the other outputs when the call's
  /// transaction commits. Throws IoError when the rename fails.
  void complete();

 private:
  std::string path_, target_, temp_;
  int slot_ = -1;
  bool done_ = false;
};

/// While one is alive, outputs completed on any thread are renamed at once even inside a transaction: for
/// files a call writes and then reads back itself (rfcorr-match's cache of spectra, tables and forests),
/// which are complete on their own and must exist before the call ends.
class ImmediateOutputs {
 public:
  ImmediateOutputs();
  ~ImmediateOutputs();
  ImmediateOutputs(const ImmediateOutputs&) = delete;
  ImmediateOutputs& operator=(const ImmediateOutputs&) = delete;
};

/// A text output (CSV, maps, reports) through an OutputFile: an std::ofstream on the temporary.
class TextOutput : public std::ofstream {
 public:
  explicit TextOutput(const std::string& path);
  TextOutput(TextOutput&& o) noexcept : std::ofstream(std::move(o)), file_(std::move(o.file_)) {}
  /// Closes the stream (IoError naming the output and the cause, e.g. a full disk or the file-size limit)
  /// and completes the output.
  void commit();
  const std::string& path() const { return file_.path(); }

 private:
  OutputFile file_;
};

/// Writes `data` to `path` as one output (OutputFile, a checked close, the rename).
/// @throws IoError naming `path` and the cause (a full disk, the file-size limit)
void write_file(const std::string& path, const std::string& data);

/// write_file unless `path` already holds exactly `data` (its time stamp then stays, for make).
/// @return true when the file was written
bool write_file_if_changed(const std::string& path, const std::string& data);

/// A file named on a call's command line.
struct CallPath {
  std::string flag, path;
  bool output = false;  ///< the call writes it (else it reads it)
};

/// The outputs of one stage call. While one is open, OutputFile::complete() defers the rename to commit().
/// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove the call's temporaries, and ignores SIGXFSZ.
class OutputTransaction {
 public:
  /// @param[in] paths  every file named on the call's command line: an output that is the same file as one
  ///                   of its inputs is refused, also an output whose name the call derives
  explicit OutputTransaction(std::vector<CallPath> paths);
  /// As above, with the flags starting with `--out` taken as the outputs.
  explicit OutputTransaction(std::vector<std::pair<std::string, std::string>> paths = {});
  /// Removes every temporary of the call that was not committed and restores the signal handlers.
  ~OutputTransaction();
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;
  /// Renames every completed output into place, in the order they were completed.
  void commit();
};

/// Checks an output path before anything is computed: UsageError when it names a folder, a device, a FIFO
/// or a socket, or when its folder does not exist. Symlinks are followed.
/// @param[in] flag  the option that named it, for the message
void check_output_path(const std::string& path, const std::string& flag);

/// Checks a file given as input before it is opened: InputError when it is a FIFO, a device or a socket
/// (opening a FIFO would block). Missing files and folders are left to the reader's own message.
void check_input_path(const std::string& path, const std::string& flag);

/// Checks, before any work, that an input file can be read: IoError "PATH: no such file (WHAT)" when it is
/// missing, "PATH: is a folder, not a file (WHAT)", "PATH: cannot open for reading: <cause> (WHAT)"; and
/// check_input_path's refusals. A call that reads many files checks them all first, so a typo in the last
/// one costs no computation.
/// @param[in] what  how the caller's front named it ("--test", "rfcorr.match(sym=...)")
void require_readable(const std::string& path, const std::string& what);

/// Checks, before any work, that a folder the call creates or writes into can be written: IoError naming it
/// and `what` when it (or, when it does not exist yet, its nearest existing parent) is not a writable folder.
void require_writable_folder(const std::string& path, const std::string& what);

/// The part of a temporary's name before `.tmp.PID.N` for the output `target`: its file name, or when that
/// would not fit NAME_MAX, a prefix of it and a hash of the whole name.
std::string temporary_stem(const std::string& target);

/// "PATH: cannot write: <the cause>" for a write that failed with errno `err` (ENOSPC: disk full; EFBIG: the
/// file-size limit; 0: unknown): the message every writer gives, naming the output, never its temporary.
std::string write_failure(const std::string& path, int err);

/// True when `a` and `b` name the same file: the same inode when both exist, else the same normalised
/// absolute path (symlinks resolved as far as they exist).
bool same_file(const std::string& a, const std::string& b);

/// The largest output (or in-memory result) a call may produce, in bytes: RFCORR_MAX_OUTPUT_GB (default 8),
/// unlimited when set_force_size() was called (a stage's --force).
std::uint64_t max_output_bytes();
void set_force_size(bool force);

/// Refuses (UsageError) a result whose estimated size exceeds max_output_bytes(), naming what and how big.
/// @param[in] bytes    the estimate (or an upper bound, which `what` then says)
/// @param[in] what     e.g. "the WKS table (12000 features x 4344 vertices, float32)"
/// @param[in] options  the options that set the size, for the message, e.g. "wks.num_energies or wks.k_values"
void check_output_size(double bytes, const std::string& what, const std::string& options = "");

}  // namespace rfcorr::io
