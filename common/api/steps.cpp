#include "api/steps.hpp"

#include "forest/labelling.hpp"
#include "geodesic/solver.hpp"
#include "io/output.hpp"
#include "util/error.hpp"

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
  io::check_output_size(4.0 * double(ks.size()) * double(grid.energies.size()) * double(spectrum.num_vertices()),
                        "the WKS table (" + std::to_string(ks.size()) + " k x " + std::to_string(grid.energies.size()) +
                            " energies x " + std::to_string(spectrum.num_vertices()) + " vertices, float32)");
  return wks::compute_wks_table(spectrum.eigenvalues, spectrum.eigenvectors, spectrum.num_components, grid, ks,
                                options.normalisation);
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
