#include "spectral/subtree_solve.hpp"
#include "util/parallel.hpp"

#include <algorithm>
#include <queue>
#include <stdexcept>
#include <utility>

namespace rfcorr::spectral {
namespace {

// Four bins serve one, two or four threads evenly; the number is fixed so that the partition, and with it
// every rounding, is the same whatever the number of threads.
constexpr int kBins = 4;
// Below this many factor entries a solve takes well under a millisecond and threads do not pay.
constexpr size_t kThreadedEntries = size_t(1) << 18;

}  // namespace

SubtreeLdlSolver::SubtreeLdlSolver(int n, std::vector<int> col_ptr, std::vector<int> rows, std::vector<double> values,
                                   Eigen::VectorXd diagonal, std::vector<int> perm)
    : n_(n), col_ptr_(std::move(col_ptr)), rows_(std::move(rows)), values_(std::move(values)),
      diagonal_(std::move(diagonal)), perm_(std::move(perm)) {
  if (int(col_ptr_.size()) != n + 1 || diagonal_.size() != n || int(perm_.size()) != n ||
      rows_.size() != values_.size() || size_t(col_ptr_[size_t(n)]) != rows_.size())
    throw std::invalid_argument("SubtreeLdlSolver: inconsistent factor arrays");

  // Elimination tree: the parent of column j is the first row below the diagonal (rows ascend).
  std::vector<int> parent(size_t(n), -1);
  std::vector<long long> work(static_cast<size_t>(n)), subtree(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    if (col_ptr_[size_t(j) + 1] > col_ptr_[size_t(j)]) parent[size_t(j)] = rows_[size_t(col_ptr_[size_t(j)])];
    work[size_t(j)] = subtree[size_t(j)] = col_ptr_[size_t(j) + 1] - col_ptr_[size_t(j)] + 1;
  }
  long long total = 0;
  for (int j = 0; j < n; ++j) {  // children come before parents
    total += work[size_t(j)];
    if (parent[size_t(j)] >= 0) subtree[size_t(parent[size_t(j)])] += subtree[size_t(j)];
  }
  std::vector<std::vector<int>> children(static_cast<size_t>(n));
  std::vector<int> roots;
  for (int j = 0; j < n; ++j) (parent[size_t(j)] >= 0 ? children[size_t(parent[size_t(j)])] : roots).push_back(j);

  // Cut the largest subtree at its root (the root joins the top part) until every remaining subtree is
  // small enough to balance over the bins. Ties go to the lower column, so the cut is deterministic.
  auto heavier = [&](int a, int b) {
    return subtree[size_t(a)] < subtree[size_t(b)] || (subtree[size_t(a)] == subtree[size_t(b)] && a > b);
  };
  std::priority_queue<int, std::vector<int>, decltype(heavier)> candidates(heavier, roots);
  const long long target = total / (2 * kBins);
  long long top_work = 0;
  std::vector<int> top;
  while (!candidates.empty() && subtree[size_t(candidates.top())] > target && top_work < total / 4) {
    const int t = candidates.top();
    candidates.pop();
    top.push_back(t);
    top_work += work[size_t(t)];
    for (int c : children[size_t(t)]) candidates.push(c);
  }
  std::vector<int> subtrees;
  while (!candidates.empty()) {
    subtrees.push_back(candidates.top());  // heaviest first
    candidates.pop();
  }
  // Longest-processing-time assignment of the subtrees to the bins.
  std::vector<int> bin_of(size_t(n), -1);
  std::vector<long long> load(kBins, 0);
  bins_.assign(kBins, {});
  for (int r : subtrees) {
    const int b = int(std::min_element(load.begin(), load.end()) - load.begin());
    load[size_t(b)] += subtree[size_t(r)];
    std::vector<int> stack = {r};
    while (!stack.empty()) {
      const int j = stack.back();
      stack.pop_back();
      bin_of[size_t(j)] = b;
      bins_[size_t(b)].push_back(j);
      for (int c : children[size_t(j)]) stack.push_back(c);
    }
  }
  for (auto& bin : bins_) std::sort(bin.begin(), bin.end());
  std::sort(top.begin(), top.end());
  top_ = top;

  // A column's ancestors are in its own subtree, then (above the subtree's root) in the top part; rows ascend
  // along the ancestor path, so each column splits into a bin part followed by a top part.
  std::vector<int> slot(size_t(n), -1);
  for (size_t t = 0; t < top_.size(); ++t) slot[size_t(top_[t])] = int(t);
  split_.resize(size_t(n));
  top_slot_.assign(rows_.size(), -1);
  for (int j = 0; j < n; ++j) {
    int q = col_ptr_[size_t(j)];
    if (bin_of[size_t(j)] >= 0)
      while (q < col_ptr_[size_t(j) + 1] && bin_of[size_t(rows_[size_t(q)])] == bin_of[size_t(j)]) ++q;
    split_[size_t(j)] = q;
    for (; q < col_ptr_[size_t(j) + 1]; ++q) {
      top_slot_[size_t(q)] = slot[size_t(rows_[size_t(q)])];
      if (top_slot_[size_t(q)] < 0) throw std::logic_error("SubtreeLdlSolver: an ancestor is in another bin");
    }
  }
  // Pairs of consecutive columns (j, j + 1) where j + 1 is j's parent and the rest of j's pattern is exactly
  // j + 1's (a supernode of two): one sweep over the shared rows serves both, which reads the row indices and
  // the vector once for two columns (CHOLMOD's simplicial solve does the same).
  paired_.assign(size_t(n), 0);
  auto pair_up = [&](const std::vector<int>& sequence, bool in_bin) {
    for (size_t p = 0; p + 1 < sequence.size(); ++p) {
      const int j = sequence[p];
      if (sequence[p + 1] != j + 1) continue;
      const int q0 = col_ptr_[size_t(j)], q1 = col_ptr_[size_t(j) + 1], q2 = col_ptr_[size_t(j) + 2];
      if (q1 == q0 || rows_[size_t(q0)] != j + 1 || q1 - q0 != q2 - q1 + 1) continue;
      if (!std::equal(rows_.begin() + q0 + 1, rows_.begin() + q1, rows_.begin() + q1)) continue;
      if (in_bin && split_[size_t(j)] - q0 - 1 != split_[size_t(j) + 1] - q1) continue;
      paired_[size_t(j)] = 1;
      ++p;  // j + 1 is taken
    }
  };
  for (const auto& bin : bins_) pair_up(bin, true);
  pair_up(top_, false);
  threaded_ = rows_.size() >= kThreadedEntries;
  work_.resize(n);
  accumulators_.resize(Eigen::Index(top_.size()), kBins);
}

void SubtreeLdlSolver::forward_bin(int b) const {
  double* y = work_.data();
  double* acc = accumulators_.col(b).data();
  const int* rows = rows_.data();
  const int* slots = top_slot_.data();
  const double* v = values_.data();
  const auto& bin = bins_[size_t(b)];
  for (size_t p = 0; p < bin.size(); ++p) {
    const int j = bin[p];
    const int q0 = col_ptr_[size_t(j)];
    if (paired_[size_t(j)]) {
      const int q1 = col_ptr_[size_t(j) + 1], e = col_ptr_[size_t(j) + 2], s = split_[size_t(j) + 1];
      const double y0 = y[j], y1 = y[j + 1] - v[q0] * y0;
      y[j + 1] = y1;
      int a = q0 + 1, q = q1;
      for (; q < s; ++a, ++q) y[rows[q]] -= v[a] * y0 + v[q] * y1;
      for (; q < e; ++a, ++q) acc[slots[q]] += v[a] * y0 + v[q] * y1;
      ++p;
      continue;
    }
    const double yj = y[j];
    int q = q0;
    for (const int s = split_[size_t(j)]; q < s; ++q) y[rows[q]] -= v[q] * yj;
    for (const int e = col_ptr_[size_t(j) + 1]; q < e; ++q) acc[slots[q]] += v[q] * yj;
  }
}

void SubtreeLdlSolver::backward_sequence(const std::vector<int>& sequence) const {
  double* x = work_.data();
  const int* rows = rows_.data();
  const double* v = values_.data();
  for (size_t p = sequence.size(); p-- > 0;) {
    const int j = sequence[p];
    if (p > 0 && sequence[p - 1] == j - 1 && paired_[size_t(j) - 1]) {
      // the pair (j - 1, j): both sums in one sweep over j's rows
      const int q0 = col_ptr_[size_t(j) - 1], q1 = col_ptr_[size_t(j)], e = col_ptr_[size_t(j) + 1];
      double s0 = x[j - 1], s1 = x[j];
      for (int a = q0 + 1, q = q1; q < e; ++a, ++q) {
        const double xi = x[rows[q]];
        s1 -= v[q] * xi;
        s0 -= v[a] * xi;
      }
      x[j] = s1;
      x[j - 1] = s0 - v[q0] * s1;
      --p;
      continue;
    }
    double s = x[j];
    for (int q = col_ptr_[size_t(j)]; q < col_ptr_[size_t(j) + 1]; ++q) s -= v[q] * x[rows[q]];
    x[j] = s;
  }
}

void SubtreeLdlSolver::solve(const double* b, double* x) const {
  double* y = work_.data();
  for (int k = 0; k < n_; ++k) y[k] = b[perm_[size_t(k)]];
  accumulators_.setZero();
  // L y = P b
  util::ParallelErrors forward_errors;
#pragma omp parallel for schedule(dynamic, 1) if (threaded_)
  for (int bin = 0; bin < kBins; ++bin) forward_errors.run([&] { forward_bin(bin); });
  forward_errors.rethrow();
  auto bins_sum = [&](size_t t) {
    double sum = 0;
    for (int bin = 0; bin < kBins; ++bin) sum += accumulators_(Eigen::Index(t), bin);
    return sum;
  };
  for (size_t t = 0; t < top_.size(); ++t) {
    const int j = top_[t];
    const int q0 = col_ptr_[size_t(j)];
    if (paired_[size_t(j)]) {
      const int q1 = col_ptr_[size_t(j) + 1], e = col_ptr_[size_t(j) + 2];
      const double y0 = y[j] - bins_sum(t), y1 = y[j + 1] - bins_sum(t + 1) - values_[size_t(q0)] * y0;
      y[j] = y0;
      y[j + 1] = y1;
      for (int a = q0 + 1, q = q1; q < e; ++a, ++q) y[rows_[size_t(q)]] -= values_[size_t(a)] * y0 + values_[size_t(q)] * y1;
      ++t;
      continue;
    }
    const double yj = y[j] - bins_sum(t);
    y[j] = yj;
    for (int q = q0; q < col_ptr_[size_t(j) + 1]; ++q) y[rows_[size_t(q)]] -= values_[size_t(q)] * yj;
  }
  // D z = y
  for (int k = 0; k < n_; ++k) y[k] /= diagonal_(k);
  // L^T w = z, top part first
  backward_sequence(top_);
  util::ParallelErrors backward_errors;
#pragma omp parallel for schedule(dynamic, 1) if (threaded_)
  for (int bin = 0; bin < kBins; ++bin) backward_errors.run([&] { backward_sequence(bins_[size_t(bin)]); });
  backward_errors.rethrow();
  // x = P^T w
  for (int k = 0; k < n_; ++k) x[perm_[size_t(k)]] = y[k];
}

}  // namespace rfcorr::spectral
