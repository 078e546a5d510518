#pragma once
// The wave kernel signature family of paper Eq. 5 (Aubry, Schlickewei, Cremers 2011; docs/spectrum.md),
// with wks.normalisation = "per_energy" normalised as in Aubry's descriptor:
//
//   p(x; e, k) = sum_{i=c..k} w_e(lambda_i) phi_i(x)^2 / sum_{i=c..k} w_e(lambda_i),
//   w_e(lambda) = exp(-(log e - log lambda)^2 / (2 sigma^2)),
//
// or, with wks.normalisation = "none", Eq. 5 as the paper writes it: the numerator alone.
//
// where c is the number of zero eigenvalues skipped (1 for a connected shape: lambda_0 = 0 has no
// logarithm) and k counts eigenpairs from index 1. The weight w_e is the paper's f_e^2: sigma here is the
// standard deviation of the weight in log-energy, as in Aubry's code and pyFM (the paper's f_e itself has
// standard deviation sqrt(2) sigma). With A-orthonormal phi, sum_x A_xx p(x; e, k) = 1 for every (e, k).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "config/options.hpp"
#include "wks/wks_table.hpp"

namespace rfcorr::wks {

/// Config section "wks".
struct WksOptions {
  int num_energies = 100;
  double variance = 6;
  /// The descriptors are built from the spectrum's first eigenpairs only: the spectra hold more for ZoomOut,
  /// and a table's meaning must not depend on how many were computed.
  int num_eigenpairs = 100;
  std::vector<int> k_values = {5, 9, 17, 30, 54, 99};
  /// One grid for every shape, so that a feature (e, k) means the same on all of them (the forest compares
  /// them across shapes). Unit-area shapes have lambda_99 ~ 4 pi 99 (Weyl; log 7.1 measured on TOSCA) and
  /// log lambda_1 from 1.4 (humans) to 1.9 (cats, wolves): the range holds Aubry's per-shape range of every
  /// TOSCA class.
  std::vector<double> log_energy_range = {1.0, 6.95};
  /// See Normalisation; measured on TOSCA cats in bench/forest/README.md.
  Normalisation normalisation = Normalisation::kNone;
  /// Measured on FAUST_r (20 training shapes, 5 test shapes, the forest's own labels): within 0.05 of the true
  /// point 52.2% without these rows, 81.7% with them (docs/orientation.md).
  std::vector<double> orientation_energies = {0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  int orientation_smoothing = 40;

  void declare(config::OptionSet& s) {
    s.add("num_energies", &num_energies, "energies e of the grid (Aubry: 100)").at_least(2);
    s.add("variance", &variance, "sigma = variance x the log-energy spacing (Aubry's wks_variance: 6)")
        .above(0);
    s.add("num_eigenpairs", &num_eigenpairs,
          "eigenpairs of the spectrum the descriptors use, the first ones (0 = all; fewer if the spectrum holds "
          "fewer)")
        .at_least(0);
    s.add("k_values", &k_values,
          "eigenpair counts k of the table, each in 1..K-1 (K: the eigenpairs used); k = K-1 (the standard WKS) "
          "is always added")
        .at_least(1);
    s.add("log_energy_range", &log_energy_range,
          "[log e_min, log e_max] of a grid shared by all shapes (needed to compare features across shapes); "
          "empty = Aubry's recipe from each shape's own eigenvalues")
        .sizes({0, 2})
        .ascending()
        .at_least(-700)  // exp() of the bounds must stay finite and non-zero in double precision
        .at_most(700);
    s.add_enum("normalisation", &normalisation, normalisation_names(),
               "per_energy: weights divided by their sum (Aubry's WKS, every feature integrates to 1); none: "
               "paper Eq. 5 as written, the weighted sum alone");
    s.add("orientation_energies", &orientation_energies,
          "positions in the energy grid (0 = lowest energy, 1 = highest) of the WKS functions f whose pairwise "
          "pseudo-scalars <n, grad f_a x grad f_b> are added as orientation rows (they tell left from right, "
          "which the WKS cannot; docs/orientation.md); empty = none")
        .at_least(0)
        .at_most(1);
    s.add("orientation_smoothing", &orientation_smoothing,
          "eigenpairs on which the orientation rows are low-passed (at most the spectrum's)")
        .at_least(1);
  }
};

/// Energies e (ascending) and the filter width sigma (log-energy units).
struct EnergyGrid {
  Eigen::VectorXd energies;
  double sigma = 0;
};

/// Aubry's recipe: log-energies evenly spaced from log lambda_c (the first non-zero eigenvalue) to
/// log(lambda_max) / 1.02, sigma = variance x spacing; eigenvalues below 1e-6 count as 1e-6 as in his code.
/// @param[in] eigenvalues     ascending
/// @param[in] num_zero_modes  c, the number of leading zero eigenvalues (connected components)
/// @param[in] num_energies    N >= 2
/// @param[in] variance        Aubry's wks_variance
EnergyGrid aubry_energy_grid(const Eigen::VectorXd& eigenvalues, int num_zero_modes, int num_energies,
                             double variance);

/// A grid from a fixed log-energy range (the same for every shape): N log-energies evenly spaced in
/// [log_min, log_max], sigma = variance x spacing.
EnergyGrid fixed_energy_grid(double log_min, double log_max, int num_energies, double variance);

/// p(.; e, k) for one energy and one k, straight from the formula (no table).
/// @param[in] eigenvalues     K, ascending
/// @param[in] eigenvectors    #V x K, A-orthonormal
/// @param[in] num_zero_modes  c: terms i = c..k are summed
/// @param[in] energy          e > 0
/// @param[in] k               c <= k < K
/// @param[in] sigma           filter width in log-energy
/// @param[in] normalisation   see Normalisation
/// @return #V values
Eigen::VectorXd wks_signature(const Eigen::VectorXd& eigenvalues, const Eigen::MatrixXd& eigenvectors,
                              int num_zero_modes, double energy, int k, double sigma,
                              Normalisation normalisation = Normalisation::kPerEnergy);

/// The table of p(x; e, k) over an energy grid and a k grid, in WksTable's feature-major layout.
/// @param[in] eigenvalues     K, ascending
/// @param[in] eigenvectors    #V x K, A-orthonormal
/// @param[in] num_zero_modes  c >= 1 (the shape's connected components)
/// @param[in] grid            energies and sigma
/// @param[in] k_values        ascending, distinct, each in 1..K-1, counted as on a connected shape: the sum for
///                            k runs over eigenpairs c..min(k + c - 1, K - 1), the first k non-constant modes
///                            (on a connected shape, c = 1: eigenpairs 1..k); the table records k_values
/// @param[in] normalisation   see Normalisation (kNone: energies far from the spectrum give 0)
/// Deterministic: computed over fixed vertex blocks, whatever the number of threads.
WksTable compute_wks_table(const Eigen::VectorXd& eigenvalues, const Eigen::MatrixXd& eigenvectors,
                           int num_zero_modes, const EnergyGrid& grid, const Eigen::VectorXi& k_values,
                           Normalisation normalisation = Normalisation::kPerEnergy);

/// Row `feature` of the table in the per_energy form (Aubry's WKS), whatever the table's own form: the
/// descriptor baselines compare in (e.g. the WKS-affinity baseline). Rows whose weight sum underflowed are 0.
/// Throws InputError (naming `table_name`) for an unnormalised table without weight sums.
Eigen::VectorXf per_energy_row(const WksTable& table, int feature, const std::string& table_name);

/// The grid and k values the options ask for on a spectrum of K eigenpairs with c zero modes: checks the
/// options (UsageError naming the key), sorts and deduplicates k_values and adds K - 1.
/// @param[in] what  the spectrum's file name, for messages about k values that do not fit it (InputError)
Eigen::VectorXi resolve_k_values(const WksOptions& options, int num_eigenpairs, int num_zero_modes,
                                 const std::string& what);
/// The energy-index pairs (a < b) of the orientation rows the options ask for on a grid of num_energies:
/// every pair of the distinct indices round(position x (num_energies - 1)).
Eigen::Matrix<int, Eigen::Dynamic, 2> resolve_orientation_pairs(const WksOptions& options, int num_energies);
EnergyGrid resolve_energy_grid(const WksOptions& options, const Eigen::VectorXd& eigenvalues, int num_zero_modes);

}  // namespace rfcorr::wks
