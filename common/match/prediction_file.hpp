#pragma once
// The prediction artifact (kind "prediction"): a soft correspondence from a test shape to a label set,
// written by rfcorr-predict (the forest) and rfcorr-affinity (the WKS baseline), read by the regularisation.
// Layout (docs/artifacts.md): /X CSR [labels, vertices] float32 (columns sum to 1), /label int32 [vertices]
// (most likely label), /probability float32 [vertices].
#include <Eigen/Core>
#include <string>

#include "io/hdf5.hpp"
#include "match/prediction.hpp"

namespace rfcorr::match {

/// The CSR layout of common/io as an Eigen row-major sparse matrix, and back.
PredictionMatrix from_csr(const io::CsrMatrix& m);
io::CsrMatrix to_csr(const PredictionMatrix& X);

/// Most likely label (ties: the smallest) and its probability, per column.
void most_likely_labels(const PredictionMatrix& X, Eigen::VectorXi& label, Eigen::VectorXf& probability);

/// Writes /X, /label, /probability into `root`.
void write_prediction(const io::Group& root, const PredictionMatrix& X);

/// Reads a prediction artifact and checks it (finite, non-negative, label in range).
Prediction read_prediction(const std::string& path);

}  // namespace rfcorr::match
