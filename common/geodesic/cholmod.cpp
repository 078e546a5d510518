#include "geodesic/cholmod.hpp"

#include <cholmod.h>

#include <cstring>
#include <string>

#include "util/error.hpp"

namespace rfcorr::geodesic {

struct CholmodFactor::State {
  cholmod_common common;
  cholmod_factor* factor = nullptr;
};

CholmodFactor::CholmodFactor(const Eigen::SparseMatrix<double>& matrix, const char* what)
    : state_(std::make_unique<State>()), rows_(int(matrix.rows())) {
  cholmod_common* c = &state_->common;
  cholmod_start(c);
  c->print = 0;
  c->supernodal = CHOLMOD_AUTO;
  c->final_ll = 1;

  // CHOLMOD reads the lower triangle of a symmetric matrix (stype = -1) in compressed columns.
  Eigen::SparseMatrix<double> lower = matrix.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  cholmod_sparse a;
  std::memset(&a, 0, sizeof(a));
  a.nrow = a.ncol = size_t(matrix.rows());
  a.nzmax = size_t(lower.nonZeros());
  a.p = lower.outerIndexPtr();
  a.i = lower.innerIndexPtr();
  a.x = lower.valuePtr();
  a.stype = -1;
  a.itype = CHOLMOD_INT;
  a.xtype = CHOLMOD_REAL;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;

  state_->factor = cholmod_analyze(&a, c);
  if (!state_->factor || c->status < CHOLMOD_OK) {
    cholmod_finish(c);
    throw NumericalError(std::string(what) + ": CHOLMOD could not analyse the matrix (status " +
                         std::to_string(c->status) + ")");
  }
  cholmod_factorize(&a, state_->factor, c);
  if (c->status != CHOLMOD_OK || state_->factor->minor < state_->factor->n) {
    std::string problem = c->status == CHOLMOD_NOT_POSDEF
                              ? "is not positive definite (column " + std::to_string(state_->factor->minor) + ")"
                              : "could not be factorised (CHOLMOD status " + std::to_string(c->status) + ")";
    cholmod_free_factor(&state_->factor, c);
    cholmod_finish(c);
    throw NumericalError(std::string(what) + ": the matrix " + problem);
  }
  if (state_->factor->is_super) {
    factor_nnz_ = 0;
    const int* super = static_cast<const int*>(state_->factor->super);
    const int* pi = static_cast<const int*>(state_->factor->pi);
    for (size_t s = 0; s < state_->factor->nsuper; ++s)
      factor_nnz_ += long(super[s + 1] - super[s]) * long(pi[s + 1] - pi[s]);
  } else {
    const int* colcount = static_cast<const int*>(state_->factor->ColCount);
    for (size_t j = 0; j < state_->factor->n; ++j) factor_nnz_ += colcount[j];
  }
}

CholmodFactor::~CholmodFactor() {
  if (state_) {
    if (state_->factor) cholmod_free_factor(&state_->factor, &state_->common);
    cholmod_finish(&state_->common);
  }
}

void CholmodFactor::solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const {
  // A private workspace per call: the factor is only read, so concurrent calls do not interfere.
  cholmod_common c;
  cholmod_start(&c);
  c.print = 0;
  cholmod_dense b;
  std::memset(&b, 0, sizeof(b));
  b.nrow = size_t(rhs.rows());
  b.ncol = size_t(rhs.cols());
  b.nzmax = b.nrow * b.ncol;
  b.d = b.nrow;
  b.x = const_cast<double*>(rhs.data());
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  cholmod_dense *x = nullptr, *y = nullptr, *e = nullptr;
  int ok = cholmod_solve2(CHOLMOD_A, state_->factor, &b, nullptr, &x, nullptr, &y, &e, &c);
  if (!ok || !x) {
    cholmod_finish(&c);
    throw NumericalError("CHOLMOD solve failed (status " + std::to_string(c.status) + ")");
  }
  solution.resize(rhs.rows(), rhs.cols());
  std::memcpy(solution.data(), x->x, sizeof(double) * size_t(rhs.size()));
  cholmod_free_dense(&x, &c);
  cholmod_free_dense(&y, &c);
  cholmod_free_dense(&e, &c);
  cholmod_finish(&c);
}

}  // namespace rfcorr::geodesic
