#pragma once
// The work folder of rfcorr-match: the intermediate artifacts (spectra, WKS tables, the forest), each under a
// name that carries a key of everything it depends on (the input files' content and the config sections that
// make it), so that a second call with the same inputs and options reads them instead of computing them, and a
// changed input or option makes a new file beside the old one rather than reusing a stale one. The files are
// ordinary stage artifacts (docs/artifacts.md): rfcorr-predict, rfcorr-fmap, h5py read them as they read the
// stages' own.
#include <nlohmann/json.hpp>
#include <array>
#include <string>
#include <vector>

#include "api/steps.hpp"
#include "forest/forest.hpp"
#include "spectral/spectrum.hpp"
#include "symmetry/symmetry.hpp"
#include "wks/wks_table.hpp"

namespace rfcorr::api {

/// A 16-hex-digit key of a text (FNV-1a 64, the hash of docs/artifacts.md applied to the text).
std::string text_key(const std::string& text);

/// A shape's cached spectrum and WKS table.
struct CachedShape {
  std::string name;           ///< the mesh file's stem
  std::string mesh_path;
  std::string spectrum_path;  ///< in the work folder
  std::string wks_path;
  std::string key;            ///< of the WKS table (mesh content + spectrum and wks sections)
  spectral::Spectrum spectrum;
  wks::WksTable wks;
};

/// What the cache functions record and report.
struct CacheContext {
  std::string work_dir;    ///< created when missing
  std::string program;     ///< written as the artifacts' `stage`
  bool reused = false;     ///< set by each call: whether it read the artifact instead of computing it
};

/// The spectrum and WKS table of a mesh file: read from the work folder when there, else computed as
/// rfcorr-spectrum and rfcorr-wks compute them and written there (atomically).
/// @param[in] mesh_path  the mesh file
/// @param[in] spectrum_options, wks_options  the sections
/// @param[in,out] context  the work folder; context.reused tells whether both were read
/// @param[in] stretch  factors to stretch the mesh by along its principal axes first (a training copy,
///                     train.augment; rfcorr-spectrum --stretch), or 1, 1, 1
CachedShape cached_shape(const std::string& mesh_path, const spectral::SpectrumOptions& spectrum_options,
                         const wks::WksOptions& wks_options, CacheContext& context,
                         const std::array<double, 3>& stretch = {1, 1, 1});

/// The forest of training shapes with their labellings ("identity" or a labelling file, as rfcorr-train's
/// --labels): read from the work folder when trained before on the same tables, labellings and "train"
/// section, else trained and written there.
/// @param[in] shapes     the training shapes (their WKS tables and keys)
/// @param[in] labelling  one per shape ("identity" or a file), or empty for all identity
/// @param[in] section    the "train" section
/// @param[out] forest_path  the artifact's path
forest::Forest cached_forest(const std::vector<const CachedShape*>& shapes, const std::vector<std::string>& labelling,
                             const TrainSection& section, CacheContext& context, std::string* forest_path);

/// The labelling of a training mesh from its correspondence files as rfcorr-labels writes it (read_correspondence,
/// labels_from_correspondence), in the work folder as `<stem>.<key>.labels.txt`, the key of the mesh's, the
/// files' and the reference's content and the "labels" section: read from there when made before.
/// @param[in] mesh_path       the training mesh (as rfcorr-labels --mesh)
/// @param[in] reference_path  the reference mesh (its vertices are the labels)
/// @param[in] num_reference   its vertex count
/// @return the labelling file's path (for rfcorr-train's --labels, train.label_base 0)
std::string cached_labelling(const std::string& mesh_path, const std::string& reference_path, int num_reference,
                             const CorrespondenceFiles& files, const correspondence::LabelsOptions& options,
                             CacheContext& context);

/// The symmetry map of a shape as the pipelines compute a shape's own (rfcorr-symmetry on its spectrum
/// artifact: symmetry::compute_symmetry on the spectrum's unit-area mesh), read from the work folder when
/// computed before from the same spectrum and "symmetry" section, else computed and written there.
/// @param[in] shape    a cached shape (its spectrum)
/// @param[in] options  the "symmetry" section
/// @return the symmetry artifact's path (read it with eval::read_symmetry_with_quality)
std::string cached_symmetry(const CachedShape& shape, const symmetry::SymmetryOptions& options, CacheContext& context);

}  // namespace rfcorr::api
