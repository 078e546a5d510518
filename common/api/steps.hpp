#pragma once
// The stages' bodies as library calls on data in memory, for the fronts that do not go through files
// (the Python module, rfcorr-match): each function computes exactly what its stage writes, from the same
// options structs (so the same config keys and defaults), and raises the stages' errors.
//
// rfcorr-wks, rfcorr-fps and rfcorr-train call them too; tests/python compares the Python calls with the
// stages' artifacts bit for bit.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "config/options.hpp"
#include "correspondence/correspondence.hpp"
#include "fmap/confidence.hpp"
#include "geodesic/solver.hpp"
#include "forest/forest.hpp"
#include "mesh/mesh.hpp"
#include "mesh/stretch.hpp"
#include "sampling/fps.hpp"
#include "spectral/spectrum.hpp"
#include "wks/wks.hpp"

namespace rfcorr::api {

/// The spectrum as rfcorr-spectrum writes it and every later stage reads it back: the eigenvectors rounded
/// to float32 (the artifact's type), so that WKS tables, forests and maps computed from it in memory are
/// those the stages compute from the file.
/// @param[in] mesh     the mesh as read (any scale)
/// @param[in] options  the "spectrum" section
/// @param[in] name     the mesh's name, for messages
/// @throws InputError naming `name` when the mesh cannot have a Laplacian, NumericalError when the solver fails
spectral::Spectrum stored_spectrum(const mesh::TriMesh& mesh, const spectral::SpectrumOptions& options,
                                   const std::string& name);

/// Rounds a spectrum's eigenvectors to float32 in place, as writing and reading its artifact does.
void round_as_stored(spectral::Spectrum& spectrum);

/// The WKS table rfcorr-wks computes from a spectrum.
/// @param[in] spectrum  e.g. from stored_spectrum or spectral::read_spectrum
/// @param[in] options   the "wks" section (the descriptors use the spectrum's first wks.num_eigenpairs)
/// @param[in] name      the spectrum's name, for messages about k values that do not fit it
/// @throws UsageError naming the key for options out of range or a table above the output size limit
///         (io::check_output_size), InputError for k values beyond the spectrum
wks::WksTable wks_table(const spectral::Spectrum& spectrum, const wks::WksOptions& options, const std::string& name);

/// Whether M may be a part of R (a cut or holed scan), as the game's scale search and the confidence ask:
/// M's boundary is longer than R's by more than `boundary` (unit-area lengths). A point cloud never is: the
/// local triangles of its Laplacian leave boundary edges everywhere.
/// @param[in] M, R      the spectra of the test shape and of the target
/// @param[in] boundary  gtmatch.scale_search_boundary or the confidence_part_boundary key
/// @param[out] extra    when not null, M's boundary length minus R's (0 for a point cloud)
bool may_be_part(const spectral::Spectrum& M, const spectral::Spectrum& R, double boundary, double* extra = nullptr);

/// How far a point map M -> R can be trusted without ground truth (fmap::map_confidence on heat-method
/// distances among farthest point samples of M), logged as information, and a warning on stderr naming `what`
/// when it is below options.warn_below: a map that is probably wrong says so.
/// @param[in] M, R     the spectra of the test shape and of the target (their unit-area meshes and bases)
/// @param[in] T        the map, one vertex of R per vertex of M
/// @param[in] options  the confidence_* keys of `section`
/// @param[in] section  the config section the keys belong to ("fmap", "refine"), for the warning
/// @param[in] what     what the map is, for the messages (e.g. "M.spectrum.h5 -> R.spectrum.h5: the refined map")
/// @param[in] heat_M, heat_R  the caller's heat-method solvers of M and R, when it has them (otherwise, or
///                            for solvers of another method, they are set up here)
fmap::MapConfidence point_map_confidence(const spectral::Spectrum& M, const spectral::Spectrum& R,
                                         const std::vector<int>& T, const fmap::ConfidenceOptions& options,
                                         const std::string& section, const std::string& what,
                                         const geodesic::DistanceSolver* heat_M = nullptr,
                                         const geodesic::DistanceSolver* heat_R = nullptr);

/// The distance solver the confidence uses on `mesh`: `given` when it is a heat-method solver, otherwise one set
/// up in `own` (a caller that measures several maps of one pair sets them up once).
const geodesic::DistanceSolver& confidence_solver(const geodesic::DistanceSolver* given, const mesh::TriMesh& mesh,
                                                 std::unique_ptr<geodesic::DistanceSolver>& own);

/// point_map_confidence without the messages (its `flagged` set all the same), for a caller that compares
/// candidate maps before it reports the one it keeps (report_confidence).
fmap::MapConfidence measure_point_map_confidence(const spectral::Spectrum& M, const spectral::Spectrum& R,
                                                 const std::vector<int>& T, const fmap::ConfidenceOptions& options,
                                                 const geodesic::DistanceSolver* heat_M = nullptr,
                                                 const geodesic::DistanceSolver* heat_R = nullptr);

/// The messages of point_map_confidence for a confidence already measured.
void report_confidence(const fmap::MapConfidence& c, const fmap::ConfidenceOptions& options,
                       const std::string& section, const std::string& what);

/// The farthest point samples rfcorr-fps computes (Euclidean or geodesic, as options.metric says).
/// @param[in] mesh     the mesh (rfcorr-match and the pipelines sample the spectrum's unit-area mesh)
/// @param[in] options  the "fps" section
/// @throws UsageError for a metric or method that does not exist or a count out of range
sampling::FpsResult farthest_points(const mesh::TriMesh& mesh, const sampling::FpsOptions& options);

/// Config section "train": the forest's options and how the labels are read (the declaration of
/// rfcorr-train's section, here so that every front that trains shares it).
struct TrainSection {
  forest::TrainOptions forest;
  int num_labels = 0;
  int label_base = 0;
  int pieces = 1;
  int augment = 0;
  double augment_girth = 1.2;
  double augment_length = 1.08;
  int augment_seed = 1;

  void declare(config::OptionSet& s) {
    forest.declare(s);
    s.add("num_labels", &num_labels,
          "size of the label set L; 0 = the vertex count of the first training shape (the canonical shape)")
        .at_least(0);
    s.add("label_base", &label_base, "index base (0 or 1) of the numbers in --labels files").base();
    s.add("pieces", &pieces,
          "for rfcorr-plan: train each forest in this many calls of --trees ranges (e.g. on several cluster "
          "nodes), joined by --merge into the same forest; 1 = one call. A single rfcorr-train call ignores it")
        .at_least(1);
    s.add("augment", &augment,
          "for rfcorr-plan: train also on this many copies of each labelled shape, each stretched along its "
          "principal axes (another build, the same labels); 0 = none. A single rfcorr-train call ignores it")
        .at_least(0);
    s.add("augment_girth", &augment_girth,
          "a copy's factor across its second and third principal axes (its girth) is drawn log-uniformly in "
          "[1 / this, this], each axis's then varied by up to 5%")
        .at_least(1);
    s.add("augment_length", &augment_length,
          "a copy's factor along its first principal axis (its length or height) is drawn log-uniformly in "
          "[1 / this, this]")
        .at_least(1);
    s.add("augment_seed", &augment_seed, "seed of the copies' factors (with the shape's name and the copy)").at_least(0);
  }
  /// The stretch factors of copy `copy` (1, 2, ..., augment) of the training shape `name`: what the plans and
  /// rfcorr-match both train on (mesh::stretch_factors with this section's seed and ranges).
  std::array<double, 3> copy_factors(const std::string& name, int copy) const {
    return mesh::stretch_factors(std::uint64_t(augment_seed), name, copy, augment_girth, augment_length);
  }
  /// |L|: num_labels, or the vertex count of the first training shape when it is 0.
  int resolved_num_labels(int first_shape_vertices) const {
    return num_labels > 0 ? num_labels : first_shape_vertices;
  }
};

/// A labelling given by name as rfcorr-train takes it: "identity" (or empty) is the identity, anything else a
/// labelling file (forest::read_labelling, with the section's label_base).
/// @param[in] points_hint  how the caller's front takes common-point files (e.g. "give it to --train-points, with
///                         the reference's to --reference-points"), for the refusal of one given as a labelling
/// @return the labels (empty = identity)
/// @throws UsageError naming the file and points_hint for a common-point file (is_common_point_file)
std::vector<int> labelling_from(const std::string& spec, int num_vertices, int num_labels, const TrainSection& section,
                                const std::string& points_hint = "label the shape from it with rfcorr-labels --points");

/// Whether a file is a common-point file (FAUST_r's NAME.vts: line k names the shape's own vertex at common
/// point k): one index per line like a labelling, but indices of the shape, not labels, so read as a labelling
/// it gives wrong labels without an error whenever its length happens to be the shape's vertex count.
bool is_common_point_file(const std::string& path);

/// The correspondence files a training shape is labelled from when it does not share the reference's mesh
/// (rfcorr-labels): both shapes' common points, or pairs.
struct CorrespondenceFiles {
  std::string points, reference_points;  ///< line k of each: the shape's / the reference's vertex at point k
  std::string pairs;                     ///< or 'shape-vertex reference-vertex' per line
};

/// Reads the point pairs of a shape and the reference from their correspondence files, as rfcorr-labels reads
/// them (correspondence::read_common_points with the point counts checked against each other, or
/// read_vertex_pairs), with the "labels" section's base.
/// @throws InputError "FILE: line N: ..." for indices out of range, counts that differ, malformed lines
correspondence::PointPairs read_correspondence(const CorrespondenceFiles& files, int num_shape, int num_reference,
                                               const correspondence::LabelsOptions& options);

/// rfcorr-labels' labelling of a shape from point pairs: each named vertex labelled by its reference vertex
/// (the first pair naming it), the others as labels.uncovered says (the nearest named vertex, or -1); the
/// counts logged as information.
/// @param[in] shape  the shape (its edges, or its points' neighbours for a point cloud, for the nearest fill)
/// @param[in] name   the shape's name for the log
std::vector<int> labels_from_correspondence(const mesh::TriMesh& shape, const correspondence::PointPairs& pairs,
                                            const correspondence::LabelsOptions& options, const std::string& name);

/// A shape for labelling as rfcorr-labels reads --mesh: a mesh file, a point cloud (a file without faces: its
/// labels need its points only) or a spectrum artifact's mesh.
mesh::TriMesh read_labelled_shape(const std::string& path);

/// Writes a labelling as rfcorr-labels does (text, one 0-based label per line, -1 = unlabelled, a '#' header;
/// rfcorr-train --labels with train.label_base 0 reads it).
void write_labelling(const std::string& path, const std::vector<int>& labels, const std::string& program);

}  // namespace rfcorr::api
