// Drift checks of the reliability guarantees over the source tree (docs/reliability.md): every file the
// library, the stages or the Python module write goes through common/io (io::OutputFile, io::TextOutput,
// io::write_file, io::ArtifactWriter), and every OpenMP region in common/ carries its exceptions out through
// util::ParallelErrors. Each check reads the sources as text, so that a new writer or region that bypasses
// them fails here rather than on a full disk or under a memory limit.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

bool is_source(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".cpp" || ext == ".hpp" || ext == ".h" || ext == ".cc";
}

/// The C++ sources under `folders` (relative to the checkout), but those under `except`.
std::vector<fs::path> sources(const std::vector<std::string>& folders, const std::string& except = "") {
  std::vector<fs::path> out;
  for (const auto& folder : folders) {
    const fs::path root = rfcorr::test::source_file(folder);
    if (!fs::exists(root)) continue;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
      if (!e.is_regular_file() || !is_source(e.path())) continue;
      if (!except.empty() && e.path().string().find(rfcorr::test::source_file(except).string()) == 0) continue;
      out.push_back(e.path());
    }
  }
  return out;
}

/// The lines of a file, each with its `//` comment removed (outside string literals, roughly: a `//` after an
/// even number of quotes).
std::vector<std::string> code_lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    int quotes = 0;
    for (size_t i = 0; i + 1 < line.size(); ++i) {
      if (line[i] == '"' && (i == 0 || line[i - 1] != '\\')) ++quotes;
      if (line[i] == '/' && line[i + 1] == '/' && quotes % 2 == 0) {
        line.resize(i);
        break;
      }
    }
    lines.push_back(line);
  }
  return lines;
}

struct Pattern {
  const char* what;
  std::regex re;
};

/// Ways of opening a file for writing (or having a program write one) outside common/io.
const std::vector<Pattern>& writer_patterns() {
  static const std::vector<Pattern> p = {
      {"an std::ofstream / std::fstream", std::regex(R"(\b(basic_)?o?fstream\b)")},
      {"fopen/freopen/fdopen with a writing mode", std::regex(R"(\b(fopen|freopen|fdopen)\s*\([^;]*"[^"]*[wa+][^"]*")")},
      {"open() with O_WRONLY, O_RDWR, O_CREAT, O_TRUNC or O_APPEND",
       std::regex(R"(\b(open|openat)\s*\([^;]*\bO_(WRONLY|RDWR|CREAT|TRUNC|APPEND)\b)")},
      {"creat()", std::regex(R"(\bcreat\s*\()")},
      {"H5Fcreate or an HDF5 file opened read-write", std::regex(R"(\bH5Fcreate\b|H5F_ACC_RDWR)")},
      {"matio writing (Mat_CreateVer, Mat_VarWrite)", std::regex(R"(\bMat_(CreateVer|Create|VarWrite)\b)")},
      {"std::filesystem::copy / copy_file", std::regex(R"(\b(copy_file|fs::copy|filesystem::copy)\s*\()")},
      {"popen (a program that may write files)", std::regex(R"(\bpopen\s*\()")},
  };
  return p;
}

/// What in `line` writes a file, or nullptr.
const char* writer_in(const std::string& line) {
  static const std::regex include(R"(^\s*#\s*include\b)");
  if (std::regex_search(line, include)) return nullptr;
  for (const auto& p : writer_patterns())
    if (std::regex_search(line, p.re)) return p.what;
  return nullptr;
}

}  // namespace

TEST_CASE("drift: no code outside common/io opens a file for writing (every output goes through io::OutputFile)",
          "[drift][reliability]") {
  const auto files = sources({"common", "stages", "python"}, "common/io");
  REQUIRE(files.size() > 50);
  std::vector<std::string> found;
  for (const auto& f : files) {
    const auto lines = code_lines(f);
    for (size_t i = 0; i < lines.size(); ++i)
      if (const char* what = writer_in(lines[i]))
        found.push_back(fs::relative(f, rfcorr::test::source_file("")).string() + ":" + std::to_string(i + 1) + ": " +
                        what + ": " + lines[i]);
  }
  INFO("write through io::TextOutput, io::write_file or io::ArtifactWriter (common/io/output.hpp) instead");
  for (const auto& x : found) UNSCOPED_INFO(x);
  CHECK(found.empty());
}

TEST_CASE("drift: the writer patterns find each way of writing a file they name", "[drift][reliability]") {
  // The check above is only as good as its patterns: each must find the writer it names, and none a reader.
  const std::vector<std::string> writers = {
      "std::ofstream out(tmp);",
      "  std::fstream f(path, std::ios::out);",
      "std::FILE* f = std::fopen(p.c_str(), \"wb\");",
      "FILE* f = fopen(path, \"a\");",
      "int fd = ::open(path, O_WRONLY | O_CREAT, 0644);",
      "hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);",
      "fs::copy_file(a, b);",
      "FILE* pipe = ::popen(command.c_str(), \"r\");",
  };
  const std::vector<std::string> readers = {
      "std::ifstream in(path);", "std::FILE* f = std::fopen(path.c_str(), \"rb\");",
      "int fd = ::open(\"/dev/null\", O_RDONLY);", "hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);",
      "#include <fstream>"};
  auto matches = [](const std::string& line) { return writer_in(line) != nullptr; };
  for (const auto& w : writers) {
    INFO(w);
    CHECK(matches(w));
  }
  for (const auto& r : readers) {
    INFO(r);
    CHECK_FALSE(matches(r));
  }
}

TEST_CASE("drift: every OpenMP region in common/ carries its exceptions out through util::ParallelErrors",
          "[drift][reliability]") {
  const std::regex region(R"(^\s*#\s*pragma\s+omp\s+parallel\b)");
  int regions = 0;
  std::vector<std::string> bare;
  for (const auto& f : sources({"common", "stages", "python"}, "common/util/parallel.hpp")) {
    const auto lines = code_lines(f);
    for (size_t i = 0; i < lines.size(); ++i) {
      if (!std::regex_search(lines[i], region)) continue;
      ++regions;
      // The ParallelErrors is declared just before the region (within three lines of code).
      bool guarded = false;
      for (size_t back = 1, seen = 0; back <= i && seen < 3; ++back) {
        const std::string& prev = lines[i - back];
        if (prev.find_first_not_of(" \t") == std::string::npos) continue;
        ++seen;
        if (prev.find("ParallelErrors") != std::string::npos) guarded = true;
      }
      // ... and used inside it.
      bool used = false;
      for (size_t k = i + 1; k < lines.size() && k <= i + 6; ++k)
        if (lines[k].find(".run(") != std::string::npos) used = true;
      if (!guarded || !used)
        bare.push_back(fs::relative(f, rfcorr::test::source_file("")).string() + ":" + std::to_string(i + 1) + ": " +
                       lines[i]);
    }
  }
  CHECK(regions >= 20);
  INFO("an exception leaving an OpenMP region ends the process (std::terminate); see common/util/parallel.hpp");
  for (const auto& x : bare) UNSCOPED_INFO(x);
  CHECK(bare.empty());
}
