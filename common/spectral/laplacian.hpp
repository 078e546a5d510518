#pragma once
// The discrete Laplace–Beltrami operator of a triangle mesh in its weak form: the cotangent stiffness matrix W
// and a lumped (diagonal) mass matrix A, so that W phi = lambda A phi is the eigenproblem of paper Sec. 4 and
// docs/spectrum.md. Both are assembled per face, so a non-manifold or inconsistently oriented soup is
// fine; degenerate faces and unused vertices are the caller's to reject first (check_spectral_mesh).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>

#include "config/options.hpp"
#include "mesh/mesh.hpp"

namespace rfcorr::spectral {

using SparseMatrix = Eigen::SparseMatrix<double>;  ///< column-major, int indices

/// How the area around a vertex is lumped onto the diagonal of A.
enum class MassType {
  kBarycentric,  ///< one third of the area of each incident triangle (the default)
  kVoronoi,      ///< mixed Voronoi area (Meyer et al. 2003): Voronoi cells, halved/quartered on obtuse faces
};

/// "barycentric", "voronoi".
const config::EnumNames<MassType>& mass_type_names();
const std::string& to_string(MassType type);

/// Cotangent stiffness, positive semi-definite: for an edge ij with opposite angles a, b (one of them on a
/// boundary edge) W_ij = -(cot a + cot b) / 2, and W_ii = -sum_j W_ij, so that W 1 = 0.
/// @param[in] mesh  mesh with in-range indices and no zero-area face
/// @return #V x #V symmetric sparse matrix (both triangles stored)
SparseMatrix cotangent_stiffness(const mesh::TriMesh& mesh);

/// Lumped mass: the diagonal of A.
/// @param[in] mesh  mesh with in-range indices
/// @param[in] type  barycentric or mixed Voronoi
/// @return #V vector; sums to the surface area
Eigen::VectorXd lumped_mass(const mesh::TriMesh& mesh, MassType type = MassType::kBarycentric);

/// Rejects what makes the Laplacian unusable, beyond mesh::check_mesh's errors (non-finite coordinates,
/// out-of-range indices, no faces): a face naming a vertex twice or of zero area (its cotangents are
/// infinite), and a vertex no face uses (zero mass, so W - sigma A is singular). Throws InputError naming
/// `name`, the first offending element and how many there are; warns about the rest check_mesh reports.
/// @param[in] mesh  the mesh as read
/// @param[in] name  its file name, for messages
/// @return number of connected components
int check_spectral_mesh(const mesh::TriMesh& mesh, const std::string& name);

}  // namespace rfcorr::spectral
