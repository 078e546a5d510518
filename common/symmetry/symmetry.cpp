#include "symmetry/symmetry.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "geodesic/point_index.hpp"
#include "mesh/geometry.hpp"
#include "util/error.hpp"
#include "util/parallel.hpp"

namespace rfcorr::symmetry {

namespace {

struct Plane {
  Eigen::Vector3d n;
  double offset;
};

// Nearest vertex to every reflected vertex, and the distances.
void match(const mesh::TriMesh& m, const geodesic::PointIndex& index, const Plane& plane, std::vector<int>& to,
           std::vector<double>& distance) {
  const int n = m.num_vertices();
  to.resize(size_t(n));
  distance.resize(size_t(n));
  util::ParallelErrors errors;
#pragma omp parallel for schedule(static)
  for (int v = 0; v < n; ++v)
    errors.run([&] {
      Eigen::Vector3d r = reflect(m.V.row(v).transpose(), plane.n, plane.offset);
      auto [w, d2] = index.nearest(r.data());
      to[size_t(v)] = w;
      distance[size_t(v)] = std::sqrt(d2);
    });
  errors.rethrow();
}

double mean(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return x.empty() ? 0.0 : s / double(x.size());
}

// Trimmed ICP for a mirror plane: refit to the closest `trim` fraction of the matched pairs.
Plane refine(const mesh::TriMesh& m, const geodesic::PointIndex& index, Plane plane, const SymmetryOptions& o) {
  std::vector<int> to;
  std::vector<double> distance;
  for (int it = 0; it < o.iterations; ++it) {
    match(m, index, plane, to, distance);
    std::vector<double> sorted = distance;
    size_t keep = std::max<size_t>(3, size_t(o.trim * double(sorted.size())));
    keep = std::min(keep, sorted.size());
    std::nth_element(sorted.begin(), sorted.begin() + long(keep) - 1, sorted.end());
    const double cut = sorted[keep - 1];
    // A pair (p, q) mirrored by the plane has p - q along the normal and its midpoint on the plane. Pairs
    // that are (nearly) fixed points carry no direction but do carry the offset.
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    std::vector<int> used;
    for (int v = 0; v < m.num_vertices(); ++v) {
      if (distance[size_t(v)] > cut) continue;
      Eigen::Vector3d d = m.V.row(v).transpose() - m.V.row(to[size_t(v)]).transpose();
      scatter += d * d.transpose();
      used.push_back(v);
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
    Eigen::Vector3d n = eig.eigenvectors().col(2);
    if (!(eig.eigenvalues()[2] > 0)) break;  // every pair is a fixed point: nothing to refine
    if (n.dot(plane.n) < 0) n = -n;
    double offset = 0;
    for (int v : used) offset += n.dot(0.5 * (m.V.row(v) + m.V.row(to[size_t(v)])).transpose());
    offset /= double(used.size());
    const bool converged = (n - plane.n).norm() < 1e-12 && std::abs(offset - plane.offset) < 1e-12;
    plane = {n, offset};
    if (converged) break;
  }
  return plane;
}

}  // namespace

SymmetryResult compute_symmetry(const mesh::TriMesh& m, const SymmetryOptions& o) {
  config::validate("symmetry", o, "symmetry plane");
  const int n = m.num_vertices();
  if (n < 3 || m.num_faces() < 1) throw InputError("mesh", "", "too small for a symmetry plane");
  SymmetryResult r;
  r.sqrt_area = std::sqrt(mesh::surface_area(m));

  // Area-weighted centroid and covariance: the principal planes are the candidates.
  Eigen::VectorXd areas = mesh::face_areas(m);
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(n);
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) weight[m.F(f, k)] += areas[f] / 3.0;
  const double total = weight.sum();
  Eigen::Vector3d centroid = (m.V.transpose() * weight) / total;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int v = 0; v < n; ++v) {
    Eigen::Vector3d x = m.V.row(v).transpose() - centroid;
    cov += weight[v] * x * x.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / total);

  geodesic::PointIndex index(geodesic::PointIndex::Points(m.V));
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> to;
  std::vector<double> distance;
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Vector3d normal = eig.eigenvectors().col(2 - axis);  // 0 = largest variance
    Plane plane = refine(m, index, {normal, normal.dot(centroid)}, o);
    match(m, index, plane, to, distance);
    double score = mean(distance);
    if (score < best) {
      best = score;
      r.normal = plane.n;
      r.offset = plane.offset;
      r.map = to;
      r.residual = distance;
      r.chosen_axis = axis;
    }
  }
  for (double& d : r.residual) d /= r.sqrt_area;
  r.mean_residual = mean(r.residual);
  r.max_residual = *std::max_element(r.residual.begin(), r.residual.end());
  long involutive = 0;
  for (int v = 0; v < n; ++v) involutive += r.map[size_t(r.map[size_t(v)])] == v;
  r.involution = double(involutive) / double(n);
  return r;
}

}  // namespace rfcorr::symmetry
