#pragma once
// Orientation: what tells a map from its mirror image. Intrinsic descriptors (WKS, the forest's labels,
// geodesic distances) are the same at a point of a symmetric shape and at its mirror point, so a map and its
// mirror are equally good for them. On a consistently oriented surface (mesh/orient.hpp) the normal n gives
// the tangent planes a sense of rotation, which a reflection reverses:
//  * the orientation operator of a function g (Ren, Poulenard, Wonka, Ovsjanikov 2018):
//      O_g(f) = <n, grad f x grad g>,
//    linear in f, a pseudo-scalar: on the mirror image (x -> -x, faces reversed) it changes sign. An
//    orientation-preserving map commutes with the operators of corresponding descriptors, C O^M_g = O^R_g' C;
//    a reversing one anti-commutes.
//  * the orientation score of a point map T: M -> R: the mapped surface T(M) (M's faces on R's positions,
//    smoothed in M's basis) against R's own normals at the images: +1 for a map that keeps the sides, -1 for
//    a mirrored one, per vertex for a map with mirrored limbs. It needs neither descriptors nor a symmetry map.
// docs/orientation.md has the equations and the measurements.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "config/options.hpp"
#include "fmap/functional_map.hpp"
#include "mesh/mesh.hpp"

namespace rfcorr::fmap {

/// Unit face normals (#F x 3, from the vertex order) and face areas.
void face_normals(const mesh::TriMesh& mesh, Eigen::MatrixXd& normals, Eigen::VectorXd& areas);

/// Area-weighted unit vertex normals (#V x 3); a vertex without faces gets 0.
Eigen::MatrixXd vertex_normals(const mesh::TriMesh& mesh);

/// The gradient of the piecewise-linear function f on each face (#F x 3, in the face's plane).
Eigen::MatrixXd face_gradients(const mesh::TriMesh& mesh, const Eigen::VectorXd& f);

/// The orientation operator O_g as a #V x #V sparse matrix: (O_g f)(v) = the area-weighted mean over the
/// faces around v of <n, grad f x grad g> (constant on each face).
/// @param[in] grad_g     #F x 3 gradient of g (face_gradients)
/// @param[in] normalize  use grad g / |grad g| (as pyFM does: the operator then depends on g's level sets only)
Eigen::SparseMatrix<double> orientation_operator(const mesh::TriMesh& mesh, const Eigen::MatrixXd& grad_g,
                                                 bool normalize = false);

/// Phi_k^T A O_g Phi_k (k x k): the orientation operator in the reduced basis (A = diag(mass)).
/// @param[in] phi   #V x >= k basis
/// @param[in] mass  #V lumped mass
/// @param[in] g     #V function
Eigen::MatrixXd reduced_orientation_operator(const mesh::TriMesh& mesh, const Eigen::VectorXd& mass,
                                             const Basis& phi, int k, const Eigen::VectorXd& g,
                                             bool normalize = false);

/// Orientation features (docs/orientation.md): for each pair (a, b), the per-vertex pseudo-scalar
/// <n, grad f_a x grad f_b> (the orientation operator O_{f_b} applied to f_a), low-passed onto the first
/// `smoothing` eigenpairs (phi_K phi_K^T A): projecting on intrinsic functions keeps the sign change on a
/// mirror image, and it removes the noise of per-face gradients, since the pattern that tells the sides apart is
/// at the scale of regions.
/// @param[in] functions  #V x m, column a = f_a
/// @param[in] pairs      P x 2 column indices into functions
/// @param[in] phi        #V x >= smoothing, A-orthonormal
/// @param[in] mass       #V lumped mass
/// @return P x #V, row j for pairs.row(j)
Eigen::MatrixXd pseudo_scalar_rows(const mesh::TriMesh& mesh, const Eigen::MatrixXd& functions,
                                   const Eigen::Matrix<int, Eigen::Dynamic, 2>& pairs, const Basis& phi,
                                   const Eigen::VectorXd& mass, int smoothing);

/// The orientation score of a point map T: M -> R, per vertex of M and overall.
struct OrientationScore {
  double global = 0;          ///< in [-1, 1]: sum of signed mapped areas / sum of their absolute values
  Eigen::VectorXd local;      ///< #V_M, in [-1, 1]: the same around each vertex, smoothed (see options)
  double mirrored_area = 0;   ///< fraction of M's area whose smoothed local score is negative
};

/// Which side decision choose_side makes.
enum class OrientationMode {
  kNone,    ///< none: the map as it is
  kGlobal,  ///< the whole map or its mirror, whichever scores higher
  kLocal,   ///< also every region whose smoothed local score is negative goes to its mirror side
};
inline const config::EnumNames<OrientationMode>& orientation_mode_names() {
  static const config::EnumNames<OrientationMode> names = {
      {"none", OrientationMode::kNone}, {"global", OrientationMode::kGlobal}, {"local", OrientationMode::kLocal}};
  return names;
}

/// Options of the orientation score and of the side decision (fmap and refine sections: "orientation_*").
struct OrientationOptions {
  /// global: with the orientation rows the forest's labels keep the sides, and the local moves cost plain
  /// accuracy on posed shapes (FAUST_r ZoomOut plain mean x 100: 3.49 local, 1.8 global or none), while the
  /// whole-map check still catches a map that comes out mirrored (docs/orientation.md, section 9).
  OrientationMode mode = OrientationMode::kGlobal;
  int smoothing = 30;          ///< eigenpairs of M the mapped positions and the local score are smoothed on
  /// A plane symmetry whose reflected surface lies farther than this (sqrt(area) units, mean) from the surface
  /// is not used: the pose is not mirror-symmetric and its map pairs points that do not correspond. FAUST_r
  /// (rfcorr-symmetry on the 19 test targets): the 11 planes that put 93-99% of the points within 0.05 of their
  /// true mirror have 0.007-0.020, the other 8 (0.2-79%) 0.030-0.076 (docs/orientation.md).
  double max_symmetry_residual = 0.025;
  void declare(config::OptionSet& s, const std::string& prefix);
};

/// Scores T: the positions p_R(T(v)) projected on M's first `smoothing` eigenpairs, each face of M with those
/// positions compared with R's vertex normals at its corners' images: cos between the mapped face's normal
/// and R's, weighted by the mapped face's area.
/// @param[in] phi_M, mass_M  M's basis and mass (the smoothing)
OrientationScore orientation_score(const mesh::TriMesh& M, const Basis& phi_M, const Eigen::VectorXd& mass_M,
                                   const mesh::TriMesh& R, const std::vector<int>& T, int smoothing);

/// What choose_side did.
struct SideDecision {
  double score_before = 0, score_after = 0;  ///< global orientation scores of T and of the result
  double mirrored_area = 0;                  ///< fraction of M's area moved to the mirror side
  bool mirrored_whole = false;               ///< the whole map was replaced by its mirror
};

/// Keeps the side of a map M -> R that its orientation says is right, using R's symmetry map sym (a
/// reflection of R: sym(sym(r)) ~ r, orientation-reversing): mode global replaces T by sym o T when that
/// scores higher; mode local also moves every vertex whose smoothed local score is negative to sym(T(v))
/// (a mirrored limb goes back to its side). Entries of sym that are -1 (no mirror point) keep T.
/// @param[in,out] T  point map M -> R
SideDecision choose_side(std::vector<int>& T, const mesh::TriMesh& M, const Basis& phi_M,
                         const Eigen::VectorXd& mass_M, const mesh::TriMesh& R, const std::vector<int>& sym,
                         const OrientationOptions& options);

}  // namespace rfcorr::fmap
