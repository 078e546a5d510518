#pragma once
// The Laplace-Beltrami spectrum of a shape as every later stage uses it: the mesh scaled to unit area, its
// lumped mass, and the first k eigenpairs of W phi = lambda A phi. The spectrum artifact holds all of it
// (docs/artifacts.md, "spectrum"), so that later stages need only that file.
#include <Eigen/Core>
#include <string>

#include "config/options.hpp"
#include "io/hdf5.hpp"
#include "mesh/mesh.hpp"
#include "mesh/orient.hpp"
#include "spectral/eigensolver.hpp"
#include "spectral/laplacian.hpp"
#include "spectral/robust.hpp"

namespace rfcorr::spectral {

/// What a mesh of several connected components gets (spectrum.disconnected).
enum class Disconnected { kWarn, kError };
inline const config::EnumNames<Disconnected>& disconnected_names() {
  static const config::EnumNames<Disconnected> names = {{"warn", Disconnected::kWarn}, {"error", Disconnected::kError}};
  return names;
}

/// Config section "spectrum".
struct SpectrumOptions {
  int num_eigenpairs = 100;
  double shift = -0.01;
  int ncv = 0;
  double tolerance = 1e-10;
  int max_restarts = 1000;
  MassType mass = MassType::kBarycentric;
  Factorization factorization = Factorization::kCholmodSimplicial;
  Disconnected disconnected = Disconnected::kWarn;
  double min_component_share = 0.01;
  bool orient = true;
  LaplacianType laplacian = LaplacianType::kAuto;
  RobustOptions robust;

  void declare(config::OptionSet& s) {
    s.add("num_eigenpairs", &num_eigenpairs, "eigenpairs k to compute (lambda_0 = 0 included)")
        .at_least(2);
    s.add("shift", &shift, "shift-invert shift sigma < 0, in unit-area eigenvalue units").below(0);
    s.add("ncv", &ncv, "Lanczos subspace dimension; 0 = 2k + 1").at_least(0);
    // The eigensolver refuses a subspace that cannot hold the k eigenpairs, but only after the factorisation.
    s.relation("ncv = 0 or ncv > num_eigenpairs", [this]() -> std::string {
      if (ncv == 0 || ncv > num_eigenpairs) return "";
      return "ncv = " + std::to_string(ncv) + " must exceed num_eigenpairs = " + std::to_string(num_eigenpairs) +
             " (or be 0: 2k + 1)";
    });
    s.add("tolerance", &tolerance, "relative tolerance on the Ritz residual").above(0).below(1);
    s.add("max_restarts", &max_restarts, "implicit restarts before giving up").at_least(0);
    s.add_enum("mass", &mass, mass_type_names(), "lumped mass: barycentric | voronoi (mixed Voronoi, Meyer et al. 2003)");
    s.add_enum("laplacian", &laplacian, laplacian_type_names(),
               "auto (cotangent on a clean mesh; robust on one with zero-area faces, faces naming a vertex twice, "
               "non-manifold edges or vertices, or cracks of coincident vertices) | cotangent (the mesh as it is; "
               "refuses degenerate faces) | robust (tufted-cover intrinsic Delaunay Laplacian of Sharp and Crane "
               "2020: any triangle input, coincident vertices welded); a point cloud always gets the point-cloud "
               "Laplacian of the same paper");
    s.relation("mass = voronoi needs laplacian = cotangent", [this]() -> std::string {
      if (mass != MassType::kVoronoi || laplacian != LaplacianType::kRobust) return "";
      return "spectrum.mass = voronoi needs spectrum.laplacian = cotangent or auto (the robust Laplacian lumps the "
             "mass of its intrinsic Delaunay triangles: barycentric)";
    });
    s.add("mollify_factor", &robust.mollify_factor,
          "robust Laplacian: every triangle satisfies the triangle inequality by this times the mean edge length "
          "(lengths grow by the least amount that ensures it; 0 on a clean mesh)")
        .at_least(0);
    s.add("weld_tolerance", &robust.weld_tolerance,
          "robust Laplacian and point clouds: vertices closer than this times the bounding-box diagonal are one "
          "(each copy gets the eigenvector values of the welded vertex and a share of its mass); 0: no welding")
        .at_least(0);
    s.add("point_cloud_neighbours", &robust.point_cloud_neighbours,
          "point clouds: the k nearest neighbours of each point's local Delaunay triangulation")
        .at_least(3);
    s.add_enum("factorization", &factorization, factorization_names(),
               "cholmod-simplicial | cholmod-supernodal | eigen-ldlt");
    s.add_enum("disconnected", &disconnected, disconnected_names(),
               "a mesh of several components (one zero eigenvalue each): warn | error");
    s.add("min_component_share", &min_component_share,
          "components holding less than this share of the surface's mass (marching-cubes islands, scanner specks) "
          "get no eigenpairs of their own: each of their vertices takes the eigenvector values of the nearest vertex "
          "of the rest, so that the first eigenpairs are the surface's and not a zero per speck (the largest "
          "component is always kept; 0: every component its own)")
        .at_least(0)
        .below(1);
    s.add("orient", &orient,
          "orient the faces of every component consistently, outward by signed volume (mesh/orient.hpp; the "
          "vertex indices and the spectrum do not change, the orientation-aware steps need it)");
  }
};

/// A mesh at unit area with its Laplacian, ready for the eigensolver.
struct LaplacianProblem {
  mesh::TriMesh mesh;    ///< scaled to unit area (a point cloud: its points and local triangles)
  double scale = 1;      ///< s = 1 / sqrt(original area); mesh.V = s * original positions
  double area = 0;       ///< original surface area (robust and point clouds: the operator's total mass)
  SparseMatrix W;        ///< stiffness (scale-invariant), on the operator's vertices
  Eigen::VectorXd mass;  ///< lumped mass of the unit-area operator (sums to 1), on the operator's vertices
  int num_components = 1;
  std::string laplacian = "cotangent";  ///< "cotangent", "robust" or "point-cloud"
  /// Welded coincident vertices: per mesh vertex its operator vertex, and per operator vertex the number of
  /// mesh vertices it stands for. Empty: the operator's vertices are the mesh's.
  std::vector<int> welded;
  std::vector<int> group_size;
  int num_operator_vertices() const { return int(mass.size()); }
};

/// The spectrum of a shape.
struct Spectrum {
  mesh::TriMesh mesh;            ///< scaled to unit area (a point cloud: its points and local triangles)
  double scale = 1;              ///< s = 1 / sqrt(original area): original positions = mesh.V / s
  double area = 0;               ///< original surface area
  int num_components = 1;        ///< connected components = number of zero eigenvalues
  /// Vertices of components below spectrum.min_component_share, which carry their nearest kept vertex's
  /// eigenvector values and are not counted in num_components.
  int small_component_vertices = 0;
  Eigen::VectorXd eigenvalues;   ///< k, ascending, of the unit-area mesh
  Eigen::MatrixXd eigenvectors;  ///< #V x k, A-orthonormal (stored as float32)
  Eigen::VectorXd mass;          ///< #V lumped mass of the unit-area mesh
  EigenSolverStats stats;        ///< how the eigenpairs were computed (empty when read from a file)
  std::string laplacian = "cotangent";  ///< the operator: "cotangent", "robust" or "point-cloud"
  bool point_cloud() const { return laplacian == "point-cloud"; }

  int num_vertices() const { return mesh.num_vertices(); }
  int num_eigenpairs() const { return int(eigenvalues.size()); }
};

/// Checks the mesh (check_spectral_mesh), scales it to unit area and assembles the cotangent W and A.
/// @param[in] mesh  the mesh as read
/// @param[in] mass  lumped mass type
/// @param[in] name  the mesh's file name, for messages
/// @throws InputError naming `name` when the mesh cannot have a Laplacian
LaplacianProblem make_laplacian_problem(const mesh::TriMesh& mesh, MassType mass, const std::string& name);

/// The relative eigenpair residual above which solve_spectrum warns, and above which it refuses the result.
constexpr double kResidualWarning = 1e-6, kResidualRefused = 1e-3;

/// Judges an eigensolver's max_residual: NumericalError naming `name` above kResidualRefused (the eigenpairs
/// are not the mesh's: an ill-conditioned W - shift A, typically sliver faces), a warning naming it above
/// kResidualWarning.
void check_residual(double residual, const std::string& name);

/// The operator options.laplacian names (cotangent: as above), or the point-cloud Laplacian for a mesh
/// without faces; the robust and point-cloud operators are scaled so that their mass sums to 1.
/// @param[in] mesh  the mesh as read (faces oriented already when wanted; a point cloud's surface is oriented
///                  here when options.orient)
/// @param[in] options  the "spectrum" section
/// @param[in] name  the mesh's file name, for messages
/// @throws InputError naming `name` when the input cannot have a Laplacian
LaplacianProblem make_laplacian_problem(const mesh::TriMesh& mesh, const SpectrumOptions& options,
                                        const std::string& name);

/// Solves for the first options.num_eigenpairs eigenpairs. Components holding less than
/// options.min_component_share of the mass are left out of the eigenproblem, their vertices given the values of
/// the nearest vertex (in R^3) of the components kept.
/// @param[in] problem  from make_laplacian_problem
/// @param[in] options  the "spectrum" section
/// @param[in] name     the mesh's file name, for messages
/// @throws InputError when the mesh has too few vertices for k or is disconnected with disconnected = error,
///         NumericalError when the solver fails, its residual is far above the tolerance (check_residual) or an
///         eigenvalue is below zero (W is positive semi-definite: rounding gone wrong, typically sliver faces)
Spectrum solve_spectrum(const LaplacianProblem& problem, const SpectrumOptions& options, const std::string& name);

/// What spectrum.laplacian = auto makes of a mesh: kRobust when the cotangent Laplacian is undefined on it
/// (zero-area faces, faces naming a vertex twice) or sees another surface than the one meant (non-manifold
/// edges or vertices; coincident vertices on boundary edges, the cracks marching cubes and unwelded exports
/// leave), kCotangent otherwise; cotangent and robust are returned as they are. Says what it chose and why.
/// @param[in] mesh     the mesh as read
/// @param[in] options  the "spectrum" section
/// @param[in] name     the mesh's file name, for messages
/// @return kCotangent or kRobust
/// @throws InputError when auto would need the robust Laplacian but spectrum.mass = voronoi
LaplacianType resolve_laplacian(const mesh::TriMesh& mesh, const SpectrumOptions& options, const std::string& name);

/// Orients the faces as the spectrum stage does (mesh::orient_faces, when options.orient): on the surface the
/// Laplacian sees, i.e. with coincident vertices welded for the robust Laplacian, so that patches separated
/// only by cracks of duplicate vertices are oriented as one; the vertex indices do not change.
/// @param[in,out] mesh  the mesh as read
/// @param[in] options  the "spectrum" section
/// @return what orient_faces changed (all zero when options.orient is off)
mesh::OrientationReport orient_input(mesh::TriMesh& mesh, const SpectrumOptions& options);

/// resolve_laplacian, orient_input, make_laplacian_problem, then solve_spectrum.
Spectrum compute_spectrum(const mesh::TriMesh& mesh, const SpectrumOptions& options, const std::string& name);

/// Writes the datasets and attributes of docs/artifacts.md "spectrum" into `root`.
void write_spectrum(const io::Group& root, const Spectrum& spectrum);

/// Where each part of a spectrum comes from, for validate_spectrum's messages: the artifact's datasets, or the
/// arguments a caller was given (rfcorr.wks in Python: "evals", "evecs", "mass").
struct SpectrumParts {
  std::string eigenvalues = "/eigenvalues", eigenvectors = "/eigenvectors", mass = "/mass",
              num_components = "num_components";
};

/// The checks every spectrum passes before a stage uses it, read from an artifact or given in memory: finite
/// eigenvalues in ascending order, finite eigenvectors with one column per eigenvalue, a positive finite mass
/// per eigenvector row (when `s.mass` is not empty), at least one component.
/// @param[in] s      the spectrum
/// @param[in] name   the file or call, for messages
/// @param[in] parts  the names of its parts, for messages
/// @throws InputError naming `name` and the part
void validate_spectrum(const Spectrum& s, const std::string& name, const SpectrumParts& parts = {});

/// Reads a spectrum artifact, checking its kind, shapes and that its values are finite.
/// @throws IoError when the file cannot be read, InputError naming the file and dataset when it is not a
///         well-formed spectrum
Spectrum read_spectrum(const std::string& path);

/// Whether `path` is a spectrum artifact of a point cloud (its /mesh holds the local triangles, no manifold
/// mesh): the stages that need a manifold mesh refuse it by this. False for a mesh file or any other file.
/// @param[in] path  a --mesh argument
bool is_point_cloud_artifact(const std::string& path);

/// Throws InputError naming `path` when it is a point cloud's spectrum artifact, saying that `what` needs a
/// manifold mesh and what to use instead.
/// @param[in] path  a --mesh argument
/// @param[in] what  what needs the mesh, e.g. "the exact geodesics (CGAL, geodesics.method = exact)"
/// @param[in] instead  e.g. "use geodesics.method = heat"
void refuse_point_cloud(const std::string& path, const std::string& what, const std::string& instead);

/// Writes W (group "stiffness", anndata CSR layout with float64 data) and the mass (dataset "mass") of a
/// problem, so that another solver can be run on exactly the same matrices (bench/spectrum).
void write_operators(const io::Group& root, const LaplacianProblem& problem);

}  // namespace rfcorr::spectral
