#pragma once
// Exact Euclidean nearest neighbours between the rows of two point sets in a spectral embedding: the kernel
// of every functional-map-to-point-map conversion. Three backends, all exact:
//  * a kd-tree (nanoflann), fast in low dimensions (ZoomOut starts at 20);
//  * blocked brute force on GEMM tiles;
//  * a kd-tree over the first kPrefixDimension coordinates, whose distances are lower bounds of the full
//    ones: the nearest full distance among the prefix's nearest few bounds the search, and a radius query in
//    the prefix returns every point that can still be closer. A kd-tree on all 100 coordinates degenerates
//    (measured 8x slower than brute force on TOSCA cat0), while spectral embeddings are intrinsically
//    two-dimensional, so the bounded candidates stay few.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "config/options.hpp"

namespace rfcorr::fmap {

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// kSurface needs the target mesh's faces (surface_nearest.hpp) and is resolved by the callers that have them.
enum class NearestMethod { kAuto, kKdTree, kBruteForce, kPrefixKdTree, kApproximate, kSurface };

/// "auto", "kdtree", "brute", "prefix", "approx", "surface" (fmap.nearest, refine.nearest).
const config::EnumNames<NearestMethod>& nearest_method_names();

/// Index over fixed target points that answers nearest-neighbour queries, built once, queried many times.
class NearestNeighbors {
 public:
  /// @param[in] targets  n x d target points (rows)
  /// @param[in] method   backend; kAuto picks the kd-tree up to `kKdTreeMaxDimension` dimensions and the prefix
  ///                     kd-tree above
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
  static constexpr int kPrefixDimension = 12;
  static constexpr int kApproximateCandidates = 64;

 private:
  struct KdTree;
  std::vector<int> query_brute_force(const RowMatrixXf& queries) const;
  std::vector<int> query_prefix(const RowMatrixXf& queries) const;
  void knn_brute_force(const RowMatrixXf& queries, int k, Eigen::MatrixXi& indices, Eigen::MatrixXf& distances) const;
  RowMatrixXf targets_;
  RowMatrixXf prefix_;  // first kPrefixDimension columns of the targets (prefix kd-tree)
  Eigen::VectorXf target_norms_;
  NearestMethod method_;
  std::unique_ptr<KdTree> tree_;
};

/// One-shot convenience: nearest target row for every query row.
std::vector<int> nearest_rows(const RowMatrixXf& queries, const RowMatrixXf& targets,
                              NearestMethod method = NearestMethod::kAuto);

}  // namespace rfcorr::fmap
