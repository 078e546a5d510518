// The output-commit discipline (io/output.hpp): temporaries beside the target, renames deferred to the end of
// a call, refusals, stale temporaries of dead processes, symlinks written through.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>

#include "io/output.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {

void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

size_t count_temporaries(const fs::path& dir) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().find(".tmp.") != std::string::npos;
  return n;
}

/// A PID that no process has: a child that has exited and been reaped.
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status;
  ::waitpid(pid, &status, 0);
  return pid;
}

}  // namespace

TEST_CASE("an output outside a call is renamed when complete, an abandoned one leaves the previous file",
          "[io][output]") {
  const fs::path d = test::scratch_dir("output_single");
  put(d / "a.txt", "old");
  {
    io::OutputFile out((d / "a.txt").string());
    CHECK(fs::path(out.temp()).parent_path() == d);
    put(out.temp(), "new, unfinished");
  }
  CHECK(test::slurp(d / "a.txt") == "old");
  CHECK(count_temporaries(d) == 0);
  {
    io::TextOutput out((d / "a.txt").string());
    out << "new";
    out.commit();
  }
  CHECK(test::slurp(d / "a.txt") == "new");
  CHECK(count_temporaries(d) == 0);
}

TEST_CASE("inside a transaction every output waits for commit(), without it nothing is replaced",
          "[io][output]") {
  const fs::path d = test::scratch_dir("output_transaction");
  put(d / "a.txt", "old a");
  put(d / "b.txt", "old b");
  {
    io::OutputTransaction tx;
    io::TextOutput a((d / "a.txt").string());
    a << "new a";
    a.commit();
    CHECK(test::slurp(d / "a.txt") == "old a");  // complete, but waiting for the other outputs
    io::TextOutput b((d / "b.txt").string());
    b << "new b";
    // b is never committed: the call failed
  }
  CHECK(test::slurp(d / "a.txt") == "old a");
  CHECK(test::slurp(d / "b.txt") == "old b");
  CHECK(count_temporaries(d) == 0);
  {
    io::OutputTransaction tx;
    for (const char* name : {"a.txt", "b.txt"}) {
      io::TextOutput o((d / name).string());
      o << "new " << name;
      o.commit();
    }
    tx.commit();
  }
  CHECK(test::slurp(d / "a.txt") == "new a.txt");
  CHECK(test::slurp(d / "b.txt") == "new b.txt");
  CHECK(count_temporaries(d) == 0);
}

TEST_CASE("outputs that are inputs, written twice, folders, devices or FIFOs are refused", "[io][output]") {
  const fs::path d = test::scratch_dir("output_refused");
  put(d / "in.off", "input");
  fs::create_symlink("in.off", d / "alias.off");
  {
    io::OutputTransaction tx({{"--mesh", (d / "in.off").string(), false}, {"--out", (d / "alias.off").string(), true}});
    CHECK_THROWS_AS(io::OutputFile((d / "alias.off").string()), UsageError);
    io::OutputFile once((d / "x.h5").string());
    CHECK_THROWS_AS(io::OutputFile((d / "x.h5").string()), UsageError);
  }
  CHECK(test::slurp(d / "in.off") == "input");
  fs::create_directories(d / "dir");
  ::mkfifo((d / "fifo").c_str(), 0644);
  CHECK_THROWS_AS(io::OutputFile((d / "dir").string()), UsageError);
  CHECK_THROWS_AS(io::OutputFile("/dev/full"), UsageError);
  CHECK_THROWS_AS(io::OutputFile((d / "fifo").string()), UsageError);
  CHECK_THROWS_AS(io::OutputFile((d / "no" / "x").string()), IoError);
  CHECK_THROWS_AS(io::check_input_path((d / "fifo").string(), "--mesh"), InputError);
  CHECK_NOTHROW(io::check_input_path((d / "in.off").string(), "--mesh"));
  CHECK(io::same_file((d / "in.off").string(), (d / "alias.off").string()));
  CHECK(io::same_file((d / "in.off").string(), (d / "." / "in.off").string()));
  CHECK_FALSE(io::same_file((d / "in.off").string(), (d / "x.h5").string()));
  CHECK(count_temporaries(d) == 0);
}

TEST_CASE("a symlinked output replaces its target and keeps the link", "[io][output]") {
  const fs::path d = test::scratch_dir("output_symlink");
  fs::create_directories(d / "store");
  put(d / "store" / "t.txt", "old");
  fs::create_symlink("store/t.txt", d / "link.txt");
  {
    io::OutputFile raw((d / "link.txt").string());
    CHECK(fs::path(raw.temp()).parent_path() == d / "store");  // the rename stays on the target's file system
  }
  io::TextOutput out((d / "link.txt").string());
  out << "new";
  out.commit();
  CHECK(fs::is_symlink(d / "link.txt"));
  CHECK(test::slurp(d / "store" / "t.txt") == "new");
}

TEST_CASE("stale temporaries of dead processes are removed by the next writer of the same name", "[io][output]") {
  const fs::path d = test::scratch_dir("output_stale");
  const std::string dead = std::to_string(dead_pid()), alive = std::to_string(::getppid());
  put(d / ("a.h5.tmp." + dead), "left by a killed run");
  put(d / ("a.h5.tmp." + dead + ".3"), "left by a killed run");
  put(d / ("a.h5.tmp." + alive + ".0"), "being written by a live process");
  put(d / ("b.h5.tmp." + dead), "another output's");
  put(d / "a.h5.tmp.notapid", "not ours");
  io::OutputFile out((d / "a.h5").string());
  CHECK_FALSE(fs::exists(d / ("a.h5.tmp." + dead)));
  CHECK_FALSE(fs::exists(d / ("a.h5.tmp." + dead + ".3")));
  CHECK(fs::exists(d / ("a.h5.tmp." + alive + ".0")));
  CHECK(fs::exists(d / ("b.h5.tmp." + dead)));
  CHECK(fs::exists(d / "a.h5.tmp.notapid"));
}

TEST_CASE("the output size limit refuses an estimate above it unless forced", "[io][output]") {
  CHECK_NOTHROW(io::check_output_size(1e6, "a small table"));
  CHECK_THROWS_AS(io::check_output_size(1e15, "a petabyte"), UsageError);
  io::set_force_size(true);
  CHECK_NOTHROW(io::check_output_size(1e15, "a petabyte"));
  io::set_force_size(false);
}

TEST_CASE("an output name of 255 bytes gets a temporary within NAME_MAX, one stem per name", "[io][output]") {
  const fs::path d = test::scratch_dir("output_long_name");
  const std::string long_a = std::string(251, 'a') + ".csv", long_b = std::string(251, 'a') + ".txt";
  REQUIRE(long_a.size() == 255);
  const std::string stem_a = io::temporary_stem((d / long_a).string()), stem_b = io::temporary_stem((d / long_b).string());
  CHECK(stem_a != stem_b);                                    // the hash keeps the names apart
  CHECK(stem_a == io::temporary_stem((d / long_a).string()));  // and is the same for every writer of a name
  CHECK(io::temporary_stem((d / "short.h5").string()) == "short.h5");
  {
    io::OutputFile out((d / long_a).string());
    CHECK(fs::path(out.temp()).filename().string().size() <= 255);
    CHECK(fs::path(out.temp()).parent_path() == d);
  }
  io::TextOutput text((d / long_a).string());
  text << "written";
  text.commit();
  CHECK(test::slurp(d / long_a) == "written");
  // A killed writer's temporary of the long name is found and removed by the next writer.
  const std::string stale = stem_a + ".tmp." + std::to_string(dead_pid()) + ".0";
  put(d / stale, "left by a killed run");
  io::TextOutput again((d / long_a).string());
  again << "again";
  again.commit();
  CHECK(!fs::exists(d / stale));
  CHECK(count_temporaries(d) == 0);
}

TEST_CASE("write failures name the output and the cause, never the temporary", "[io][output]") {
  CHECK(io::write_failure("out.h5", ENOSPC) == "out.h5: cannot write: no space left on the device (disk full)");
  CHECK_THAT(io::write_failure("out.h5", EFBIG), Catch::StartsWith("out.h5: cannot write: ") &&
                                                     Catch::Contains("file-size limit"));
  CHECK(io::write_failure("out.h5", 0) == "out.h5: cannot write: write error (disk full?)");
  const fs::path d = test::scratch_dir("output_write_file");
  io::write_file((d / "bytes.bin").string(), std::string("\0\1\2", 3));
  CHECK(test::slurp(d / "bytes.bin") == std::string("\0\1\2", 3));
  CHECK(io::write_file_if_changed((d / "bytes.bin").string(), std::string("\0\1\2", 3)) == false);
  CHECK(io::write_file_if_changed((d / "bytes.bin").string(), "new") == true);
  CHECK(test::slurp(d / "bytes.bin") == "new");
  CHECK(count_temporaries(d) == 0);
}

TEST_CASE("inside a transaction an output that is an input of the call is refused, also a derived one",
          "[io][output]") {
  const fs::path d = test::scratch_dir("output_derived");
  put(d / "m.errors.csv", "the map, an input");
  {
    io::OutputTransaction tx(std::vector<io::CallPath>{{"--map", (d / "m.errors.csv").string(), false},
                                                       {"--csv", (d / "m").string(), false}});
    CHECK_THROWS_AS(io::TextOutput((d / "m.errors.csv").string()), UsageError);
    CHECK_NOTHROW(io::TextOutput((d / "m.curve.csv").string()));
  }
  CHECK(test::slurp(d / "m.errors.csv") == "the map, an input");
  CHECK(count_temporaries(d) == 0);
}
