#pragma once
// A functional map from descriptors alone, without training: the standard axiomatic pipeline (Ovsjanikov et
// al. 2012, with the terms of Nogneng and Ovsjanikov 2017 and the orientation term of Ren, Poulenard, Wonka
// and Ovsjanikov 2018, as pyFM fits them), for shapes the forest was not trained for and as the check a
// learned map must pass. C (k x k, M -> R) minimises
//
//   w_d sum_i ||C a_i - b_i||^2                     descriptors a_i = Phi_M^T A_M f_i, b_i = Phi_R^T A_R g_i
// + w_l sum_ij (lambda^R_i - lambda^M_j)^2 C_ij^2    commutativity with the Laplacians (normalised differences)
// + w_c sum_i ||C P^M_i - P^R_i C||^2                commutativity with the descriptors' multiplication operators
// + w_o sum_i ||C O^M_i - O^R_i C||^2                commutativity with their orientation operators (keeps sides)
//
// with f_i, g_i the WKS functions of both shapes at the same energies. Every term is quadratic in C, so the
// minimiser is one k^2 x k^2 positive-definite solve (k = 40: 1,600 unknowns), exact where pyFM runs L-BFGS.
#include <Eigen/Core>
#include <vector>

#include "config/options.hpp"
#include "fmap/confidence.hpp"
#include "fmap/functional_map.hpp"
#include "mesh/mesh.hpp"
#include "wks/wks_table.hpp"

namespace rfcorr::fmap {

/// The weights and sizes of the descriptor map (config keys of the section that uses it).
struct DescriptorMapOptions {
  int num_eigenpairs = 40;            ///< k
  int num_descriptors = 25;           ///< WKS energies used, evenly spread over the grid
  double descriptor_weight = 1.0;     ///< w_d
  double laplacian_weight = 1e-2;     ///< w_l
  double commutativity_weight = 1e-1; ///< w_c
  /// w_o (0: no orientation term; a symmetric shape's map may then be mirrored). 0.1 rather than pyFM's 1: on
  /// 12 FAUST_r pairs of unseen people the maps after ZoomOut were 66% within 0.05 against 53% with 1.
  double orientation_weight = 0.1;
  void declare(config::OptionSet& s, const std::string& prefix);
};

/// The section "unsupervised" (rfcorr-fmap unsupervised): the descriptor map's keys, the confidence of the
/// point map it gives, and how the pipelines' ZoomOut of that map departs from the refine section's.
struct UnsupervisedOptions {
  DescriptorMapOptions map;
  ConfidenceOptions confidence;
  /// ZoomOut starts at the descriptor map's own size, not at refine.k_start: its first step then keeps what
  /// the descriptors determined (docs/unsupervised.md has the measurement).
  int zoomout_k_start = 40;
  /// refine.keep_input_within for this map: 0, plain ZoomOut. Keeping the input's targets suits a learned
  /// map that is already precise; an unsupervised start map is not.
  double zoomout_keep_input_within = 0;
  void declare(config::OptionSet& s);
};

/// One shape's side of the problem.
struct DescriptorShape {
  const mesh::TriMesh* mesh = nullptr;  ///< oriented (the orientation term needs its normals)
  const Basis* phi = nullptr;           ///< |V| x >= k, A-orthonormal
  const Eigen::VectorXd* mass = nullptr;
  const Eigen::VectorXd* eigenvalues = nullptr;
  Eigen::MatrixXd descriptors;          ///< |V| x d, column i = f_i (the same energies on both shapes)
};

/// The descriptor functional map C_MR (k x k).
/// @throws InputError when the shapes have different descriptor counts or too few eigenpairs
Eigen::MatrixXd descriptor_fmap(const DescriptorShape& M, const DescriptorShape& R, const DescriptorMapOptions& options);

/// The descriptors of a WKS table for descriptor_fmap: `count` of its energies, spread evenly over the grid
/// (the first and the last included), at the table's largest k; the orientation rows are left out. The rows'
/// scaling does not matter: descriptor_fmap gives every descriptor unit norm.
/// @param[in] table  a shape's WKS table (rfcorr-wks)
/// @param[in] count  descriptors wanted (at most the table's energies)
/// @return |V| x count
Eigen::MatrixXd wks_descriptors(const wks::WksTable& table, int count);

}  // namespace rfcorr::fmap
