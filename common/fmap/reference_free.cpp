#include "fmap/reference_free.hpp"

#include <algorithm>
#include <numeric>

#include "util/error.hpp"
#include "util/parallel.hpp"

namespace rfcorr::fmap {

Eigen::MatrixXd reference_free_fmap(const SparseRowMatrix& X_M, const SparseRowMatrix& X_N, const Basis& phi_M,
                                    const Eigen::VectorXd& mass_M, const Basis& phi_N,
                                    const Eigen::VectorXd& mass_N) {
  if (X_M.rows() != X_N.rows()) throw InputError("reference-free map: the predictions have different label sets (" + std::to_string(X_M.rows()) + " and " + std::to_string(X_N.rows()) + " labels)");
  if (X_M.cols() != phi_M.rows() || mass_M.size() != phi_M.rows() || X_N.cols() != phi_N.rows() ||
      mass_N.size() != phi_N.rows())
    throw Error(ExitCode::kInternal, "reference_free_fmap: sizes do not fit");
  // Bayes with a uniform prior over N's surface: P(n | label) = P(label | n) A_N(n) / sum_n' P(label | n') A_N(n').
  SparseRowMatrix Pn = X_N * mass_N.asDiagonal();
  for (Eigen::Index l = 0; l < Pn.outerSize(); ++l) {
    double sum = 0;
    for (SparseRowMatrix::InnerIterator it(Pn, l); it; ++it) sum += it.value();
    if (sum > 0)
      for (SparseRowMatrix::InnerIterator it(Pn, l); it; ++it) it.valueRef() /= sum;
  }
  Eigen::MatrixXd left = Pn * phi_N;                          // |L| x k_N
  Eigen::MatrixXd right = X_M * (mass_M.asDiagonal() * phi_M);  // |L| x k_M
  return left.transpose() * right;
}

Eigen::MatrixXi reference_free_candidates(const Eigen::MatrixXd& C_MN, const Basis& phi_M, const Basis& phi_N,
                                          const std::vector<int>& samples, int count, Eigen::MatrixXd* scores) {
  const Eigen::Index kN = C_MN.rows(), kM = C_MN.cols();
  count = std::min<int>(count, int(phi_N.rows()));
  Eigen::MatrixXi result(Eigen::Index(samples.size()), count);
  if (scores) scores->resize(Eigen::Index(samples.size()), count);
  util::ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 1)
  for (Eigen::Index s = 0; s < Eigen::Index(samples.size()); ++s)
    errors.run([&] {
      const int m = samples[size_t(s)];
      Eigen::VectorXd column = phi_N.leftCols(kN) * (C_MN * phi_M.row(m).head(kM).transpose());
      std::vector<int> order(static_cast<size_t>(column.size()));
      std::iota(order.begin(), order.end(), 0);
      std::partial_sort(order.begin(), order.begin() + count, order.end(), [&](int a, int b) {
        return column[a] != column[b] ? column[a] > column[b] : a < b;
      });
      for (int j = 0; j < count; ++j) {
        result(s, j) = order[size_t(j)];
        if (scores) (*scores)(s, j) = column[order[size_t(j)]];
      }
    });
  errors.rethrow();
  return result;
}

}  // namespace rfcorr::fmap
