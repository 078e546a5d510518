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
  double seconds_total = 0;
};

/// Writes a refined map artifact's datasets and attributes into `root`.
void write_refined_map(const io::Group& root, const RefinedMap& refined);

}  // namespace rfcorr::fmap
