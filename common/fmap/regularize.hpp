#pragma once
// The least-squares regularisation of paper Eq. 16 from the sparse matches: the distance maps of the matched
// points on both shapes (Eq. 13) projected on the bases (Eq. 14), one k x k solve, and the point maps of the
// functional map before and after (Fig. 2).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "fmap/confidence.hpp"
#include "config/options.hpp"
#include "fmap/functional_map.hpp"
#include "fmap/orientation.hpp"
#include "geodesic/solver.hpp"

namespace rfcorr::fmap {

/// The functions of the matched points in Eq. 16.
enum class LandmarkFunction {
  kDistance,  ///< the paper's d_p = d_M(p, .)
  kGaussian,  ///< exp(-d^2 / (2 width^2)), a bump around p, beyond the paper: see regularize.cpp
};
inline const config::EnumNames<LandmarkFunction>& landmark_function_names() {
  static const config::EnumNames<LandmarkFunction> names = {{"distance", LandmarkFunction::kDistance},
                                                            {"gaussian", LandmarkFunction::kGaussian}};
  return names;
}

/// The "fmap" config section.
struct RegularizeOptions {
  /// Size k of the functional map (fewer if the spectra hold fewer; 0 = all): spectra computed with more
  /// eigenpairs for ZoomOut leave Eq. 16 as it was.
  int num_eigenpairs = 100;
  /// mu of Eq. 16. The paper's mu = 1 acts on distances in its shapes' own units (TOSCA: sqrt(area) of a few
  /// hundred); on unit-area shapes the same balance needs a mu of that order (measured: docs/regularisation.md).
  double match_weight = 100.0;
  NearestMethod nearest = NearestMethod::kAuto;  ///< point-map conversion: auto (surface search), kdtree, brute (exact), surface
  LandmarkFunction landmark_function = LandmarkFunction::kGaussian;
  double landmark_width = 0.1;  ///< width of the gaussian landmark functions (unit-area shapes)
  bool pred_map = true;  ///< also convert C_pred to a point map (RegularizedMap::map_pred)
  OrientationOptions orientation;  ///< side decision of the regularised map (with --sym; fmap/orientation.hpp)
  /// rho of the orientation-preserving term (Ren et al. 2018) on the landmark functions' operators; 0 = off.
  double orientation_weight = 0;
  int orientation_eigenpairs = 40;  ///< k_o: the block of C the orientation term acts on
  ConfidenceOptions confidence;  ///< how the regularised map's confidence is measured (keys confidence_*)
  void declare(config::OptionSet& s);
};

/// Both functional maps and their point maps.
struct RegularizedMap {
  Eigen::MatrixXd C_pred;     ///< k x k, from the prediction (Eq. 8)
  Eigen::MatrixXd C_reg;      ///< k x k, Eq. 16 (equal to C_pred without matches)
  std::vector<int> map_pred;  ///< point map M -> R of C_pred (empty when options.pred_map is off)
  std::vector<int> map_reg;   ///< point map M -> R of C_reg
  double seconds_distance_maps = 0, seconds_solve = 0;
  double seconds_orientation_operators = 0;  ///< the orientation term's operators (options.orientation_weight)
  int orientation_iterations = 0;            ///< conjugate-gradient iterations of the orientation term
  double seconds_conversion = 0;       ///< point map of C_reg (the regularisation's own)
  double seconds_conversion_pred = 0;  ///< point map of C_pred (the "before" curve)
};

/// Regularises a predicted functional map with weighted sparse matches.
/// @param[in] C_pred    k_R x k_M predicted map (at least the size options ask for)
/// @param[in] phi_M, mass_M, phi_R, mass_R  bases and lumped masses of both shapes
/// @param[in] p, q, w   matched vertices of M and R with their weights
/// @param[in] solver_M, solver_R  distances on both shapes (may be null when there are no matches)
/// @param[in] mesh_M, mesh_R  the (oriented) meshes, needed when options.orientation_weight > 0
/// @param[in] distance_scale_M  factor on M's distances so that they agree with R's (SparseMatches::distance_scale:
///                    about sqrt(share) for a part of R scaled to unit area), so that the landmark bumps of both
///                    shapes have one width on the surface
RegularizedMap regularize(const Eigen::MatrixXd& C_pred, const Basis& phi_M, const Eigen::VectorXd& mass_M,
                          const Basis& phi_R, const Eigen::VectorXd& mass_R, const std::vector<int>& p,
                          const std::vector<int>& q, const std::vector<double>& w,
                          const geodesic::DistanceSolver* solver_M, const geodesic::DistanceSolver* solver_R,
                          const RegularizeOptions& options, const mesh::Faces* faces_R = nullptr,
                          const mesh::TriMesh* mesh_M = nullptr, const mesh::TriMesh* mesh_R = nullptr,
                          double distance_scale_M = 1);

}  // namespace rfcorr::fmap
