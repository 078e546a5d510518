#include "api/steps.hpp"

#include <algorithm>
#include <cstdio>

#include "fmap/orientation.hpp"
#include "forest/labelling.hpp"
#include "geodesic/solver.hpp"
#include "io/output.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

namespace rfcorr::api {

void round_as_stored(spectral::Spectrum& spectrum) {
  spectrum.eigenvectors = spectrum.eigenvectors.cast<float>().cast<double>();
}

spectral::Spectrum stored_spectrum(const mesh::TriMesh& mesh, const spectral::SpectrumOptions& options,
                                   const std::string& name) {
  spectral::Spectrum s = spectral::compute_spectrum(mesh, options, name);
  round_as_stored(s);
  return s;
}

wks::WksTable wks_table(const spectral::Spectrum& spectrum, const wks::WksOptions& options, const std::string& name) {
  const Eigen::VectorXi ks = wks::resolve_k_values(options, spectrum.num_eigenpairs(), spectrum.num_components, name);
  const wks::EnergyGrid grid = wks::resolve_energy_grid(options, spectrum.eigenvalues, spectrum.num_components);
  const auto pairs = wks::resolve_orientation_pairs(options, int(grid.energies.size()));
  const double rows = double(ks.size()) * double(grid.energies.size()) + double(pairs.rows());
  // The eigenvectors' rows, not the mesh's: a spectrum given as bare eigenpairs (rfcorr.wks) has no mesh.
  const double vertices = double(spectrum.eigenvectors.rows());
  io::check_output_size(4.0 * rows * vertices,
                        "the WKS table (" + std::to_string(ks.size()) + " k x " + std::to_string(grid.energies.size()) +
                            " energies + " + std::to_string(pairs.rows()) + " orientation rows, x " +
                            std::to_string(spectrum.eigenvectors.rows()) + " vertices, float32)",
                        "wks.num_energies, wks.k_values or wks.orientation_energies");
  wks::WksTable table = wks::compute_wks_table(spectrum.eigenvalues, spectrum.eigenvectors, spectrum.num_components,
                                               grid, ks, options.normalisation);
  // Without faces (a spectrum given as bare eigenpairs, e.g. rfcorr.wks in Python) there is no orientation.
  if (pairs.rows() == 0 || spectrum.mesh.num_faces() == 0) return table;
  const int ik = table.num_k() - 1;  // the standard WKS: every eigenpair
  std::vector<int> energies(pairs.data(), pairs.data() + pairs.size());  // the energies the pairs use
  std::sort(energies.begin(), energies.end());
  energies.erase(std::unique(energies.begin(), energies.end()), energies.end());
  Eigen::MatrixXd functions(table.num_vertices(), Eigen::Index(energies.size()));
  Eigen::Matrix<int, Eigen::Dynamic, 2> columns(pairs.rows(), 2);
  for (size_t c = 0; c < energies.size(); ++c)
    functions.col(Eigen::Index(c)) = wks::per_energy_row(table, table.feature_index(ik, energies[c]), name).cast<double>();
  for (Eigen::Index j = 0; j < pairs.size(); ++j)
    columns.data()[j] = int(std::lower_bound(energies.begin(), energies.end(), pairs.data()[j]) - energies.begin());
  const int smoothing = std::min(options.orientation_smoothing, spectrum.num_eigenpairs());
  const Eigen::MatrixXd orientation =
      fmap::pseudo_scalar_rows(spectrum.mesh, functions, columns, spectrum.eigenvectors, spectrum.mass, smoothing);
  table.values.conservativeResize(table.num_wks_features() + pairs.rows(), Eigen::NoChange);
  table.values.bottomRows(pairs.rows()) = orientation.cast<float>();
  table.orientation_pairs = pairs;
  table.orientation_smoothing = smoothing;
  return table;
}

fmap::MapConfidence point_map_confidence(const spectral::Spectrum& M, const spectral::Spectrum& R,
                                         const std::vector<int>& T, const fmap::ConfidenceOptions& options,
                                         const std::string& section, const std::string& what,
                                         const geodesic::DistanceSolver* heat_M,
                                         const geodesic::DistanceSolver* heat_R) {
  // The heat method whatever geodesics.method says: 2 x 64 sources need no exact distances, and it runs on
  // point clouds' local triangles and on degenerate meshes alike. The caller's solvers when they are heat.
  std::unique_ptr<geodesic::DistanceSolver> own_M, own_R;
  auto heat = [](const geodesic::DistanceSolver* given, const mesh::TriMesh& mesh,
                 std::unique_ptr<geodesic::DistanceSolver>& own) -> const geodesic::DistanceSolver& {
    if (given && given->method() == geodesic::Method::kHeat) return *given;
    own = geodesic::make_solver(mesh, geodesic::Method::kHeat);
    return *own;
  };
  const geodesic::DistanceSolver& solver_M = heat(heat_M, M.mesh, own_M);
  const geodesic::DistanceSolver& solver_R = heat(heat_R, R.mesh, own_R);
  fmap::MapConfidence c =
      fmap::map_confidence(M.mesh, M.eigenvectors, M.mass, solver_M, R.mesh, solver_R, T, {}, options);
  c.flagged = c.value < options.warn_below;
  log::info(what + ": " + fmap::describe(c));
  if (c.flagged) {
    char threshold[32];
    std::snprintf(threshold, sizeof threshold, "%.2f", options.warn_below);
    log::warn(what + " is probably wrong: " + fmap::describe(c) + " is below " + section +
              ".confidence_warn_below = " + threshold +
              (c.orientation < options.orientation_good ? " (the map may be mirrored, in whole or in part)"
                                                        : " (parts of it are placed inconsistently)") +
              "; docs/confidence.md says what to try");
  }
  return c;
}

sampling::FpsResult farthest_points(const mesh::TriMesh& mesh, const sampling::FpsOptions& options) {
  if (options.metric == sampling::Metric::kEuclidean)
    return sampling::farthest_points_euclidean(mesh, options.num_samples, options.seed);
  auto solver = geodesic::make_solver(mesh, options.geodesic_method);
  return sampling::farthest_points_geodesic(*solver, options.num_samples, options.seed);
}

std::vector<int> labelling_from(const std::string& spec, int num_vertices, int num_labels, const TrainSection& section) {
  if (spec.empty() || spec == "identity") return {};
  return forest::read_labelling(spec, num_vertices, num_labels, section.label_base);
}

}  // namespace rfcorr::api
