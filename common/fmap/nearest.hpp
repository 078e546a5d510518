#pragma once
// Exact Euclidean nearest neighbours between the rows of two point sets in a spectral embedding: the kernel
// of every functional-map-to-point-map conversion. Two backends: a kd-tree (nanoflann), fast in the low
// dimensions ZoomOut starts from, and blocked brute force on BLAS-3 style products, which wins once the
// dimension grows (a kd-tree degenerates towards brute force in ~100 dimensions).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace rfcorr::fmap {

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

enum class NearestMethod { kAuto, kKdTree, kBruteForce };

/// Parses "auto", "kdtree" or "brute" (UsageError otherwise).
NearestMethod parse_nearest_method(const std::string& name);

/// Index over fixed target points that answers nearest-neighbour queries, built once, queried many times.
class NearestNeighbors {
 public:
  /// @param[in] targets  n x d target points (rows)
  /// @param[in] method   backend; kAuto picks the kd-tree up to `kKdTreeMaxDimension` dimensions
  explicit NearestNeighbors(RowMatrixXf targets, NearestMethod method = NearestMethod::kAuto);
  ~NearestNeighbors();
  NearestNeighbors(NearestNeighbors&&) noexcept;
  NearestNeighbors& operator=(NearestNeighbors&&) noexcept;

  /// For each query row, the index of its nearest target row (ties: the smaller index). Parallel over queries;
  /// the result does not depend on the number of threads.
  /// @param[in] queries  m x d
  /// @return m indices into the targets
  std::vector<int> query(const RowMatrixXf& queries) const;

  /// The k nearest target rows of each query row, nearest first (ties: the smaller index).
  /// @param[out] indices    m x k target indices
  /// @param[out] distances  m x k squared Euclidean distances
  void query_knn(const RowMatrixXf& queries, int k, Eigen::MatrixXi& indices, Eigen::MatrixXf& distances) const;

  int dimension() const { return int(targets_.cols()); }
  NearestMethod method() const { return method_; }

  static constexpr int kKdTreeMaxDimension = 24;

 private:
  struct KdTree;
  std::vector<int> query_brute_force(const RowMatrixXf& queries) const;
  void knn_brute_force(const RowMatrixXf& queries, int k, Eigen::MatrixXi& indices, Eigen::MatrixXf& distances) const;
  RowMatrixXf targets_;
  Eigen::VectorXf target_norms_;
  NearestMethod method_;
  std::unique_ptr<KdTree> tree_;
};

/// One-shot convenience: nearest target row for every query row.
std::vector<int> nearest_rows(const RowMatrixXf& queries, const RowMatrixXf& targets,
                              NearestMethod method = NearestMethod::kAuto);

}  // namespace rfcorr::fmap
