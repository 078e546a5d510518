#pragma once
// Seeded randomness that gives the same numbers on every platform and standard library: an artifact (a forest,
// a sample, an evaluation) must be reproducible from its seed anywhere, and <random>'s distributions differ
// between libraries. So the generator (SplitMix64) and the draws are written out here; std::mt19937_64, whose
// raw output the standard fixes, may drive the same draws (ZoomOut's and the plan's seeded choices do, and
// keep doing so because their results are recorded).
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace rfcorr::util {

/// SplitMix64's output function: a bijection of 64-bit integers with good avalanche.
inline std::uint64_t splitmix64_finalize(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// SplitMix64's first output from state x: one increment by the golden ratio, then the finaliser.
inline std::uint64_t mix64(std::uint64_t x) { return splitmix64_finalize(x + 0x9e3779b97f4a7c15ULL); }

/// The seed of an independent stream, from a parent seed and a child index (a tree, a node, a candidate):
/// counter-based, so that a draw does not depend on the order in which threads reach it.
inline std::uint64_t derive_seed(std::uint64_t parent, std::uint64_t child) {
  return mix64(parent ^ mix64(child ^ 0x632be59bd9b4e019ULL));
}

/// A real in [0, 1) with 53 random bits of one 64-bit draw of `generator`.
template <class Generator>
double uniform01(Generator& generator) {
  return static_cast<double>(generator() >> 11) * 0x1.0p-53;
}

/// The SplitMix64 generator (a UniformRandomBitGenerator) with the bounded draws the library needs.
class SplitMix64 {
 public:
  using result_type = std::uint64_t;
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type(0); }

  result_type next() {
    state_ += 0x9e3779b97f4a7c15ULL;
    return splitmix64_finalize(state_);
  }
  result_type operator()() { return next(); }

  /// An integer in [0, n) by multiply-shift (its bias, below n / 2^64, is immaterial here). n must be > 0.
  std::uint64_t below(std::uint64_t n) { return static_cast<std::uint64_t>((static_cast<unsigned __int128>(next()) * n) >> 64); }

  /// A real in [0, 1) with 53 random bits.
  double uniform01() { return util::uniform01(*this); }

 private:
  std::uint64_t state_;
};

/// A seeded subset of 0..n-1 of `count` elements, ascending: the first `count` steps of a Fisher-Yates
/// shuffle (step i swaps i with i + generator() % (n - i)). All of 0..n-1 when count <= 0 or count >= n.
/// @param[in] n          the number of elements
/// @param[in] count      how many to keep
/// @param[in,out] generator  called `count` times (SplitMix64, std::mt19937_64, ...)
template <class Generator>
std::vector<int> seeded_sorted_subset(int n, int count, Generator& generator) {
  std::vector<int> all(static_cast<size_t>(std::max(n, 0)));
  std::iota(all.begin(), all.end(), 0);
  if (count <= 0 || count >= n) return all;
  for (int i = 0; i < count; ++i)
    std::swap(all[size_t(i)], all[size_t(i) + size_t(generator() % std::uint64_t(n - i))]);
  all.resize(size_t(count));
  std::sort(all.begin(), all.end());
  return all;
}

/// A Fisher-Yates shuffle from the back (step i = n..2 swaps i - 1 with generator() % i).
/// @param[in,out] items      shuffled in place
/// @param[in,out] generator  called n - 1 times
template <class T, class Generator>
void seeded_shuffle(std::vector<T>& items, Generator& generator) {
  for (size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[size_t(generator() % i)]);
}

}  // namespace rfcorr::util
