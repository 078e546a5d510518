#pragma once
// Internal to eigensolver.cpp (include it nowhere else): Spectra 1.0's Lanczos factorisation, specialised for
// a diagonal mass matrix.
//
// Spectra's generic Lanczos step re-orthogonalises each new vector against the whole basis with up to five
// classical Gram-Schmidt corrections, each two single-threaded matrix-vector products over the n x ncv
// basis, and compresses the basis on a restart with one matrix-vector product per column. At #V = 52K, k = 100
// that is three quarters of the run time (bench/spectrum/README.md). The specialisation below keeps Spectra's
// algorithm (implicit restarts, Ritz values, convergence test) and changes only how the basis is
// orthogonalised and updated:
//   - the three-term recurrence, then one full classical Gram-Schmidt pass, and a second one only when the
//     pass removed more than 1 - 1/sqrt(2) of the vector's norm (the DGKS criterion ARPACK uses);
//   - the passes and the restart's V <- V Q are blocked over fixed row blocks and run on all threads; each
//     block's partial result is computed and summed in a fixed order, so the result does not depend on the
//     number of threads;
//   - B-inner products use the diagonal directly.
// The types are keyed on rfcorr::spectral::detail::DiagonalMass, so no other use of Spectra is affected.
#include <Spectra/LinAlg/Lanczos.h>
#include <Spectra/MatOp/internal/ArnoldiOp.h>
#include <Spectra/Util/Version.h>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "util/log.hpp"

static_assert(SPECTRA_MAJOR_VERSION == 1 && SPECTRA_MINOR_VERSION == 0,
              "spectra_lanczos.hpp specialises Spectra 1.0's Lanczos internals; check them for this version");

namespace rfcorr::spectral::detail {

/// Time spent in the specialised parts, for EigenSolverStats.
struct LanczosCounters {
  double orthogonalize_seconds = 0;
  double compress_seconds = 0;
  long long passes = 0;
};

/// y = A x for a diagonal A; the key type of the Spectra specialisations below.
class DiagonalMass {
 public:
  using Scalar = double;
  DiagonalMass(const Eigen::VectorXd& diagonal, LanczosCounters* counters)
      : diagonal_(diagonal), counters_(counters) {}
  Eigen::Index rows() const { return diagonal_.size(); }
  Eigen::Index cols() const { return diagonal_.size(); }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<Eigen::VectorXd>(y, rows()) = diagonal_.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(x, rows()));
  }
  const Eigen::VectorXd& diagonal() const { return diagonal_; }
  LanczosCounters* counters() const { return counters_; }

 private:
  const Eigen::VectorXd& diagonal_;
  LanczosCounters* counters_;
};

/// out = V^T z, over fixed row blocks on all threads, block partials summed in block order.
void transpose_times(const Eigen::Ref<const Eigen::MatrixXd>& V, const Eigen::VectorXd& z,
                     Eigen::Ref<Eigen::VectorXd> out);

/// f -= V h, over fixed row blocks on all threads.
void subtract_times(const Eigen::Ref<const Eigen::MatrixXd>& V, const Eigen::Ref<const Eigen::VectorXd>& h,
                    Eigen::Ref<Eigen::VectorXd> f);

/// V(:, 0:cols) <- V * Q(:, 0:cols), in place, over fixed row blocks on all threads.
void times_in_place(Eigen::MatrixXd& V, const Eigen::MatrixXd& Q, Eigen::Index cols);

/// V * Y, over fixed row blocks on all threads.
Eigen::MatrixXd times(const Eigen::MatrixXd& V, const Eigen::MatrixXd& Y);

}  // namespace rfcorr::spectral::detail

namespace Spectra {

/// B-inner products with the diagonal mass (Spectra's generic ArnoldiOp multiplies by B through the operator).
template <typename OpType>
class ArnoldiOp<double, OpType, rfcorr::spectral::detail::DiagonalMass> {
  using Mass = rfcorr::spectral::detail::DiagonalMass;
  using Vector = Eigen::VectorXd;

 public:
  ArnoldiOp(const OpType& op, const Mass& mass) : m_op(op), m_mass(mass), m_cache(op.rows()) {}
  ArnoldiOp(ArnoldiOp&& other) : m_op(other.m_op), m_mass(other.m_mass) { m_cache.swap(other.m_cache); }

  Eigen::Index rows() const { return m_op.rows(); }
  const Mass& mass() const { return m_mass; }

  template <typename Arg1, typename Arg2>
  double inner_product(const Arg1& x, const Arg2& y) const {
    return (x.array() * m_mass.diagonal().array() * y.array()).sum();
  }
  template <typename Arg1, typename Arg2>
  void trans_product(const Arg1& x, const Arg2& y, Eigen::Ref<Vector> res) const {
    m_cache = m_mass.diagonal().cwiseProduct(y);
    rfcorr::spectral::detail::transpose_times(x, m_cache, res);
  }
  template <typename Arg>
  double norm(const Arg& x) const {
    return std::sqrt(inner_product(x, x));
  }
  void perform_op(const double* x_in, double* y_out) const { m_op.perform_op(x_in, y_out); }

 private:
  const OpType& m_op;
  const Mass& m_mass;
  mutable Vector m_cache;
};

/// Lanczos with one (DGKS-conditioned second) full re-orthogonalisation pass and threaded basis products.
template <typename OpType>
class Lanczos<double, ArnoldiOp<double, OpType, rfcorr::spectral::detail::DiagonalMass>>
    : public Arnoldi<double, ArnoldiOp<double, OpType, rfcorr::spectral::detail::DiagonalMass>> {
  using ArnoldiOpType = ArnoldiOp<double, OpType, rfcorr::spectral::detail::DiagonalMass>;
  using Base = Arnoldi<double, ArnoldiOpType>;
  using Index = Eigen::Index;
  using Matrix = Eigen::MatrixXd;
  using Vector = Eigen::VectorXd;
  using MapConstMat = Eigen::Map<const Matrix>;
  using Base::m_beta;
  using Base::m_eps;
  using Base::m_fac_f;
  using Base::m_fac_H;
  using Base::m_fac_V;
  using Base::m_k;
  using Base::m_m;
  using Base::m_n;
  using Base::m_near_0;
  using Base::m_op;

 public:
  template <typename T>
  Lanczos(T&& op, Index m) : Base(std::forward<T>(op), m) {}

  void factorize_from(Index from_k, Index to_m, Index& op_counter) override {
    if (to_m <= from_k) return;
    if (from_k > m_k)
      throw std::invalid_argument("Lanczos: from_k (= " + std::to_string(from_k) +
                                  ") is larger than the current subspace dimension (= " + std::to_string(m_k) + ")");
    // Same invariant-subspace threshold as Spectra's Lanczos.
    const double beta_thresh = m_eps * std::sqrt(double(m_n));
    // A pass that keeps more than 1/sqrt(2) of the norm leaves the vector orthogonal to working precision
    // (Daniel, Gragg, Kaufman, Stewart 1976); otherwise cancellation may have left components along V.
    constexpr double kDgks = 0.7071067811865476;
    auto* counters = m_op.mass().counters();
    Vector c(to_m), w(m_n);
    m_fac_H.rightCols(m_m - from_k).setZero();
    m_fac_H.block(from_k, 0, m_m - from_k, from_k).setZero();
    for (Index i = from_k; i <= to_m - 1; ++i) {
      bool restart = false;
      if (m_beta < m_near_0) {
        MapConstMat V(m_fac_V.data(), m_n, i);
        this->expand_basis(V, 2 * i, m_fac_f, m_beta, op_counter);
        restart = true;
      }
      m_fac_V.col(i).noalias() = m_fac_f / m_beta;
      m_fac_H(i, i - 1) = restart ? 0.0 : m_beta;
      m_fac_H(i - 1, i) = m_fac_H(i, i - 1);

      m_op.perform_op(&m_fac_V(0, i), w.data());
      ++op_counter;

      rfcorr::log::Timer timer;
      if (!restart) w.noalias() -= m_fac_H(i, i - 1) * m_fac_V.col(i - 1);
      m_fac_H(i, i) = m_op.inner_product(m_fac_V.col(i), w);
      m_fac_f.noalias() = w - m_fac_H(i, i) * m_fac_V.col(i);
      double before = m_op.norm(m_fac_f);
      const Index i1 = i + 1;
      MapConstMat Vs(m_fac_V.data(), m_n, i1);
      for (int pass = 0; pass < 3; ++pass) {
        m_op.trans_product(Vs, m_fac_f, c.head(i1));
        rfcorr::spectral::detail::subtract_times(Vs, c.head(i1), m_fac_f);
        ++counters->passes;
        m_fac_H(i - 1, i) += c[i - 1];
        m_fac_H(i, i - 1) = m_fac_H(i - 1, i);
        m_fac_H(i, i) += c[i];
        m_beta = m_op.norm(m_fac_f);
        if (m_beta < beta_thresh) {
          m_fac_f.setZero();
          m_beta = 0;
          break;
        }
        if (m_beta > kDgks * before) break;
        before = m_beta;
      }
      counters->orthogonalize_seconds += timer.seconds();
    }
    m_k = to_m;
  }

  // As Spectra's Lanczos.
  void compress_H(const TridiagQR<double>& decomp) {
    decomp.matrix_QtHQ(m_fac_H);
    m_k--;
  }

  // As Arnoldi::compress_V, with one blocked threaded product instead of a matrix-vector product per column
  // (the entries of Q that Spectra skips are exact zeros, so the result is the same up to rounding).
  void compress_V(const Matrix& Q) {
    rfcorr::log::Timer timer;
    rfcorr::spectral::detail::times_in_place(m_fac_V, Q, m_k + 1);
    Vector fk = m_fac_f * Q(m_m - 1, m_k - 1) + m_fac_V.col(m_k) * m_fac_H(m_k, m_k - 1);
    m_fac_f.swap(fk);
    m_beta = m_op.norm(m_fac_f);
    m_op.mass().counters()->compress_seconds += timer.seconds();
  }
};

}  // namespace Spectra
