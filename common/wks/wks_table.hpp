#pragma once
// The table of wave kernel signatures p(x; e, k) (paper Eq. 5) that the forest samples its split functions
// from: one row per (k, e) pair of a grid, one column per vertex. Feature-major so that the forest, which
// evaluates one feature over many samples at a time, reads contiguous memory.
#include <Eigen/Core>
#include <string>

#include "config/options.hpp"

namespace rfcorr::wks {

/// How the weights of p(x; e, k) are scaled (docs/artifacts.md). kPerEnergy: divided by their sum over
/// i = c..k (Aubry's WKS: every feature integrates to 1 over the surface). kNone: paper Eq. 5 as written,
/// sum_i w_e(lambda_i) phi_i(x)^2 (a feature integrates to that sum of weights, which carries how much of the
/// spectrum lies near e).
enum class Normalisation { kPerEnergy, kNone };

/// "none", "per_energy" (wks.normalisation, the tables' attribute).
const config::EnumNames<Normalisation>& normalisation_names();
const std::string& to_string(Normalisation n);
/// Inverse of to_string; std::invalid_argument "'name': must be one of none | per_energy" for anything else.
Normalisation parse_normalisation(const std::string& name);

using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct WksTable {
  Eigen::VectorXd energies;  ///< n_e energies e (not log e), ascending
  Eigen::VectorXi k_values;  ///< n_k eigenpair counts, ascending, each in 1..(#eigenpairs - 1)
  double sigma = 0;          ///< width of the log-normal filter, in log-energy units
  Normalisation normalisation = Normalisation::kPerEnergy;
  /// Per feature row: sum_{i=c..k} w_e(lambda_i), the per_energy divisor, so that either form of a row can be
  /// had from the other (0 where it underflows; empty in tables written before it was stored).
  Eigen::VectorXd weight_sums;
  /// Orientation rows (docs/orientation.md): row n_k * n_e + j holds <n, grad f_a x grad f_b> for the pair
  /// (a, b) = orientation_pairs.row(j) of energy indices, f the per_energy WKS at the largest k, low-passed on
  /// the first orientation_smoothing eigenpairs. A pseudo-scalar: it changes sign on a mirror image, so these
  /// are the rows that tell a point from its mirror point (the WKS rows cannot). Empty: no such rows.
  Eigen::Matrix<int, Eigen::Dynamic, 2> orientation_pairs;
  int orientation_smoothing = 0;
  /// (n_k * n_e + #orientation_pairs) x #V; row feature_index(ik, ie) holds p(.; energies[ie], k_values[ik])
  FeatureMatrix values;

  int num_energies() const { return int(energies.size()); }
  int num_k() const { return int(k_values.size()); }
  int num_features() const { return int(values.rows()); }
  /// The WKS rows, without the orientation rows after them.
  int num_wks_features() const { return num_k() * num_energies(); }
  int num_orientation_features() const { return int(orientation_pairs.rows()); }
  int num_vertices() const { return int(values.cols()); }
  /// Row of the table holding p(.; energies[ie], k_values[ik]).
  int feature_index(int ik, int ie) const { return ik * num_energies() + ie; }
};

}  // namespace rfcorr::wks
