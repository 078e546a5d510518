#include "fmap/regularize.hpp"

#include <algorithm>
#include <cmath>

#include "fmap/least_squares.hpp"
#include "util/error.hpp"
#include "util/log.hpp"
#include "util/parallel.hpp"

namespace rfcorr::fmap {

void RegularizeOptions::declare(config::OptionSet& s) {
  s.add("num_eigenpairs", &num_eigenpairs,
        "size k of the functional map: the spectra's first k eigenpairs (fewer if they hold fewer; 0 = all)")
      .at_least(0);
  // mu < 0 would make I + mu D_p W D_p^T indefinite: the solve of Eq. 16 needs it positive definite.
  s.add("match_weight", &match_weight,
        "weight mu of the matches' distance-map term of Eq. 16 on unit-area shapes (the paper's 1 in its units)")
      .at_least(0);
  s.add_enum("nearest", &nearest, nearest_method_names(),
             "point-map conversion: auto (surface search above 24 dimensions), kdtree, brute (exact), surface");
  s.add_enum("landmark_function", &landmark_function, landmark_function_names(),
             "functions of the matched points: distance (paper Eq. 13) or gaussian (exp(-d^2 / 2 width^2))");
  s.add("landmark_width", &landmark_width, "width of the gaussian landmark functions (unit-area shapes)").above(0);
  s.add("pred_map", &pred_map,
        "also convert C_pred to a point map (/map_pred, the before curve of Fig. 2); the experiments evaluate "
        "the forest's own labels (/map_forest) instead and turn it off (a third of rfcorr-fmap's time)");
  orientation.declare(s, "");
  s.add("orientation_weight", &orientation_weight,
        "rho of the orientation-preserving term (Ren et al. 2018): C commutes with the orientation operators of "
        "the matched landmark functions (0 = off; docs/orientation.md)")
      .at_least(0);
  s.add("orientation_eigenpairs", &orientation_eigenpairs, "the k_o x k_o block of C the orientation term acts on")
      .at_least(1);
  confidence.declare(s);
}

namespace {
// Why gaussians by default: distance maps are smooth, so 50 of them span few directions of the k x k map
// and leave its antisymmetric (left/right) part to C_pred. With the 50 true matches of TOSCA cat6 -> cat0
// and C fitted to them at k = 20, distance maps give 43% within 0.05, gaussians of width 0.1 88%; with the
// game's matches the regularised maps of cat6-10 gained 1.1 points on average (docs/regularisation.md).
// Phi^T A D for distance maps D (#V x P), with unreachable vertices (another component) counted as zero:
// they carry no information about the match, and a silent large number would dominate the projection.
Eigen::MatrixXd landmark_functions(Eigen::MatrixXd D, const RegularizeOptions& o) {
  const bool gaussian = o.landmark_function == LandmarkFunction::kGaussian;
  const double s = 2 * o.landmark_width * o.landmark_width;
  for (Eigen::Index i = 0; i < D.size(); ++i) {
    double& d = D.data()[i];
    if (gaussian) d = std::isfinite(d) ? std::exp(-d * d / s) : 0;
    else if (!std::isfinite(d)) d = 0;
  }
  return D;
}
Eigen::MatrixXd project(const Basis& phi, const Eigen::VectorXd& mass, const Eigen::MatrixXd& D, int k) {
  return phi.leftCols(k).transpose() * (mass.asDiagonal() * D);
}
// The orientation operators of the landmark functions on one shape, each scaled to unit Frobenius norm (the
// term then weighs every match alike whatever its bump's steepness).
std::vector<Eigen::MatrixXd> landmark_operators(const mesh::TriMesh& mesh, const Eigen::VectorXd& mass,
                                                const Basis& phi, const Eigen::MatrixXd& F, int k) {
  std::vector<Eigen::MatrixXd> ops(size_t(F.cols()));
  util::ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 1)
  for (Eigen::Index j = 0; j < F.cols(); ++j)
    errors.run([&] {
      Eigen::MatrixXd O = reduced_orientation_operator(mesh, mass, phi, k, F.col(j));
      const double n = O.norm();
      ops[size_t(j)] = n > 0 ? Eigen::MatrixXd(O / n) : O;
    });
  errors.rethrow();
  return ops;
}
}  // namespace

RegularizedMap regularize(const Eigen::MatrixXd& C_pred, const Basis& phi_M, const Eigen::VectorXd& mass_M,
                          const Basis& phi_R, const Eigen::VectorXd& mass_R, const std::vector<int>& p,
                          const std::vector<int>& q, const std::vector<double>& w,
                          const geodesic::DistanceSolver* solver_M, const geodesic::DistanceSolver* solver_R,
                          const RegularizeOptions& o, const mesh::Faces* faces_R, const mesh::TriMesh* mesh_M,
                          const mesh::TriMesh* mesh_R, double distance_scale_M) {
  config::validate("fmap", o, "regularisation");
  const int available = int(std::min({C_pred.rows(), C_pred.cols(), phi_M.cols(), phi_R.cols()}));
  const int k = o.num_eigenpairs > 0 ? std::min(o.num_eigenpairs, available) : available;
  if (p.size() != q.size() || p.size() != w.size()) throw Error(ExitCode::kInternal, "regularize: match lists differ in length");
  const NearestMethod nearest = o.nearest;
  RegularizedMap r;
  r.C_pred = C_pred.topLeftCorner(k, k);
  log::Timer timer;
  if (!p.empty()) {
    if (!solver_M || !solver_R) throw Error(ExitCode::kInternal, "regularize: matches but no distance solvers");
    const Eigen::MatrixXd F_p = landmark_functions(distance_scale_M * solver_M->distances(p), o);
    const Eigen::MatrixXd F_q = landmark_functions(solver_R->distances(q), o);
    Eigen::MatrixXd D_p = project(phi_M, mass_M, F_p, k);
    Eigen::MatrixXd D_q = project(phi_R, mass_R, F_q, k);
    r.seconds_distance_maps = timer.seconds();
    timer.reset();
    const Eigen::Map<const Eigen::VectorXd> weights(w.data(), Eigen::Index(w.size()));
    if (o.orientation_weight > 0) {
      if (!mesh_M || !mesh_R) throw Error(ExitCode::kInternal, "regularize: the orientation term needs both meshes");
      const int ko = std::min(k, o.orientation_eigenpairs);
      if (ko < 1) throw UsageError("fmap.orientation_eigenpairs must be at least 1");
      const auto O_M = landmark_operators(*mesh_M, mass_M, phi_M, F_p, ko);
      const auto O_R = landmark_operators(*mesh_R, mass_R, phi_R, F_q, ko);
      r.seconds_orientation_operators = timer.seconds();
      timer.reset();
      r.C_reg = regularized_fmap_oriented(r.C_pred, D_p, D_q, weights, o.match_weight, O_M, O_R, weights,
                                          o.orientation_weight, &r.orientation_iterations);
    } else {
      r.C_reg = regularized_fmap(r.C_pred, D_p, D_q, weights, o.match_weight);
    }
  } else {
    r.C_reg = r.C_pred;
  }
  r.seconds_solve = timer.seconds();
  timer.reset();
  if (o.pred_map || p.empty()) r.map_pred = p2p_from_fmap(r.C_pred, phi_M, phi_R, nearest, faces_R);
  r.seconds_conversion_pred = timer.seconds();
  timer.reset();
  r.map_reg = p.empty() ? r.map_pred : p2p_from_fmap(r.C_reg, phi_M, phi_R, nearest, faces_R);
  if (!o.pred_map) r.map_pred.clear();
  r.seconds_conversion = timer.seconds();
  return r;
}

}  // namespace rfcorr::fmap
