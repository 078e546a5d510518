#include "match/problem.hpp"

#include "fmap/functional_map.hpp"
#include "fmap/reference_free.hpp"
#include "util/error.hpp"
#include "util/parallel.hpp"

namespace rfcorr::match {

void check_problem(const MatchingProblem& p, const ProblemNames& names) {
  if (p.prediction_M.num_vertices() != p.M.num_vertices())
    throw InputError(names.prediction, "", "predicts " + std::to_string(p.prediction_M.num_vertices()) +
                                               " vertices but the test shape " + names.test + " has " +
                                               std::to_string(p.M.num_vertices()));
  if (p.M.num_eigenpairs() != p.R.num_eigenpairs())
    throw InputError(names.reference, "", "has " + std::to_string(p.R.num_eigenpairs()) + " eigenpairs, the test shape " +
                                              std::to_string(p.M.num_eigenpairs()) + " (compute both spectra alike)");
  if (p.prediction_R) {
    if (p.prediction_R->num_vertices() != p.R.num_vertices())
      throw InputError(names.reference_prediction, "", "predicts " + std::to_string(p.prediction_R->num_vertices()) +
                                                           " vertices but " + names.reference + " has " +
                                                           std::to_string(p.R.num_vertices()));
    if (p.prediction_R->num_labels() != p.prediction_M.num_labels())
      throw InputError(names.reference_prediction, "", "has " + std::to_string(p.prediction_R->num_labels()) +
                                                           " labels, " + names.prediction + " " +
                                                           std::to_string(p.prediction_M.num_labels()) +
                                                           " (predictions of different forests?)");
  } else if (p.label_of_R.empty() && p.prediction_M.num_labels() != p.R.num_vertices()) {
    throw InputError(names.prediction, "", "has " + std::to_string(p.prediction_M.num_labels()) + " labels but the reference " +
                                               names.reference + " has " + std::to_string(p.R.num_vertices()) +
                                               " vertices: the reference must carry the forest's labels (a training shape "
                                               "of the class, or a labelling of it)");
  }
  if (!p.label_of_R.empty() && int(p.label_of_R.size()) != p.R.num_vertices())
    throw InputError(names.reference, "labels", "the labelling has " + std::to_string(p.label_of_R.size()) +
                                                    " entries for " + std::to_string(p.R.num_vertices()) + " vertices");
}

MatchingProblem load_problem(const std::string& test, const std::string& reference, const std::string& prediction,
                             const std::string& reference_prediction) {
  MatchingProblem p;
  p.M = spectral::read_spectrum(test);
  p.R = spectral::read_spectrum(reference);
  p.prediction_M = read_prediction(prediction);
  if (!reference_prediction.empty()) p.prediction_R = read_prediction(reference_prediction);
  check_problem(p, {test, reference, prediction, reference_prediction});
  return p;
}

namespace {
fmap::SparseRowMatrix as_double(const PredictionMatrix& X) { return X.cast<double>(); }
}  // namespace

Eigen::MatrixXd predicted_fmap(const MatchingProblem& p) {
  if (p.reference_free())
    return fmap::reference_free_fmap(as_double(p.prediction_M.X), as_double(p.prediction_R->X), p.M.eigenvectors,
                                     p.M.mass, p.R.eigenvectors, p.R.mass);
  SoftMap X_MR = soft_map_to_reference(p.prediction_M.X, p.label_of_R, p.R.num_vertices());
  return fmap::fmap_from_soft_map(X_MR, p.R.eigenvectors, p.M.eigenvectors, p.M.mass);
}

std::vector<Candidate> predicted_candidates(const MatchingProblem& p, const Eigen::MatrixXd& C_MR,
                                            const std::vector<int>& samples, int max_per_sample,
                                            double min_probability) {
  if (!p.reference_free())
    return candidates_at_samples(soft_map_to_reference(p.prediction_M.X, p.label_of_R, p.R.num_vertices()), samples,
                                 max_per_sample, min_probability);
  Eigen::MatrixXd scores;
  Eigen::MatrixXi best = fmap::reference_free_candidates(C_MR, p.M.eigenvectors, p.R.eigenvectors, samples,
                                                         max_per_sample > 0 ? max_per_sample : 20, &scores);
  std::vector<Candidate> out;
  for (Eigen::Index s = 0; s < best.rows(); ++s) {
    const double top = scores(s, 0);
    for (Eigen::Index j = 0; j < best.cols(); ++j) {
      double prior = top > 0 ? std::max(scores(s, j), 0.0) / top : 1.0;
      if (prior <= 0 || prior < min_probability) continue;
      out.push_back({int(s), best(s, j), prior});
    }
  }
  return out;
}

namespace {
// The vertices of `map` without a target (-1) get the point the predicted functional map gives them.
void fill_unmapped(const MatchingProblem& p, std::vector<int>& map) {
  std::vector<int> missing;
  for (size_t m = 0; m < map.size(); ++m)
    if (map[m] < 0) missing.push_back(int(m));
  if (missing.empty()) return;
  const Eigen::MatrixXd C = predicted_fmap(p);
  const Eigen::Index kR = C.rows(), kM = C.cols();
  const Eigen::MatrixXd targets = p.R.eigenvectors.leftCols(kR) * C;  // |R| x k_M
  util::ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 16)
  for (size_t i = 0; i < missing.size(); ++i)
    errors.run([&] {
      const Eigen::RowVectorXd query = p.M.eigenvectors.row(missing[i]).head(kM);
      Eigen::Index best = 0;
      (targets.rowwise() - query).rowwise().squaredNorm().minCoeff(&best);
      map[size_t(missing[i])] = int(best);
    });
  errors.rethrow();
}
}  // namespace

std::vector<int> forest_point_map(const MatchingProblem& p) {
  std::vector<int> map = forest_label_map(p);
  fill_unmapped(p, map);
  return map;
}

std::vector<int> forest_label_map(const MatchingProblem& p) {
  if (!p.reference_free()) return map_from_labels(p.prediction_M.label, p.label_of_R, p.R.num_vertices());
  // argmax_n sum_l X_M(l, m) Xn_N(l, n), accumulated per m over the labels of its column.
  const PredictionMatrix& XM = p.prediction_M.X;
  PredictionMatrix XN = p.prediction_R->X;
  for (Eigen::Index l = 0; l < XN.outerSize(); ++l) {
    double sum = 0;
    for (PredictionMatrix::InnerIterator it(XN, l); it; ++it) sum += it.value();
    if (sum > 0)
      for (PredictionMatrix::InnerIterator it(XN, l); it; ++it) it.valueRef() = float(it.value() / sum);
  }
  Eigen::SparseMatrix<float, Eigen::ColMajor, int> XMc = XM;  // columns = vertices of M
  std::vector<int> map(static_cast<size_t>(XM.cols()), -1);
  util::ParallelErrors errors;
#pragma omp parallel
  {
    std::vector<double> acc;
    std::vector<int> touched;
    errors.run([&] { acc.assign(static_cast<size_t>(XN.cols()), 0.0); });
#pragma omp for schedule(dynamic, 256)
    for (Eigen::Index m = 0; m < XM.cols(); ++m)
      errors.run([&] {
        for (Eigen::SparseMatrix<float, Eigen::ColMajor, int>::InnerIterator it(XMc, m); it; ++it)
          for (PredictionMatrix::InnerIterator jt(XN, it.row()); jt; ++jt) {
            if (acc[size_t(jt.col())] == 0) touched.push_back(int(jt.col()));
            acc[size_t(jt.col())] += double(it.value()) * jt.value();
          }
        int best = -1;
        for (int n : touched)
          if (best < 0 || acc[size_t(n)] > acc[size_t(best)] || (acc[size_t(n)] == acc[size_t(best)] && n < best)) best = n;
        map[size_t(m)] = best;
        for (int n : touched) acc[size_t(n)] = 0;
        touched.clear();
      });
  }
  errors.rethrow();
  return map;
}

}  // namespace rfcorr::match
