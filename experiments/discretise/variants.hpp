#pragma once
// The meshings rfcorr-discretise-dataset makes of one shape (README.md beside this file): isotropic remeshes at
// other resolutions, a locally refined mesh of uneven density, an edge-collapse decimation, the marching-cubes
// mesh of a voxelisation with its degenerate leftovers, and a point cloud with normals.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace rfcorr::experiments::discretise {

/// A variant, as named on the command line and in the file names.
struct Variant {
  enum class Kind { kIsotropic, kUneven, kDecimate, kMarchingCubes, kCloud, kCut, kHoles };
  std::string name;  ///< e.g. "iso13"
  Kind kind = Kind::kIsotropic;
  double ratio = 1;  ///< isotropic and decimate: the vertex count as a multiple of the input's; cut: the area
                     ///< kept; holes: the area removed (fractions of the input's)
};

/// Parses a variant name: isoNN (isotropic remesh to NN/10 times the vertices: iso13, iso30), decimNN
/// (edge-collapse decimation to NN/10 times: decim04), uneven, mc, cloud, cutNN (a plane cut keeping NN% of
/// the area: cut60), holesNN (geodesic discs removing NN% of the area: holes20).
/// @throws UsageError for another name
Variant parse_variant(const std::string& name);

/// Isotropic remeshing (CGAL 5.5 Polygon_mesh_processing::isotropic_remeshing, vertices projected back onto
/// the input surface) with a target edge length set so that the result has about `ratio` times the input's
/// vertices: a first pass at the length the input's mean edge suggests, then (each from the input, at most six
/// in all) the length corrected by the square root of the vertex count's error, or bisected once the count is
/// bracketed, until within 3%; the pass nearest to the count is kept.
/// @param[in] m           closed or open triangle mesh
/// @param[in] ratio       wanted vertex count / input's
/// @param[in] iterations  remeshing iterations per pass
/// @param[in] file        the input's name, for messages
/// @return the remeshed mesh, oriented as orient_faces does (outward)
mesh::TriMesh isotropic(const mesh::TriMesh& m, double ratio, unsigned iterations, const std::string& file);

/// Options of the uneven variant.
struct UnevenOptions {
  int seeds = 4;           ///< faces drawn at random (uniformly among the faces), the centres of refinement
  double radius = 0.15;    ///< outer radius of each refined region, x sqrt(area) (Euclidean, about the face centroid)
  double factor = 2.5;     ///< edge length inside the inner half of the radius = the input's mean edge / factor
  unsigned iterations = 5;
};

/// What the uneven refinement did: the density (vertices per unit area, from the faces around them) in the
/// inner regions and outside every region.
struct UnevenReport {
  std::vector<int> seed_faces;
  double inner_density = 0, outer_density = 0;
};

/// Local refinement: faces whose centroid lies within `radius` of a seed face's centroid are remeshed
/// isotropically at the input's mean edge / sqrt(factor), then those within radius / 2 at the mean edge /
/// factor (CGAL isotropic remeshing of those faces only, vertices projected onto the input's surface, an AABB
/// tree of its triangles); every other
/// face stays as it was. The density therefore rises by about factor^2 towards each seed, in two steps.
/// @param[in] m     closed triangle mesh
/// @param[in] o     options
/// @param[in] seed  seed of the face draw
/// @param[in] file  for messages
/// @param[out] report  seeds and densities (may be null)
mesh::TriMesh uneven(const mesh::TriMesh& m, const UnevenOptions& o, uint64_t seed, const std::string& file,
                     UnevenReport* report = nullptr);

/// Edge-collapse simplification (CGAL Surface_mesh_simplification, Lindstrom-Turk cost and placement) until
/// the edge count is below `ratio` times the input's (the vertex count follows on a closed mesh).
mesh::TriMesh decimate(const mesh::TriMesh& m, double ratio, const std::string& file);

/// A scalar field on a regular grid: value(i, j, k) at origin + h (i, j, k).
struct Grid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double h = 1;
  int nx = 0, ny = 0, nz = 0;
  std::vector<double> values;  ///< i fastest, then j, then k
  double& at(int i, int j, int k) { return values[(size_t(k) * size_t(ny) + size_t(j)) * size_t(nx) + size_t(i)]; }
  double at(int i, int j, int k) const { return values[(size_t(k) * size_t(ny) + size_t(j)) * size_t(nx) + size_t(i)]; }
  Eigen::Vector3d point(int i, int j, int k) const { return origin + h * Eigen::Vector3d(i, j, k); }
};

/// Marching cubes of the level 0 of a grid, inside where the value is negative (a grid point of value 0 is
/// outside). One vertex per grid edge whose ends lie on different sides, at the linear interpolation
/// (1 - t) p0 + t p1, shared by the cubes around that edge; nothing is merged or removed afterwards, so a
/// grid point whose value is exactly 0 gives coincident vertices (one per crossing edge at it) and faces of
/// zero area among them, as marching cubes produce them. Each cube's triangles come from its level lines on
/// its six faces, where a face with two diagonal inside corners joins or separates them as the bilinear
/// interpolant's saddle says (the asymptotic decider): the same on both cubes of a face, so the surface is
/// closed. A closed line becomes a fan whose diagonals avoid the cube's faces, or, where no apex allows that,
/// a fan about an added vertex at its centre; so every edge has two faces. Triangles face the outside
/// (increasing values).
/// @param[in] grid  at least 2 points along each axis
mesh::TriMesh marching_cubes(const Grid& grid);

/// Options of the marching-cubes variant.
struct MarchingCubesOptions {
  int target_vertices = 12500;  ///< the grid spacing is set (up to three passes) to give about this many vertices
  double truncation = 3;        ///< the signed distance is clamped to +-truncation grid spacings
  /// The volume stores the clamped signed distance quantised to this step (x the grid spacing), as an 8-bit
  /// volume would (256 levels over +-3 spacings is about 1/42): grid points within half a step of the
  /// surface then hold exactly 0. 0: not quantised.
  double quantum = 1.0 / 32;
};

/// What the marching-cubes variant found.
struct MarchingCubesReport {
  double h = 0;                 ///< grid spacing used
  int nx = 0, ny = 0, nz = 0;   ///< grid size
  long zero_points = 0;         ///< grid points holding exactly 0 (the sources of coincident vertices)
  long unbalanced_lines = 0;    ///< grid lines whose crossing signs do not sum to zero (an open or torn input)
};

/// The signed distance to a closed mesh on a grid of spacing h over its bounding box (2 spacings of margin, the
/// grid shifted off round coordinates): the sign from the winding number, counted exactly along each grid line
/// parallel to x from the signed crossings of the line with the triangles (inside where it is positive, so
/// self-overlapping parts stay inside), the magnitude from the distance to the nearest triangle (CGAL AABB
/// tree), clamped and quantised as `o` says.
/// @param[in] m  closed, consistently oriented (outward) triangle mesh
Grid signed_distance_grid(const mesh::TriMesh& m, double h, const MarchingCubesOptions& o, MarchingCubesReport* report);

/// The marching-cubes variant: signed_distance_grid then marching_cubes, the spacing set to give about
/// o.target_vertices vertices (first from the area, about 1.5 area / h^2 vertices, then corrected).
mesh::TriMesh marching_cubes_variant(const mesh::TriMesh& m, const MarchingCubesOptions& o, const std::string& file,
                                     MarchingCubesReport* report = nullptr);

/// Points with unit normals.
struct PointCloud {
  mesh::Vertices points, normals;
};

/// Area-uniform samples of the surface: a face drawn with probability proportional to its area, a point drawn
/// uniformly in it; the normal there is the barycentric interpolation of the vertex normals (area-weighted
/// face normals, the mesh oriented outward first), normalised. Coordinates and normals are rounded to float,
/// as the PLY file stores them.
/// @param[in] m     closed triangle mesh
/// @param[in] n     number of points
/// @param[in] seed  seed of the draw
PointCloud sample_cloud(const mesh::TriMesh& m, int n, uint64_t seed);

/// Writes a point cloud as a binary little-endian PLY: one element vertex with float x, y, z, nx, ny, nz, no
/// face element; through io::OutputFile (a temporary renamed into place when complete).
void write_cloud_ply(const std::string& path, const PointCloud& cloud);

/// A part of a shape: a subset of its faces and of the vertices they use, nothing moved or added.
struct Part {
  mesh::TriMesh mesh;
  std::vector<int> new_index;  ///< per vertex of the input: its index in the part, -1 where it was removed
  double kept_area = 0;        ///< the part's area / the input's
};

/// The part of `m` made of the faces `keep` marks, reduced to its largest connected component (by area), so
/// that a cut through a thin limb leaves no stray piece.
/// @param[in] m     the input
/// @param[in] keep  one flag per face
Part keep_largest_part(const mesh::TriMesh& m, const std::vector<char>& keep);

/// A plane cut: the faces whose centroid lies on one side of a plane, the plane's offset set (bisection) so
/// that they hold `keep` of the area, then the largest component. The normal is a seeded random direction;
/// where the largest component holds less than 0.9 x `keep` (the plane cut a limb loose), up to 20 further
/// directions are tried and the part whose area is nearest to `keep` is kept.
/// @param[in] m     a triangle mesh
/// @param[in] keep  the area fraction to keep, in (0, 1)
/// @param[in] seed  seed of the directions
/// @param[in] file  for messages
/// @throws NumericalError when no direction leaves a part
Part plane_cut(const mesh::TriMesh& m, double keep, uint64_t seed, const std::string& file);

/// Holes: `holes` geodesic discs (distances along the mesh's edges from centres drawn by area, seeded, each
/// at least the disc's diameter from the others where possible) of one radius, set by bisection so that the
/// faces inside a disc (all three vertices within the radius) hold `remove` of the area; the largest component
/// of the rest.
/// @param[in] m       a connected triangle mesh
/// @param[in] remove  the area fraction to remove, in (0, 1)
/// @param[in] holes   number of discs
/// @param[in] seed    seed of the centres
/// @param[in] file    for messages
Part geodesic_holes(const mesh::TriMesh& m, double remove, int holes, uint64_t seed, const std::string& file);

/// What a meshing holds that a clean mesh does not.
struct Degeneracies {
  long zero_area_faces = 0;     ///< faces of area at most 1e-10 x the mean face area (mesh::validate_mesh)
  long repeated_index_faces = 0;
  long duplicate_vertices = 0;  ///< vertices at exactly the position of a vertex of lower index
  long boundary_edges = 0, nonmanifold_edges = 0;
  int components = 0;
};

/// Counts the degeneracies of a mesh (a point cloud: duplicate points only).
Degeneracies count_degeneracies(const mesh::TriMesh& m);

}  // namespace rfcorr::experiments::discretise
