#pragma once
// Point maps in artifacts: the map artifact (kind "map", docs/artifacts.md) of rfcorr-refine (ZoomOut's
// refinement: /map int32 [|M|], /C float64 [k, k] the last pull-back map, and the orientation scores of the
// side decisions) and rfcorr-compose (/map), and the point-map datasets of any artifact (/map, /map_forest,
// ... of an fmap artifact) as the stages that refine, compose or show them read them.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "fmap/confidence.hpp"
#include "fmap/orientation.hpp"
#include "io/hdf5.hpp"
#include "mesh/mesh.hpp"

namespace rfcorr::fmap {

/// Writes a point map as an int32 dataset.
void write_point_map(const io::Group& root, const std::string& name, const std::vector<int>& map);

/// Reads the point map `dataset` (int32 [n]) of an artifact of any kind.
/// @param[in] path        the file
/// @param[in] dataset     e.g. "map", "map_forest"
/// @param[in] num_source  its length must be this (-1: any)
/// @param[in] num_target  every entry must be a vertex 0..num_target-1 of the reference (-1: not checked)
/// @throws InputError naming the file: "has no dataset 'X'", a length other than num_source, and
///         "/X entry m: target T is not a vertex of the reference"
std::vector<int> read_point_map(const std::string& path, const std::string& dataset, long num_source = -1,
                                int num_target = -1);

/// Records in an artifact of point maps M -> N what identifies N, the mesh they go to: attributes
/// target_num_vertices, target_num_faces, target_connectivity (sampling::connectivity_fingerprint, as fps
/// artifacts record their mesh) and target_shape (shape_signature), so that an evaluation against another
/// mesh is refused rather than scored.
void write_map_target(const io::Group& root, const mesh::TriMesh& target);

/// A number that identifies a mesh's geometry whatever its scale, position and rotation (the pipeline's unit-
/// area spectrum artifact and the mesh file agree) but that another pose of the same connectivity changes: the
/// mean distance of 16 spread vertices from the vertices' centroid, over sqrt(area). 0 without faces.
double shape_signature(const mesh::TriMesh& mesh);

/// Checks that the maps of `path` go to `target` when the artifact records their target (write_map_target):
/// InputError naming the file, both vertex counts (or connectivities, or shapes) and `target_name` otherwise.
/// Text maps and artifacts without the record are not checked.
void check_map_target(const std::string& path, const mesh::TriMesh& target, const std::string& target_name);

/// Writes a map's confidence as attributes of `root`: confidence (the value), confidence_consistency,
/// confidence_pair_agreement, confidence_distortion, confidence_orientation, confidence_samples.
void write_confidence(const io::Group& root, const MapConfidence& c);

/// Reads what write_confidence wrote.
/// @return false (and `c` untouched) when the artifact has no confidence (written before it existed, or by a
///         stage that does not measure it)
bool read_confidence(const io::Group& root, MapConfidence& c);

/// The confidence of the point map `dataset` of the file `path`, when it has one.
/// @return false for a text map, a dataset other than /map, or an artifact without a confidence
bool read_map_confidence(const std::string& path, const std::string& dataset, MapConfidence& c);

/// What rfcorr-refine writes: the refined map and how it was got.
struct RefinedMap {
  std::vector<int> map;  ///< M -> R
  Eigen::MatrixXd C;     ///< ZoomOut's last pull-back functional map
  bool oriented = false;  ///< the side was decided (a symmetry map was given, refine.orientation not none)
  SideDecision before, after;  ///< the decisions before and after ZoomOut (zero when not taken)
  MapConfidence confidence;    ///< of `map`
  bool retried = false;        ///< refined again with the local side decision (refine.orientation_retry)
  bool took_local = false;     ///< ... and that map kept
  double seconds_total = 0;
};

/// Writes a refined map artifact's datasets and attributes into `root`.
void write_refined_map(const io::Group& root, const RefinedMap& refined);

}  // namespace rfcorr::fmap
