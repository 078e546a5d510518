#pragma once
// Helpers every test file shares: where the real datasets and scratch files are, and how a test that needs
// data skips cleanly when the shared datasets are absent (ctest counts output containing RFCORR-SKIP as skipped).
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace rfcorr::test {

/// Path of a dataset file unpacked for the tests, e.g. data_file("tosca/cat0.off").
inline std::filesystem::path data_file(const std::string& relative) {
  return std::filesystem::path(RFCORR_TEST_DATA_DIR) / relative;
}

/// Path of a file committed in the repository, e.g. source_file("data/demo/wolf0.off").
inline std::filesystem::path source_file(const std::string& relative) {
  return std::filesystem::path(RFCORR_SOURCE_DIR) / relative;
}

/// Path of a stage executable, e.g. stage("spectrum") -> build/bin/rfcorr-spectrum.
inline std::filesystem::path stage(const std::string& name) {
  return std::filesystem::path(RFCORR_BIN_DIR) / ("rfcorr-" + name);
}

/// A fresh, empty scratch folder for one test, under the build folder.
inline std::filesystem::path scratch_dir(const std::string& name) {
  auto dir = std::filesystem::path(RFCORR_TEST_TMP_DIR) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// A path quoted for the shell.
inline std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

/// Runs a command line with its stderr in `err`; returns its exit code (-1 when it did not exit normally).
inline int run(const std::string& command, const std::filesystem::path& err) {
  const int status = std::system((command + " 2> '" + err.string() + "'").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The whole content of a file.
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace rfcorr::test

/// Skips the rest of the current test case when a dataset file is missing (users run the suite without them).
#define RFCORR_REQUIRE_DATA(relative)                                                          \
  do {                                                                                         \
    if (!std::filesystem::exists(rfcorr::test::data_file(relative))) {                         \
      std::cout << "RFCORR-SKIP: " << rfcorr::test::data_file(relative).string()               \
                << " is absent (the shared datasets were not unpacked)" << std::endl;          \
      return;                                                                                  \
    }                                                                                          \
  } while (0)
