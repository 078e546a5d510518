#pragma once
// Running a helper program (gnuplot) with its input and output in memory: no file of ours is written by it
// or for it, so that what it produces reaches the disk through io::OutputFile like every other output.
#include <string>
#include <vector>

namespace rfcorr::util {

/// What a program printed and how it ended.
struct ProgramResult {
  bool started = false;  ///< false when the program could not be run (not installed: exit status 127)
  int exit_status = -1;  ///< its exit status, or 128 + the signal that ended it
  std::string out, err;  ///< everything it wrote to stdout and stderr
};

/// Runs `argv[0]` (looked up on PATH) with `input` on its standard input and waits for it to end.
/// @param[in] argv   the program and its arguments
/// @param[in] input  written to its standard input, which is then closed
ProgramResult run_program(const std::vector<std::string>& argv, const std::string& input);

}  // namespace rfcorr::util
