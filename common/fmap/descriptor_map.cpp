#include "fmap/descriptor_map.hpp"

#include <Eigen/Cholesky>

#include <cmath>

#include "fmap/orientation.hpp"
#include "util/error.hpp"

namespace rfcorr::fmap {

void DescriptorMapOptions::declare(config::OptionSet& s, const std::string& prefix) {
  s.add(prefix + "eigenpairs", &num_eigenpairs, "size k of the descriptor functional map").at_least(2);
  s.add(prefix + "descriptors", &num_descriptors, "WKS energies used as descriptors, spread evenly over the grid")
      .at_least(1);
  s.add(prefix + "descriptor_weight", &descriptor_weight, "weight of descriptor preservation ||C a - b||^2")
      .above(0);
  s.add(prefix + "laplacian_weight", &laplacian_weight, "weight of the commutativity with the Laplacians")
      .at_least(0);
  s.add(prefix + "commutativity_weight", &commutativity_weight,
        "weight of the commutativity with the descriptors' multiplication operators")
      .at_least(0);
  s.add(prefix + "orientation_weight", &orientation_weight,
        "weight of the commutativity with the descriptors' orientation operators (keeps left and right; 0 = off)")
      .at_least(0);
}

void UnsupervisedOptions::declare(config::OptionSet& s) {
  map.declare(s, "");
  confidence.declare(s);
  s.add("zoomout_k_start", &zoomout_k_start,
        "refine.k_start of the pipelines' ZoomOut of this map (capped at refine.k_end): the descriptor map's size "
        "keeps what the descriptors determined")
      .at_least(1);
  s.add("zoomout_keep_input_within", &zoomout_keep_input_within,
        "refine.keep_input_within of the pipelines' ZoomOut of this map (0 = plain ZoomOut, which mends a start "
        "map that is right only in places)")
      .at_least(0);
}

Eigen::MatrixXd wks_descriptors(const wks::WksTable& table, int count) {
  if (table.num_energies() < 1 || table.num_k() < 1) throw InputError("descriptor map: the WKS table has no features");
  const int n_e = table.num_energies();
  count = std::min(count, n_e);
  Eigen::MatrixXd D(table.num_vertices(), count);
  for (int i = 0; i < count; ++i) {
    const int ie = count == 1 ? n_e - 1 : int((long(i) * (n_e - 1)) / (count - 1));
    D.col(i) = table.values.row(table.feature_index(table.num_k() - 1, ie)).transpose().cast<double>();
  }
  return D;
}

namespace {

// The per-shape pieces: projected descriptors (k x d) and, per descriptor, its multiplication and orientation
// operators in the reduced basis (k x k).
struct Projected {
  Eigen::MatrixXd coefficients;
  std::vector<Eigen::MatrixXd> multiplication, orientation;
};

Projected project(const DescriptorShape& s, int k, bool with_commutativity, bool with_orientation) {
  const Eigen::MatrixXd phi = s.phi->leftCols(k);
  const Eigen::VectorXd& A = *s.mass;
  Projected p;
  const Eigen::Index d = s.descriptors.cols();
  Eigen::MatrixXd f = s.descriptors;
  for (Eigen::Index i = 0; i < d; ++i) {  // unit A-norm, so that every energy weighs alike
    const double norm = std::sqrt((A.array() * f.col(i).array().square()).sum());
    if (norm > 0) f.col(i) /= norm;
  }
  p.coefficients = phi.transpose() * (A.asDiagonal() * f);
  for (Eigen::Index i = 0; i < d; ++i) {
    if (with_commutativity)
      p.multiplication.push_back(phi.transpose() * ((A.array() * f.col(i).array()).matrix().asDiagonal() * phi));
    if (with_orientation)
      p.orientation.push_back(reduced_orientation_operator(*s.mesh, A, *s.phi, k, f.col(i), true));
  }
  return p;
}

// H += sum_i K_i^T K_i for K_i c = vec(C P_i - Q_i C) (column-major vec, C k x k):
// K^T K = P P^T (x) I - P (x) Q - P^T (x) Q^T + I (x) Q^T Q, with (X (x) Y)[i + k j, i' + k j'] = X(j,j') Y(i,i').
void add_commutativity(Eigen::MatrixXd& H, const std::vector<Eigen::MatrixXd>& P, const std::vector<Eigen::MatrixXd>& Q,
                       double weight, int k) {
  if (weight <= 0 || P.empty()) return;
  Eigen::MatrixXd PPt = Eigen::MatrixXd::Zero(k, k), QtQ = Eigen::MatrixXd::Zero(k, k);
  Eigen::MatrixXd cross = Eigen::MatrixXd::Zero(k * k, k * k);
  for (size_t t = 0; t < P.size(); ++t) {
    PPt += P[t] * P[t].transpose();
    QtQ += Q[t].transpose() * Q[t];
    for (int j = 0; j < k; ++j)
      for (int jj = 0; jj < k; ++jj) cross.block(k * j, k * jj, k, k) += P[t](j, jj) * Q[t];
  }
  for (int j = 0; j < k; ++j)
    for (int jj = 0; jj < k; ++jj) {
      auto block = H.block(k * j, k * jj, k, k);
      if (j == jj) block += weight * QtQ;
      block.diagonal().array() += weight * PPt(j, jj);
    }
  H -= weight * (cross + cross.transpose());
}

}  // namespace

Eigen::MatrixXd descriptor_fmap(const DescriptorShape& M, const DescriptorShape& R, const DescriptorMapOptions& o) {
  if (M.descriptors.cols() != R.descriptors.cols())
    throw InputError("descriptor map: the shapes have " + std::to_string(M.descriptors.cols()) + " and " +
                     std::to_string(R.descriptors.cols()) + " descriptors");
  const int available = int(std::min({M.phi->cols(), R.phi->cols(), M.eigenvalues->size(), R.eigenvalues->size()}));
  const int k = std::min(o.num_eigenpairs, available);
  if (k < 2) throw InputError("descriptor map: the spectra have fewer than 2 eigenpairs");
  const bool comm = o.commutativity_weight > 0, orient = o.orientation_weight > 0;
  const Projected pm = project(M, k, comm, orient), pr = project(R, k, comm, orient);
  const Eigen::MatrixXd& A = pm.coefficients;  // k x d
  const Eigen::MatrixXd& B = pr.coefficients;

  const int n = k * k;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  const Eigen::MatrixXd AAt = o.descriptor_weight * (A * A.transpose());
  for (int j = 0; j < k; ++j)
    for (int jj = 0; jj < k; ++jj) H.block(k * j, k * jj, k, k).diagonal().array() += AAt(j, jj);
  const Eigen::MatrixXd BAt = o.descriptor_weight * (B * A.transpose());  // k_R x k_M
  const Eigen::VectorXd g = Eigen::Map<const Eigen::VectorXd>(BAt.data(), n);

  if (o.laplacian_weight > 0) {
    Eigen::MatrixXd diff(k, k);  // (lambda^R_i - lambda^M_j)^2, normalised as pyFM does
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) diff(i, j) = std::pow((*R.eigenvalues)[i] - (*M.eigenvalues)[j], 2);
    const double norm = diff.norm();
    if (norm > 0) diff /= norm;
    for (int j = 0; j < k; ++j)
      for (int i = 0; i < k; ++i) H(i + k * j, i + k * j) += o.laplacian_weight * diff(i, j);
  }
  add_commutativity(H, pm.multiplication, pr.multiplication, o.commutativity_weight, k);
  add_commutativity(H, pm.orientation, pr.orientation, o.orientation_weight, k);

  Eigen::LLT<Eigen::MatrixXd> llt(H);
  if (llt.info() != Eigen::Success) throw NumericalError("descriptor map: the normal equations are not positive definite");
  const Eigen::VectorXd c = llt.solve(g);
  if (!c.allFinite()) throw NumericalError("descriptor map: non-finite solution");
  return Eigen::Map<const Eigen::MatrixXd>(c.data(), k, k);
}

}  // namespace rfcorr::fmap
