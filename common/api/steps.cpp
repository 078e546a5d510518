#include "api/steps.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

#include "fmap/orientation.hpp"
#include "forest/labelling.hpp"
#include "mesh/geometry.hpp"
#include "spectral/mesh_input.hpp"
#include "geodesic/solver.hpp"
#include "mesh/read.hpp"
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
  const int K = options.num_eigenpairs > 0 ? std::min(options.num_eigenpairs, spectrum.num_eigenpairs())
                                           : spectrum.num_eigenpairs();
  const Eigen::VectorXd eigenvalues = spectrum.eigenvalues.head(K);
  const Eigen::MatrixXd eigenvectors = spectrum.eigenvectors.leftCols(K);
  const Eigen::VectorXi ks = wks::resolve_k_values(options, K, spectrum.num_components, name);
  const wks::EnergyGrid grid = wks::resolve_energy_grid(options, eigenvalues, spectrum.num_components);
  const auto pairs = wks::resolve_orientation_pairs(options, int(grid.energies.size()));
  const double rows = double(ks.size()) * double(grid.energies.size()) + double(pairs.rows());
  // The eigenvectors' rows, not the mesh's: a spectrum given as bare eigenpairs (rfcorr.wks) has no mesh.
  const double vertices = double(spectrum.eigenvectors.rows());
  io::check_output_size(4.0 * rows * vertices,
                        "the WKS table (" + std::to_string(ks.size()) + " k x " + std::to_string(grid.energies.size()) +
                            " energies + " + std::to_string(pairs.rows()) + " orientation rows, x " +
                            std::to_string(spectrum.eigenvectors.rows()) + " vertices, float32)",
                        "wks.num_energies, wks.k_values or wks.orientation_energies");
  wks::WksTable table =
      wks::compute_wks_table(eigenvalues, eigenvectors, spectrum.num_components, grid, ks, options.normalisation);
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
  const int smoothing = std::min(options.orientation_smoothing, K);
  const Eigen::MatrixXd orientation =
      fmap::pseudo_scalar_rows(spectrum.mesh, functions, columns, eigenvectors, spectrum.mass, smoothing);
  table.values.conservativeResize(table.num_wks_features() + pairs.rows(), Eigen::NoChange);
  table.values.bottomRows(pairs.rows()) = orientation.cast<float>();
  table.orientation_pairs = pairs;
  table.orientation_smoothing = smoothing;
  return table;
}

bool may_be_part(const spectral::Spectrum& M, const spectral::Spectrum& R, double boundary, double* extra) {
  const bool cloud = M.point_cloud() || R.point_cloud();
  const double longer = cloud ? 0.0 : mesh::extra_boundary_length(M.mesh, R.mesh);
  if (extra) *extra = longer;
  return !cloud && longer > boundary;
}

const geodesic::DistanceSolver& confidence_solver(const geodesic::DistanceSolver* given, const mesh::TriMesh& mesh,
                                                 std::unique_ptr<geodesic::DistanceSolver>& own) {
  // The heat method whatever geodesics.method says: 2 x 64 sources need no exact distances, and it runs on
  // point clouds' local triangles and on degenerate meshes alike.
  if (given && given->method() == geodesic::Method::kHeat) return *given;
  own = geodesic::make_solver(mesh, geodesic::Method::kHeat);
  return *own;
}

fmap::MapConfidence measure_point_map_confidence(const spectral::Spectrum& M, const spectral::Spectrum& R,
                                                 const std::vector<int>& T, const fmap::ConfidenceOptions& options,
                                                 const geodesic::DistanceSolver* heat_M,
                                                 const geodesic::DistanceSolver* heat_R) {
  std::unique_ptr<geodesic::DistanceSolver> own_M, own_R;
  const geodesic::DistanceSolver& solver_M = confidence_solver(heat_M, M.mesh, own_M);
  const geodesic::DistanceSolver& solver_R = confidence_solver(heat_R, R.mesh, own_R);
  fmap::ConfidenceOptions used = options;
  if (!may_be_part(M, R, options.part_boundary)) used.part_scale_min = 1;
  fmap::MapConfidence c =
      fmap::map_confidence(M.mesh, M.eigenvectors, M.mass, solver_M, R.mesh, solver_R, T, {}, used);
  c.flagged = c.value < options.warn_below;
  return c;
}

void report_confidence(const fmap::MapConfidence& c, const fmap::ConfidenceOptions& options,
                       const std::string& section, const std::string& what) {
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
}

fmap::MapConfidence point_map_confidence(const spectral::Spectrum& M, const spectral::Spectrum& R,
                                         const std::vector<int>& T, const fmap::ConfidenceOptions& options,
                                         const std::string& section, const std::string& what,
                                         const geodesic::DistanceSolver* heat_M,
                                         const geodesic::DistanceSolver* heat_R) {
  const fmap::MapConfidence c = measure_point_map_confidence(M, R, T, options, heat_M, heat_R);
  report_confidence(c, options, section, what);
  return c;
}

sampling::FpsResult farthest_points(const mesh::TriMesh& mesh, const sampling::FpsOptions& options) {
  if (options.metric == sampling::Metric::kEuclidean)
    return sampling::farthest_points_euclidean(mesh, options.num_samples, options.seed);
  auto solver = geodesic::make_solver(mesh, options.geodesic_method);
  return sampling::farthest_points_geodesic(*solver, options.num_samples, options.seed);
}

bool is_common_point_file(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".vts";
}

std::vector<int> labelling_from(const std::string& spec, int num_vertices, int num_labels, const TrainSection& section,
                                const std::string& points_hint) {
  if (spec.empty() || spec == "identity") return {};
  if (is_common_point_file(spec))
    throw UsageError(spec + ": a common-point file (line k names the shape's own vertex at common point k), not a "
                     "labelling (one label per vertex): " + points_hint);
  return forest::read_labelling(spec, num_vertices, num_labels, section.label_base);
}

correspondence::PointPairs read_correspondence(const CorrespondenceFiles& files, int num_shape, int num_reference,
                                               const correspondence::LabelsOptions& options) {
  using namespace correspondence;
  if (files.pairs.empty()) {
    const CommonPoints a = read_common_points(files.points, num_shape, options.base);
    const CommonPoints r = read_common_points(files.reference_points, num_reference, options.base, long(a.size()));
    return pair_common_points(a, r, {}, files.points, files.reference_points);
  }
  return read_vertex_pairs(files.pairs, num_shape, num_reference, options.base);
}

std::vector<int> labels_from_correspondence(const mesh::TriMesh& shape, const correspondence::PointPairs& pairs,
                                            const correspondence::LabelsOptions& options, const std::string& name) {
  std::vector<int> labels = correspondence::labels_from_pairs(pairs, shape.num_vertices());
  int covered = 0;
  for (int l : labels) covered += l >= 0;
  const int filled =
      options.uncovered == correspondence::Uncovered::kNearest ? correspondence::fill_from_nearest(shape, labels) : 0;
  log::info(name + ": " + std::to_string(covered) + " of " + std::to_string(shape.num_vertices()) +
            " vertices named by " + std::to_string(pairs.size()) + " correspondences; " + std::to_string(filled) +
            " labelled from the nearest named vertex, " + std::to_string(shape.num_vertices() - covered - filled) +
            " unlabelled");
  return labels;
}

mesh::TriMesh read_labelled_shape(const std::string& path) {
  if (!spectral::is_hdf5_path(path)) {
    mesh::TriMesh m = mesh::read_mesh(path);
    if (m.is_point_cloud()) {
      if (!m.V.allFinite()) throw InputError(path, "", "a point cloud with non-finite coordinates");
      return m;
    }
  }
  return spectral::load_mesh(path);
}

void write_labelling(const std::string& path, const std::vector<int>& labels, const std::string& program) {
  io::TextOutput out(path);
  out << "# " << program << ": label (0-based vertex of the reference) of each vertex, -1 = unlabelled\n";
  for (int l : labels) out << l << "\n";
  out.commit();
}

}  // namespace rfcorr::api
