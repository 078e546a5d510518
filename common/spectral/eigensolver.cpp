#include "spectral/eigensolver.hpp"

// Spectra's templates first, then the specialisations for the diagonal mass, then the solver that uses them.
#include <Spectra/SymGEigsShiftSolver.h>

#include "spectral/spectra_lanczos.hpp"
#include "spectral/subtree_solve.hpp"

#include <Eigen/SparseCholesky>
#include <cholmod.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "util/error.hpp"
#include "util/log.hpp"
#include "util/parallel.hpp"

namespace rfcorr::spectral {

const config::EnumNames<Factorization>& factorization_names() {
  static const config::EnumNames<Factorization> names = {{"cholmod-simplicial", Factorization::kCholmodSimplicial},
                                                         {"cholmod-supernodal", Factorization::kCholmodSupernodal},
                                                         {"eigen-ldlt", Factorization::kEigenLdlt}};
  return names;
}

const std::string& to_string(Factorization f) { return config::enum_name(factorization_names(), f); }

nlohmann::json EigenSolverStats::to_json() const {
  return {{"factorize_seconds", factorize_seconds},
          {"solve_seconds", solve_seconds},
          {"orthogonalize_seconds", orthogonalize_seconds},
          {"compress_seconds", compress_seconds},
          {"eigenvector_seconds", eigenvector_seconds},
          {"lanczos_seconds", lanczos_seconds},
          {"solves", solves},
          {"orthogonalization_passes", orthogonalization_passes},
          {"restarts", restarts},
          {"factor_nonzeros", factor_nonzeros},
          {"ncv", ncv},
          {"max_residual", max_residual}};
}

// ---- blocked, threaded basis products (declared in spectra_lanczos.hpp) -----------------------------------

namespace detail {
namespace {
// Rows per block: a multiple of the SIMD width, small enough for the blocks to balance over the threads.
// Fixed, so that the results do not depend on the number of threads.
constexpr Eigen::Index kRowBlock = 1024;
Eigen::Index num_blocks(Eigen::Index n) { return (n + kRowBlock - 1) / kRowBlock; }
// Below this many basis entries a product takes microseconds and waking the threads costs more than it saves
// (much more on a loaded machine, where a thread may wait a whole time slice at the barrier).
bool worth_threads(const Eigen::Ref<const Eigen::MatrixXd>& V) { return V.rows() * V.cols() >= (Eigen::Index(1) << 20); }
}  // namespace

void transpose_times(const Eigen::Ref<const Eigen::MatrixXd>& V, const Eigen::VectorXd& z,
                     Eigen::Ref<Eigen::VectorXd> out) {
  const Eigen::Index n = V.rows(), nb = num_blocks(n);
  Eigen::MatrixXd partial(V.cols(), nb);
  util::ParallelErrors errors;
#pragma omp parallel for schedule(static) if (worth_threads(V))
  for (Eigen::Index b = 0; b < nb; ++b)
    errors.run([&] {
      const Eigen::Index lo = b * kRowBlock, len = std::min(kRowBlock, n - lo);
      partial.col(b).noalias() = V.middleRows(lo, len).transpose() * z.segment(lo, len);
    });
  errors.rethrow();
  out = partial.col(0);
  for (Eigen::Index b = 1; b < nb; ++b) out += partial.col(b);
}

void subtract_times(const Eigen::Ref<const Eigen::MatrixXd>& V, const Eigen::Ref<const Eigen::VectorXd>& h,
                    Eigen::Ref<Eigen::VectorXd> f) {
  const Eigen::Index n = V.rows(), nb = num_blocks(n);
  util::ParallelErrors errors;
#pragma omp parallel for schedule(static) if (worth_threads(V))
  for (Eigen::Index b = 0; b < nb; ++b)
    errors.run([&] {
      const Eigen::Index lo = b * kRowBlock, len = std::min(kRowBlock, n - lo);
      f.segment(lo, len).noalias() -= V.middleRows(lo, len) * h;
    });
  errors.rethrow();
}

void times_in_place(Eigen::MatrixXd& V, const Eigen::MatrixXd& Q, Eigen::Index cols) {
  const Eigen::Index n = V.rows(), m = Q.rows(), nb = num_blocks(n);
  // After the implicit shifts, column j < cols - 1 of Q is zero below row m - (cols - 1) + j (Spectra's
  // compress_V relies on the same structure): multiply chunks of columns by the rows they use only.
  constexpr Eigen::Index kChunk = 16;
  util::ParallelErrors errors;
#pragma omp parallel for schedule(static) if (worth_threads(V))
  for (Eigen::Index b = 0; b < nb; ++b)
    errors.run([&] {
      const Eigen::Index lo = b * kRowBlock, len = std::min(kRowBlock, n - lo);
      Eigen::MatrixXd block(len, cols);
      for (Eigen::Index c0 = 0; c0 < cols; c0 += kChunk) {
        const Eigen::Index c1 = std::min(cols, c0 + kChunk);
        const Eigen::Index rows = c1 == cols ? m : std::min(m, m - (cols - 1) + c1);
        block.middleCols(c0, c1 - c0).noalias() = V.block(lo, 0, len, rows) * Q.block(0, c0, rows, c1 - c0);
      }
      V.block(lo, 0, len, cols) = block;
    });
  errors.rethrow();
}
Eigen::MatrixXd times(const Eigen::MatrixXd& V, const Eigen::MatrixXd& Y) {
  const Eigen::Index n = V.rows(), nb = num_blocks(n);
  Eigen::MatrixXd result(n, Y.cols());
  util::ParallelErrors errors;
#pragma omp parallel for schedule(static) if (worth_threads(V))
  for (Eigen::Index b = 0; b < nb; ++b)
    errors.run([&] {
      const Eigen::Index lo = b * kRowBlock, len = std::min(kRowBlock, n - lo);
      result.middleRows(lo, len).noalias() = V.middleRows(lo, len) * Y;
    });
  errors.rethrow();
  return result;
}
}  // namespace detail

// ---- factorisations of K = W - sigma A ------------------------------------------------------------------

namespace {

/// A factorised symmetric positive definite matrix that solves K x = b.
class Factor {
 public:
  virtual ~Factor() = default;
  /// @param[in] K  lower triangle of the matrix, compressed
  virtual void factorize(const SparseMatrix& K) = 0;
  virtual void solve(const double* b, double* x) const = 0;
  virtual long long nonzeros() const = 0;
};

class EigenLdltFactor : public Factor {
 public:
  void factorize(const SparseMatrix& K) override {
    ldlt_.compute(K);
    if (ldlt_.info() != Eigen::Success)
      throw NumericalError("the LDL^T factorisation of W - shift A failed (Eigen: the matrix is not positive definite)");
    if (!(ldlt_.vectorD().array() > 0).all())
      throw NumericalError("W - shift A is not positive definite (a pivot of its LDL^T factorisation is <= 0)");
  }
  void solve(const double* b, double* x) const override {
    Eigen::Map<Eigen::VectorXd>(x, ldlt_.rows()) = ldlt_.solve(Eigen::Map<const Eigen::VectorXd>(b, ldlt_.rows()));
  }
  long long nonzeros() const override { return ldlt_.matrixL().nestedExpression().nonZeros() + ldlt_.rows(); }

 private:
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt_;
};

class CholmodFactor : public Factor {
 public:
  explicit CholmodFactor(bool supernodal) : supernodal_(supernodal) {
    cholmod_start(&common_);
    common_.print = 0;  // failures are reported through the status below
    common_.nmethods = 1;
    common_.method[0].ordering = CHOLMOD_AMD;  // METIS orders as well here but takes 8x longer (README)
    common_.supernodal = supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    common_.final_ll = supernodal ? 1 : 0;
  }
  ~CholmodFactor() override {
    if (factor_) cholmod_free_factor(&factor_, &common_);
    cholmod_free_dense(&x_, &common_);
    cholmod_free_dense(&y_, &common_);
    cholmod_free_dense(&e_, &common_);
    cholmod_finish(&common_);
  }
  void factorize(const SparseMatrix& K) override {
    cholmod_sparse view{};
    view.nrow = view.ncol = size_t(K.rows());
    view.nzmax = size_t(K.nonZeros());
    view.p = const_cast<int*>(K.outerIndexPtr());
    view.i = const_cast<int*>(K.innerIndexPtr());
    view.x = const_cast<double*>(K.valuePtr());
    view.stype = -1;  // lower triangle
    view.itype = CHOLMOD_INT;
    view.xtype = CHOLMOD_REAL;
    view.dtype = CHOLMOD_DOUBLE;
    view.sorted = 1;
    view.packed = 1;
    factor_ = cholmod_analyze(&view, &common_);
    if (!factor_ || common_.status < CHOLMOD_OK)
      throw NumericalError("CHOLMOD could not analyse W - shift A (status " + std::to_string(common_.status) + ")");
    cholmod_factorize(&view, factor_, &common_);
    if (common_.status == CHOLMOD_NOT_POSDEF || factor_->minor < factor_->n)
      throw NumericalError("W - shift A is not positive definite (CHOLMOD stopped at column " +
                           std::to_string(factor_->minor) + ")");
    if (common_.status < CHOLMOD_OK)
      throw NumericalError("CHOLMOD could not factorise W - shift A (status " + std::to_string(common_.status) + ")");
    nonzeros_ = (long long)common_.lnz;
    if (!supernodal_) {
      // The simplicial LDL^T factor goes to the threaded subtree solver; CHOLMOD's copy is no longer needed.
      subtree_ = std::make_unique<SubtreeLdlSolver>(subtree_solver(*factor_));
      cholmod_free_factor(&factor_, &common_);
    }
  }
  void solve(const double* b, double* x) const override {
    if (subtree_) {
      subtree_->solve(b, x);
      return;
    }
    cholmod_dense rhs{};
    rhs.nrow = rhs.nzmax = rhs.d = factor_->n;
    rhs.ncol = 1;
    rhs.x = const_cast<double*>(b);
    rhs.xtype = CHOLMOD_REAL;
    rhs.dtype = CHOLMOD_DOUBLE;
    // cholmod_solve2 reuses x_, y_, e_ between calls instead of allocating per solve.
    if (!cholmod_solve2(CHOLMOD_A, factor_, &rhs, nullptr, &x_, nullptr, &y_, &e_, &common_))
      throw NumericalError("CHOLMOD solve failed (status " + std::to_string(common_.status) + ")");
    std::copy_n(static_cast<const double*>(x_->x), factor_->n, x);
  }
  long long nonzeros() const override { return nonzeros_; }

 private:
  /// The strictly lower part of L, D and the permutation of a simplicial LDL^T factor.
  static SubtreeLdlSolver subtree_solver(const cholmod_factor& L) {
    const int n = int(L.n);
    const int* p = static_cast<const int*>(L.p);
    const int* nz = static_cast<const int*>(L.nz);
    const int* rows = static_cast<const int*>(L.i);
    const double* values = static_cast<const double*>(L.x);
    std::vector<int> col_ptr(size_t(n) + 1, 0), r;
    std::vector<double> v;
    r.reserve(L.nzmax);
    v.reserve(L.nzmax);
    Eigen::VectorXd d(n);
    for (int j = 0; j < n; ++j) {
      d(j) = values[p[j]];  // the first entry of each column is D_jj
      for (int q = p[j] + 1; q < p[j] + nz[j]; ++q) {
        r.push_back(rows[q]);
        v.push_back(values[q]);
      }
      col_ptr[size_t(j) + 1] = int(r.size());
    }
    const int* perm = static_cast<const int*>(L.Perm);
    return SubtreeLdlSolver(n, std::move(col_ptr), std::move(r), std::move(v), std::move(d),
                            std::vector<int>(perm, perm + n));
  }

  bool supernodal_;
  mutable cholmod_common common_;
  cholmod_factor* factor_ = nullptr;
  std::unique_ptr<SubtreeLdlSolver> subtree_;
  mutable cholmod_dense *x_ = nullptr, *y_ = nullptr, *e_ = nullptr;
  long long nonzeros_ = 0;
};

std::unique_ptr<Factor> make_factor(Factorization f) {
  if (f == Factorization::kEigenLdlt) return std::make_unique<EigenLdltFactor>();
  return std::make_unique<CholmodFactor>(f == Factorization::kCholmodSupernodal);
}

/// The solve half of Spectra's shift-invert operator (W - sigma A)^{-1} A; the multiplication by A is the
/// DiagonalMass. The factorisation is done once, beforehand, so set_shift only checks the shift agrees.
class ShiftSolveOp {
 public:
  using Scalar = double;
  ShiftSolveOp(const Factor& factor, Eigen::Index n, double shift, EigenSolverStats* stats)
      : factor_(factor), n_(n), shift_(shift), stats_(stats) {}
  Eigen::Index rows() const { return n_; }
  Eigen::Index cols() const { return n_; }
  void set_shift(double sigma) {
    if (sigma != shift_) throw std::logic_error("ShiftSolveOp: the factorisation was made for another shift");
  }
  void perform_op(const double* x, double* y) const {
    log::Timer timer;
    factor_.solve(x, y);
    stats_->solve_seconds += timer.seconds();
    ++stats_->solves;
  }

 private:
  const Factor& factor_;
  Eigen::Index n_;
  double shift_;
  EigenSolverStats* stats_;
};

/// Spectra's shift-invert solver with access to its Lanczos basis V and projected matrix H, so that the
/// eigenvectors V Y can be formed with the threaded, thread-count independent product (Spectra's own
/// eigenvectors() is Eigen's threaded product, whose blocking depends on the number of threads).
class LanczosSolver
    : public Spectra::SymGEigsShiftSolver<ShiftSolveOp, detail::DiagonalMass, Spectra::GEigsMode::ShiftInvert> {
  using Base = Spectra::SymGEigsShiftSolver<ShiftSolveOp, detail::DiagonalMass, Spectra::GEigsMode::ShiftInvert>;

 public:
  using Base::Base;

  /// The k Ritz pairs of smallest eigenvalue, ascending, exactly as Spectra's eigenvalues() and eigenvectors()
  /// select and sort them once every wanted pair has converged.
  void ritz_pairs(Eigen::Index k, double shift, Eigen::VectorXd& values, Eigen::MatrixXd& vectors) const {
    const Spectra::TridiagEigen<double> decomp(this->m_fac.matrix_H());
    const Eigen::VectorXd& theta = decomp.eigenvalues();
    const std::vector<Eigen::Index> wanted = Spectra::argsort(Spectra::SortRule::LargestMagn, theta, theta.size());
    Eigen::VectorXd lambda(k);
    for (Eigen::Index j = 0; j < k; ++j) lambda(j) = 1 / theta(wanted[size_t(j)]) + shift;
    const std::vector<Eigen::Index> order = Spectra::argsort(Spectra::SortRule::SmallestAlge, lambda, k);
    Eigen::MatrixXd Y(theta.size(), k);
    values.resize(k);
    for (Eigen::Index j = 0; j < k; ++j) {
      values(j) = lambda(order[size_t(j)]);
      Y.col(j) = decomp.eigenvectors().col(wanted[size_t(order[size_t(j)])]);
    }
    vectors = detail::times(this->m_fac.matrix_V(), Y);
  }
};

/// Makes the largest-magnitude entry of each column positive (the first one on ties).
void normalise_signs(Eigen::MatrixXd& vectors) {
  for (Eigen::Index j = 0; j < vectors.cols(); ++j) {
    Eigen::Index at = 0;
    vectors.col(j).cwiseAbs().maxCoeff(&at);
    if (vectors(at, j) < 0) vectors.col(j) = -vectors.col(j);
  }
}

}  // namespace

// ---- the solver -----------------------------------------------------------------------------------------

struct ShiftInvertEigenSolver::Impl {
  SparseMatrix W;  // a copy (a few MB), so that the solver does not depend on the caller's matrix living on
  Eigen::VectorXd mass;
  double shift;
  std::unique_ptr<Factor> factor;
  double factorize_seconds = 0;
};

ShiftInvertEigenSolver::ShiftInvertEigenSolver(const SparseMatrix& W, const Eigen::VectorXd& mass, double shift,
                                               Factorization factorization)
    : impl_(new Impl{W, mass, shift, make_factor(factorization)}) {
  if (!(shift < 0)) {
    std::ostringstream m;
    m << "the shift must be negative (below the zero eigenvalue, so that W - shift A is positive definite), got "
      << shift;
    throw UsageError(m.str());
  }
  if (W.rows() != W.cols() || W.rows() != mass.size())
    throw std::invalid_argument("ShiftInvertEigenSolver: W and the mass must have the same size");
  if (!(mass.array() > 0).all()) throw NumericalError("the mass matrix has a non-positive entry");
  log::Timer timer;
  SparseMatrix shifted_mass(W.rows(), W.cols());
  shifted_mass.setIdentity();
  shifted_mass.diagonal() = -shift * mass;
  SparseMatrix K = SparseMatrix(W + shifted_mass).triangularView<Eigen::Lower>();
  K.makeCompressed();
  impl_->factor->factorize(K);
  impl_->factorize_seconds = timer.seconds();
}

ShiftInvertEigenSolver::~ShiftInvertEigenSolver() = default;

double ShiftInvertEigenSolver::shift() const { return impl_->shift; }
double ShiftInvertEigenSolver::factorize_seconds() const { return impl_->factorize_seconds; }
long long ShiftInvertEigenSolver::factor_nonzeros() const { return impl_->factor->nonzeros(); }

EigenDecomposition ShiftInvertEigenSolver::solve(int k, const EigenSolverOptions& options) const {
  const Eigen::Index n = impl_->W.rows();
  if (k < 1 || k >= n)
    throw InputError("cannot compute " + std::to_string(k) + " eigenpairs of a mesh of " + std::to_string(n) +
                     " vertices (at most #vertices - 1 = " + std::to_string(n - 1) + ")");
  const int ncv = int(std::min<Eigen::Index>(options.ncv > 0 ? options.ncv : 2 * k + 1, n));
  if (ncv <= k)
    throw UsageError("ncv = " + std::to_string(options.ncv) + " must exceed the number of eigenpairs (" +
                     std::to_string(k) + ")");

  EigenDecomposition result;
  EigenSolverStats& stats = result.stats;
  stats.factorize_seconds = impl_->factorize_seconds;
  stats.factor_nonzeros = impl_->factor->nonzeros();
  stats.ncv = ncv;
  detail::LanczosCounters counters;
  ShiftSolveOp op(*impl_->factor, n, impl_->shift, &stats);
  detail::DiagonalMass mass(impl_->mass, &counters);

  log::Timer timer;
  LanczosSolver eigs(op, mass, k, ncv, impl_->shift);
  eigs.init();  // Spectra's fixed pseudo-random start vector: deterministic
  const Eigen::Index converged =
      eigs.compute(Spectra::SortRule::LargestMagn, options.max_restarts, options.tolerance, Spectra::SortRule::SmallestAlge);
  stats.lanczos_seconds = timer.seconds();
  stats.restarts = eigs.num_iterations();
  stats.orthogonalize_seconds = counters.orthogonalize_seconds;
  stats.compress_seconds = counters.compress_seconds;
  stats.orthogonalization_passes = counters.passes;
  if (eigs.info() != Spectra::CompInfo::Successful || converged < k) {
    std::ostringstream m;
    m << "the eigensolver did not converge: " << converged << " of " << k << " eigenpairs after "
      << eigs.num_iterations() << " iterations (ncv " << ncv << ", tolerance " << options.tolerance
      << "); try a larger ncv or max_restarts";
    throw NumericalError(m.str());
  }

  timer.reset();
  eigs.ritz_pairs(k, impl_->shift, result.values, result.vectors);
  normalise_signs(result.vectors);
  stats.eigenvector_seconds = timer.seconds();
  if (!result.values.allFinite() || !result.vectors.allFinite())
    throw NumericalError("the eigensolver returned non-finite values");

  // ||W phi - lambda A phi||_{A^-1}, relative to the largest eigenvalue: the scale of W on this subspace.
  const Eigen::MatrixXd R = impl_->W * result.vectors - impl_->mass.asDiagonal() * result.vectors * result.values.asDiagonal();
  const Eigen::VectorXd residual = (impl_->mass.cwiseInverse().asDiagonal() * R.cwiseAbs2()).colwise().sum().cwiseSqrt().transpose();
  stats.max_residual = residual.maxCoeff() / std::max(std::abs(result.values(k - 1)), 1e-300);
  // The caller judges the residual (spectral::check_residual), naming the mesh.
  return result;
}

EigenDecomposition smallest_eigenpairs(const SparseMatrix& W, const Eigen::VectorXd& mass, int k, double shift,
                                       Factorization factorization, const EigenSolverOptions& options) {
  return ShiftInvertEigenSolver(W, mass, shift, factorization).solve(k, options);
}

}  // namespace rfcorr::spectral
