#include <catch2/catch.hpp>

#include <fstream>

#include "forest/labelling.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;

namespace {

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  const auto path = test::scratch_dir(dir) / name;
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

TEST_CASE("labelling files: one label per vertex, or vertex-label pairs", "[forest][labels]") {
  SECTION("one per line, 0-based, -1 leaves a vertex out") {
    const auto f = write("labels_a", "l.txt", "# header\n2\n0\n-1\n1\n");
    CHECK(forest::read_labelling(f, 4, 3, 0) == std::vector<int>{2, 0, -1, 1});
  }
  SECTION("all on one line, 1-based as written by the datasets (floats), 0 leaves a vertex out") {
    const auto f = write("labels_b", "l.txt", "3.0000000e+00 1.0000000e+00 0 2\n");
    CHECK(forest::read_labelling(f, 4, 3, 1) == std::vector<int>{2, 0, -1, 1});
  }
  SECTION("pairs, 1-based, vertices not listed are left out") {
    const auto f = write("labels_c", "ref.txt", "1 3\n4 1\n");
    CHECK(forest::read_labelling(f, 5, 3, 1) == std::vector<int>{2, -1, -1, 0, -1});
  }
}

TEST_CASE("labelling files that do not fit are rejected with the file and line", "[forest][labels]") {
  const auto wrong_count = write("labels_bad1", "l.txt", "0\n1\n2\n");
  CHECK_THROWS_AS(forest::read_labelling(wrong_count, 4, 3, 0), InputError);
  CHECK_THROWS_WITH(forest::read_labelling(wrong_count, 4, 3, 0),
                    Catch::Matchers::Contains("l.txt") && Catch::Matchers::Contains("3 labels for a shape of 4"));
  const auto out_of_range = write("labels_bad2", "l.txt", "0\n1\n\n3\n2\n");
  CHECK_THROWS_WITH(forest::read_labelling(out_of_range, 4, 3, 0),
                    Catch::Matchers::Contains("line 4") && Catch::Matchers::Contains("label 3 is outside 0..2"));
  const auto twice = write("labels_bad3", "ref.txt", "1 1\n2 2\n1 3\n");
  CHECK_THROWS_WITH(forest::read_labelling(twice, 4, 3, 1),
                    Catch::Matchers::Contains("line 3") && Catch::Matchers::Contains("labelled twice"));
  const auto bad_vertex = write("labels_bad4", "ref.txt", "1 1\n9 2\n");
  CHECK_THROWS_WITH(forest::read_labelling(bad_vertex, 4, 3, 1), Catch::Matchers::Contains("vertex 9 is outside 1..4"));
}
