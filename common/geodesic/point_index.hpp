#pragma once
// Nearest-neighbour and radius queries over a fixed set of points in R^d (nanoflann kd-tree). Used for the
// Euclidean balls of bounded exact geodesics and for the symmetry map's nearest-vertex matching.
#include <Eigen/Core>
#include <memory>
#include <utility>
#include <vector>

namespace rfcorr::geodesic {

class PointIndex {
 public:
  using Points = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  /// Indexes the rows of `points` (copied).
  explicit PointIndex(Points points);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  int size() const { return int(points_.rows()); }
  int dimension() const { return int(points_.cols()); }
  const Points& points() const { return points_; }

  /// The nearest point (smallest index among equally near ones is not guaranteed) and its squared distance.
  /// Safe to call from several threads.
  std::pair<int, double> nearest(const double* query) const;

  /// Indices of the points within Euclidean distance `radius` of `query`, in increasing index order.
  std::vector<int> within(const double* query, double radius) const;

 private:
  struct Tree;
  Points points_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace rfcorr::geodesic
