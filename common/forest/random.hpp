#pragma once
// Counter-based randomness for the forest. Every draw of a tree is derived from (forest seed, tree index,
// node id, candidate index) rather than taken from a shared stream, so that the trained forest is the same
// bit for bit whatever the number of threads and whatever order the nodes are processed in. The generator
// is written out (SplitMix64) instead of using <random> distributions, whose output differs between
// standard libraries: a forest artifact must be reproducible from its seed on any platform.
#include <cstdint>

namespace rfcorr::forest {

/// SplitMix64 finaliser: a bijection of 64-bit integers with good avalanche.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Seed of an independent stream, derived from a parent seed and a child index (tree, node, candidate, ...).
inline std::uint64_t derive_seed(std::uint64_t parent, std::uint64_t child) {
  return mix64(parent ^ mix64(child ^ 0x632be59bd9b4e019ULL));
}

/// SplitMix64 generator with the few bounded draws the forest needs.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    state_ += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  /// Integer in [0, n) (multiply-shift; the bias, below n / 2^64, is immaterial here). n must be > 0.
  std::uint64_t below(std::uint64_t n) {
    return static_cast<std::uint64_t>((static_cast<unsigned __int128>(next()) * n) >> 64);
  }

  /// Real in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

}  // namespace rfcorr::forest
