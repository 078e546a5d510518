#include "fmap/nearest.hpp"

#include <nanoflann.hpp>

#include <algorithm>
#include <limits>

#include "util/error.hpp"
#include "util/parallel.hpp"

namespace rfcorr::fmap {

struct NearestNeighbors::KdTree {
  using Adaptor = nanoflann::KDTreeEigenMatrixAdaptor<RowMatrixXf, -1, nanoflann::metric_L2, true>;
  Adaptor index;
  KdTree(int dim, const RowMatrixXf& points) : index(dim, std::cref(points), 16) { index.index->buildIndex(); }
};

const config::EnumNames<NearestMethod>& nearest_method_names() {
  static const config::EnumNames<NearestMethod> names = {
      {"auto", NearestMethod::kAuto},          {"kdtree", NearestMethod::kKdTree},
      {"brute", NearestMethod::kBruteForce},   {"prefix", NearestMethod::kPrefixKdTree},
      {"approx", NearestMethod::kApproximate}, {"surface", NearestMethod::kSurface}};
  return names;
}

NearestNeighbors::NearestNeighbors(RowMatrixXf targets, NearestMethod method)
    : targets_(std::move(targets)), method_(method) {
  if (targets_.rows() == 0) throw InputError("nearest neighbours: no target points");
  if (method_ == NearestMethod::kSurface) method_ = NearestMethod::kAuto;  // no mesh here: the exact default
  if (method_ == NearestMethod::kAuto)
    method_ = targets_.cols() <= kKdTreeMaxDimension ? NearestMethod::kKdTree : NearestMethod::kPrefixKdTree;
  if ((method_ == NearestMethod::kPrefixKdTree || method_ == NearestMethod::kApproximate) &&
      targets_.cols() <= kPrefixDimension)
    method_ = NearestMethod::kKdTree;
  if (method_ == NearestMethod::kKdTree) {
    tree_ = std::make_unique<KdTree>(int(targets_.cols()), targets_);
  } else if (method_ == NearestMethod::kPrefixKdTree || method_ == NearestMethod::kApproximate) {
    prefix_ = targets_.leftCols(kPrefixDimension);
    tree_ = std::make_unique<KdTree>(kPrefixDimension, prefix_);
  }
  target_norms_ = targets_.rowwise().squaredNorm();
}

NearestNeighbors::~NearestNeighbors() = default;
NearestNeighbors::NearestNeighbors(NearestNeighbors&&) noexcept = default;
NearestNeighbors& NearestNeighbors::operator=(NearestNeighbors&&) noexcept = default;

std::vector<int> NearestNeighbors::query(const RowMatrixXf& queries) const {
  if (queries.cols() != targets_.cols())
    throw Error(ExitCode::kInternal, "nearest neighbours: queries have " + std::to_string(queries.cols()) +
                                         " dimensions, targets " + std::to_string(targets_.cols()));
  if (method_ == NearestMethod::kBruteForce) return query_brute_force(queries);
  if (method_ == NearestMethod::kPrefixKdTree || method_ == NearestMethod::kApproximate) return query_prefix(queries);
  std::vector<int> result(static_cast<size_t>(queries.rows()));
  util::ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 256)
  for (Eigen::Index i = 0; i < queries.rows(); ++i)
    errors.run([&] {
      Eigen::Index index = 0;
      float dist = 0;
      nanoflann::KNNResultSet<float, Eigen::Index> rs(1);
      rs.init(&index, &dist);
      tree_->index.index->findNeighbors(rs, queries.row(i).data(), nanoflann::SearchParams(32, 0.0f, false));
      result[size_t(i)] = int(index);
    });
  errors.rethrow();
  return result;
}

std::vector<int> NearestNeighbors::query_prefix(const RowMatrixXf& queries) const {
  const bool exact = method_ == NearestMethod::kPrefixKdTree;
  const int kSeeds = exact ? 8 : kApproximateCandidates;
  const int P = kPrefixDimension;
  std::vector<int> result(static_cast<size_t>(queries.rows()));
  util::ParallelErrors errors;
#pragma omp parallel
  {
    std::vector<std::pair<Eigen::Index, float>> within;
    std::vector<Eigen::Index> seed_index;
    std::vector<float> seed_dist;
    errors.run([&] {
      seed_index.resize(static_cast<size_t>(kSeeds));
      seed_dist.resize(static_cast<size_t>(kSeeds));
    });
#pragma omp for schedule(dynamic, 256)
    for (Eigen::Index i = 0; i < queries.rows(); ++i)
      errors.run([&] {
        const float* q = queries.row(i).data();
        nanoflann::KNNResultSet<float, Eigen::Index> rs(static_cast<size_t>(kSeeds));
        rs.init(seed_index.data(), seed_dist.data());
        tree_->index.index->findNeighbors(rs, q, nanoflann::SearchParams(32, 0.0f, true));
        // The best full distance among the seeds bounds the answer; prefix distances are lower bounds.
        auto full = [&](Eigen::Index t) { return (targets_.row(t) - queries.row(i)).squaredNorm(); };
        Eigen::Index best = seed_index[0];
        float best_d = full(best);
        const size_t found = rs.size();
        for (size_t s = 1; s < found; ++s) {
          float d = full(seed_index[s]);
          if (d < best_d || (d == best_d && seed_index[s] < best)) best = seed_index[s], best_d = d;
        }
        if (exact && found == size_t(kSeeds) && seed_dist[size_t(kSeeds - 1)] <= best_d) {
          // Some point outside the seeds may still be closer: every such point has prefix distance <= best_d.
          within.clear();
          nanoflann::SearchParams params(32, 0.0f, false);
          tree_->index.index->radiusSearch(q, best_d * (1 + 1e-6f) + 1e-30f, within, params);
          for (const auto& item : within) {
            if (item.second > best_d) continue;
            float d = full(item.first);
            if (d < best_d || (d == best_d && item.first < best)) best = item.first, best_d = d;
          }
        }
        result[size_t(i)] = int(best);
      });
  }
  errors.rethrow();
  (void)P;
  return result;
}

std::vector<int> NearestNeighbors::query_brute_force(const RowMatrixXf& queries) const {
  Eigen::MatrixXi idx;
  Eigen::MatrixXf dist;
  knn_brute_force(queries, 1, idx, dist);
  return std::vector<int>(idx.data(), idx.data() + idx.size());
}

void NearestNeighbors::query_knn(const RowMatrixXf& queries, int k, Eigen::MatrixXi& indices,
                                 Eigen::MatrixXf& distances) const {
  if (queries.cols() != targets_.cols()) throw Error(ExitCode::kInternal, "nearest neighbours: dimensions differ");
  k = std::min<int>(k, int(targets_.rows()));
  indices.resize(queries.rows(), k);
  distances.resize(queries.rows(), k);
  // The prefix trees answer single nearest neighbours only.
  if (method_ != NearestMethod::kKdTree) return knn_brute_force(queries, k, indices, distances);
  util::ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 256)
  for (Eigen::Index i = 0; i < queries.rows(); ++i)
    errors.run([&] {
      std::vector<Eigen::Index> idx(static_cast<size_t>(k));
      std::vector<float> d(static_cast<size_t>(k));
      nanoflann::KNNResultSet<float, Eigen::Index> rs(static_cast<size_t>(k));
      rs.init(idx.data(), d.data());
      tree_->index.index->findNeighbors(rs, queries.row(i).data(), nanoflann::SearchParams(32, 0.0f, true));
      for (int j = 0; j < k; ++j) {
        indices(i, j) = int(idx[size_t(j)]);
        distances(i, j) = d[size_t(j)];
      }
    });
  errors.rethrow();
}

void NearestNeighbors::knn_brute_force(const RowMatrixXf& queries, int k_out, Eigen::MatrixXi& indices,
                                       Eigen::MatrixXf& distances) const {
  // ||q - t||^2 = ||q||^2 - 2 q.t + ||t||^2 on GEMM tiles selects candidates fast but loses digits to
  // cancellation; a few more candidates than asked are kept and re-ranked by the exact distance.
  constexpr int kSpare = 4;
  k_out = std::min<int>(k_out, int(targets_.rows()));
  const int k = std::min<int>(k_out + kSpare, int(targets_.rows()));
  indices.resize(queries.rows(), k_out);
  distances.resize(queries.rows(), k_out);
  constexpr Eigen::Index kQueryBlock = 256, kTargetBlock = 2048;
  const Eigen::Index m = queries.rows(), n = targets_.rows();
  const Eigen::Index blocks = (m + kQueryBlock - 1) / kQueryBlock;
  util::ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 1)
  for (Eigen::Index b = 0; b < blocks; ++b)
    errors.run([&] {
      const Eigen::Index q0 = b * kQueryBlock, qn = std::min(kQueryBlock, m - q0);
      // per query a max-heap of the k best (distance, index) pairs
      std::vector<std::vector<std::pair<float, int>>> heaps(static_cast<size_t>(qn));
      // Row-major: the selection below walks a query's distances contiguously.
      Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> tile(qn, kTargetBlock);
      Eigen::VectorXf qnorm = queries.middleRows(q0, qn).rowwise().squaredNorm();
      for (Eigen::Index t0 = 0; t0 < n; t0 += kTargetBlock) {
        const Eigen::Index tn = std::min(kTargetBlock, n - t0);
        tile.leftCols(tn).noalias() = queries.middleRows(q0, qn) * targets_.middleRows(t0, tn).transpose();
        for (Eigen::Index i = 0; i < qn; ++i) {
          auto& h = heaps[size_t(i)];
          const float* row = tile.row(i).data();
          const float* tnorm = target_norms_.data() + t0;
          const float qi = qnorm[i];
          for (Eigen::Index j = 0; j < tn; ++j) {
            const float d = qi + tnorm[j] - 2.0f * row[j];
            if (int(h.size()) >= k && !(d <= h.front().first)) continue;  // the common case: not among the best
            std::pair<float, int> cand{std::max(0.0f, d), int(t0 + j)};
            if (int(h.size()) < k) {
              h.push_back(cand);
              std::push_heap(h.begin(), h.end());
            } else if (cand < h.front()) {
              std::pop_heap(h.begin(), h.end());
              h.back() = cand;
              std::push_heap(h.begin(), h.end());
            }
          }
        }
      }
      for (Eigen::Index i = 0; i < qn; ++i) {
        auto& h = heaps[size_t(i)];
        for (auto& c : h) c.first = (targets_.row(c.second) - queries.row(q0 + i)).squaredNorm();
        std::sort(h.begin(), h.end());
        for (int j = 0; j < k_out; ++j) {
          indices(q0 + i, j) = h[size_t(j)].second;
          distances(q0 + i, j) = h[size_t(j)].first;
        }
      }
    });
  errors.rethrow();
}

std::vector<int> nearest_rows(const RowMatrixXf& queries, const RowMatrixXf& targets, NearestMethod method) {
  return NearestNeighbors(targets, method).query(queries);
}

}  // namespace rfcorr::fmap
