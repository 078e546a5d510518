#pragma once
// From a forest prediction to the candidate matches of the game (paper Eq. 15):
//   O = {(m, r) : m among the farthest point samples of M, (X_{M,R})_{rm} > 0},
// where X_{M,R} = X_R^{-1} X_M re-indexes the labels of the prediction by the vertices of the reference R
// (Eq. 7): (X_{M,R})_{rm} = (X_M)_{T_R(r), m}.
#include <Eigen/SparseCore>
#include <vector>

#include "match/game.hpp"
#include "match/prediction.hpp"

namespace rfcorr::match {

using SoftMap = Eigen::SparseMatrix<double, Eigen::ColMajor>;               ///< |R| x |M|, columns = distributions

/// X_{M,R} of Eq. 7.
/// @param[in] X_M         |L| x |M| prediction
/// @param[in] label_of_R  label of each vertex of R (T_R); empty = the identity (|R| = |L|)
/// @param[in] num_R       |R|
/// @return |R| x |M|; labels that no vertex of R carries are dropped (columns then sum to < 1)
SoftMap soft_map_to_reference(const PredictionMatrix& X_M, const std::vector<int>& label_of_R, int num_R);

/// Candidate matches at the samples: for each sample the entries of its column of X_{M,R}, most probable
/// first, at most `max_per_sample` of them and only those with probability >= `min_probability`.
/// Candidate::p is the index of the sample in `samples`; Candidate::q the vertex of R (not yet compacted).
std::vector<Candidate> candidates_at_samples(const SoftMap& X_MR, const std::vector<int>& samples, int max_per_sample,
                                             double min_probability);

/// Replaces Candidate::q (vertices of R) by indices into the returned list of distinct vertices, so that the
/// game needs distances among those vertices only.
/// @return the distinct vertices of R, in order of first appearance
std::vector<int> compact_targets(std::vector<Candidate>& candidates);

/// The point map of the most likely labels: vertex m of M goes to the vertex of R that carries label[m]
/// (-1 where no vertex of R carries it).
/// @param[in] label       most likely label of each vertex of M
/// @param[in] label_of_R  label of each vertex of R (empty = the identity)
/// @param[in] num_R       |R|
std::vector<int> map_from_labels(const Eigen::VectorXi& label, const std::vector<int>& label_of_R, int num_R);

}  // namespace rfcorr::match
