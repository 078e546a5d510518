#pragma once
// ZoomOut (Melzi, Ren, Rodola, Sharma, Wonka, Ovsjanikov, SIGGRAPH Asia 2019), from the paper's description:
// starting from a point map, alternate (1) the pull-back functional map of the current point map on the first
// k eigenpairs and (2) the point map that functional map encodes, growing k from k_start to k_end.
// It refines whatever it is given: from a partly mirrored map it may settle on the mirror.
//
// Speed: the intermediate steps only need a functional map, which a few thousand well-spread vertices of M
// determine as well as all of them (ZoomOut's own sub-sampling remark), so they map a seeded sample of M
// (num_samples) and fit C_RM by mass-weighted least squares on it; the last step maps every vertex. The
// searches are exact: a steepest-descent search over R's mesh stops in local minima of the oscillating
// high-frequency embedding (from the ground truth of TOSCA cat9 -> cat0 it ended at 81% within 0.05 instead
// of 99.8%).
#include <vector>

#include "fmap/confidence.hpp"
#include "config/options.hpp"
#include "fmap/functional_map.hpp"
#include "fmap/orientation.hpp"

namespace rfcorr::fmap {

/// The last step's search of every vertex of M among every vertex of R (refine.final_nearest).
enum class FinalNearest {
  kSurface,  ///< a descent along R's edges from the best points of a fine subset
  kExact,    ///< the backend of ZoomOutOptions::nearest
};
inline const config::EnumNames<FinalNearest>& final_nearest_names() {
  static const config::EnumNames<FinalNearest> names = {{"surface", FinalNearest::kSurface}, {"exact", FinalNearest::kExact}};
  return names;
}

/// Where rfcorr-refine decides the side of the map (refine.orientation_at).
enum class OrientationAt { kBefore, kAfter, kBoth };
inline const config::EnumNames<OrientationAt>& orientation_at_names() {
  static const config::EnumNames<OrientationAt> names = {
      {"before", OrientationAt::kBefore}, {"after", OrientationAt::kAfter}, {"both", OrientationAt::kBoth}};
  return names;
}

/// The "refine" config section.
struct ZoomOutOptions {
  int k_start = 20;  ///< first spectral size
  int k_end = 100;   ///< last spectral size (at most the number of eigenpairs)
  int step = 5;      ///< increase of k per iteration
  /// With orientation = global and a symmetry map, a refined map the confidence does not fully trust is
  /// refined again with orientation = local, and the map of higher confidence is kept: a region left on the
  /// mirror side comes back where the whole-map decision cannot move it (docs/orientation.md, section 4).
  bool orientation_retry = true;
  NearestMethod nearest = NearestMethod::kAuto;  ///< nearest-neighbour backend: auto (exact), kdtree, brute or surface
  FinalNearest final_nearest = FinalNearest::kSurface;
  int num_samples = 8000;  ///< vertices of each shape the intermediate steps use (0 or >= |V|: all)
  /// Where ZoomOut moved a vertex's target by at most this distance (Euclidean, in units of sqrt(Area(R)), as
  /// the errors are), the input's target is kept; one more step at k_end then smooths the merged map.
  /// 0: plain ZoomOut. The default 0.1 is measured in docs/regularisation.md.
  double keep_input_within = 0.1;
  /// A test shape that is a part of the reference (a cut or holed scan) is mapped onto a share rho of R's area,
  /// rho estimated as the share the input map's image covers (geodesic::covered_fraction). Where rho is below
  /// this, ZoomOut is partial: M's first ceil(rho k) eigenpairs against R's first k (a part's spectrum is
  /// denser by 1 / rho: Weyl's law), a rectangular functional map as in partial functional maps; at or above
  /// it, square as for whole shapes. 0: always square. Whole shapes' regularised maps cover 93-100% of the
  /// reference (TOSCA, FAUST_r pairs from one subject), so the threshold stays below them.
  double partial_below = 0.85;
  uint64_t seed = 1;       ///< seed of the sample
  OrientationOptions orientation;  ///< side decision (with --sym; fmap/orientation.hpp)
  OrientationAt orientation_at = OrientationAt::kBoth;
  ConfidenceOptions confidence;  ///< how the refined map's confidence is measured (keys confidence_*)
  void declare(config::OptionSet& s);
};

/// Refines a point map M -> R.
/// @param[in] T0      initial point map (|M| targets into R)
/// @param[in] phi_M   |M| x K basis of M (A-orthonormal)
/// @param[in] mass_M  |M| lumped mass
/// @param[in] phi_R   |R| x K basis of R
/// @param[out] C_RM   the last pull-back functional map (k_end x k_end; ceil(rho k_end) x k_end when partial), if not null
/// @param[in] mesh_R  R's mesh: its faces for the surface search (options.final_nearest, options.nearest; without
///                    the mesh every search is exact), its vertices for options.keep_input_within (which needs it)
/// @return the refined point map
std::vector<int> zoomout(const std::vector<int>& T0, const Basis& phi_M, const Eigen::VectorXd& mass_M,
                         const Basis& phi_R, const ZoomOutOptions& options, Eigen::MatrixXd* C_RM = nullptr,
                         const mesh::TriMesh* mesh_R = nullptr);

/// The share of R's area a map's image covers, as zoomout estimates a part's share (1 without R's mesh or when R
/// is a point cloud).
double image_share(const std::vector<int>& T, const mesh::TriMesh* mesh_R);

}  // namespace rfcorr::fmap
