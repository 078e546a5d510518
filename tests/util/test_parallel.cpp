// util::ParallelErrors: an exception thrown on any thread of an OpenMP region reaches the caller after the
// region, the rest of the region's work is skipped, and a region without failures runs every item.
#include <catch2/catch.hpp>

#include <omp.h>

#include <atomic>
#include <chrono>
#include <new>
#include <stdexcept>
#include <thread>
#include <vector>

#include "util/parallel.hpp"

using rfcorr::util::ParallelErrors;

TEST_CASE("ParallelErrors: the first exception of a parallel loop is rethrown after the region", "[util][parallel]") {
  for (int threads : {1, 2, 4}) {
    INFO(threads << " threads");
    omp_set_num_threads(threads);
    const int n = 10000;
    std::atomic<int> ran{0};
    ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 1)
    for (int i = 0; i < n; ++i)
      errors.run([&] {
        // Items after the failing one wait for the failure (bounded), so that on a loaded machine the other
        // threads cannot finish the whole loop before the failing item's thread is scheduled.
        if (i > 17) {
          const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
          while (!errors.failed() && std::chrono::steady_clock::now() < give_up) std::this_thread::yield();
        }
        ++ran;
        if (i == 17) throw std::runtime_error("item 17 failed");
      });
    CHECK(errors.failed());
    CHECK_THROWS_WITH(errors.rethrow(), "item 17 failed");
    CHECK(ran.load() >= 18 / threads);  // the failing item itself ran
    CHECK(ran.load() <= 18 + threads);  // the rest was skipped once it failed
  }
  omp_set_num_threads(omp_get_num_procs());
}

TEST_CASE("ParallelErrors: std::bad_alloc in a region's set-up reaches the caller as itself", "[util][parallel]") {
  ParallelErrors errors;
  std::atomic<int> items{0};
#pragma omp parallel num_threads(2)
  {
    std::vector<double> buffer;
    errors.run([&] {
      if (omp_get_thread_num() == 0) throw std::bad_alloc();
      buffer.resize(8);
    });
#pragma omp for
    for (int i = 0; i < 1000; ++i) errors.run([&] { ++items; });
  }
  CHECK_THROWS_AS(errors.rethrow(), std::bad_alloc);
  CHECK(items.load() < 1000);
}

TEST_CASE("ParallelErrors: without a failure every item runs once and nothing is thrown", "[util][parallel]") {
  const int n = 5000;
  std::vector<int> count(n, 0);
  ParallelErrors errors;
#pragma omp parallel for
  for (int i = 0; i < n; ++i) errors.run([&] { ++count[i]; });
  CHECK_NOTHROW(errors.rethrow());
  CHECK_FALSE(errors.failed());
  for (int i = 0; i < n; ++i) REQUIRE(count[i] == 1);
}
