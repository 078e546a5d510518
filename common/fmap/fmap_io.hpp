#pragma once
// The functional-map artifact (kind "fmap", docs/artifacts.md): what rfcorr-fmap computes. Layout: /C_pred and
// /C float64 [k, k] (the predicted and the regularised functional map), /map (the regularised point map),
// /map_pred (C_pred's, when computed) and /map_forest (the forest's most likely labels'), int32 [|M|]
// indices of R; attributes: the matches used, timings and the orientation scores. The point maps are read by
// name (fmap/map_io.hpp read_point_map, eval::read_map).
#include <vector>

#include "fmap/orientation.hpp"
#include "fmap/regularize.hpp"
#include "io/hdf5.hpp"

namespace rfcorr::fmap {

/// What an fmap artifact records beside the regularisation's maps.
struct FmapRecord {
  std::vector<int> map_forest;        ///< the most likely labels' point map M -> R
  int num_matches = 0;
  bool reference_free = false;        ///< R is a second unseen shape (Sec. 3.2)
  double seconds_solver_setup = 0;
  bool orientation_term = false;      ///< fmap.orientation_weight > 0: its operators' time and iterations
  /// The side decision (with a symmetry map, `side_decided`) or, without one, the map's orientation score in
  /// side.score_after.
  SideDecision side;
  bool side_decided = false;
  double seconds_orientation = 0;
  MapConfidence confidence;           ///< of the regularised map /map
  double seconds_total = 0;
};

/// Writes the maps and the record into `root` (an ArtifactWriter's root).
/// @param[in] root    where to write
/// @param[in] maps    the regularisation's functional and point maps and its timings
/// @param[in] record  the rest
void write_fmap(const io::Group& root, const RegularizedMap& maps, const FmapRecord& record);

}  // namespace rfcorr::fmap
