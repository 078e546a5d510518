#pragma once
// The robust Laplacian of Sharp and Crane, "A Laplacian for Nonmanifold Triangle Meshes" (SGP 2020), for any
// triangle input and for point clouds (docs/spectrum.md, "The robust Laplacian"):
//  * coincident vertices are welded first (marching cubes and unwelded exports leave cracks of duplicate
//    vertices that share no face), so that the operator sees one surface;
//  * every face is doubled into the intrinsic tufted cover (mesh/intrinsic.hpp), on which every edge is
//    manifold whatever the input was (zero-area faces, faces naming a vertex twice, non-manifold edges and
//    vertices, inconsistent orientation);
//  * edge lengths are mollified (every triangle then satisfies the triangle inequality with a margin of
//    mollify_factor times the mean edge length), flipped to the intrinsic Delaunay triangulation, and the
//    cotangent stiffness and lumped mass of the result, halved for the two copies, are the operators;
//  * a point cloud's operators are those of the union of its points' local Delaunay triangulations
//    (mesh/point_cloud.hpp), divided by 3.
// On a clean mesh that is already intrinsic Delaunay this is exactly the cotangent Laplacian with barycentric
// mass (up to rounding; a test checks it).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "config/options.hpp"
#include "mesh/intrinsic.hpp"
#include "mesh/mesh.hpp"
#include "mesh/neighbours.hpp"
#include "spectral/laplacian.hpp"

namespace rfcorr::spectral {

/// Which operator a mesh gets (spectrum.laplacian).
enum class LaplacianType {
  kCotangent,  ///< the cotangent Laplacian of the mesh as it is (refuses degenerate faces)
  kRobust,     ///< the tufted-cover intrinsic Delaunay Laplacian with mollification (any triangle input)
  kAuto,       ///< cotangent on a clean mesh, robust where the cotangent Laplacian is undefined or cut by cracks
};

/// "auto", "cotangent", "robust".
const config::EnumNames<LaplacianType>& laplacian_type_names();

/// The robust Laplacian's settings (keys of the spectrum section).
struct RobustOptions {
  double mollify_factor = 1e-5;     ///< triangle-inequality margin, relative to the mean edge length
  double weld_tolerance = mesh::kDefaultWeldTolerance;   ///< coincident vertices: closer than this times the bounding-box diagonal
  int point_cloud_neighbours = 30;  ///< k nearest neighbours of each point's local triangulation
};

/// Operators on the welded vertices, and how they map back to the input's.
struct RobustOperators {
  SparseMatrix W;             ///< stiffness on the welded vertices (positive semi-definite, W 1 = 0)
  Eigen::VectorXd mass;       ///< lumped mass on the welded vertices
  mesh::Welding welding;      ///< input vertex -> welded vertex
  double mollify_epsilon = 0; ///< what mollification added to every edge length (0: nothing needed)
  long flips = 0;             ///< intrinsic Delaunay flips on the cover
  mesh::TuftedCoverReport cover;
  /// A point cloud's surface for the later stages: its local triangles, each once, on the input's vertex
  /// indices (a welded group's first point), counter-clockwise about the normals.
  mesh::Faces surface;
  int points_without_triangles = 0;  ///< a point cloud's points whose neighbourhood gave no triangle
  int num_components = 0;            ///< connected components of what the operator joins
};

/// Cotangent stiffness and lumped (barycentric) mass of an intrinsic triangulation, both times `weight`.
/// Loop edges (a vertex to itself) contribute nothing, as (u_i - u_i)^2 = 0.
/// @param[in] t  any intrinsic triangulation (faces may name a vertex twice)
/// @param[in] weight  factor on both (1/2 for a tufted cover, 1/6 for a point cloud's)
/// @param[out] W  #V x #V stiffness
/// @param[out] mass  #V
void intrinsic_operators(const mesh::IntrinsicTriangulation& t, double weight, SparseMatrix& W,
                         Eigen::VectorXd& mass);

/// The robust Laplacian of a triangle soup.
/// @param[in] mesh  in-range indices, finite coordinates, at least one face
/// @param[in] options  mollification and welding
RobustOperators robust_laplacian(const mesh::TriMesh& mesh, const RobustOptions& options);

/// The point-cloud Laplacian of a mesh without faces (normals from mesh.N when it has them, else PCA).
/// @param[in] cloud  points (and optional normals), finite
/// @param[in] options  neighbours, mollification and welding
RobustOperators point_cloud_laplacian(const mesh::TriMesh& cloud, const RobustOptions& options);

}  // namespace rfcorr::spectral
