#pragma once
// Training-time augmentation by another build: a labelled shape stretched along its principal axes (taller,
// wider, thinner) keeps its labels, since every vertex stays where it was on the surface, while its wave kernel
// signatures change as another subject's of the class would. A forest trained on such copies learns features
// that hold across builds (docs/forest.md, "Training on stretched copies").
#include <Eigen/Core>
#include <array>
#include <string>

#include "mesh/mesh.hpp"

namespace rfcorr::mesh {

/// The principal axes of a vertex set (the eigenvectors of its covariance about the centroid, columns ordered
/// by decreasing spread, right-handed).
Eigen::Matrix3d principal_axes(const Vertices& V);

/// Scales V about its centroid by factors[i] along principal axis i (principal_axes); the faces are untouched.
/// @param[in,out] V        the vertices
/// @param[in] factors      one positive factor per axis (1, 1, 1 leaves V as it is)
void stretch_along_principal_axes(Vertices& V, const std::array<double, 3>& factors);

/// The factors of copy `copy` of the shape `name`, from the seed, the name and the copy alone (the same copies
/// whatever else is trained): along the first principal axis (a body's length or height) a factor drawn
/// log-uniformly in [1 / max_length, max_length]; along the other two (its girth) one factor drawn in
/// [1 / max_girth, max_girth], each axis's then varied by up to 5%. Another build is mostly thicker or thinner
/// across, and a little longer or shorter: stretching the three axes independently also flattens a body, which
/// no subject is, and measured worse.
/// @param[in] seed        the augmentation seed
/// @param[in] name        the shape's name (e.g. "tr_reg_003")
/// @param[in] copy        1, 2, ...
/// @param[in] max_girth   >= 1
/// @param[in] max_length  >= 1
std::array<double, 3> stretch_factors(std::uint64_t seed, const std::string& name, int copy, double max_girth,
                                      double max_length);

/// Parses "1.07,0.94,1.12" (rfcorr-spectrum --stretch).
/// @throws UsageError naming `what` unless it is three positive finite numbers
std::array<double, 3> parse_stretch(const std::string& text, const std::string& what);

/// "1.070,0.940,1.120": the factors as the plans pass them (three decimals, what parse_stretch reads back).
std::string format_stretch(const std::array<double, 3>& factors);

}  // namespace rfcorr::mesh
