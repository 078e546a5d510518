#include "spectral/spectrum.hpp"

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "geodesic/point_index.hpp"
#include "io/artifact.hpp"
#include "io/output.hpp"
#include "mesh/geometry.hpp"
#include "mesh/orient.hpp"
#include "mesh/validate.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

namespace rfcorr::spectral {

LaplacianProblem make_laplacian_problem(const mesh::TriMesh& mesh, MassType mass, const std::string& name) {
  LaplacianProblem p;
  p.num_components = check_spectral_mesh(mesh, name);
  p.mesh = mesh;
  p.area = mesh::surface_area(mesh);
  p.scale = mesh::scale_to_unit_area(p.mesh);
  // Cotangents are scale-invariant; assembling on the scaled mesh keeps W and A consistent with mesh.V.
  p.W = cotangent_stiffness(p.mesh);
  p.mass = lumped_mass(p.mesh, mass);
  if (!p.W.coeffs().allFinite() || !p.mass.allFinite())
    throw InputError(name, "", "the Laplacian has non-finite entries (a face is too close to degenerate)");
  return p;
}

namespace {
// The smallest eigenvalue a solve may return, relative to the largest: computed zeros are 1e-13 or so.
constexpr double kNegativeEigenvalue = 1e-6;
// Scales a robust or point-cloud operator's input to unit area, the area being the operator's total mass.
void scale_to_unit_mass(LaplacianProblem& p, const std::string& name) {
  p.area = p.mass.sum();
  if (!(p.area > 0) || !std::isfinite(p.area))
    throw InputError(name, "", "the surface has no area (total mass " + std::to_string(p.area) + ")");
  p.scale = 1 / std::sqrt(p.area);
  p.mesh.V *= p.scale;
  p.mass *= p.scale * p.scale;
}

// The problem of robust or point-cloud operators on `surface`, before scaling; `massless` is the first input
// vertex whose operator vertex has no mass (-1: none).
LaplacianProblem problem_of(mesh::TriMesh surface, RobustOperators& op, const std::string& laplacian, int& massless) {
  LaplacianProblem p;
  p.laplacian = laplacian;
  p.mesh = std::move(surface);
  p.W = std::move(op.W);
  p.mass = op.mass;
  p.num_components = op.num_components;
  if (op.welding.num_merged() > 0) {
    p.welded = op.welding.welded;
    p.group_size = op.welding.group_size;
  }
  massless = -1;
  for (int i = 0; i < int(op.welding.welded.size()) && massless < 0; ++i)
    if (!(op.mass(op.welding.welded[size_t(i)]) > 0)) massless = i;
  return p;
}

std::string summary(const RobustOperators& op) {
  std::ostringstream m;
  m << op.welding.num_merged() << " coincident vertices welded, " << op.cover.nonmanifold_edges
    << " non-manifold and " << op.cover.boundary_edges << " boundary edges on the tufted cover, edge lengths + "
    << op.mollify_epsilon << " (mollification), " << op.flips << " intrinsic Delaunay flips";
  return m.str();
}

LaplacianProblem robust_problem(const mesh::TriMesh& mesh, const SpectrumOptions& options, const std::string& name) {
  mesh::check_mesh(mesh, name);  // errors (non-finite, out of range, no face); the rest is only reported
  RobustOperators op = robust_laplacian(mesh, options.robust);
  int massless;
  LaplacianProblem p = problem_of(mesh, op, "robust", massless);
  if (massless >= 0)
    throw InputError(name, "vertex " + std::to_string(massless),
                     "is in no face and coincides with no vertex that is, so its mass is zero and the Laplacian is "
                     "singular");
  scale_to_unit_mass(p, name);
  log::info(name + ": robust Laplacian: " + summary(op));
  return p;
}

LaplacianProblem point_cloud_problem(const mesh::TriMesh& cloud, const SpectrumOptions& options,
                                     const std::string& name) {
  if (!cloud.V.allFinite()) throw InputError(name, "", "a point cloud with non-finite coordinates");
  if (cloud.N.rows() != 0 && (cloud.N.rows() != cloud.V.rows() || !cloud.N.allFinite()))
    throw InputError(name, "", "a point cloud whose normals are not one finite vector per point");
  if (options.mass == MassType::kVoronoi)
    log::warn(name + ": spectrum.mass = voronoi does not apply to a point cloud: the mass is lumped from its "
                     "local triangles");
  RobustOperators op = point_cloud_laplacian(cloud, options.robust);
  mesh::TriMesh surface;
  surface.V = cloud.V;
  surface.F = op.surface;
  int massless;
  LaplacianProblem p = problem_of(std::move(surface), op, "point-cloud", massless);
  if (massless >= 0)
    throw InputError(name, "point " + std::to_string(massless),
                     "is in no local triangle (its " + std::to_string(options.robust.point_cloud_neighbours) +
                         " nearest neighbours are collinear in its tangent plane); raise "
                         "spectrum.point_cloud_neighbours");
  scale_to_unit_mass(p, name);
  if (options.orient) mesh::orient_faces(p.mesh);
  log::info(name + ": point cloud of " + std::to_string(cloud.num_vertices()) + " points (" +
            (cloud.N.rows() ? "normals from the file" : "PCA normals") + "), " +
            std::to_string(p.mesh.num_faces()) + " local triangles; " + summary(op));
  return p;
}

// The components of the operator's graph (the pattern of W) holding less than `min_share` of its mass; the
// largest is kept whatever its share.
struct SmallComponents {
  std::vector<int> kept_index;  ///< per operator vertex: its row in the reduced problem, -1 when left out
  int num_vertices = 0;         ///< operator vertices left out
  int num_components = 0;       ///< components left out
  int kept_components = 0;
};

SmallComponents small_components(const LaplacianProblem& p, double min_share) {
  const int n = p.num_operator_vertices();
  std::vector<int> component(size_t(n), -1);
  std::vector<double> mass;
  std::vector<int> stack;
  for (int first = 0; first < n; ++first) {
    if (component[size_t(first)] >= 0) continue;
    const int c = int(mass.size());
    mass.push_back(0);
    component[size_t(first)] = c;
    stack.push_back(first);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      mass[size_t(c)] += p.mass(v);
      for (SparseMatrix::InnerIterator it(p.W, v); it; ++it)
        if (component[size_t(it.row())] < 0) {
          component[size_t(it.row())] = c;
          stack.push_back(int(it.row()));
        }
    }
  }
  SmallComponents small;
  const double total = p.mass.sum();
  const size_t largest = size_t(std::max_element(mass.begin(), mass.end()) - mass.begin());
  std::vector<char> keep(mass.size());
  for (size_t c = 0; c < mass.size(); ++c) {
    keep[c] = c == largest || mass[c] >= min_share * total;
    ++(keep[c] ? small.kept_components : small.num_components);
  }
  small.kept_index.assign(size_t(n), -1);
  int next = 0;
  for (int v = 0; v < n; ++v) {
    if (keep[size_t(component[size_t(v)])])
      small.kept_index[size_t(v)] = next++;
    else
      ++small.num_vertices;
  }
  return small;
}

// The problem restricted to the kept vertices (W and mass only: what the eigensolver needs).
LaplacianProblem without_small_components(const LaplacianProblem& p, const SmallComponents& small) {
  const int m = p.num_operator_vertices() - small.num_vertices;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(size_t(p.W.nonZeros()));
  LaplacianProblem r;
  r.mass.resize(m);
  for (int v = 0; v < int(p.W.outerSize()); ++v) {
    const int col = small.kept_index[size_t(v)];
    if (col < 0) continue;
    r.mass(col) = p.mass(v);
    for (SparseMatrix::InnerIterator it(p.W, v); it; ++it)
      entries.emplace_back(small.kept_index[size_t(it.row())], col, it.value());
  }
  r.W.resize(m, m);
  r.W.setFromTriplets(entries.begin(), entries.end());
  r.num_components = small.kept_components;
  r.laplacian = p.laplacian;
  return r;
}

// The eigenvectors of the kept vertices extended to every operator vertex: a left-out one takes the row of
// the kept vertex nearest to it in R^3.
Eigen::MatrixXd with_small_components(const Eigen::MatrixXd& kept, const LaplacianProblem& p,
                                      const SmallComponents& small) {
  const int n = p.num_operator_vertices();
  geodesic::PointIndex::Points positions(n, 3);
  std::vector<char> placed(size_t(n), 0);
  for (int i = 0; i < p.mesh.num_vertices(); ++i) {
    const int w = p.welded.empty() ? i : p.welded[size_t(i)];
    if (!placed[size_t(w)]) positions.row(w) = p.mesh.V.row(i);
    placed[size_t(w)] = 1;
  }
  geodesic::PointIndex::Points kept_positions(kept.rows(), 3);
  for (int v = 0; v < n; ++v)
    if (small.kept_index[size_t(v)] >= 0) kept_positions.row(small.kept_index[size_t(v)]) = positions.row(v);
  const geodesic::PointIndex index(std::move(kept_positions));
  Eigen::MatrixXd all(n, kept.cols());
  for (int v = 0; v < n; ++v) {
    const int row = small.kept_index[size_t(v)];
    all.row(v) = kept.row(row >= 0 ? row : index.nearest(positions.row(v).data()).first);
  }
  return all;
}

}  // namespace

void check_residual(double residual, const std::string& name) {
  // Converged Ritz pairs have residuals of 1e-12 to 3e-8 (TOSCA, KIDS); far more means W - shift A was too
  // ill-conditioned for the solves (faces of nearly zero area: slivers just above the zero-area threshold
  // gave 1104), and the eigenpairs are not the mesh's.
  std::ostringstream m;
  m << name << ": eigenpair residual " << residual << " (||W phi - lambda A phi|| relative to lambda_max)";
  if (!(residual <= kResidualRefused))
    throw NumericalError(m.str() + " is far above " + std::to_string(kResidualRefused) +
                         ": the eigenpairs do not solve the mesh's eigenproblem; W - shift A is too ill-conditioned, "
                         "typically from faces of nearly zero area (slivers): repair or remesh them, or use spectrum.laplacian = "
                         "robust (its intrinsic Delaunay flips and mollification take them)");
  if (residual > kResidualWarning)
    log::warn(m.str() + " exceeds " + std::to_string(kResidualWarning) +
              ": W - shift A may be ill-conditioned (nearly degenerate triangles?)");
}

LaplacianType resolve_laplacian(const mesh::TriMesh& mesh, const SpectrumOptions& options, const std::string& name) {
  if (options.laplacian != LaplacianType::kAuto || mesh.is_point_cloud()) return options.laplacian;
  const mesh::MeshReport report = mesh::validate_mesh(mesh);
  if (!mesh::is_usable(report)) return LaplacianType::kCotangent;  // its checks name the errors
  std::vector<std::string> why;
  auto count = [&why](long long n, const std::string& what) {
    if (n > 0) why.push_back(std::to_string(n) + " " + what);
  };
  count(report.zero_area_faces.count, "zero-area faces");
  count(report.repeated_index_faces.count, "faces naming a vertex twice");
  count(report.nonmanifold_edges.count, "non-manifold edges");
  count(report.nonmanifold_vertices.count, "non-manifold vertices");
  if (report.boundary_edges.count > 0) {
    // A crack: copies of one point on the boundary, where the surface was meant to continue.
    const mesh::Welding welding = mesh::weld_coincident(mesh.V, options.robust.weld_tolerance);
    count(welding.num_merged(), "coincident vertices on a mesh with boundary edges");
  }
  if (why.empty()) return LaplacianType::kCotangent;
  std::string list;
  for (size_t i = 0; i < why.size(); ++i) list += (i ? ", " : "") + why[i];
  if (options.mass == MassType::kVoronoi)
    throw InputError(name, "", list + ": the cotangent Laplacian does not apply, and spectrum.mass = voronoi needs "
                                      "it (use spectrum.mass = barycentric, or repair the mesh)");
  log::info(name + ": spectrum.laplacian = auto: the robust Laplacian (" + list + ")");
  return LaplacianType::kRobust;
}

LaplacianProblem make_laplacian_problem(const mesh::TriMesh& mesh, const SpectrumOptions& options,
                                        const std::string& name) {
  if (mesh.is_point_cloud()) return point_cloud_problem(mesh, options, name);
  LaplacianType type = options.laplacian;
  if (type == LaplacianType::kAuto) type = resolve_laplacian(mesh, options, name);
  if (type == LaplacianType::kRobust) return robust_problem(mesh, options, name);
  return make_laplacian_problem(mesh, options.mass, name);
}

Spectrum solve_spectrum(const LaplacianProblem& full, const SpectrumOptions& options, const std::string& name) {
  config::validate("spectrum", options, name);  // the declared rules (k >= 2, ncv > k, ...), whoever set the values
  // Specks (marching-cubes islands, scanner debris) would each take a zero eigenvalue and an indicator
  // eigenvector, pushing the surface's eigenfunctions out of the first k and breaking the correspondence of
  // basis indices between shapes that functional maps rely on.
  const SmallComponents small = small_components(full, options.min_component_share);
  LaplacianProblem reduced;
  if (small.num_vertices > 0) {
    reduced = without_small_components(full, small);
    std::ostringstream m;
    m << name << ": " << small.num_components << " of its components hold less than " << options.min_component_share
      << " of the area (spectrum.min_component_share): their " << small.num_vertices
      << " vertices take the eigenvector values of the nearest vertex of the rest";
    log::info(m.str());
  }
  const LaplacianProblem& problem = small.num_vertices > 0 ? reduced : full;
  const int n = problem.num_operator_vertices(), k = options.num_eigenpairs;
  if (n <= k)
    throw InputError(name, "", std::to_string(n) + " vertices are too few for " + std::to_string(k) +
                                   " eigenpairs (spectrum.num_eigenpairs must be below the vertex count)");
  {
    // The Lanczos basis (n x ncv), the Ritz vectors (n x k) in double, their float32 copy as stored, and the
    // projected ncv x ncv problem with its restart rotations.
    const double ncv = double(std::min<long long>(options.ncv > 0 ? options.ncv : 2LL * k + 1, n));
    io::check_output_size(8.0 * n * ncv + 12.0 * n * k + 32.0 * ncv * ncv,
                          "the eigensolver's memory (" + std::to_string(n) + " vertices x (ncv = " +
                              std::to_string((long long)ncv) + " Lanczos vectors + " + std::to_string(k) +
                              " eigenvectors))",
                          "spectrum.num_eigenpairs or spectrum.ncv");
  }
  if (2 * k + 1 > n) {
    // The subspace is then capped at n: every restart re-orthogonalises n vectors of length n.
    const long long ncv = std::min<long long>(options.ncv > 0 ? options.ncv : 2LL * k + 1, n);
    log::warn(name + ": spectrum.num_eigenpairs = " + std::to_string(k) + " for " + std::to_string(n) +
              " vertices: the Lanczos subspace holds ncv = " + std::to_string(ncv) +
              " vectors, and its cost grows as n x ncv^2 (this can take minutes); the WKS uses the first few "
              "hundred at most");
  }
  if (problem.num_components > 1) {
    const std::string what = std::to_string(problem.num_components) + " connected components, so the first " +
                             std::to_string(problem.num_components) + " eigenvalues are 0";
    if (options.disconnected == Disconnected::kError)
      throw InputError(name, "", what + " (spectrum.disconnected = error)");
    log::warn(name + ": " + what + "; the WKS skips them");
  }
  EigenSolverOptions eo;
  eo.ncv = options.ncv;
  eo.tolerance = options.tolerance;
  eo.max_restarts = options.max_restarts;
  EigenDecomposition d = smallest_eigenpairs(problem.W, problem.mass, k, options.shift,
                                             options.factorization, eo);
  check_residual(d.stats.max_residual, name);
  // W is positive semi-definite for every mesh (a sum of element stiffness matrices): an eigenvalue well below
  // zero is rounding in W - shift A gone wrong, as faces of nearly zero area do (eigenvalues -849 and -729 on a wolf
  // with cap slivers just above the zero-area threshold, at a residual of 7e-6 that passed).
  if (d.values.size() > 0 && d.values(0) < -kNegativeEigenvalue * std::max(1.0, std::abs(d.values(d.values.size() - 1)))) {
    std::ostringstream m;
    m << name << ": eigenvalue " << d.values(0) << " is negative (the Laplacian has none below 0; the largest is "
      << d.values(d.values.size() - 1) << "): W - shift A is too ill-conditioned for the solves, typically from faces "
      << "of nearly zero area (slivers): repair or remesh them, or use spectrum.laplacian = robust";
    throw NumericalError(m.str());
  }
  Spectrum s;
  s.mesh = full.mesh;
  s.scale = full.scale;
  s.area = full.area;
  s.num_components = problem.num_components;
  s.small_component_vertices = small.num_vertices;
  s.eigenvalues = std::move(d.values);
  s.laplacian = full.laplacian;
  s.stats = d.stats;
  if (small.num_vertices > 0) d.vectors = with_small_components(d.vectors, full, small);
  if (full.welded.empty()) {
    s.eigenvectors = std::move(d.vectors);
    s.mass = full.mass;
    return s;
  }
  // Every copy of a welded vertex takes its values and an equal share of its mass, so that Phi^T A Phi = I
  // still holds on the mesh's vertices.
  const int nv = full.mesh.num_vertices();
  s.eigenvectors.resize(nv, d.vectors.cols());
  s.mass.resize(nv);
  for (int i = 0; i < nv; ++i) {
    const int w = full.welded[size_t(i)];
    s.eigenvectors.row(i) = d.vectors.row(w);
    s.mass(i) = full.mass(w) / full.group_size[size_t(w)];
  }
  return s;
}

mesh::OrientationReport orient_input(mesh::TriMesh& mesh, const SpectrumOptions& options) {
  if (!options.orient) return {};
  if (options.laplacian != LaplacianType::kRobust || mesh.is_point_cloud()) return mesh::orient_faces(mesh);
  const mesh::Welding welding = mesh::weld_coincident(mesh.V, options.robust.weld_tolerance);
  if (welding.num_merged() == 0) return mesh::orient_faces(mesh);
  mesh::TriMesh welded = mesh::apply_welding(mesh, welding);
  const mesh::Faces before = welded.F;
  const mesh::OrientationReport report = mesh::orient_faces(welded);
  // orient_faces only reverses faces; a reversed one gets its input corners reversed too.
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (welded.F.row(f) != before.row(f)) std::swap(mesh.F(f, 1), mesh.F(f, 2));
  return report;
}

Spectrum compute_spectrum(const mesh::TriMesh& mesh, const SpectrumOptions& options, const std::string& name) {
  SpectrumOptions resolved = options;
  resolved.laplacian = resolve_laplacian(mesh, options, name);
  mesh::TriMesh oriented = mesh;
  orient_input(oriented, resolved);
  return solve_spectrum(make_laplacian_problem(oriented, resolved, name), resolved, name);
}

void write_spectrum(const io::Group& root, const Spectrum& s) {
  {
    auto [handle, group] = root.create_group("mesh");
    io::write_matrix(group, "vertices", s.mesh.V);
    io::write_matrix(group, "faces", s.mesh.F);
  }
  io::write_attr(root, "scale", s.scale);
  io::write_attr(root, "area", s.area);
  io::write_attr(root, "num_components", int64_t(s.num_components));
  io::write_attr(root, "small_component_vertices", int64_t(s.small_component_vertices));
  io::write_vector(root, "eigenvalues", s.eigenvalues);
  io::write_matrix(root, "eigenvectors", s.eigenvectors.cast<float>().eval());
  io::write_vector(root, "mass", s.mass);
  io::write_attr(root, "solver_stats", s.stats.to_json().dump());
  io::write_attr(root, "laplacian", s.laplacian);
  io::write_attr(root, "point_cloud", int64_t(s.point_cloud()));
}

namespace {

void require(bool ok, const std::string& file, const std::string& dataset, const std::string& problem) {
  if (!ok) throw InputError(file, dataset, problem);
}

}  // namespace

Spectrum read_spectrum(const std::string& path) {
  io::ArtifactReader reader(path, "spectrum");
  const io::Group root = reader.root();
  Spectrum s;
  {
    auto [handle, group] = root.open_group("mesh");
    s.mesh.V = io::read_matrix<double>(group, "vertices", -1, 3);
    s.mesh.F = io::read_matrix<int32_t>(group, "faces", -1, 3);
  }
  const int n = s.mesh.num_vertices();
  require(s.mesh.V.allFinite(), path, "/mesh/vertices", "non-finite coordinates");
  require(s.mesh.F.size() == 0 || (s.mesh.F.minCoeff() >= 0 && s.mesh.F.maxCoeff() < n), path, "/mesh/faces",
          "vertex index outside 0.." + std::to_string(n - 1));
  s.scale = io::read_attr_double(root, "scale");
  s.area = io::read_attr_double(root, "area");
  s.num_components = int(io::read_attr_int(root, "num_components"));
  if (io::has_attr(root, "small_component_vertices"))
    s.small_component_vertices = int(io::read_attr_int(root, "small_component_vertices"));
  // Artifacts written before the robust Laplacian existed have no such attribute: cotangent.
  if (io::has_attr(root, "laplacian")) s.laplacian = io::read_attr_string(root, "laplacian");
  s.eigenvalues = io::read_vector<double>(root, "eigenvalues");
  const long k = long(s.eigenvalues.size());
  s.eigenvectors = io::read_matrix<float>(root, "eigenvectors", n, k).cast<double>();
  s.mass = io::read_vector<double>(root, "mass", n);
  validate_spectrum(s, path);
  require(std::isfinite(s.scale) && s.scale > 0, path, "scale", "must be positive");
  return s;
}

void validate_spectrum(const Spectrum& s, const std::string& name, const SpectrumParts& parts) {
  const Eigen::Index k = s.eigenvalues.size();
  require(s.eigenvalues.allFinite(), name, parts.eigenvalues, "non-finite values");
  for (Eigen::Index i = 1; i < k; ++i)
    require(s.eigenvalues(i) >= s.eigenvalues(i - 1), name, parts.eigenvalues,
            "not in ascending order at " + std::to_string(i) + " (" + std::to_string(s.eigenvalues(i - 1)) + " then " +
                std::to_string(s.eigenvalues(i)) + ")");
  require(s.eigenvectors.cols() == k, name, parts.eigenvectors,
          std::to_string(s.eigenvectors.cols()) + " columns for " + std::to_string(k) + " eigenvalues");
  require(s.eigenvectors.allFinite(), name, parts.eigenvectors, "non-finite values");
  if (s.mass.size() > 0) {
    require(s.mass.size() == s.eigenvectors.rows(), name, parts.mass,
            std::to_string(s.mass.size()) + " entries for " + std::to_string(s.eigenvectors.rows()) + " vertices");
    require((s.mass.array() > 0).all() && s.mass.allFinite(), name, parts.mass, "entries must be positive and finite");
  }
  require(s.num_components >= 1, name, parts.num_components, "must be at least 1");
}

bool is_point_cloud_artifact(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".h5" && ext != ".H5" && ext != ".hdf5") return false;
  io::ArtifactReader reader(path, "spectrum");
  return io::has_attr(reader.root(), "point_cloud") && io::read_attr_int(reader.root(), "point_cloud") != 0;
}

void refuse_point_cloud(const std::string& path, const std::string& what, const std::string& instead) {
  if (is_point_cloud_artifact(path))
    throw InputError(path, "", "the spectrum of a point cloud: its /mesh holds the points' local triangles, not a "
                               "manifold mesh, and " + what + " needs one; " + instead);
}

void write_operators(const io::Group& root, const LaplacianProblem& p) {
  // CSR of a symmetric matrix = CSC of the same matrix, which is what Eigen stores.
  auto [handle, group] = root.create_group("stiffness");
  const SparseMatrix& W = p.W;
  std::vector<int64_t> indptr(W.outerIndexPtr(), W.outerIndexPtr() + W.outerSize() + 1);
  io::write_array<double>(group, "data", W.valuePtr(), {hsize_t(W.nonZeros())});
  io::write_array<int32_t>(group, "indices", W.innerIndexPtr(), {hsize_t(W.nonZeros())});
  io::write_array<int64_t>(group, "indptr", indptr.data(), {hsize_t(indptr.size())});
  io::write_attr(group, "encoding-type", std::string("csr_matrix"));
  io::write_attr(group, "encoding-version", std::string("0.1.0"));
  io::write_attr(group, "shape", std::vector<int64_t>{W.rows(), W.cols()});
  io::write_vector(root, "mass", p.mass);
  // Welded coincident vertices: the matrices are on the operator's vertices; this maps the mesh's to them.
  if (!p.welded.empty()) {
    const Eigen::VectorXi welded = Eigen::Map<const Eigen::VectorXi>(p.welded.data(), Eigen::Index(p.welded.size()));
    io::write_vector(root, "operator_vertex", welded);
  }
}

}  // namespace rfcorr::spectral
