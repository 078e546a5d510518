#include "geodesic/heat.hpp"

#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>

#include "geodesic/cholmod.hpp"
#include "geodesic/internal.hpp"
#include "geodesic/intrinsic.hpp"
#include "mesh/neighbours.hpp"
#include "mesh/topology.hpp"
#include "util/error.hpp"

namespace rfcorr::geodesic {

namespace {

// One triangle of the operators, laid out in its own plane from its side lengths: corner 0 at the origin,
// corner 1 on the x axis, corner 2 above it.
struct Face {
  Eigen::Vector3i corner;
  double area;
  Eigen::Matrix<double, 2, 3> gradient;  // column k: gradient of the hat function of corner k
};

// lengths: l01, l12, l20. Returns false for a triangle without area.
bool layout_face(const Eigen::Vector3i& corner, double l01, double l12, double l20, Face& face) {
  if (!(l01 > 0)) return false;
  double x = (l01 * l01 + l20 * l20 - l12 * l12) / (2 * l01);
  double y2 = l20 * l20 - x * x;
  if (!(y2 > 0)) return false;
  const Eigen::Vector2d p[3] = {{0, 0}, {l01, 0}, {x, std::sqrt(y2)}};
  const double twice_area = l01 * p[2].y();
  // A needle or cap whose angles cannot be computed reliably carries no area worth keeping.
  if (!(twice_area > 1e-12 * std::max({l01 * l01, l12 * l12, l20 * l20}))) return false;
  face.corner = corner;
  face.area = 0.5 * twice_area;
  for (int k = 0; k < 3; ++k) {
    // The side opposite corner k, counter-clockwise, turned a quarter inwards: it points to corner k.
    Eigen::Vector2d side = p[(k + 2) % 3] - p[(k + 1) % 3];
    face.gradient.col(k) = Eigen::Vector2d(-side.y(), side.x()) / twice_area;
  }
  return true;
}

}  // namespace

struct HeatSolver::Impl {
  int n = 0;                            // vertices of the input
  int nv = 0;                           // vertices of the operators (coincident input vertices welded)
  std::vector<int> original;            // operator vertex -> input vertex (the first of a welded group)
  std::vector<int> same_as;             // input vertex -> the input vertex whose distances it takes (welded)
  std::vector<std::vector<int>> copies; // input vertex -> operator vertices (empty: on no face)
  std::vector<Face> faces;
  Eigen::VectorXi component;            // per operator vertex, -1 on no face
  double t = 0;
  int degenerate = 0;
  long flips = 0;
  int block = 32;
  std::unique_ptr<CholmodFactor> heat_flow, poisson;

  void build(const mesh::TriMesh& mesh, const HeatOptions& options);
  void factorise(double mean_side, const HeatOptions& options);
  void solve_block(const int* sources, int count, Eigen::Ref<Eigen::MatrixXd> out) const;
};

void HeatSolver::Impl::build(const mesh::TriMesh& input, const HeatOptions& options) {
  n = input.num_vertices();
  block = std::max(1, options.block_size);
  // Coincident vertices that share no face (marching cubes, unwelded exports) would be cracks the heat
  // cannot cross: they are one vertex of the operators, and every copy gets its distances.
  const mesh::Welding welding = mesh::weld_coincident(input.V, mesh::kDefaultWeldTolerance);
  mesh::TriMesh welded_mesh;
  if (welding.num_merged() > 0) welded_mesh = mesh::apply_welding(input, welding);
  const mesh::TriMesh& mesh = welding.num_merged() > 0 ? welded_mesh : input;
  double side_sum = 0;
  long sides = 0;
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      side_sum += (mesh.V.row(mesh.F(f, k)) - mesh.V.row(mesh.F(f, (k + 1) % 3))).norm();
      ++sides;
    }
  // Both ways work on the soup's own vertices: per-face operators ignore orientation, and the intrinsic
  // triangulation only needs faces reoriented (no vertex is split, see intrinsic_from_soup).
  nv = mesh.num_vertices();
  original.assign(size_t(nv), -1);
  copies.assign(size_t(n), {});
  for (int i = n - 1; i >= 0; --i) original[size_t(welding.welded[size_t(i)])] = i;
  if (welding.num_merged() > 0) {
    same_as.resize(size_t(n));
    for (int i = 0; i < n; ++i) same_as[size_t(i)] = original[size_t(welding.welded[size_t(i)])];
  }
  Face face;
  if (!options.intrinsic_delaunay) {
    for (int f = 0; f < mesh.num_faces(); ++f) {
      Eigen::Vector3i c = mesh.F.row(f).transpose();
      auto len = [&](int a, int b) { return (mesh.V.row(c[a]) - mesh.V.row(c[b])).norm(); };
      if (c[0] != c[1] && c[1] != c[2] && c[0] != c[2] && layout_face(c, len(0, 1), len(1, 2), len(2, 0), face))
        faces.push_back(face);
      else
        ++degenerate;
    }
  } else {
    SoupOrientation report;
    IntrinsicTriangulation tri = intrinsic_from_soup(mesh, &report);
    degenerate = report.dropped_faces;
    flips = flip_to_delaunay(tri, mesh::default_max_flips(tri));
    for (int f = 0; f < tri.num_faces(); ++f) {
      Eigen::Vector3i c(tri.tail[size_t(3 * f)], tri.tail[size_t(3 * f + 1)], tri.tail[size_t(3 * f + 2)]);
      if (layout_face(c, tri.length[size_t(3 * f)], tri.length[size_t(3 * f + 1)], tri.length[size_t(3 * f + 2)], face))
        faces.push_back(face);
      else
        ++degenerate;
    }
  }
  // Components of what the operators connect (flips keep them: a flip stays inside two faces).
  mesh::TriMesh kept;
  kept.V = mesh.V;
  kept.F.resize(Eigen::Index(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) kept.F.row(Eigen::Index(f)) = faces[f].corner.transpose();
  mesh::connected_components(kept, component);
  for (int i = 0; i < n; ++i)
    if (component[welding.welded[size_t(i)]] >= 0) copies[size_t(i)].push_back(welding.welded[size_t(i)]);
  factorise(sides ? side_sum / double(sides) : 0.0, options);
}

void HeatSolver::Impl::factorise(double mean_side, const HeatOptions& options) {
  t = options.time_factor * mean_side * mean_side;
  // Stiffness L = G^T A G (the cotangent Laplacian, positive semi-definite) and lumped mass M.
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(nv);
  std::vector<Eigen::Triplet<double>> stiffness;
  stiffness.reserve(faces.size() * 9);
  for (const Face& f : faces)
    for (int i = 0; i < 3; ++i) {
      mass[f.corner[i]] += f.area / 3.0;
      for (int j = 0; j < 3; ++j)
        stiffness.emplace_back(f.corner[i], f.corner[j], f.area * f.gradient.col(i).dot(f.gradient.col(j)));
    }
  Eigen::SparseMatrix<double> L(nv, nv);
  L.setFromTriplets(stiffness.begin(), stiffness.end());

  // L is singular (constants on each component): L + eps M with eps = 1e-10 of the typical ratio of
  // stiffness to mass removes that without a measurable effect (the right-hand side has no constant part).
  // A vertex on no face has no equation; it is pinned so that both systems stay definite.
  double mean_mass = 0, mean_diag = 0;
  int on_faces = 0;
  for (int i = 0; i < nv; ++i)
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
  Eigen::SparseMatrix<double> Mdiag(nv, nv), Pin(nv, nv);
  std::vector<Eigen::Triplet<double>> m_entries, pin_entries;
  for (int i = 0; i < nv; ++i) {
    if (mass[i] > 0) {
      m_entries.emplace_back(i, i, mass[i]);
    } else {
      pin_entries.emplace_back(i, i, 1.0);
    }
  }
  Mdiag.setFromTriplets(m_entries.begin(), m_entries.end());
  Pin.setFromTriplets(pin_entries.begin(), pin_entries.end());
  Eigen::SparseMatrix<double> flow = Mdiag + t * L + Pin;
  Eigen::SparseMatrix<double> poiss = L + eps * Mdiag + Pin;
  heat_flow = std::make_unique<CholmodFactor>(flow, "heat method (M + tL)");
  poisson = std::make_unique<CholmodFactor>(poiss, "heat method (L + eps M)");
}

void HeatSolver::Impl::solve_block(const int* sources, int count, Eigen::Ref<Eigen::MatrixXd> out) const {
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nv, count), u;
  for (int j = 0; j < count; ++j)
    for (int c : copies[size_t(sources[j])]) rhs(c, j) = 1.0;
  heat_flow->solve(rhs, u);
  // Normalised negative gradient of the heat per face, integrated against each hat function's gradient:
  // the right-hand side of the Poisson problem min |grad phi - X|^2, i.e. L phi = G^T A X. Row-major copies
  // keep a vertex's values for all sources of the block together.
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const RowMajor ur = u;
  RowMajor div = RowMajor::Zero(nv, count);
  for (const Face& f : faces) {
    const double* u0 = ur.row(f.corner[0]).data();
    const double* u1 = ur.row(f.corner[1]).data();
    const double* u2 = ur.row(f.corner[2]).data();
    double* d0 = div.row(f.corner[0]).data();
    double* d1 = div.row(f.corner[1]).data();
    double* d2 = div.row(f.corner[2]).data();
    const Eigen::Matrix<double, 2, 3>& g = f.gradient;
    for (int j = 0; j < count; ++j) {
      const double gx = g(0, 0) * u0[j] + g(0, 1) * u1[j] + g(0, 2) * u2[j];
      const double gy = g(1, 0) * u0[j] + g(1, 1) * u1[j] + g(1, 2) * u2[j];
      const double norm = std::sqrt(gx * gx + gy * gy);
      if (!(norm > 0)) continue;  // no heat arrived (another component): no direction
      const double xs = -f.area / norm, x = gx * xs, y = gy * xs;
      d0[j] += g(0, 0) * x + g(1, 0) * y;
      d1[j] += g(0, 1) * x + g(1, 1) * y;
      d2[j] += g(0, 2) * x + g(1, 2) * y;
    }
  }
  rhs = div;
  Eigen::MatrixXd phi;
  poisson->solve(rhs, phi);
  const double inf = std::numeric_limits<double>::infinity();
  for (int j = 0; j < count; ++j) {
    const int s = sources[j];
    auto column = out.col(j);
    column.setConstant(inf);
    column[s] = 0.0;
    const auto& starts = copies[size_t(s)];
    if (starts.empty()) continue;
    double base = inf;
    for (int c : starts) base = std::min(base, phi(c, j));
    // A split vertex may join pieces that are separate components of the repaired mesh.
    std::vector<int> reached;
    for (int c : starts) reached.push_back(component[c]);
    for (int v = 0; v < nv; ++v) {
      if (std::find(reached.begin(), reached.end(), component[v]) == reached.end()) continue;
      double& o = column[original[size_t(v)]];
      o = std::min(o, std::max(0.0, phi(v, j) - base));
    }
    column[s] = 0.0;
    if (!same_as.empty())
      for (int i = 0; i < n; ++i)
        if (same_as[size_t(i)] != i) column[i] = column[same_as[size_t(i)]];
  }
}

HeatSolver::HeatSolver(const mesh::TriMesh& mesh, const HeatOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->build(mesh, options);
}

HeatSolver::~HeatSolver() = default;

int HeatSolver::num_vertices() const { return impl_->n; }
double HeatSolver::time_step() const { return impl_->t; }
int HeatSolver::num_degenerate_faces() const { return impl_->degenerate; }
long HeatSolver::num_flips() const { return impl_->flips; }
long HeatSolver::factor_nonzeros() const {
  return impl_->heat_flow->factor_nonzeros() + impl_->poisson->factor_nonzeros();
}

Eigen::MatrixXd HeatSolver::distances(const std::vector<int>& sources) const {
  Eigen::MatrixXd out(impl_->n, Eigen::Index(sources.size()));
  distances_by_block(sources, [&](int first, const Eigen::Ref<const Eigen::MatrixXd>& block) {
    out.middleCols(first, block.cols()) = block;
  });
  return out;
}

void HeatSolver::distances_by_block(const std::vector<int>& sources, const BlockConsumer& consume) const {
  internal::check_sources(sources, impl_->n);
  const int S = int(sources.size());
  const int block = impl_->block;
  const int blocks = (S + block - 1) / block;
  // Blocks are fixed by the block size, not by the thread count, so every column is computed the same way
  // whatever the number of threads.
  internal::parallel_for(blocks, [&](int b) {
    const int first = b * block, count = std::min(block, S - first);
    Eigen::MatrixXd out(impl_->n, count);
    impl_->solve_block(sources.data() + first, count, out);
    consume(first, out);
  });
}

}  // namespace rfcorr::geodesic
