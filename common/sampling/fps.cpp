#include "sampling/fps.hpp"

#include <limits>

#include "util/error.hpp"
#include "util/parallel.hpp"
#include "util/random.hpp"

namespace rfcorr::sampling {

namespace {

void check_count(int count, int n) {
  if (n < 1) throw UsageError("farthest point sampling: the mesh has no vertices");
  if (count < 1 || count > n)
    throw UsageError("farthest point sampling: " + std::to_string(count) + " samples requested, expected 1.." +
                     std::to_string(n) + " (the number of vertices)");
}

// Index of the largest entry, the smallest index among ties.
int arg_max(const std::vector<double>& d) {
  int best = 0;
  for (int i = 1; i < int(d.size()); ++i)
    if (d[size_t(i)] > d[size_t(best)]) best = i;
  return best;
}

// The loop both metrics share: `update(sample, nearest)` lowers nearest[] with the distances from `sample`.
template <class Update>
FpsResult sample(int n, int count, uint64_t seed, const Update& update) {
  check_count(count, n);
  FpsResult r;
  std::vector<double> nearest(size_t(n), std::numeric_limits<double>::infinity());
  int next = first_sample(n, seed);
  double radius = std::numeric_limits<double>::infinity();
  for (int k = 0; k < count; ++k) {
    r.samples.push_back(next);
    r.radius.push_back(radius);
    update(next, nearest);
    next = arg_max(nearest);
    radius = nearest[size_t(next)];
  }
  return r;
}

}  // namespace

int first_sample(int num_vertices, uint64_t seed) {
  return int(util::mix64(seed) % uint64_t(num_vertices));
}

FpsResult farthest_points_euclidean(const mesh::TriMesh& mesh, int count, uint64_t seed) {
  return sample(mesh.num_vertices(), count, seed, [&](int s, std::vector<double>& nearest) {
    const Eigen::RowVector3d p = mesh.V.row(s);
    util::ParallelErrors errors;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < mesh.num_vertices(); ++i)
      errors.run([&] { nearest[size_t(i)] = std::min(nearest[size_t(i)], (mesh.V.row(i) - p).norm()); });
    errors.rethrow();
  });
}

FpsResult farthest_points_geodesic(const geodesic::DistanceSolver& solver, int count, uint64_t seed) {
  return sample(solver.num_vertices(), count, seed, [&](int s, std::vector<double>& nearest) {
    Eigen::VectorXd d = solver.distance(s);
    for (int i = 0; i < solver.num_vertices(); ++i) nearest[size_t(i)] = std::min(nearest[size_t(i)], d[i]);
    nearest[size_t(s)] = 0.0;  // an unreachable sample is still taken
  });
}

}  // namespace rfcorr::sampling
