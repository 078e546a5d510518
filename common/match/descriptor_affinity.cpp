#include "match/descriptor_affinity.hpp"

#include <cmath>

#include "util/error.hpp"

namespace rfcorr::match {

PredictionMatrix descriptor_affinity(const fmap::RowMatrixXf& descriptors_M, const fmap::RowMatrixXf& descriptors_R,
                                     int neighbours) {
  if (descriptors_M.cols() != descriptors_R.cols())
    throw InputError("descriptor affinity: the descriptors have " + std::to_string(descriptors_M.cols()) + " and " +
                     std::to_string(descriptors_R.cols()) + " dimensions");
  if (neighbours < 1) throw UsageError("descriptor affinity: neighbours must be >= 1");
  Eigen::MatrixXi idx;
  Eigen::MatrixXf dist2;
  fmap::NearestNeighbors(descriptors_R).query_knn(descriptors_M, neighbours, idx, dist2);
  const double floor = 1e-24 * std::max(1.0, double(descriptors_R.squaredNorm() / std::max<Eigen::Index>(1, descriptors_R.rows())));
  std::vector<Eigen::Triplet<float>> entries;
  entries.reserve(size_t(idx.size()));
  for (Eigen::Index m = 0; m < idx.rows(); ++m) {
    const double s2 = std::max(double(dist2(m, 0)), floor);
    Eigen::VectorXd w(idx.cols());
    for (Eigen::Index j = 0; j < idx.cols(); ++j) w[j] = std::exp(-(double(dist2(m, j)) - double(dist2(m, 0))) / (2 * s2));
    w /= w.sum();
    for (Eigen::Index j = 0; j < idx.cols(); ++j) entries.emplace_back(idx(m, j), int(m), float(w[j]));
  }
  PredictionMatrix X(descriptors_R.rows(), descriptors_M.rows());
  X.setFromTriplets(entries.begin(), entries.end());
  return X;
}

}  // namespace rfcorr::match
