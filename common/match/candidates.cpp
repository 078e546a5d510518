#include "match/candidates.hpp"

#include <algorithm>
#include <unordered_map>

#include "util/error.hpp"

namespace rfcorr::match {

SoftMap soft_map_to_reference(const PredictionMatrix& X_M, const std::vector<int>& label_of_R, int num_R) {
  const int L = int(X_M.rows());
  std::vector<int> vertex_of_label(size_t(L), -1);
  if (label_of_R.empty()) {
    if (num_R != L)
      throw InputError("reference labelling", "", "the reference has " + std::to_string(num_R) +
                                                     " vertices but the forest " + std::to_string(L) +
                                                     " labels; give the reference's labelling");
    for (int l = 0; l < L; ++l) vertex_of_label[size_t(l)] = l;
  } else {
    if (int(label_of_R.size()) != num_R)
      throw InputError("reference labelling", "", "has " + std::to_string(label_of_R.size()) + " entries for " +
                                                     std::to_string(num_R) + " vertices");
    for (int r = 0; r < num_R; ++r) {
      int l = label_of_R[size_t(r)];
      if (l < 0) continue;
      if (l >= L) throw InputError("reference labelling", "vertex " + std::to_string(r), "label " + std::to_string(l) + " is not below the forest's " + std::to_string(L) + " labels");
      if (vertex_of_label[size_t(l)] < 0) vertex_of_label[size_t(l)] = r;  // T_R is a bijection on its support
    }
  }
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(size_t(X_M.nonZeros()));
  for (int l = 0; l < L; ++l) {
    const int r = vertex_of_label[size_t(l)];
    if (r < 0) continue;
    for (PredictionMatrix::InnerIterator it(X_M, l); it; ++it) entries.emplace_back(r, it.col(), double(it.value()));
  }
  SoftMap X(num_R, X_M.cols());
  X.setFromTriplets(entries.begin(), entries.end());
  return X;
}

std::vector<Candidate> candidates_at_samples(const SoftMap& X_MR, const std::vector<int>& samples, int max_per_sample,
                                             double min_probability) {
  std::vector<Candidate> out;
  for (size_t s = 0; s < samples.size(); ++s) {
    const int m = samples[s];
    if (m < 0 || m >= X_MR.cols()) throw InputError("samples", "entry " + std::to_string(s), "vertex " + std::to_string(m) + " is out of range");
    std::vector<std::pair<double, int>> column;
    for (SoftMap::InnerIterator it(X_MR, m); it; ++it)
      if (it.value() > 0 && it.value() >= min_probability) column.emplace_back(it.value(), int(it.row()));
    std::sort(column.begin(), column.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    });
    if (max_per_sample > 0 && int(column.size()) > max_per_sample) column.resize(size_t(max_per_sample));
    for (const auto& [prob, r] : column) out.push_back({int(s), r, prob});
  }
  return out;
}

std::vector<int> compact_targets(std::vector<Candidate>& candidates) {
  std::vector<int> targets;
  std::unordered_map<int, int> index;
  for (auto& c : candidates) {
    auto [it, inserted] = index.emplace(c.q, int(targets.size()));
    if (inserted) targets.push_back(c.q);
    c.q = it->second;
  }
  return targets;
}

std::vector<int> map_from_labels(const Eigen::VectorXi& label, const std::vector<int>& label_of_R, int num_R) {
  std::vector<int> vertex_of_label;
  if (!label_of_R.empty()) {
    int L = 0;
    for (int l : label_of_R) L = std::max(L, l + 1);
    for (Eigen::Index m = 0; m < label.size(); ++m) L = std::max(L, label[m] + 1);
    vertex_of_label.assign(size_t(L), -1);
    for (int r = 0; r < int(label_of_R.size()); ++r)
      if (label_of_R[size_t(r)] >= 0 && vertex_of_label[size_t(label_of_R[size_t(r)])] < 0)
        vertex_of_label[size_t(label_of_R[size_t(r)])] = r;
  }
  std::vector<int> map(static_cast<size_t>(label.size()), -1);
  for (Eigen::Index m = 0; m < label.size(); ++m) {
    const int l = label[m];
    if (l < 0) continue;
    map[size_t(m)] = label_of_R.empty() ? (l < num_R ? l : -1) : (size_t(l) < vertex_of_label.size() ? vertex_of_label[size_t(l)] : -1);
  }
  return map;
}

}  // namespace rfcorr::match
