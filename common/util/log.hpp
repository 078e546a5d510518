#pragma once
// Progress and information on stderr. Stages call set_quiet(true) for --quiet; results go to files, never here.
#include <chrono>
#include <cstdio>
#include <string>

namespace rfcorr::log {

/// Turns informational and progress output off (errors are always printed).
void set_quiet(bool quiet);
bool quiet();

/// Sets the prefix of every line, normally the stage's executable name.
void set_program(const std::string& name);

/// Prints "program: message" on stderr unless quiet.
void info(const std::string& message);

/// Prints "program: warning: message" on stderr unless quiet.
void warn(const std::string& message);

/// Prints "program: error: message" on stderr, always.
void error(const std::string& message);

/// Progress of a long loop, printed at most every `interval` seconds: "what: done/total (pct%), elapsed".
/// Thread-safe: update() may be called from several threads.
class Progress {
 public:
  Progress(std::string what, long long total, double interval_seconds = 2.0);
  ~Progress();
  /// Adds `n` finished items.
  void advance(long long n = 1);
  /// Prints the final line (also done by the destructor).
  void finish();

 private:
  void print(long long done, bool final);
  std::string what_;
  long long total_;
  double interval_;
  long long done_ = 0;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

/// Wall-clock timer for reports.
class Timer {
 public:
  Timer() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void reset() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace rfcorr::log
