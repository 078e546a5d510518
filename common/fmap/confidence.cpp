#include "fmap/confidence.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "fmap/orientation.hpp"
#include "mesh/geometry.hpp"
#include "sampling/fps.hpp"
#include "util/error.hpp"

namespace rfcorr::fmap {

void ConfidenceOptions::declare(config::OptionSet& s) {
  s.add("confidence_samples", &num_samples,
        "farthest point samples of the test shape at which the map's geodesic distances are compared")
      .at_least(4);
  s.add("confidence_tolerance", &tolerance,
        "two samples agree when their distance on the test shape and their images' distance on the target "
        "differ by at most this (sqrt(area) units) plus confidence_relative_tolerance of the distance")
      .at_least(0);
  s.add("confidence_relative_tolerance", &relative_tolerance, "see confidence_tolerance").at_least(0);
  s.add("confidence_agreement_good", &agreement_good,
        "fraction of sample pairs agreeing from which a map's distances count as kept (the confidence is not "
        "lowered)")
      .at_least(0)
      .at_most(1);
  s.add("confidence_agreement_bad", &agreement_bad,
        "fraction of sample pairs agreeing at which a map counts as wrong (confidence 0); linear in between")
      .at_least(0)
      .at_most(1);
  s.relation("confidence_agreement_bad < confidence_agreement_good", [this]() -> std::string {
    if (agreement_bad < agreement_good) return "";
    return "confidence_agreement_bad must be below confidence_agreement_good";
  });
  s.add("confidence_orientation_good", &orientation_good,
        "orientation score from which a map counts as keeping the sides (the confidence is not lowered)")
      .at_least(-1)
      .at_most(1);
  s.add("confidence_orientation_bad", &orientation_bad,
        "orientation score at which a map counts as mirrored (confidence 0); linear in between")
      .at_least(-1)
      .at_most(1);
  s.relation("confidence_orientation_bad < confidence_orientation_good", [this]() -> std::string {
    if (orientation_bad < orientation_good) return "";
    return "confidence_orientation_bad must be below confidence_orientation_good";
  });
  s.add("confidence_warn_below", &warn_below,
        "a map whose confidence is lower is reported on stderr as probably wrong (0 = never)")
      .at_least(0)
      .at_most(1);
  s.add("confidence_orientation_smoothing", &orientation_smoothing,
        "eigenpairs on which the orientation score of the confidence smooths the mapped positions")
      .at_least(1);
  s.add("confidence_part_scale_min", &part_scale_min,
        "for a test shape with more boundary than the target (a part, enlarged at unit area), compare its "
        "distances at the factor in 1 .. this (steps of 0.05) that agrees best; 1 = never")
      .above(0)
      .at_most(1);
  s.add("confidence_part_boundary", &part_boundary,
        "a test shape whose boundary is longer than the target's by this (unit-area lengths) may be a part")
      .at_least(0);
}

namespace {
MapConfidence confidence_at_scale(const Eigen::MatrixXd& D_M, const Eigen::MatrixXd& D_R, double orientation,
                                  const ConfidenceOptions& o, double scale) {
  const Eigen::Index S = D_M.rows();
  if (D_M.cols() != S || D_R.rows() != S || D_R.cols() != S)
    throw Error(ExitCode::kInternal, "confidence_from_distances: the distance matrices differ in size");
  MapConfidence c;
  c.num_samples = int(S);
  c.orientation = orientation;
  if (S < 2) return c;
  long agreeing_pairs = 0, pairs = 0, finite_pairs = 0;
  int consistent = 0;
  double distortion = 0;
  for (Eigen::Index a = 0; a < S; ++a) {
    int agree = 0, partners = 0;
    for (Eigen::Index b = 0; b < S; ++b) {
      if (a == b) continue;
      const double dm = scale * D_M(a, b), dr = D_R(a, b);
      ++partners;
      if (std::isfinite(dm) && std::isfinite(dr)) distortion += std::abs(dm - dr), ++finite_pairs;
      // Unreachable (another component) never agrees.
      const bool ok = std::isfinite(dm) && std::isfinite(dr) &&
                      std::abs(dm - dr) <= o.tolerance + o.relative_tolerance * std::max(dm, dr);
      agree += ok;
    }
    agreeing_pairs += agree;
    pairs += partners;
    consistent += 2 * agree > partners;
  }
  c.pair_agreement = double(agreeing_pairs) / double(pairs);
  c.distortion = finite_pairs > 0 ? distortion / double(finite_pairs) : std::numeric_limits<double>::infinity();
  c.consistency = double(consistent) / double(S);
  const auto ramp = [](double x, double bad, double good) {
    return good > bad ? std::clamp((x - bad) / (good - bad), 0.0, 1.0) : 1.0;
  };
  c.value = ramp(c.pair_agreement, o.agreement_bad, o.agreement_good) *
            ramp(orientation, o.orientation_bad, o.orientation_good);
  c.distance_scale = scale;
  return c;
}
}  // namespace

MapConfidence confidence_from_distances(const Eigen::MatrixXd& D_M, const Eigen::MatrixXd& D_R, double orientation,
                                        const ConfidenceOptions& o, double scale_min) {
  MapConfidence best = confidence_at_scale(D_M, D_R, orientation, o, 1.0);
  const int num_scales = 1 + int(std::floor((1.0 - scale_min) / 0.05 + 1e-9));
  for (int i = 1; i < num_scales; ++i) {
    MapConfidence c = confidence_at_scale(D_M, D_R, orientation, o, 1.0 - 0.05 * i);
    // Of equal agreements (the tolerance admits a range of scales), the scale that fits the distances best.
    if (c.pair_agreement > best.pair_agreement || (c.pair_agreement == best.pair_agreement && c.distortion < best.distortion))
      best = c;
  }
  return best;
}

MapConfidence map_confidence(const mesh::TriMesh& M, const Basis& phi_M, const Eigen::VectorXd& mass_M,
                             const geodesic::DistanceSolver& solver_M, const mesh::TriMesh& R,
                             const geodesic::DistanceSolver& solver_R, const std::vector<int>& T,
                             const std::vector<int>& samples, const ConfidenceOptions& o) {
  if (int(T.size()) != M.num_vertices())
    throw Error(ExitCode::kInternal, "map_confidence: the map has " + std::to_string(T.size()) + " entries for " +
                                         std::to_string(M.num_vertices()) + " vertices");
  std::vector<int> points = samples;
  if (points.empty())
    points = sampling::farthest_points_euclidean(M, std::min(o.num_samples, M.num_vertices()), 0).samples;
  if (int(points.size()) > o.num_samples) points.resize(size_t(o.num_samples));
  std::vector<int> images;
  images.reserve(points.size());
  for (int p : points) {
    if (p < 0 || p >= M.num_vertices()) throw Error(ExitCode::kInternal, "map_confidence: sample out of range");
    images.push_back(T[size_t(p)]);
  }
  const Eigen::MatrixXd D_M = geodesic::pairwise_distances(solver_M, points, true);
  const Eigen::MatrixXd D_R = geodesic::pairwise_distances(solver_R, images, true);
  const int smoothing = std::min<int>(o.orientation_smoothing, int(phi_M.cols()));
  const double orientation = orientation_score(M, phi_M, mass_M, R, T, smoothing).global;
  const bool part = o.part_scale_min < 1 && mesh::extra_boundary_length(M, R) > o.part_boundary;
  return confidence_from_distances(D_M, D_R, orientation, o, part ? o.part_scale_min : 1.0);
}

std::string describe(const MapConfidence& c) {
  char text[200];
  std::snprintf(text, sizeof text, "confidence %.2f (pairs agreeing %.2f, orientation %+.2f, distortion %.3f)", c.value,
                c.pair_agreement, c.orientation, c.distortion);
  return text;
}

size_t most_trusted(const std::vector<MapConfidence>& candidates, double tie) {
  if (candidates.empty()) throw std::invalid_argument("most_trusted: no candidates");
  double highest = candidates.front().value;
  for (const auto& c : candidates) highest = std::max(highest, c.value);
  size_t best = candidates.size();
  for (size_t i = 0; i < candidates.size(); ++i)
    if (candidates[i].value >= highest - tie && (best == candidates.size() || candidates[i].distortion < candidates[best].distortion))
      best = i;
  return best;
}

}  // namespace rfcorr::fmap
