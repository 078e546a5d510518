#pragma once
// What the regularisation stages (gtmatch, fmap) share: from a test shape M, a target shape R and the
// prediction(s), the predicted functional map, the candidate matches at M's samples and the forest's own
// point map, both for matching to a reference (Sec. 3.1: R is a training shape, the labels are its vertices
// through its labelling T_R) and without one (Sec. 3.2: R = N is itself predicted, and the labels relate
// the two shapes).
#include <optional>
#include <string>
#include <vector>

#include "match/candidates.hpp"
#include "match/prediction_file.hpp"
#include "spectral/spectrum.hpp"

namespace rfcorr::match {

struct MatchingProblem {
  spectral::Spectrum M;                    ///< test shape
  spectral::Spectrum R;                    ///< reference (or the second unseen shape N)
  Prediction prediction_M;             ///< X_M
  std::optional<Prediction> prediction_R;  ///< X_N when matching without a reference
  std::vector<int> label_of_R;             ///< T_R (empty = identity); unused without a reference
  bool reference_free() const { return prediction_R.has_value(); }
};

/// What messages call the parts of a problem (file paths, or names for data in memory).
struct ProblemNames {
  std::string test, reference, prediction, reference_prediction;
};

/// Checks that the parts of a problem fit together: the predictions' vertex and label counts against the
/// shapes, equal eigenpair counts, a labelling of R of R's size.
/// @throws InputError naming the part that does not fit
void check_problem(const MatchingProblem& problem, const ProblemNames& names);

/// Reads the files and checks that they fit together (check_problem).
/// @param[in] reference_prediction  empty: match to a reference; else the prediction of R (= N)
MatchingProblem load_problem(const std::string& test, const std::string& reference, const std::string& prediction,
                             const std::string& reference_prediction);

/// The functional map the prediction induces, C_MR (k_R x k_M): Eq. 8 with a reference, Eq. 18 without.
Eigen::MatrixXd predicted_fmap(const MatchingProblem& problem);

/// Candidates at the samples (Eq. 15). With a reference: the support of X_MR's columns. Without: the
/// `max_per_sample` most likely points of N from the columns of Phi_N C Phi_M^T (Sec. 3.2), with priors = the
/// scores scaled to (0, 1] per sample.
std::vector<Candidate> predicted_candidates(const MatchingProblem& problem, const Eigen::MatrixXd& C_MR,
                                            const std::vector<int>& samples, int max_per_sample,
                                            double min_probability);

/// The forest's own point map M -> R: each vertex to the vertex of R of its most likely label (with a
/// reference), or to the vertex n maximising (Xn_N^T X_M)_{nm} (without). A vertex whose labels name no
/// vertex of R (a label the reference's labelling leaves out, or none predicted on N) takes the point the
/// predicted functional map sends it to, so every entry is a vertex of R.
std::vector<int> forest_point_map(const MatchingProblem& problem);

/// forest_point_map without the functional map's fill: -1 where the labels name no vertex of R.
std::vector<int> forest_label_map(const MatchingProblem& problem);

}  // namespace rfcorr::match
