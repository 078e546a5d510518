#include "match/prediction_file.hpp"

#include <cmath>

#include "io/artifact.hpp"
#include "util/error.hpp"

namespace rfcorr::match {

PredictionMatrix from_csr(const io::CsrMatrix& m) {
  if (m.rows > INT32_MAX || m.cols > INT32_MAX || m.nnz() > INT32_MAX)
    throw InputError("prediction matrix too large for 32-bit indices");
  PredictionMatrix X(Eigen::Index(m.rows), Eigen::Index(m.cols));
  std::vector<Eigen::Triplet<float>> t;
  t.reserve(size_t(m.nnz()));
  for (int64_t r = 0; r < m.rows; ++r)
    for (int64_t i = m.indptr[size_t(r)]; i < m.indptr[size_t(r + 1)]; ++i) t.emplace_back(int(r), m.indices[size_t(i)], m.data[size_t(i)]);
  X.setFromTriplets(t.begin(), t.end());
  return X;
}

io::CsrMatrix to_csr(const PredictionMatrix& Xin) {
  PredictionMatrix X = Xin;
  X.makeCompressed();
  io::CsrMatrix m;
  m.rows = X.rows();
  m.cols = X.cols();
  m.indptr.assign(X.outerIndexPtr(), X.outerIndexPtr() + X.rows() + 1);
  m.indices.assign(X.innerIndexPtr(), X.innerIndexPtr() + X.nonZeros());
  m.data.assign(X.valuePtr(), X.valuePtr() + X.nonZeros());
  return m;
}

void most_likely_labels(const PredictionMatrix& X, Eigen::VectorXi& label, Eigen::VectorXf& probability) {
  label = Eigen::VectorXi::Constant(X.cols(), -1);
  probability = Eigen::VectorXf::Zero(X.cols());
  for (Eigen::Index l = 0; l < X.outerSize(); ++l)  // rows in ascending label order: the first maximum wins
    for (PredictionMatrix::InnerIterator it(X, l); it; ++it)
      if (it.value() > probability[it.col()]) {
        probability[it.col()] = it.value();
        label[it.col()] = int(l);
      }
}

void write_prediction(const io::Group& root, const PredictionMatrix& X) {
  Eigen::VectorXi label;
  Eigen::VectorXf probability;
  most_likely_labels(X, label, probability);
  io::write_csr(root, "X", to_csr(X));
  io::write_vector(root, "label", label);
  io::write_vector(root, "probability", probability);
}

Prediction read_prediction(const std::string& path) {
  io::ArtifactReader r(path, "prediction");
  Prediction p;
  io::CsrMatrix m = io::read_csr(r.root(), "X");
  for (size_t i = 0; i < m.data.size(); ++i)
    if (!std::isfinite(m.data[i]) || m.data[i] < 0)
      throw InputError(path, "/X entry " + std::to_string(i), "probability " + std::to_string(m.data[i]) + " is not a finite non-negative number");
  p.X = from_csr(m);
  p.label = io::read_vector<int32_t>(r.root(), "label", m.cols);
  p.probability = io::read_vector<float>(r.root(), "probability", m.cols);
  for (Eigen::Index v = 0; v < p.label.size(); ++v)
    if (p.label[v] < -1 || p.label[v] >= m.rows)
      throw InputError(path, "/label entry " + std::to_string(v), "label " + std::to_string(p.label[v]) + " is out of range");
  return p;
}

}  // namespace rfcorr::match
