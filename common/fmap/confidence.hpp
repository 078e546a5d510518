#pragma once
// How much a point map M -> R can be trusted, without ground truth. Two things go wrong with maps, and each
// has a test that needs neither the truth nor a symmetry map:
//  * points sent to the wrong place: a map that is right keeps the geodesic distances among points (the
//    shapes of one class are nearly isometric), so among well-spread samples a of M most partners b satisfy
//    d_M(a, b) ~ d_R(T(a), T(b)). The fraction of sample pairs that agree falls with every misplaced
//    region, including one placed consistently within itself (a limb turned as a whole); the fraction of
//    samples agreeing with most others does not, once the right part is the larger;
//  * a whole map or a region mirrored: distances cannot see it (a mirror keeps them), the surface's
//    orientation can (orientation_score: +1 for a map that keeps the sides, -1 for a mirrored one).
// The confidence is their product: the pair agreement mapped linearly from `agreement_bad` (0) to
// `agreement_good` (1), scaled down as the orientation score falls from `orientation_good` to
// `orientation_bad`. docs/confidence.md has the measurements that set the defaults and the warning threshold.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "config/options.hpp"
#include "fmap/functional_map.hpp"
#include "geodesic/solver.hpp"
#include "mesh/mesh.hpp"

namespace rfcorr::fmap {

/// The keys "confidence_*" of the sections whose stages write maps (fmap, refine).
struct ConfidenceOptions {
  int num_samples = 64;          ///< farthest point samples of M at which the distances are compared
  double tolerance = 0.05;       ///< |d_M - d_R| allowed, in sqrt(area) units (unit-area shapes)...
  double relative_tolerance = 0.15;  ///< ... plus this fraction of the distance (non-isometric classes)
  double agreement_good = 1.0;       ///< pair agreement at and above which the distances count as kept
  double agreement_bad = 0.75;       ///< pair agreement at and below which the map counts as wrong (confidence 0)
  double orientation_good = 0.3;     ///< orientation score at and above which the sides count as kept
  double orientation_bad = -0.1;     ///< score at and below which the map counts as mirrored (confidence 0)
  double warn_below = 0.7;           ///< the stages warn on stderr when a map's confidence is lower (docs/confidence.md)
  int orientation_smoothing = 30;    ///< eigenpairs the orientation score smooths the mapped positions on
  /// A part of the target (a cut or holed scan) is enlarged by 1 / sqrt(its share) at unit area, so its
  /// distances are too long and a right map of it would count as wrong. For a test shape whose boundary is
  /// longer than the target's by more than part_boundary (unit-area lengths, as gtmatch.scale_search_boundary),
  /// M's distances are compared at the factor in 1, 0.95, ... part_scale_min that agrees best. 1: never.
  double part_scale_min = 0.6;
  double part_boundary = 0.1;  ///< see part_scale_min
  void declare(config::OptionSet& s);
};

/// What the confidence of a map is made of.
struct MapConfidence {
  double value = 0;            ///< in [0, 1]: the agreement factor x the orientation factor
  double consistency = 0;      ///< fraction of the samples whose distances agree with most partners
  double pair_agreement = 0;   ///< fraction of all sample pairs whose distances agree
  double distortion = 0;       ///< mean |d_M - d_R| over the sample pairs (sqrt(area) units; finer than the
                               ///< fractions for telling two good maps of one pair apart)
  double orientation = 0;      ///< global orientation score of the map, in [-1, 1]
  double distance_scale = 1;   ///< the factor on M's distances they were compared at (below 1 for a part)
  int num_samples = 0;
  bool flagged = false;        ///< value < the warn_below it was judged by: reported as probably wrong
};

/// The confidence of a point map.
/// @param[in] M, R            the meshes (unit area, oriented as the spectrum stage leaves them)
/// @param[in] phi_M, mass_M   M's basis and mass (the orientation score's smoothing)
/// @param[in] solver_M, solver_R  distances on both shapes
/// @param[in] T               the map, one vertex of R per vertex of M
/// @param[in] samples         vertices of M to compare distances at (e.g. farthest point samples); the first
///                            options.num_samples are used
/// @param[in] options         tolerances and the orientation factor's range
MapConfidence map_confidence(const mesh::TriMesh& M, const Basis& phi_M, const Eigen::VectorXd& mass_M,
                             const geodesic::DistanceSolver& solver_M, const mesh::TriMesh& R,
                             const geodesic::DistanceSolver& solver_R, const std::vector<int>& T,
                             const std::vector<int>& samples, const ConfidenceOptions& options);

/// The same from distances already computed: D_M among the samples, D_R among their images.
/// @param[in] D_M, D_R      S x S
/// @param[in] orientation   the map's global orientation score
/// @param[in] scale_min     M's distances are compared at the factor in 1, 0.95, ... scale_min whose pair
///                          agreement is highest (1: as they are)
MapConfidence confidence_from_distances(const Eigen::MatrixXd& D_M, const Eigen::MatrixXd& D_R, double orientation,
                                        const ConfidenceOptions& options, double scale_min = 1);

/// Which of several maps of one matching (M -> R, their confidences computed at the same samples of M) to
/// trust most, without ground truth: among the maps whose value is within `tie` of the highest, the one of the
/// lowest distortion (the value saturates at 1 for good maps; the distortion still tells them apart).
/// @param[in] candidates  one confidence per map (at least one)
/// @param[in] tie         values this close to the highest count as equal
/// @return the index of the map to keep (the first of equals)
size_t most_trusted(const std::vector<MapConfidence>& candidates, double tie);

/// One line for logs and summaries: "confidence 0.93 (pairs agreeing 0.98, orientation +0.81, distortion 0.021)".
std::string describe(const MapConfidence& c);

}  // namespace rfcorr::fmap
