#include "fmap/orientation.hpp"

#include <Eigen/Geometry>

#include <cmath>

#include "util/error.hpp"

namespace rfcorr::fmap {

void OrientationOptions::declare(config::OptionSet& s, const std::string& prefix) {
  s.add_enum(prefix + "orientation", &mode, orientation_mode_names(),
        "keep the side the surface orientation says is right, with the reference's symmetry map (--sym): none, "
        "global (the map or its mirror, whichever scores higher) or local (also every region whose smoothed "
        "orientation score is negative goes to its mirror side); docs/orientation.md");
  s.add(prefix + "orientation_smoothing", &smoothing,
        "eigenpairs of the test shape on which the mapped positions and the local orientation score are smoothed")
      .at_least(1);
  s.add(prefix + "orientation_max_residual", &max_symmetry_residual,
        "skip the side decision when the symmetry artifact's mean residual (sqrt(area) units: how far the "
        "reflected surface lies from the surface) is above this: a plane symmetry of a pose that is not "
        "mirror-symmetric pairs points that do not correspond")
      .above(0);
}

void face_normals(const mesh::TriMesh& mesh, Eigen::MatrixXd& normals, Eigen::VectorXd& areas) {
  normals.resize(mesh.num_faces(), 3);
  areas.resize(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)).transpose();
    const Eigen::Vector3d n = (mesh.V.row(mesh.F(f, 1)).transpose() - a).cross(mesh.V.row(mesh.F(f, 2)).transpose() - a);
    const double len = n.norm();
    areas[f] = 0.5 * len;
    normals.row(f) = len > 0 ? Eigen::RowVector3d((n / len).transpose()) : Eigen::RowVector3d::Zero();
  }
}

Eigen::MatrixXd vertex_normals(const mesh::TriMesh& mesh) {
  Eigen::MatrixXd N, V = Eigen::MatrixXd::Zero(mesh.num_vertices(), 3);
  Eigen::VectorXd A;
  face_normals(mesh, N, A);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) V.row(mesh.F(f, c)) += A[f] * N.row(f);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double len = V.row(v).norm();
    if (len > 0) V.row(v) /= len;
  }
  return V;
}

namespace {
// grad B_c = n x (v_{c+2} - v_{c+1}) / (2 area): the hat function of corner c rises across the opposite edge.
Eigen::Matrix3d hat_gradients(const mesh::TriMesh& mesh, int f, const Eigen::Vector3d& n, double area) {
  Eigen::Matrix3d G;  // row c = grad B_c
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector3d e = (mesh.V.row(mesh.F(f, (c + 2) % 3)) - mesh.V.row(mesh.F(f, (c + 1) % 3))).transpose();
    G.row(c) = area > 0 ? Eigen::RowVector3d((n.cross(e) / (2 * area)).transpose()) : Eigen::RowVector3d::Zero();
  }
  return G;
}

void check_sizes(const mesh::TriMesh& mesh, Eigen::Index rows, const char* what) {
  if (rows != mesh.num_vertices() && rows != mesh.num_faces())
    throw Error(ExitCode::kInternal, std::string("orientation: ") + what + " does not fit the mesh");
}
}  // namespace

Eigen::MatrixXd face_gradients(const mesh::TriMesh& mesh, const Eigen::VectorXd& f) {
  if (f.size() != mesh.num_vertices()) check_sizes(mesh, -1, "the function");
  Eigen::MatrixXd N, G(mesh.num_faces(), 3);
  Eigen::VectorXd A;
  face_normals(mesh, N, A);
  for (int t = 0; t < mesh.num_faces(); ++t) {
    const Eigen::Matrix3d H = hat_gradients(mesh, t, N.row(t).transpose(), A[t]);
    G.row(t) = f[mesh.F(t, 0)] * H.row(0) + f[mesh.F(t, 1)] * H.row(1) + f[mesh.F(t, 2)] * H.row(2);
  }
  return G;
}

namespace {
// Per face: w = grad g x n, so that <n, grad f x grad g> = <grad f, w> = sum_c f_c <grad B_c, w>; returns the
// #F x 3 coefficients a(t, c) = <grad B_c, w> and the face areas.
Eigen::MatrixXd operator_coefficients(const mesh::TriMesh& mesh, const Eigen::MatrixXd& grad_g, bool normalize,
                                      Eigen::VectorXd& areas) {
  if (grad_g.rows() != mesh.num_faces() || grad_g.cols() != 3) check_sizes(mesh, -1, "the gradient field");
  Eigen::MatrixXd N;
  face_normals(mesh, N, areas);
  Eigen::MatrixXd a(mesh.num_faces(), 3);
  for (int t = 0; t < mesh.num_faces(); ++t) {
    const Eigen::Vector3d n = N.row(t).transpose();
    Eigen::Vector3d g = grad_g.row(t).transpose();
    if (normalize) {
      const double len = g.norm();
      g = len > 1e-300 ? Eigen::Vector3d(g / len) : Eigen::Vector3d::Zero();
    }
    const Eigen::Vector3d w = g.cross(n);
    a.row(t) = (hat_gradients(mesh, t, n, areas[t]) * w).transpose();
  }
  return a;
}

// Sum of the areas of the faces around each vertex (3x the barycentric mass).
Eigen::VectorXd incident_area(const mesh::TriMesh& mesh, const Eigen::VectorXd& areas) {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(mesh.num_vertices());
  for (int t = 0; t < mesh.num_faces(); ++t)
    for (int c = 0; c < 3; ++c) s[mesh.F(t, c)] += areas[t];
  return s;
}
}  // namespace

Eigen::SparseMatrix<double> orientation_operator(const mesh::TriMesh& mesh, const Eigen::MatrixXd& grad_g,
                                                 bool normalize) {
  Eigen::VectorXd areas;
  const Eigen::MatrixXd a = operator_coefficients(mesh, grad_g, normalize, areas);
  const Eigen::VectorXd S = incident_area(mesh, areas);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(size_t(9) * size_t(mesh.num_faces()));
  for (int t = 0; t < mesh.num_faces(); ++t)
    for (int r = 0; r < 3; ++r) {
      const int v = mesh.F(t, r);
      if (!(S[v] > 0)) continue;
      for (int c = 0; c < 3; ++c) entries.emplace_back(v, mesh.F(t, c), areas[t] * a(t, c) / S[v]);
    }
  Eigen::SparseMatrix<double> O(mesh.num_vertices(), mesh.num_vertices());
  O.setFromTriplets(entries.begin(), entries.end());
  return O;
}

Eigen::MatrixXd pseudo_scalar_rows(const mesh::TriMesh& mesh, const Eigen::MatrixXd& functions,
                                   const Eigen::Matrix<int, Eigen::Dynamic, 2>& pairs, const Basis& phi,
                                   const Eigen::VectorXd& mass, int smoothing) {
  const Eigen::Index nv = mesh.num_vertices();
  if (functions.rows() != nv || phi.rows() != nv || mass.size() != nv || smoothing < 1 || phi.cols() < smoothing)
    throw Error(ExitCode::kInternal, "pseudo_scalar_rows: sizes do not fit");
  for (Eigen::Index j = 0; j < pairs.size(); ++j)
    if (pairs.data()[j] < 0 || pairs.data()[j] >= functions.cols())
      throw Error(ExitCode::kInternal, "pseudo_scalar_rows: a pair names a function that does not exist");
  Eigen::MatrixXd raw(nv, pairs.rows());
  std::vector<Eigen::SparseMatrix<double>> operators(size_t(functions.cols()));
  for (Eigen::Index j = 0; j < pairs.rows(); ++j) {
    auto& O = operators[size_t(pairs(j, 1))];
    if (O.size() == 0) O = orientation_operator(mesh, face_gradients(mesh, functions.col(pairs(j, 1))));
    raw.col(j) = O * functions.col(pairs(j, 0));
  }
  const auto basis = phi.leftCols(smoothing);
  const Eigen::MatrixXd coefficients = basis.transpose() * mass.asDiagonal() * raw;  // K x P
  return (basis * coefficients).transpose();
}

Eigen::MatrixXd reduced_orientation_operator(const mesh::TriMesh& mesh, const Eigen::VectorXd& mass,
                                             const Basis& phi, int k, const Eigen::VectorXd& g, bool normalize) {
  if (phi.rows() != mesh.num_vertices() || mass.size() != mesh.num_vertices() || phi.cols() < k || k < 1)
    throw Error(ExitCode::kInternal, "reduced_orientation_operator: sizes do not fit");
  Eigen::VectorXd areas;
  const Eigen::MatrixXd a = operator_coefficients(mesh, face_gradients(mesh, g), normalize, areas);
  const Eigen::VectorXd S = incident_area(mesh, areas);
  // Phi^T A O Phi = U^T W with, per face t, U(t,:) = area_t sum_v mass_v / S_v Phi(v,:) (the test side) and
  // W(t,:) = sum_c a(t,c) Phi(c,:) (the gradient side): one #F x k GEMM instead of a #V x #V operator.
  const int nf = mesh.num_faces();
  Eigen::MatrixXd U(nf, k), W(nf, k);
  for (int t = 0; t < nf; ++t) {
    U.row(t).setZero();
    W.row(t).setZero();
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.F(t, c);
      if (S[v] > 0) U.row(t) += (areas[t] * mass[v] / S[v]) * phi.row(v).head(k);
      W.row(t) += a(t, c) * phi.row(v).head(k);
    }
  }
  return U.transpose() * W;
}

OrientationScore orientation_score(const mesh::TriMesh& M, const Basis& phi_M, const Eigen::VectorXd& mass_M,
                                   const mesh::TriMesh& R, const std::vector<int>& T, int smoothing) {
  const int nv = M.num_vertices();
  if (Eigen::Index(T.size()) != nv || phi_M.rows() != nv || mass_M.size() != nv)
    throw Error(ExitCode::kInternal, "orientation_score: the map, basis and mass of M differ in size");
  const int k = std::max(1, std::min<int>(smoothing, int(phi_M.cols())));
  Eigen::MatrixXd P(nv, 3);
  for (int v = 0; v < nv; ++v) {
    if (T[size_t(v)] < 0 || T[size_t(v)] >= R.num_vertices()) throw Error(ExitCode::kInternal, "orientation_score: target out of range");
    P.row(v) = R.V.row(T[size_t(v)]);
  }
  // A point map is noisy at the scale of M's edges (neighbours land a few vertices apart, or on one vertex);
  // the mapped surface's orientation is a property of regions, so smooth the positions first.
  const auto B = phi_M.leftCols(k);
  const Eigen::MatrixXd smooth = B * (B.transpose() * (mass_M.asDiagonal() * P));
  const Eigen::MatrixXd nR = vertex_normals(R);
  Eigen::VectorXd signed_area = Eigen::VectorXd::Zero(nv), total_area = Eigen::VectorXd::Zero(nv);
  double sum_signed = 0, sum_total = 0;
  for (int t = 0; t < M.num_faces(); ++t) {
    const int a = M.F(t, 0), b = M.F(t, 1), c = M.F(t, 2);
    const Eigen::Vector3d ab = (smooth.row(b) - smooth.row(a)).transpose(), ac = (smooth.row(c) - smooth.row(a)).transpose();
    const Eigen::Vector3d n = ab.cross(ac);
    const Eigen::Vector3d ref = (nR.row(T[size_t(a)]) + nR.row(T[size_t(b)]) + nR.row(T[size_t(c)])).transpose();
    const double len = ref.norm();
    if (!(len > 0)) continue;
    const double s = n.dot(ref) / len, m = n.norm();
    sum_signed += s;
    sum_total += m;
    for (int v : {a, b, c}) {
      signed_area[v] += s;
      total_area[v] += m;
    }
  }
  OrientationScore score;
  score.global = sum_total > 0 ? sum_signed / sum_total : 0;
  // Region-level sign: both sums smoothed on the same basis (as densities), then their ratio.
  const Eigen::VectorXd ss = B * (B.transpose() * signed_area), st = B * (B.transpose() * total_area);
  score.local.resize(nv);
  double mirrored = 0;
  for (int v = 0; v < nv; ++v) {
    score.local[v] = st[v] > 0 ? std::max(-1.0, std::min(1.0, ss[v] / st[v])) : 0;
    if (score.local[v] < 0) mirrored += mass_M[v];
  }
  score.mirrored_area = mirrored / mass_M.sum();
  return score;
}

SideDecision choose_side(std::vector<int>& T, const mesh::TriMesh& M, const Basis& phi_M,
                         const Eigen::VectorXd& mass_M, const mesh::TriMesh& R, const std::vector<int>& sym,
                         const OrientationOptions& o) {
  if (o.smoothing < 1) throw UsageError("orientation_smoothing must be at least 1");
  if (Eigen::Index(sym.size()) != R.num_vertices())
    throw Error(ExitCode::kInternal, "choose_side: the symmetry map does not fit the reference");
  SideDecision d;
  if (o.mode == OrientationMode::kNone) return d;
  auto mirror = [&](int r) { return sym[size_t(r)] >= 0 ? sym[size_t(r)] : r; };
  OrientationScore s = orientation_score(M, phi_M, mass_M, R, T, o.smoothing);
  d.score_before = d.score_after = s.global;
  std::vector<int> mirrored(T.size());
  for (size_t v = 0; v < T.size(); ++v) mirrored[v] = mirror(T[v]);
  OrientationScore sm = orientation_score(M, phi_M, mass_M, R, mirrored, o.smoothing);
  if (sm.global > s.global) {
    T.swap(mirrored);
    s = std::move(sm);
    d.mirrored_whole = true;
    d.mirrored_area = 1;
    d.score_after = s.global;
  }
  if (o.mode == OrientationMode::kLocal) {
    double moved = 0;
    for (size_t v = 0; v < T.size(); ++v)
      if (s.local[Eigen::Index(v)] < 0) {
        T[v] = mirror(T[v]);
        moved += mass_M[Eigen::Index(v)];
      }
    moved /= mass_M.sum();
    d.mirrored_area = d.mirrored_whole ? 1 - moved : moved;
    if (moved > 0) d.score_after = orientation_score(M, phi_M, mass_M, R, T, o.smoothing).global;
  }
  return d;
}

}  // namespace rfcorr::fmap
