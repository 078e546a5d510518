#pragma once
// The Laplace-Beltrami spectrum of a shape as every later stage uses it: the mesh scaled to unit area, its
// lumped mass, and the first k eigenpairs of W phi = lambda A phi. The spectrum artifact holds all of it
// (docs/artifacts.md, "spectrum"), so that later stages need only that file.
#include <Eigen/Core>
#include <string>

#include "config/options.hpp"
#include "io/hdf5.hpp"
#include "mesh/mesh.hpp"
#include "spectral/eigensolver.hpp"
#include "spectral/laplacian.hpp"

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
  bool orient = true;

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
    s.add_enum("factorization", &factorization, factorization_names(),
               "cholmod-simplicial | cholmod-supernodal | eigen-ldlt");
    s.add_enum("disconnected", &disconnected, disconnected_names(),
               "a mesh of several components (one zero eigenvalue each): warn | error");
    s.add("orient", &orient,
          "orient the faces of every component consistently, outward by signed volume (mesh/orient.hpp; the "
          "vertex indices and the spectrum do not change, the orientation-aware steps need it)");
  }
};

/// A mesh at unit area with its Laplacian, ready for the eigensolver.
struct LaplacianProblem {
  mesh::TriMesh mesh;    ///< scaled to unit area
  double scale = 1;      ///< s = 1 / sqrt(original area); mesh.V = s * original positions
  double area = 0;       ///< original surface area
  SparseMatrix W;        ///< cotangent stiffness (scale-invariant)
  Eigen::VectorXd mass;  ///< lumped mass of the unit-area mesh (sums to 1)
  int num_components = 1;
};

/// The spectrum of a shape.
struct Spectrum {
  mesh::TriMesh mesh;            ///< scaled to unit area
  double scale = 1;              ///< s = 1 / sqrt(original area): original positions = mesh.V / s
  double area = 0;               ///< original surface area
  int num_components = 1;        ///< connected components = number of zero eigenvalues
  Eigen::VectorXd eigenvalues;   ///< k, ascending, of the unit-area mesh
  Eigen::MatrixXd eigenvectors;  ///< #V x k, A-orthonormal (stored as float32)
  Eigen::VectorXd mass;          ///< #V lumped mass of the unit-area mesh
  EigenSolverStats stats;        ///< how the eigenpairs were computed (empty when read from a file)

  int num_vertices() const { return mesh.num_vertices(); }
  int num_eigenpairs() const { return int(eigenvalues.size()); }
};

/// Checks the mesh (check_spectral_mesh), scales it to unit area and assembles W and A.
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

/// Solves for the first options.num_eigenpairs eigenpairs.
/// @param[in] problem  from make_laplacian_problem
/// @param[in] options  the "spectrum" section
/// @param[in] name     the mesh's file name, for messages
/// @throws InputError when the mesh has too few vertices for k or is disconnected with disconnected = error,
///         NumericalError when the solver fails, its residual is far above the tolerance (check_residual) or an
///         eigenvalue is below zero (W is positive semi-definite: rounding gone wrong, typically sliver faces)
Spectrum solve_spectrum(const LaplacianProblem& problem, const SpectrumOptions& options, const std::string& name);

/// orient_faces (when options.orient), make_laplacian_problem, then solve_spectrum.
Spectrum compute_spectrum(const mesh::TriMesh& mesh, const SpectrumOptions& options, const std::string& name);

/// Writes the datasets and attributes of docs/artifacts.md "spectrum" into `root`.
void write_spectrum(const io::Group& root, const Spectrum& spectrum);

/// Reads a spectrum artifact, checking its kind, shapes and that its values are finite.
/// @throws IoError when the file cannot be read, InputError naming the file and dataset when it is not a
///         well-formed spectrum
Spectrum read_spectrum(const std::string& path);

/// Writes W (group "stiffness", anndata CSR layout with float64 data) and the mass (dataset "mass") of a
/// problem, so that another solver can be run on exactly the same matrices (bench/spectrum).
void write_operators(const io::Group& root, const LaplacianProblem& problem);

}  // namespace rfcorr::spectral
