#pragma once
// The paper's baseline (Sec. 4.2, Fig. 4): a soft correspondence built from descriptor affinity instead of
// the forest. For each vertex m of M, its `neighbours` nearest vertices of R in descriptor space get the
// weights exp(-||f_M(m) - f_R(r)||^2 / (2 s_m^2)), normalised to sum 1, with s_m the distance to the
// nearest of them (so that the spread adapts to the local density of descriptors); s_m is floored at
// 1e-12 times the descriptor scale to stay finite for exact duplicates.
// The result has the layout of a forest prediction whose labels are the vertices of R, so the same
// regularisation runs on it.
#include <Eigen/SparseCore>

#include "config/options.hpp"
#include "fmap/nearest.hpp"
#include "match/candidates.hpp"

namespace rfcorr::match {

/// Config section "affinity" (rfcorr-affinity).
struct AffinityOptions {
  int neighbours = 15;   ///< support per vertex, comparable with a 15-tree forest's
  int dimensions = 20;   ///< principal components of the WKS searched (0 = all 100 energies)
  void declare(config::OptionSet& s) {
    s.add("neighbours", &neighbours, "nearest reference vertices in WKS space that share each vertex's probability");
    s.add("dimensions", &dimensions,
          "search the nearest neighbours in this many principal components of the reference's WKS (0 = all)");
  }
};

/// @param[in] descriptors_M  |M| x d descriptors of M (e.g. the standard WKS, rows L2-normalised)
/// @param[in] descriptors_R  |R| x d descriptors of R
/// @param[in] neighbours     support size per vertex of M
/// @param[in] dimensions     > 0: search in the first `dimensions` principal components of R's descriptors
///                           (smooth descriptors such as the WKS have few effective dimensions, and a kd-tree
///                           is exact and fast there); 0: in the full descriptor space
/// @param[out] explained     if not null: the fraction of R's descriptor variance the kept components hold
/// @return |R| x |M|, columns sum to 1
PredictionMatrix descriptor_affinity(const fmap::RowMatrixXf& descriptors_M, const fmap::RowMatrixXf& descriptors_R,
                                     int neighbours, int dimensions = 0, double* explained = nullptr);

}  // namespace rfcorr::match
