#pragma once
// Errors every stage reports, each with the exit code its class of failure maps to, so that scripts can tell
// a bad input from a numerical failure or a full disk without parsing messages.
#include <stdexcept>
#include <string>

namespace rfcorr {

/// Exit codes shared by every rfcorr stage.
enum class ExitCode : int {
  kOk = 0,
  kUsage = 1,      ///< bad command line or configuration
  kBadInput = 2,   ///< an input file is malformed or does not fit (names file, element/line, problem)
  kNumerical = 3,  ///< a solver failed or a result is not finite
  kIo = 4,         ///< a file could not be read or written
  kInternal = 5,   ///< a bug: an invariant of the code itself was broken
};

/// Base class: a message and the exit code it maps to.
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

/// Command line or configuration that cannot be used as given.
struct UsageError : Error {
  explicit UsageError(const std::string& m) : Error(ExitCode::kUsage, m) {}
};

/// Malformed or unfitting input data. The message should read "FILE: line N (or element): problem".
struct InputError : Error {
  explicit InputError(const std::string& m) : Error(ExitCode::kBadInput, m) {}
  InputError(const std::string& file, const std::string& where, const std::string& problem)
      : Error(ExitCode::kBadInput, file + ": " + (where.empty() ? "" : where + ": ") + problem) {}
};

/// A numerical method did not converge or produced non-finite values.
struct NumericalError : Error {
  explicit NumericalError(const std::string& m) : Error(ExitCode::kNumerical, m) {}
};

/// A file could not be opened, read, written or renamed.
struct IoError : Error {
  explicit IoError(const std::string& m) : Error(ExitCode::kIo, m) {}
};

}  // namespace rfcorr
