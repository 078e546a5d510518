// util/random.hpp: SplitMix64 against its published reference outputs, and the seeded draws against brute
// force and their invariants (the same numbers for a seed on every platform is what they are for).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

#include "util/random.hpp"

using namespace rfcorr;

TEST_CASE("SplitMix64 gives the reference generator's outputs", "[util][random]") {
  // Vigna's splitmix64.c from state 0: the first three outputs.
  util::SplitMix64 g(0);
  CHECK(g.next() == 0xe220a8397b1dcdafULL);
  CHECK(g.next() == 0x6e789e6aa1b965f4ULL);
  CHECK(g.next() == 0x06c45d188009454fULL);
  // mix64 is the first output from a state; the finaliser alone is the output function.
  CHECK(util::mix64(0) == 0xe220a8397b1dcdafULL);
  CHECK(util::splitmix64_finalize(0x9e3779b97f4a7c15ULL) == 0xe220a8397b1dcdafULL);
}

TEST_CASE("SplitMix64's bounded draws stay in range and are spread over it", "[util][random]") {
  util::SplitMix64 g(7);
  std::vector<int> counts(10, 0);
  for (int i = 0; i < 10000; ++i) {
    const std::uint64_t b = g.below(10);
    REQUIRE(b < 10);
    ++counts[b];
    const double u = g.uniform01();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
  }
  for (int c : counts) CHECK(c > 800);  // 1000 expected each; 800 is > 6 standard deviations below
  CHECK(util::derive_seed(1, 2) != util::derive_seed(2, 1));
  CHECK(util::derive_seed(1, 2) == util::derive_seed(1, 2));
}

TEST_CASE("seeded_sorted_subset is a partial Fisher-Yates shuffle, sorted", "[util][random]") {
  for (int n : {1, 5, 100}) {
    for (int count : {-1, 0, 1, 3, n - 1, n, n + 5}) {
      INFO("n = " << n << ", count = " << count);
      util::SplitMix64 a(11), b(11);
      const std::vector<int> subset = util::seeded_sorted_subset(n, count, a);
      // Brute force: the same steps written out.
      std::vector<int> all(static_cast<size_t>(n));
      for (int i = 0; i < n; ++i) all[size_t(i)] = i;
      std::vector<int> expected = all;
      if (count > 0 && count < n) {
        for (int i = 0; i < count; ++i) std::swap(expected[size_t(i)], expected[size_t(i) + size_t(b() % std::uint64_t(n - i))]);
        expected.resize(size_t(count));
        std::sort(expected.begin(), expected.end());
      }
      CHECK(subset == expected);
      CHECK(std::is_sorted(subset.begin(), subset.end()));
      CHECK(std::set<int>(subset.begin(), subset.end()).size() == subset.size());
      CHECK(subset.size() == size_t(count <= 0 || count >= n ? n : count));
    }
  }
  // Any generator with the standard's interface drives the same draws.
  std::mt19937_64 m1(5), m2(5);
  CHECK(util::seeded_sorted_subset(50, 10, m1) == util::seeded_sorted_subset(50, 10, m2));
}

TEST_CASE("seeded_shuffle permutes, and the same seed gives the same order", "[util][random]") {
  std::vector<int> v(20), w;
  for (int i = 0; i < 20; ++i) v[size_t(i)] = i;
  w = v;
  std::mt19937_64 g1(3), g2(3);
  util::seeded_shuffle(v, g1);
  util::seeded_shuffle(w, g2);
  CHECK(v == w);
  std::vector<int> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 20; ++i) CHECK(sorted[size_t(i)] == i);
  CHECK(v != sorted);
}
