#include "geodesic/coverage.hpp"

#include <cmath>

#include "geodesic/point_index.hpp"
#include "mesh/geometry.hpp"
#include "util/parallel.hpp"

namespace rfcorr::geodesic {

double covered_fraction(const mesh::TriMesh& target, const std::vector<int>& image, double radius) {
  if (target.num_faces() == 0) return -1;
  const int n = target.num_vertices();
  std::vector<char> hit(size_t(n), 0);
  int distinct = 0;
  for (int v : image)
    if (v >= 0 && v < n && !hit[size_t(v)]) hit[size_t(v)] = 1, ++distinct;
  if (distinct == 0) return 0;
  geodesic::PointIndex::Points points(distinct, 3);
  for (int v = 0, row = 0; v < n; ++v)
    if (hit[size_t(v)]) points.row(row++) = target.V.row(v);
  const geodesic::PointIndex index(std::move(points));
  const Eigen::VectorXd face_area = mesh::face_areas(target);
  Eigen::VectorXd vertex_area = Eigen::VectorXd::Zero(n);
  for (int f = 0; f < target.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) vertex_area(target.F(f, c)) += face_area(f) / 3;
  const double total = face_area.sum();
  if (!(total > 0)) return 0;
  const double limit = radius * std::sqrt(total);
  std::vector<char> covered(size_t(n), 0);
  util::ParallelErrors errors;
#pragma omp parallel for schedule(static)
  for (int v = 0; v < n; ++v)
    errors.run([&] {
      const Eigen::RowVector3d p = target.V.row(v);
      covered[size_t(v)] = index.nearest(p.data()).second <= limit * limit;
    });
  errors.rethrow();
  double area = 0;
  for (int v = 0; v < n; ++v) area += covered[size_t(v)] ? vertex_area(v) : 0;
  return area / total;
}

}  // namespace rfcorr::geodesic
