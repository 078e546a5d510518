#pragma once
// Solves with a sparse LDL^T factorisation on all threads. A triangular solve is sequential column after
// column, but columns in disjoint subtrees of the elimination tree never touch each other's entries: the tree
// is cut into a few subtrees of balanced work ("bins") and a top part (their common ancestors). Forward, each
// bin pushes its updates into its own rows and into a private accumulator for the top rows, then the top
// part is solved; backward, the top part first, then the bins. The bins are fixed by the factor alone and
// their contributions are summed in a fixed order, so the result does not depend on the number of threads.
// Shift-invert Lanczos spends a third of its time in these solves (bench/spectrum/README.md).
#include <Eigen/Core>
#include <vector>

namespace rfcorr::spectral {

/// A factorisation P K P^T = L D L^T ready for repeated threaded solves of K x = b.
class SubtreeLdlSolver {
 public:
  /// @param[in] n        dimension
  /// @param[in] col_ptr  n + 1 column starts of the strictly lower part of L (compressed columns)
  /// @param[in] rows     row index of each entry, ascending within each column
  /// @param[in] values   value of each entry
  /// @param[in] diagonal n entries of D
  /// @param[in] perm     n: row k of P K P^T is row perm[k] of K
  SubtreeLdlSolver(int n, std::vector<int> col_ptr, std::vector<int> rows, std::vector<double> values,
                   Eigen::VectorXd diagonal, std::vector<int> perm);

  /// x = K^{-1} b. Not re-entrant: one solve at a time per object (it keeps its workspace).
  void solve(const double* b, double* x) const;

  int size() const { return n_; }
  long long nonzeros() const { return (long long)(values_.size()) + n_; }
  /// Columns in the sequential top part, for reports.
  int top_size() const { return int(top_.size()); }

 private:
  void forward_bin(int bin) const;
  void backward_bin(int bin) const;

  int n_;
  std::vector<int> col_ptr_, rows_;
  std::vector<double> values_;
  Eigen::VectorXd diagonal_;
  std::vector<int> perm_;
  // Entries col_ptr_[j] .. split_[j] of column j lie in j's own bin, split_[j] .. col_ptr_[j+1] in the top
  // part; for the latter, top_slot_[entry] is the row's position in top_.
  std::vector<int> split_, top_slot_;
  std::vector<std::vector<int>> bins_;  // columns of each bin, ascending
  std::vector<int> top_;                // columns of the top part, ascending
  bool threaded_ = false;
  mutable Eigen::VectorXd work_;
  mutable Eigen::MatrixXd accumulators_;  // top_.size() x bins
};

}  // namespace rfcorr::spectral
