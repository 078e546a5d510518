#include "wks/wks.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "util/error.hpp"
#include "util/parallel.hpp"

namespace rfcorr::wks {
namespace {

// Aubry's code floors eigenvalues at 1e-6 before taking logarithms.
constexpr double kEigenvalueFloor = 1e-6;

double log_eigenvalue(double lambda) { return std::log(std::max(lambda, kEigenvalueFloor)); }

EnergyGrid even_log_grid(double log_min, double log_max, int num_energies, double variance) {
  EnergyGrid g;
  g.energies.resize(num_energies);
  const double spacing = (log_max - log_min) / (num_energies - 1);
  for (int i = 0; i < num_energies; ++i) g.energies(i) = std::exp(log_min + i * spacing);
  g.sigma = variance * spacing;
  return g;
}

void check_grid_arguments(int num_energies, double variance) {
  if (num_energies < 2) throw UsageError("wks.num_energies = " + std::to_string(num_energies) + ": expected >= 2");
  if (!(variance > 0)) {
    std::ostringstream m;
    m << "wks.variance = " << variance << ": expected > 0";
    throw UsageError(m.str());
  }
}

}  // namespace

const config::EnumNames<Normalisation>& normalisation_names() {
  static const config::EnumNames<Normalisation> names = {{"none", Normalisation::kNone},
                                                         {"per_energy", Normalisation::kPerEnergy}};
  return names;
}

const std::string& to_string(Normalisation n) { return config::enum_name(normalisation_names(), n); }

Normalisation parse_normalisation(const std::string& name) { return config::parse_enum(normalisation_names(), name); }

EnergyGrid aubry_energy_grid(const Eigen::VectorXd& eigenvalues, int num_zero_modes, int num_energies,
                             double variance) {
  check_grid_arguments(num_energies, variance);
  if (num_zero_modes < 1 || num_zero_modes >= eigenvalues.size())
    throw InputError("the energy grid needs a non-zero eigenvalue: " + std::to_string(eigenvalues.size()) +
                     " eigenvalues, " + std::to_string(num_zero_modes) + " of them zero modes");
  const double log_min = log_eigenvalue(eigenvalues(num_zero_modes));
  const double log_max = log_eigenvalue(eigenvalues(eigenvalues.size() - 1)) / 1.02;
  if (!(log_max > log_min)) {
    std::ostringstream m;
    m << "Aubry's energy grid is empty: log lambda_first = " << log_min << " is not below log(lambda_max)/1.02 = "
      << log_max << " (is the shape at unit area? otherwise set wks.log_energy_range)";
    throw InputError(m.str());
  }
  return even_log_grid(log_min, log_max, num_energies, variance);
}

EnergyGrid fixed_energy_grid(double log_min, double log_max, int num_energies, double variance) {
  check_grid_arguments(num_energies, variance);
  if (!(log_max > log_min) || !std::isfinite(log_min) || !std::isfinite(log_max)) {
    std::ostringstream m;
    m << "wks.log_energy_range = [" << log_min << ", " << log_max << "]: expected two finite values, ascending";
    throw UsageError(m.str());
  }
  return even_log_grid(log_min, log_max, num_energies, variance);
}

Eigen::VectorXd wks_signature(const Eigen::VectorXd& eigenvalues, const Eigen::MatrixXd& eigenvectors,
                              int num_zero_modes, double energy, int k, double sigma,
                              Normalisation normalisation) {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(eigenvectors.rows());
  double total = 0;
  // Normalised: weights relative to the largest one, so that the ratio is unchanged and nothing underflows.
  double peak = 0;
  if (normalisation == Normalisation::kPerEnergy) {
    peak = -INFINITY;
    for (int i = num_zero_modes; i <= k; ++i) {
      const double d = std::log(energy) - log_eigenvalue(eigenvalues(i));
      peak = std::max(peak, -d * d / (2 * sigma * sigma));
    }
  }
  for (int i = num_zero_modes; i <= k; ++i) {
    const double d = std::log(energy) - log_eigenvalue(eigenvalues(i));
    const double w = std::exp(-d * d / (2 * sigma * sigma) - peak);
    sum += w * eigenvectors.col(i).cwiseAbs2();
    total += w;
  }
  return normalisation == Normalisation::kNone ? sum : Eigen::VectorXd(sum / total);
}

WksTable compute_wks_table(const Eigen::VectorXd& eigenvalues, const Eigen::MatrixXd& eigenvectors,
                           int num_zero_modes, const EnergyGrid& grid, const Eigen::VectorXi& k_values,
                           Normalisation normalisation) {
  const int n = int(eigenvectors.rows()), K = int(eigenvalues.size()), c = num_zero_modes;
  const int ne = int(grid.energies.size()), nk = int(k_values.size());
  if (eigenvectors.cols() != K) throw std::invalid_argument("compute_wks_table: eigenvalues and eigenvectors disagree");
  for (int ik = 0; ik < nk; ++ik)
    if (k_values(ik) < 1 || k_values(ik) >= K || (ik > 0 && k_values(ik) <= k_values(ik - 1)))
      throw std::invalid_argument("compute_wks_table: k_values must be ascending in 1..K-1");
  if (c < 1 || c >= K) throw std::invalid_argument("compute_wks_table: num_zero_modes must be in 1..K-1");
  // k counts eigenpairs as on a connected shape: each further component's zero mode (marching cubes' islands,
  // scan debris) shifts the sum by one, so that k = 5 still sums the first 5 non-constant modes, and the
  // table's features (its recorded k values) are those a forest trained on connected shapes knows.
  Eigen::VectorXi last(nk);
  for (int ik = 0; ik < nk; ++ik) last(ik) = std::min(k_values(ik) + c - 1, K - 1);
  const int terms = nk ? last(nk - 1) - c + 1 : 0;

  // Weights, one row per feature (ik, ie), one column per term i = c..k_max; zero beyond k. Normalised rows
  // are scaled by their largest weight first, so that no energy far from the spectrum underflows to 0 / 0.
  Eigen::MatrixXd weights = Eigen::MatrixXd::Zero(nk * ne, terms);
  Eigen::VectorXd weight_sums(nk * ne);
  for (int ik = 0; ik < nk; ++ik) {
    for (int ie = 0; ie < ne; ++ie) {
      const double log_e = std::log(grid.energies(ie));
      Eigen::VectorXd exponent(last(ik) - c + 1);
      for (int i = c; i <= last(ik); ++i) {
        const double d = log_e - log_eigenvalue(eigenvalues(i));
        exponent(i - c) = -d * d / (2 * grid.sigma * grid.sigma);
      }
      const Eigen::VectorXd raw = exponent.array().exp().matrix();
      weight_sums(ik * ne + ie) = raw.sum();
      if (normalisation == Normalisation::kNone) {
        weights.row(ik * ne + ie).head(raw.size()) = raw.transpose();
      } else {
        const Eigen::VectorXd w = (exponent.array() - exponent.maxCoeff()).exp().matrix();
        weights.row(ik * ne + ie).head(w.size()) = w.transpose() / w.sum();
      }
    }
  }

  WksTable table;
  table.energies = grid.energies;
  table.k_values = k_values;
  table.sigma = grid.sigma;
  table.normalisation = normalisation;
  table.weight_sums = weight_sums;
  table.values.resize(nk * ne, n);
  // Over fixed vertex blocks, each with a single-threaded product: the same bits for any thread count.
  constexpr int kBlock = 512;
  const int blocks = (n + kBlock - 1) / kBlock;
  util::ParallelErrors errors;
#pragma omp parallel for schedule(dynamic)
  for (int b = 0; b < blocks; ++b)
    errors.run([&] {
      const int lo = b * kBlock, len = std::min(kBlock, n - lo);
      const Eigen::MatrixXd squares = eigenvectors.block(lo, c, len, terms).cwiseAbs2().transpose();  // terms x len
      Eigen::MatrixXd block(nk * ne, len);
      for (int ik = 0; ik < nk; ++ik) {
        const int t = last(ik) - c + 1;
        block.middleRows(ik * ne, ne).noalias() = weights.block(ik * ne, 0, ne, t) * squares.topRows(t);
      }
      table.values.middleCols(lo, len) = block.cast<float>();
    });
  errors.rethrow();
  return table;
}

Eigen::VectorXf per_energy_row(const WksTable& table, int feature, const std::string& table_name) {
  Eigen::VectorXf row = table.values.row(feature).transpose();
  if (table.normalisation == Normalisation::kPerEnergy) return row;
  if (table.weight_sums.size() != table.num_wks_features())
    throw InputError(table_name, "weight_sums", "an unnormalised WKS table needs its weight sums (recompute it with rfcorr-wks)");
  const double sum = table.weight_sums(feature);
  return sum > 0 ? Eigen::VectorXf(row / float(sum)) : Eigen::VectorXf(Eigen::VectorXf::Zero(row.size()));
}

Eigen::VectorXi resolve_k_values(const WksOptions& options, int num_eigenpairs, int num_zero_modes,
                                 const std::string& what) {
  std::vector<int> ks = options.k_values;
  for (int k : ks)
    if (k < 1) throw UsageError("wks.k_values: " + std::to_string(k) + " is not a positive eigenpair count");
  for (int k : ks)
    if (k >= num_eigenpairs)
      throw InputError(what, "", "wks.k_values holds " + std::to_string(k) + " but the spectrum has " +
                                     std::to_string(num_eigenpairs) + " eigenpairs (k must be below that)");
  (void)num_zero_modes;  // a shape of several components: compute_wks_table shifts every k past its zero modes
  ks.push_back(num_eigenpairs - 1);
  std::sort(ks.begin(), ks.end());
  ks.erase(std::unique(ks.begin(), ks.end()), ks.end());
  return Eigen::Map<const Eigen::VectorXi>(ks.data(), Eigen::Index(ks.size()));
}

Eigen::Matrix<int, Eigen::Dynamic, 2> resolve_orientation_pairs(const WksOptions& options, int num_energies) {
  std::vector<int> index;
  for (double p : options.orientation_energies) {
    if (!(p >= 0 && p <= 1))
      throw UsageError("wks.orientation_energies: " + std::to_string(p) + " is not a position in [0, 1]");
    index.push_back(int(std::lround(p * (num_energies - 1))));
  }
  std::sort(index.begin(), index.end());
  index.erase(std::unique(index.begin(), index.end()), index.end());
  const int n = int(index.size());
  Eigen::Matrix<int, Eigen::Dynamic, 2> pairs(n * (n - 1) / 2, 2);
  int j = 0;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) pairs.row(j++) << index[a], index[b];
  return pairs;
}

EnergyGrid resolve_energy_grid(const WksOptions& options, const Eigen::VectorXd& eigenvalues, int num_zero_modes) {
  if (options.log_energy_range.empty())
    return aubry_energy_grid(eigenvalues, num_zero_modes, options.num_energies, options.variance);
  if (options.log_energy_range.size() != 2)
    throw UsageError("wks.log_energy_range: expected [] or [log e_min, log e_max], got " +
                     std::to_string(options.log_energy_range.size()) + " values");
  return fixed_energy_grid(options.log_energy_range[0], options.log_energy_range[1], options.num_energies,
                           options.variance);
}

}  // namespace rfcorr::wks
