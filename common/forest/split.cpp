#include "forest/split.hpp"

#include <cmath>
#include <limits>

namespace rfcorr::forest {

XLogX::XLogX(std::int64_t max_count) : table_(static_cast<std::size_t>(max_count + 1), 0.0) {
  for (std::int64_t n = 2; n <= max_count; ++n) table_[n] = double(n) * std::log(double(n));
}

double xlogx(double n) { return n > 0 ? n * std::log(n) : 0.0; }

namespace {

/// Smallest 2^k - 1 >= n: the size of a complete binary search tree over the thresholds.
int complete_size(int n) {
  int size = 1;
  while (size < n) size = 2 * size + 1;
  return size;
}

}  // namespace

void threshold_gains(const float* values, const std::int32_t* labels, std::int64_t size,
                     const float* thresholds, int num_thresholds, const std::int32_t* node_counts,
                     double node_sum_nlogn, const XLogX& xlogx_counts, SweepScratch& scratch,
                     double* gains, float* midpoints) {
  const int T = num_thresholds;
  // Bin b of a sample = number of thresholds below its value, so the sample lies on the right ("<=") side
  // of threshold j exactly when j >= b. Padding with +inf makes the branch-free binary search uniform.
  const int padded = complete_size(T);
  auto& tau = scratch.padded_thresholds;
  tau.assign(static_cast<std::size_t>(padded), std::numeric_limits<float>::infinity());
  for (int j = 0; j < T; ++j) tau[j] = thresholds[j];
  const int first_step = (padded + 1) / 2;

  auto& bins = scratch.bins;
  bins.resize(static_cast<std::size_t>(size));
  auto& bin_start = scratch.bin_start;
  bin_start.assign(static_cast<std::size_t>(T + 2), 0);
  auto& bin_min = scratch.bin_min;
  auto& bin_max = scratch.bin_max;
  if (midpoints) {
    bin_min.assign(std::size_t(T + 1), std::numeric_limits<float>::infinity());
    bin_max.assign(std::size_t(T + 1), -std::numeric_limits<float>::infinity());
  }
  for (std::int64_t i = 0; i < size; ++i) {
    const float v = values[i];
    int b = 0;
    for (int step = first_step; step > 0; step >>= 1) b += (tau[b + step - 1] < v) ? step : 0;
    bins[i] = b;
    ++bin_start[b + 1];
    if (midpoints) {
      bin_min[b] = std::min(bin_min[b], v);
      bin_max[b] = std::max(bin_max[b], v);
    }
  }
  for (int b = 0; b <= T; ++b) bin_start[b + 1] += bin_start[b];
  if (midpoints) {
    // Largest value at or below tau_j (running max over bins 0..j) and smallest above (min over bins > j).
    float below = -std::numeric_limits<float>::infinity();
    std::vector<float>& above = bin_min;  // suffix minimum, in place
    for (int b = T - 1; b >= 0; --b) above[b] = std::min(above[b], above[b + 1]);
    for (int j = 0; j < T; ++j) {
      below = std::max(below, bin_max[j]);
      const float next = above[j + 1];
      float mid = thresholds[j];
      if (std::isfinite(below) && std::isfinite(next)) {
        mid = float(0.5 * (double(below) + double(next)));
        if (!(mid >= below && mid < next)) mid = below;  // adjacent floats: the lower one still separates
      }
      midpoints[j] = mid;
    }
  }

  // Counting sort of the labels by bin; only bins 0..T-1 are ever moved, bin T stays left throughout.
  auto& sorted = scratch.labels_by_bin;
  sorted.resize(static_cast<std::size_t>(size));
  auto& cursor = scratch.bin_cursor;
  cursor.assign(bin_start.begin(), bin_start.end() - 1);
  for (std::int64_t i = 0; i < size; ++i) sorted[cursor[bins[i]]++] = labels[i];

  // Sweep: all samples start left; before evaluating threshold j, the samples of bin j move right.
  std::int32_t* right = scratch.moved_counts.data();
  double sum_left = node_sum_nlogn, sum_right = 0.0;
  const double total = double(size);
  const double node_term = xlogx_counts(size) - node_sum_nlogn;  // = S H(S)
  std::int64_t moved = 0;
  for (int j = 0; j < T; ++j) {
    for (std::int32_t i = bin_start[j]; i < bin_start[j + 1]; ++i) {
      const std::int32_t c = sorted[i];
      const std::int32_t n_right = right[c];
      const std::int32_t n_left = node_counts[c] - n_right;
      sum_right += xlogx_counts(n_right + 1) - xlogx_counts(n_right);
      sum_left += xlogx_counts(n_left - 1) - xlogx_counts(n_left);
      right[c] = n_right + 1;
    }
    moved = bin_start[j + 1];
    if (moved == 0 || moved == size) {
      gains[j] = -std::numeric_limits<double>::infinity();
      continue;
    }
    const double children_term =  // S_L H(S_L) + S_R H(S_R)
        (xlogx_counts(size - moved) - sum_left) + (xlogx_counts(moved) - sum_right);
    gains[j] = (node_term - children_term) / total;
  }
  // Reset the counter through the samples that touched it: O(S), never O(#labels).
  for (std::int64_t i = 0; i < moved; ++i) right[sorted[i]] = 0;
}

}  // namespace rfcorr::forest
