#include "fmap/surface_nearest.hpp"

#include <algorithm>
#include <numeric>
#include <random>

#include "util/error.hpp"
#include "util/parallel.hpp"
#include "util/random.hpp"

namespace rfcorr::fmap {

SurfaceNearest::SurfaceNearest(RowMatrixXf targets, const mesh::Faces& faces, const SurfaceNearestOptions& o)
    : targets_(std::move(targets)), options_(o) {
  const int n = int(targets_.rows());
  if (n == 0) throw InputError("surface nearest neighbours: no target points");
  // Vertex adjacency from the faces' edges, deduplicated.
  std::vector<std::vector<int>> adj(static_cast<size_t>(n));
  for (Eigen::Index f = 0; f < faces.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      int a = faces(f, c), b = faces(f, (c + 1) % 3);
      if (a < 0 || b < 0 || a >= n || b >= n || a == b) continue;
      adj[size_t(a)].push_back(b);
      adj[size_t(b)].push_back(a);
    }
  offsets_.assign(size_t(n) + 1, 0);
  for (int v = 0; v < n; ++v) {
    auto& a = adj[size_t(v)];
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    offsets_[size_t(v) + 1] = offsets_[size_t(v)] + int(a.size());
  }
  neighbours_.reserve(size_t(offsets_.back()));
  for (const auto& a : adj) neighbours_.insert(neighbours_.end(), a.begin(), a.end());
  // A seeded uniform subset for the coarse search (all vertices when the mesh is small).
  std::mt19937_64 generator(o.seed);
  coarse_ = util::seeded_sorted_subset(n, o.coarse_points, generator);
  coarse_targets_.resize(Eigen::Index(coarse_.size()), targets_.cols());
  for (size_t i = 0; i < coarse_.size(); ++i) coarse_targets_.row(Eigen::Index(i)) = targets_.row(coarse_[i]);
}

std::vector<int> SurfaceNearest::query(const RowMatrixXf& queries, const std::vector<int>* initial) const {
  if (queries.cols() != targets_.cols()) throw Error(ExitCode::kInternal, "surface nearest: dimensions differ");
  Eigen::MatrixXi seeds;
  Eigen::MatrixXf seed_d;
  NearestNeighbors(coarse_targets_, NearestMethod::kBruteForce).query_knn(queries, options_.seeds, seeds, seed_d);
  std::vector<int> result(static_cast<size_t>(queries.rows()));
  util::ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 256)
  for (Eigen::Index i = 0; i < queries.rows(); ++i)
    errors.run([&] {
      auto dist = [&](int t) { return (targets_.row(t) - queries.row(i)).squaredNorm(); };
      int best = -1;
      float best_d = 0;
      const Eigen::Index starts = seeds.cols() + (initial ? 1 : 0);
      for (Eigen::Index s = 0; s < starts; ++s) {
        int v = s < seeds.cols() ? coarse_[size_t(seeds(i, s))] : (*initial)[size_t(i)];
        if (v < 0 || v >= targets_.rows()) continue;
        float d = dist(v);
        for (bool moved = true; moved;) {  // steepest descent along the mesh's edges
          moved = false;
          int next = v;
          float next_d = d;
          for (int e = offsets_[size_t(v)]; e < offsets_[size_t(v) + 1]; ++e) {
            int u = neighbours_[size_t(e)];
            float du = dist(u);
            if (du < next_d || (du == next_d && u < next)) next = u, next_d = du;
          }
          if (next != v) v = next, d = next_d, moved = true;
        }
        if (best < 0 || d < best_d || (d == best_d && v < best)) best = v, best_d = d;
      }
      result[size_t(i)] = best;
    });
  errors.rethrow();
  return result;
}

}  // namespace rfcorr::fmap
