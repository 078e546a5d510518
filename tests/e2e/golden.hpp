#pragma once
// An experiment's results against the table recorded in tests/e2e/golden/ (issue 17: a refactor must leave
// every experiment's results as they were). RFCORR_UPDATE_GOLDEN=1 records the new table instead, for a
// change that is meant to move the figures; the commit then shows the old and new rows side by side.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "pipeline/summary.hpp"
#include "test_support.hpp"

namespace rfcorr::test {

/// How far a recorded figure may move. The stages are deterministic for a seed whatever the thread count,
/// and on this machine a rerun gives the table byte for byte; elsewhere the BLAS inside the eigensolver picks
/// its kernels by CPU, and the last bits of an eigenvector can tip a nearest neighbour. A fraction may move
/// half a point and a mean error 2% of itself; a behaviour change moves them more.
constexpr double kGoldenFraction = 0.005, kGoldenMeanRelative = 0.02;

/// Checks every row of `table` (rfcorr-eval combine --table) against the recorded one: the same curves and
/// error kinds, the same counts of matchings, vertices, flips, failures and confidence flags, the figures within the tolerances above.
/// @param[in] table   the table the run wrote
/// @param[in] golden  the recorded table, e.g. source_file("tests/e2e/golden/demo.table.csv")
inline void check_against_golden(const std::filesystem::path& table, const std::filesystem::path& golden) {
  const char* update = std::getenv("RFCORR_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    std::filesystem::copy_file(table, golden, std::filesystem::copy_options::overwrite_existing);
    WARN("recorded " << golden.string());
    return;
  }
  REQUIRE(std::filesystem::exists(golden));
  const auto rows = pipeline::read_curve_table(table.string());
  const auto recorded = pipeline::read_curve_table(golden.string());
  std::map<std::string, pipeline::CurveRow> now;
  for (const auto& r : rows) now[r.curve + " " + r.errors] = r;
  CHECK(rows.size() == recorded.size());
  bool identical = test::slurp(table) == test::slurp(golden);
  for (const auto& g : recorded) {
    const std::string key = g.curve + " " + g.errors;
    INFO(key << " against " << golden.string() << " (RFCORR_UPDATE_GOLDEN=1 records a deliberate change)");
    REQUIRE(now.count(key));
    const auto& r = now[key];
    CHECK(r.evaluations == g.evaluations);
    CHECK(r.vertices == g.vertices);
    CHECK(r.flipped == g.flipped);
    CHECK(r.mirrored == g.mirrored);
    if (g.failed >= 0) CHECK(r.failed == g.failed);
    if (g.flagged >= 0) CHECK(r.flagged == g.flagged);
    if (g.failed_flagged >= 0) CHECK(r.failed_flagged == g.failed_flagged);
    CHECK(std::abs(r.within_005 - g.within_005) <= kGoldenFraction);
    CHECK(std::abs(r.within_010 - g.within_010) <= kGoldenFraction);
    CHECK(std::abs(r.auc - g.auc) <= kGoldenFraction);
    CHECK(std::abs(r.mean - g.mean) <= kGoldenMeanRelative * g.mean);
  }
  if (!identical) WARN(table.string() << " is within the tolerances of " << golden.string() << " but not equal byte for byte");
}

}  // namespace rfcorr::test
