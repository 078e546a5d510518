#include "geodesic/point_index.hpp"

#include <algorithm>
#include <nanoflann.hpp>

namespace rfcorr::geodesic {

namespace {
struct Adaptor {
  const PointIndex::Points* points;
  size_t kdtree_get_point_count() const { return size_t(points->rows()); }
  double kdtree_get_pt(size_t i, size_t d) const { return (*points)(Eigen::Index(i), Eigen::Index(d)); }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>, Adaptor, -1, size_t>;
}  // namespace

struct PointIndex::Tree {
  Adaptor adaptor;
  geodesic::Tree tree;
  Tree(const Points* p)
      : adaptor{p}, tree(int(p->cols()), adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree.buildIndex();
  }
};

PointIndex::PointIndex(Points points) : points_(std::move(points)) {
  tree_ = std::make_unique<Tree>(&points_);
}

PointIndex::~PointIndex() = default;

std::pair<int, double> PointIndex::nearest(const double* query) const {
  size_t index = 0;
  double d2 = 0;
  nanoflann::KNNResultSet<double, size_t> result(1);
  result.init(&index, &d2);
  tree_->tree.findNeighbors(result, query, nanoflann::SearchParams());
  return {int(index), d2};
}

std::vector<int> PointIndex::within(const double* query, double radius) const {
  std::vector<std::pair<size_t, double>> matches;
  nanoflann::SearchParams params;
  params.sorted = false;
  tree_->tree.radiusSearch(query, radius * radius, matches, params);
  std::vector<int> out;
  out.reserve(matches.size());
  for (const auto& m : matches) out.push_back(int(m.first));
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace rfcorr::geodesic
