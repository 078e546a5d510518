#pragma once
// The forest's soft correspondence from a test shape to a label set (paper Eqs. 1-2): what forest::predict
// returns, the prediction artifact holds (match/prediction_file.hpp) and the regularisation reads. One type for
// all three, so that nothing converts between copies of the same fields.
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace rfcorr::match {

using PredictionMatrix = Eigen::SparseMatrix<float, Eigen::RowMajor, int>;  ///< |L| x |M|, columns sum to 1

struct Prediction {
  PredictionMatrix X;          ///< |L| x |M|, left-stochastic (every column sums to 1)
  Eigen::VectorXi label;       ///< the most likely label of each vertex (ties: the smallest label)
  Eigen::VectorXf probability; ///< its probability
  int num_labels() const { return int(X.rows()); }
  int num_vertices() const { return int(X.cols()); }
};

}  // namespace rfcorr::match
