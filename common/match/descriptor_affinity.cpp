#include "match/descriptor_affinity.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "io/output.hpp"
#include "util/error.hpp"

namespace rfcorr::match {

namespace {
// Projects both descriptor sets on the leading principal axes of R's (centred at R's mean).
void principal_components(const fmap::RowMatrixXf& M, const fmap::RowMatrixXf& R, int dimensions,
                          fmap::RowMatrixXf& M_out, fmap::RowMatrixXf& R_out, double* explained) {
  Eigen::RowVectorXd mean = R.cast<double>().colwise().mean();
  Eigen::MatrixXd centred = R.cast<double>().rowwise() - mean;
  Eigen::MatrixXd cov = centred.transpose() * centred / double(std::max<Eigen::Index>(1, R.rows() - 1));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);  // ascending eigenvalues
  const int d = int(cov.rows()), keep = std::min(dimensions, d);
  Eigen::MatrixXd axes = es.eigenvectors().rightCols(keep);
  if (explained) {
    double total = es.eigenvalues().sum();
    *explained = total > 0 ? es.eigenvalues().tail(keep).sum() / total : 1.0;
  }
  R_out = (centred * axes).cast<float>();
  M_out = ((M.cast<double>().rowwise() - mean) * axes).cast<float>();
}
}  // namespace

PredictionMatrix descriptor_affinity(const fmap::RowMatrixXf& descriptors_M_in, const fmap::RowMatrixXf& descriptors_R_in,
                                     int neighbours, int dimensions, double* explained) {
  fmap::RowMatrixXf descriptors_M = descriptors_M_in, descriptors_R = descriptors_R_in;
  if (explained) *explained = 1.0;
  if (dimensions > 0 && dimensions < descriptors_R_in.cols() && descriptors_M_in.cols() == descriptors_R_in.cols())
    principal_components(descriptors_M_in, descriptors_R_in, dimensions, descriptors_M, descriptors_R, explained);
  if (descriptors_M.cols() != descriptors_R.cols())
    throw InputError("descriptor affinity: the descriptors have " + std::to_string(descriptors_M.cols()) + " and " +
                     std::to_string(descriptors_R.cols()) + " dimensions");
  if (neighbours < 1) throw UsageError("descriptor affinity: neighbours must be >= 1");
  {
    // Per entry: the neighbour's index and distance (8 B), its triplet (12 B), the matrix and the transposed
    // copy setFromTriplets sorts through (8 B each).
    const double k = double(std::min<Eigen::Index>(neighbours, descriptors_R.rows()));
    io::check_output_size(36.0 * double(descriptors_M.rows()) * k,
                          "the affinity (" + std::to_string(descriptors_M.rows()) + " vertices x " +
                              std::to_string((long long)k) + " neighbours)",
                          "affinity.neighbours");
  }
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
