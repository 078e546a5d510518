#include "match/matches_io.hpp"

#include <cmath>

#include "io/artifact.hpp"
#include "util/error.hpp"

namespace rfcorr::match {
namespace {
Eigen::Map<const Eigen::VectorXi> as_vector(const std::vector<int>& v) {
  return Eigen::Map<const Eigen::VectorXi>(v.data(), Eigen::Index(v.size()));
}
}  // namespace

void write_matches(const io::Group& root, const SparseMatches& m, const MatchesRecord& record) {
  io::write_vector(root, "p", as_vector(m.p));
  io::write_vector(root, "q", as_vector(m.q));
  io::write_vector(root, "weight", Eigen::Map<const Eigen::VectorXd>(m.weight.data(), Eigen::Index(m.weight.size())));
  io::write_vector(root, "round", as_vector(m.round));
  io::write_attr(root, "num_candidates", int64_t(m.num_candidates));
  io::write_attr(root, "num_targets", int64_t(m.num_targets));
  io::write_attr(root, "distance_scale", m.distance_scale);
  io::write_attr(root, "num_samples", int64_t(record.num_samples));
  io::write_attr(root, "reference_free", int64_t(record.reference_free));
  io::write_attr(root, "geodesic_method", record.geodesic_method);
  io::write_attr(root, "seconds_solver_setup", record.seconds_solver_setup);
  io::write_attr(root, "seconds_distances", m.seconds_distances);
  io::write_attr(root, "seconds_game", m.seconds_game);
  io::write_attr(root, "seconds_total", record.seconds_total);
}

SparseMatches read_matches(const std::string& path, int num_vertices_M, int num_vertices_R) {
  io::ArtifactReader r(path, "matches");
  const Eigen::VectorXi p = io::read_vector<int32_t>(r.root(), "p"), q = io::read_vector<int32_t>(r.root(), "q", p.size());
  const Eigen::VectorXd w = io::read_vector<double>(r.root(), "weight", p.size());
  SparseMatches m;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    if (p[i] < 0 || p[i] >= num_vertices_M || q[i] < 0 || q[i] >= num_vertices_R)
      throw InputError(path, "match " + std::to_string(i), "vertex out of range for these shapes");
    // A weight is the game's probability of the match: a NaN would make the regularised solve non-finite far
    // from the file that holds it.
    if (!std::isfinite(w[i]) || w[i] < 0)
      throw InputError(path, "/weight[" + std::to_string(i) + "]",
                       "weight " + std::to_string(w[i]) + " of match " + std::to_string(i) + ": a weight is finite and >= 0");
    m.p.push_back(p[i]);
    m.q.push_back(q[i]);
    m.weight.push_back(w[i]);
  }
  // Artifacts from before the scale search hold no scale: theirs was 1.
  if (io::has_attr(r.root(), "distance_scale")) {
    m.distance_scale = io::read_attr_double(r.root(), "distance_scale");
    if (!std::isfinite(m.distance_scale) || m.distance_scale <= 0)
      throw InputError(path, "attribute distance_scale", std::to_string(m.distance_scale) + ": must be finite and > 0");
  }
  return m;
}

}  // namespace rfcorr::match
