#include "geodesic/heat.hpp"

#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <cmath>
#include <limits>

#include "geodesic/cholmod.hpp"
#include "geodesic/components.hpp"
#include "geodesic/surface.hpp"
#include "geodesic/internal.hpp"
#include "util/error.hpp"

namespace rfcorr::geodesic {

struct HeatSolver::Impl {
  int n = 0;
  std::vector<Eigen::Vector3i> faces;          // faces kept (non-degenerate)
  std::vector<double> area;                    // per kept face
  std::vector<Eigen::Matrix3d> gradient;       // per kept face: column k = gradient of the hat function of corner k
  std::vector<int> component;                  // per vertex
  double t = 0;
  int degenerate = 0;
  int block = 32;
  std::unique_ptr<CholmodFactor> heat_flow, poisson;

  void build(const mesh::TriMesh& mesh, const HeatOptions& options);
  void solve_block(const int* sources, int count, Eigen::Ref<Eigen::MatrixXd> out) const;
};

void HeatSolver::Impl::build(const mesh::TriMesh& mesh, const HeatOptions& options) {
  n = mesh.num_vertices();
  block = std::max(1, options.block_size);
  component = vertex_components(mesh);
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::Triplet<double>> stiffness;
  stiffness.reserve(size_t(mesh.num_faces()) * 9);
  double side_sum = 0;
  long sides = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    Eigen::Vector3i v = mesh.F.row(f).transpose();
    Eigen::Vector3d p[3] = {mesh.V.row(v[0]).transpose(), mesh.V.row(v[1]).transpose(),
                            mesh.V.row(v[2]).transpose()};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2] || is_degenerate_triangle(p[0], p[1], p[2])) {
      ++degenerate;
      continue;
    }
    Eigen::Vector3d normal = (p[1] - p[0]).cross(p[2] - p[0]);
    double twice_area = normal.norm();
    normal /= twice_area;
    Eigen::Matrix3d g;
    for (int k = 0; k < 3; ++k) {
      // The side opposite corner k, in the face's own winding: its normal rotated into the plane points
      // towards corner k. Flipping the winding flips both the side and the normal, so g does not change.
      Eigen::Vector3d side = p[(k + 2) % 3] - p[(k + 1) % 3];
      g.col(k) = normal.cross(side) / twice_area;
      side_sum += side.norm();
      ++sides;
    }
    double a = 0.5 * twice_area;
    faces.push_back(v);
    area.push_back(a);
    gradient.push_back(g);
    for (int i = 0; i < 3; ++i) {
      mass[v[i]] += a / 3.0;
      for (int j = 0; j < 3; ++j) stiffness.emplace_back(v[i], v[j], a * g.col(i).dot(g.col(j)));
    }
  }
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(stiffness.begin(), stiffness.end());
  double h = sides ? side_sum / double(sides) : 0.0;
  t = options.time_factor * h * h;

  // A vertex on no face has no equation; pin it so that both systems stay definite (it is unreachable from
  // every other vertex anyway).
  double mean_mass = 0, mean_diag = 0;
  int on_faces = 0;
  for (int i = 0; i < n; ++i)
    if (mass[i] > 0) {
      mean_mass += mass[i];
      mean_diag += L.coeff(i, i);
      ++on_faces;
    }
  if (on_faces) {
    mean_mass /= on_faces;
    mean_diag /= on_faces;
  }
  const double eps = on_faces ? 1e-10 * mean_diag / mean_mass : 1.0;
  std::vector<Eigen::Triplet<double>> flow, poiss;
  for (int k = 0; k < L.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, k); it; ++it) {
      flow.emplace_back(int(it.row()), int(it.col()), t * it.value());
      poiss.emplace_back(int(it.row()), int(it.col()), it.value());
    }
  for (int i = 0; i < n; ++i) {
    double m = mass[i] > 0 ? mass[i] : mean_mass > 0 ? mean_mass : 1.0;
    flow.emplace_back(i, i, m);
    poiss.emplace_back(i, i, mass[i] > 0 ? eps * mass[i] : 1.0);
  }
  Eigen::SparseMatrix<double> A(n, n), B(n, n);
  A.setFromTriplets(flow.begin(), flow.end());
  B.setFromTriplets(poiss.begin(), poiss.end());
  heat_flow = std::make_unique<CholmodFactor>(A, "heat method (M + tL)");
  poisson = std::make_unique<CholmodFactor>(B, "heat method (L + eps M)");
}

void HeatSolver::Impl::solve_block(const int* sources, int count, Eigen::Ref<Eigen::MatrixXd> out) const {
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, count), u;
  for (int j = 0; j < count; ++j) rhs(sources[j], j) = 1.0;
  heat_flow->solve(rhs, u);
  // Normalised negative gradient of the heat per face, integrated against each hat function's gradient:
  // the right-hand side of the Poisson problem min |grad phi - X|^2, i.e. L phi = G^T A X.
  rhs.setZero();
  for (size_t f = 0; f < faces.size(); ++f) {
    const Eigen::Vector3i& v = faces[f];
    const Eigen::Matrix3d& g = gradient[f];
    for (int j = 0; j < count; ++j) {
      Eigen::Vector3d grad = g.col(0) * u(v[0], j) + g.col(1) * u(v[1], j) + g.col(2) * u(v[2], j);
      double norm = grad.norm();
      // Where the heat underflowed to zero there is no direction; such faces lie on another component.
      if (!(norm > 0)) continue;
      Eigen::Vector3d x = grad * (-area[f] / norm);
      for (int k = 0; k < 3; ++k) rhs(v[k], j) += g.col(k).dot(x);
    }
  }
  Eigen::MatrixXd phi;
  poisson->solve(rhs, phi);
  const double inf = std::numeric_limits<double>::infinity();
  for (int j = 0; j < count; ++j) {
    const int s = sources[j];
    const double base = phi(s, j);
    const int c = component[size_t(s)];
    for (int i = 0; i < n; ++i)
      out(i, j) = component[size_t(i)] != c ? inf : std::max(0.0, phi(i, j) - base);
    out(s, j) = 0.0;
  }
}

HeatSolver::HeatSolver(const mesh::TriMesh& mesh, const HeatOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->build(mesh, options);
}

HeatSolver::~HeatSolver() = default;

int HeatSolver::num_vertices() const { return impl_->n; }
double HeatSolver::time_step() const { return impl_->t; }
int HeatSolver::num_degenerate_faces() const { return impl_->degenerate; }
long HeatSolver::factor_nonzeros() const {
  return impl_->heat_flow->factor_nonzeros() + impl_->poisson->factor_nonzeros();
}

Eigen::MatrixXd HeatSolver::distances(const std::vector<int>& sources) const {
  internal::check_sources(sources, impl_->n);
  const int S = int(sources.size());
  Eigen::MatrixXd out(impl_->n, S);
  const int block = impl_->block;
  const int blocks = (S + block - 1) / block;
  // Blocks are fixed by the block size, not by the thread count, so every column is computed the same way
  // whatever the number of threads.
  internal::parallel_for(blocks, [&](int b) {
    const int first = b * block, count = std::min(block, S - first);
    impl_->solve_block(sources.data() + first, count, out.middleCols(first, count));
  });
  return out;
}

}  // namespace rfcorr::geodesic
