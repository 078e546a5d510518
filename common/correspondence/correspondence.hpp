#pragma once
// Correspondences between shapes that do not share a mesh (scans, remeshes: FAUST_r, SHREC'19...), in the two
// forms datasets ship them (docs/correspondence.md):
//  - common points: one file per shape, line k naming the vertex of that shape at common point k, so that
//    A[k] on A corresponds to B[k] on B (FAUST_r corres/NAME.vts). Several k may name one vertex (a vertex
//    can be the nearest one to several points of the template), and vertices named by no k are "uncovered";
//    a second file per shape may give the vertex at the left/right mirror of each common point (NAME.sym.vts);
//  - vertex pairs: one file per pair of shapes, "a b" per line (vertex a of the first shape corresponds to b
//    of the second); a may repeat.
// From either form come the forest's labels (each vertex of a training shape -> a vertex of the reference)
// and the ground truth of an evaluation (point pairs, with their mirrored targets).
#include <string>
#include <vector>

#include "config/options.hpp"
#include "mesh/mesh.hpp"

namespace rfcorr::correspondence {

/// The common points of one shape: entry k is the shape's vertex (0-based) at common point k, -1 where the
/// point is absent from the shape (a partial scan: the point lies on a part that was cut off).
using CommonPoints = std::vector<int>;

/// Point pairs between a source shape and a target shape: source[k] on the source corresponds to target[k]
/// on the target; mirror[k] (when not empty) is the target's vertex at the left/right mirror of that point,
/// -1 where unknown. `where` names the origin of each pair ("FILE: line N") for messages.
struct PointPairs {
  std::vector<int> source, target, mirror;
  std::vector<std::string> where;
  size_t size() const { return source.size(); }
};

/// Reads a common-point file: one vertex index per line (blank lines and '#' comments skipped). A partial
/// shape's file may declare, in a comment line of its own, "# absent = B" with B = base - 1 (0 in a 1-based
/// file, -1 in a 0-based one): lines holding B are then points the shape does not have (-1 in the result).
/// Without the declaration B is out of range, so that a 0-based file read as 1-based is still refused.
/// @param[in] path          the file
/// @param[in] num_vertices  the shape's vertex count: indices must lie in base..num_vertices-1+base
/// @param[in] base          1 (FAUST_r .vts) or 0
/// @param[in] expected      the number of common points (< 0: any), e.g. the count of another shape's file
/// @return the 0-based vertex of each common point
/// @throws InputError "FILE: line N: ..." for an index out of range or a line with more than one number,
///         "FILE: ..." for a wrong point count or an empty file; IoError when it cannot be read
CommonPoints read_common_points(const std::string& path, int num_vertices, int base, long expected = -1);

/// Reads a vertex-pair file: "a b" per line, a a vertex of the source, b of the target; a may repeat.
/// @param[in] path  the file
/// @param[in] num_source, num_target  vertex counts for the range checks
/// @param[in] base  1 or 0
/// @throws InputError "FILE: line N: ..." for a line without exactly two numbers or an index out of range,
///         "FILE: ..." for a file without pairs
PointPairs read_vertex_pairs(const std::string& path, int num_source, int num_target, int base);

/// The pairs of two shapes' common points: (a[k], b[k]) for every k present on both (a[k], b[k] >= 0), with
/// mirror[k] = b_mirror[k] when given (-1: unknown).
/// @param[in] a, b  common points of the source and the target (same count)
/// @param[in] b_mirror  the target's mirrored common points (empty: none)
/// @param[in] a_name, b_name, b_mirror_name  the files they came from, for messages
/// @throws InputError naming both files when the counts differ
PointPairs pair_common_points(const CommonPoints& a, const CommonPoints& b, const CommonPoints& b_mirror,
                              const std::string& a_name, const std::string& b_name,
                              const std::string& b_mirror_name = "");

/// A labelling of the source's vertices by target vertices from point pairs (the forest's labels T: V -> L
/// with L the reference's vertices). A vertex named by several pairs takes the target of the first of them
/// (their targets are, up to the remeshing, one point). Uncovered vertices are -1.
/// @param[in] pairs  source -> target pairs
/// @param[in] num_source  the source's vertex count
/// @return one label per source vertex, -1 where no pair names the vertex
std::vector<int> labels_from_pairs(const PointPairs& pairs, int num_source);

/// The neighbours of each point that fill_from_nearest joins it to on a point cloud.
constexpr int kPointCloudNeighbours = 8;

/// Gives each unlabelled vertex (-1) the label of the labelled vertex nearest to it along the mesh's edges
/// (multi-source Dijkstra on edge lengths; ties to the smaller vertex index); on a point cloud (no faces) along
/// the graph joining each point to its kPointCloudNeighbours nearest. A component without any labelled vertex
/// stays unlabelled.
/// @param[in] mesh  the labelled shape
/// @param[in,out] labels  one label per vertex, -1 = none
/// @return the number of vertices that got a label
int fill_from_nearest(const mesh::TriMesh& mesh, std::vector<int>& labels);

/// What the labelling gives the vertices no correspondence names (labels.uncovered).
enum class Uncovered {
  kNearest,  ///< the label of the nearest named vertex along the mesh's edges (fill_from_nearest)
  kExclude,  ///< unlabelled (-1): not trained on
};
inline const config::EnumNames<Uncovered>& uncovered_names() {
  static const config::EnumNames<Uncovered> names = {{"nearest", Uncovered::kNearest}, {"exclude", Uncovered::kExclude}};
  return names;
}

/// Config section "labels" (rfcorr-labels).
struct LabelsOptions {
  int base = 1;
  Uncovered uncovered = Uncovered::kNearest;

  void declare(config::OptionSet& s) {
    s.add("base", &base, "index base (0 or 1) of the correspondence files (FAUST_r .vts: 1)").base();
    s.add_enum("uncovered", &uncovered, uncovered_names(),
               "vertices no correspondence names: nearest (the label of the nearest named vertex along the mesh's "
               "edges) | exclude (unlabelled: not trained on)");
  }
};

}  // namespace rfcorr::correspondence

namespace rfcorr::correspondence {

/// A map A -> B through a reference R from maps A -> R and B -> R: x goes to the vertex y of B whose image
/// f_B(y) lies nearest (Euclidean, in R's coordinates) to f_A(x); among the vertices of B with the same image,
/// the smallest. This inverts f_B where it is defined and takes the nearest covered point of R elsewhere
/// (f_B is rarely onto), which a refinement between A and B then corrects.
/// @param[in] a_to_r  f_A: one vertex of R per vertex of A
/// @param[in] b_to_r  f_B: one vertex of R per vertex of B
/// @param[in] reference  #V_R x 3 positions of R
/// @return one vertex of B per vertex of A
std::vector<int> compose_through(const std::vector<int>& a_to_r, const std::vector<int>& b_to_r,
                                 const mesh::Vertices& reference);

}  // namespace rfcorr::correspondence
