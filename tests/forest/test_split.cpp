#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "forest/split.hpp"

using namespace rfcorr::forest;

namespace {

double brute_entropy(const std::vector<int>& labels) {
  std::map<int, int> counts;
  for (int c : labels) ++counts[c];
  double h = 0;
  for (const auto& [c, n] : counts) {
    const double p = double(n) / double(labels.size());
    h -= p * std::log(p);
  }
  return h;
}

}  // namespace

TEST_CASE("x log x table and entropy from sums match the definition", "[forest][split]") {
  const XLogX table(100);
  for (int n : {0, 1, 2, 7, 100}) CHECK(table(n) == Approx(n > 0 ? n * std::log(double(n)) : 0.0).margin(1e-12));
  const std::vector<int> labels{3, 3, 1, 4, 4, 4, 9, 3, 1, 0};
  std::map<int, int> counts;
  for (int c : labels) ++counts[c];
  double sum = 0;
  for (const auto& [c, n] : counts) sum += table(n);
  CHECK(entropy_from_sums(double(labels.size()), sum) == Approx(brute_entropy(labels)).epsilon(1e-12));
}

TEST_CASE("threshold sweep gives the information gain of every threshold", "[forest][split]") {
  std::mt19937 gen(7);
  const int num_labels = 40;
  for (int trial = 0; trial < 20; ++trial) {
    const int size = 1 + int(gen() % 600);
    const int T = 1 + int(gen() % 20);
    std::vector<float> values(size);
    std::vector<std::int32_t> labels(size);
    // Few distinct values, so that ties at thresholds are exercised; few labels per node in some trials.
    const int distinct_labels = 1 + int(gen() % num_labels);
    for (int i = 0; i < size; ++i) {
      values[i] = float(gen() % 50) / 7.0f;
      labels[i] = std::int32_t(gen() % distinct_labels);
    }
    std::vector<float> thresholds;
    for (int j = 0; j < T; ++j) thresholds.push_back(float(gen() % 60) / 7.0f - 0.5f);
    std::sort(thresholds.begin(), thresholds.end());
    thresholds.erase(std::unique(thresholds.begin(), thresholds.end()), thresholds.end());

    std::vector<std::int32_t> node_counts(num_labels, 0);
    for (int c : labels) ++node_counts[c];
    const XLogX table(size);
    double sum = 0;
    for (int c = 0; c < num_labels; ++c) sum += table(node_counts[c]);
    SweepScratch scratch(num_labels);
    std::vector<double> gains(thresholds.size());
    std::vector<float> midpoints(thresholds.size());
    threshold_gains(values.data(), labels.data(), size, thresholds.data(), int(thresholds.size()),
                    node_counts.data(), sum, table, scratch, gains.data(), midpoints.data());

    const double h = brute_entropy(std::vector<int>(labels.begin(), labels.end()));
    for (std::size_t j = 0; j < thresholds.size(); ++j) {
      std::vector<int> left, right;
      for (int i = 0; i < size; ++i) (values[i] > thresholds[j] ? left : right).push_back(labels[i]);
      // The midpoint splits alike and sits strictly inside the gap between the two sides.
      float below = -1e30f, above = 1e30f;
      for (int i = 0; i < size; ++i) {
        CHECK((values[i] > midpoints[j]) == (values[i] > thresholds[j]));
        if (values[i] > thresholds[j]) above = std::min(above, values[i]); else below = std::max(below, values[i]);
      }
      if (!left.empty() && !right.empty()) CHECK((midpoints[j] == Approx(0.5 * (below + above)).margin(1e-6)));
      if (left.empty() || right.empty()) {
        CHECK(std::isinf(gains[j]));
        CHECK(gains[j] < 0);
        continue;
      }
      const double expected = h - double(left.size()) / size * brute_entropy(left) -
                              double(right.size()) / size * brute_entropy(right);
      CHECK(gains[j] == Approx(expected).margin(1e-10));
    }
    for (int c = 0; c < num_labels; ++c) REQUIRE(scratch.moved_counts[c] == 0);  // left reset for the next call
  }
}
