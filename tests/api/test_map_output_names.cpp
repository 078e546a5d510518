// rfcorr-match's output names: one per test, unique, and a clear refusal where no name can be.
#include <catch2/catch.hpp>

#include <fstream>

#include "api/match.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

TEST_CASE("rfcorr-match names each test's maps by its stem, and by its folders where stems coincide", "[api]") {
  const fs::path dir = test::scratch_dir("map_output_names");
  for (const char* f : {"scans/a/x.off", "scans/b/x.off", "scans/b/deep/x.off", "scans/y.off", "scans/b/y.ply", "other/z.off"}) {
    fs::create_directories((dir / f).parent_path());
    std::ofstream(dir / f) << "OFF\n";
  }
  const std::string d = dir.string() + "/";
  // Distinct stems: the stems alone, as before.
  CHECK(api::map_output_names({d + "scans/a/x.off", d + "scans/y.off", d + "other/z.off"}) ==
        std::vector<std::string>{"x", "y", "z"});
  // Coinciding stems: the paths below the deepest folder that holds them all, without the extension; the
  // others keep their stems.
  CHECK(api::map_output_names({d + "scans/a/x.off", d + "other/z.off", d + "scans/b/x.off", d + "scans/b/deep/x.off"}) ==
        std::vector<std::string>{"a/x", "z", "b/x", "b/deep/x"});
  CHECK(api::map_output_names({d + "scans/y.off", d + "scans/b/y.ply"}) == std::vector<std::string>{"y", "b/y"});
  // Relative paths name the same files.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir / "scans");
  const auto relative = api::map_output_names({"a/x.off", "b/x.off"});
  fs::current_path(cwd);
  CHECK(relative == std::vector<std::string>{"a/x", "b/x"});

  // No name for these: refused, naming both inputs.
  std::ofstream(dir / "scans/a/x.ply") << "ply\n";
  CHECK_THROWS_WITH(api::map_output_names({d + "scans/a/x.off", d + "scans/a/x.ply"}),
                    Catch::Contains("--test " + d + "scans/a/x.off and --test " + d + "scans/a/x.ply would both write") &&
                        Catch::Contains("x.map.txt"));
  CHECK_THROWS_AS(api::map_output_names({d + "scans/a/x.off", d + "scans/a/x.ply"}), UsageError);
  CHECK_THROWS_WITH(api::map_output_names({d + "scans/a/x.off", d + "scans/b/../a/x.off"}),
                    Catch::Contains("--test names one mesh twice: " + d + "scans/a/x.off and " + d + "scans/b/../a/x.off"));
  fs::create_symlink(dir / "scans/a/x.off", dir / "other/x.off");
  CHECK_THROWS_WITH(api::map_output_names({d + "scans/a/x.off", d + "other/x.off"}), Catch::Contains("one mesh twice"));
}
