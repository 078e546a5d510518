#pragma once
// Geodesic distance maps on a triangle mesh: a solver object that does the expensive set-up once (repair and
// half-edge mesh, or the heat method's two factorisations) and then answers any number of source queries,
// beside one-shot functions. Sources are processed in parallel (OpenMP); results do not depend on the
// number of threads.
//
// Distances are in the units of the mesh they are computed on. A vertex that cannot be reached from a source
// (it lies on another connected component, or on no face at all) gets +infinity, never a finite stand-in;
// count_unreachable() counts them.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "config/options.hpp"
#include "mesh/mesh.hpp"

namespace rfcorr::geodesic {

/// How distances are computed.
enum class Method {
  kExact,        ///< CGAL Surface_mesh_shortest_path (exact on the polyhedral surface; seconds per source at 50K)
  kHeat,         ///< our heat method over CHOLMOD (Crane et al. 2013; milliseconds per source)
  kHeatCgal,     ///< CGAL Heat_method_3 on the mesh as it is (Direct)
  kHeatCgalIdt,  ///< CGAL Heat_method_3 on an intrinsic Delaunay triangulation of the mesh
};

/// The names of the methods: "exact", "heat", "heat-cgal", "heat-cgal-idt" (config values, artifacts).
const config::EnumNames<Method>& method_names();
/// The Method called `name`; UsageError "origin = 'name': must be one of ..." otherwise.
Method parse_method(const std::string& name, const std::string& origin = "method");
const std::string& method_name(Method method);

/// Settings of the heat method (ours).
struct HeatOptions {
  /// t = time_factor * h^2, h the mean length of the face sides (Crane et al.: 1 is the choice that
  /// converges; larger values smooth the distance, smaller ones amplify noise near the source).
  double time_factor = 1.0;
  /// Sources solved together: the triangular solves run on an n x block_size right-hand side (BLAS-3).
  /// Results do not depend on it beyond rounding in the last digits.
  int block_size = 16;  // 16 beat 32 by 1.8-1.9x at 28K and 52K (bench/regularize/README.md): the blocks stay in cache
  /// Work on the intrinsic Delaunay triangulation (geodesic/intrinsic.hpp): non-negative cotangent weights,
  /// accurate on meshes with obtuse triangles (all of TOSCA). Off: the cotangent Laplacian of the mesh as it is.
  bool intrinsic_delaunay = true;
};

/// Answers distance queries on one mesh. Thread-compatible: distances() may be called from one thread at a
/// time and parallelises internally.
class DistanceSolver {
 public:
  virtual ~DistanceSolver() = default;
  virtual int num_vertices() const = 0;
  virtual Method method() const = 0;

  /// Distance maps from each source to every vertex.
  /// @param[in] sources  vertex indices (repeats allowed)
  /// @return #V x S matrix, column s = d(sources[s], .); +infinity where unreachable
  /// @throws UsageError for a source index out of range
  virtual Eigen::MatrixXd distances(const std::vector<int>& sources) const = 0;

  /// The distance maps of distances(sources), handed over a few columns at a time, so that a caller who keeps
  /// only some values never holds the whole #V x S matrix (at 52K vertices and 480 sources: 200 MB, whose
  /// first touch alone was a sixth of rfcorr-gtmatch's time). `consume(first, block)` gets columns
  /// first .. first + block.cols() - 1 of that matrix, each exactly once; calls may come from several threads
  /// at once (for disjoint columns), so `consume` must only write what belongs to its columns.
  /// The default hands over the whole matrix in one call.
  using BlockConsumer = std::function<void(int first, const Eigen::Ref<const Eigen::MatrixXd>& block)>;
  virtual void distances_by_block(const std::vector<int>& sources, const BlockConsumer& consume) const {
    if (!sources.empty()) consume(0, distances(sources));
  }

  /// One distance map.
  Eigen::VectorXd distance(int source) const { return distances({source}).col(0); }
};

/// Builds the solver of `method` for `mesh` (does the set-up, e.g. the factorisations, now).
/// @param[in] mesh  any triangle soup (orientation, holes and singular vertices are handled)
/// @param[in] method  see Method
/// @param[in] heat  settings of the heat method (used by kHeat only)
std::unique_ptr<DistanceSolver> make_solver(const mesh::TriMesh& mesh, Method method,
                                            const HeatOptions& heat = {});

/// One-shot distance maps: make_solver(mesh, method, heat)->distances(sources).
Eigen::MatrixXd distance_maps(const mesh::TriMesh& mesh, const std::vector<int>& sources, Method method,
                              const HeatOptions& heat = {});

/// Distances among a set of points (e.g. farthest point samples), S x S. Approximate methods give slightly
/// asymmetric values; with `symmetrize` each pair gets the mean of both directions (exact methods are
/// symmetric up to rounding anyway).
/// @param[in] solver  a solver of the mesh
/// @param[in] points  vertex indices
/// @param[in] symmetrize  average d(i,j) and d(j,i)
Eigen::MatrixXd pairwise_distances(const DistanceSolver& solver, const std::vector<int>& points,
                                   bool symmetrize = true);

/// Number of +infinity entries in each column.
std::vector<long> count_unreachable(const Eigen::MatrixXd& distances);

/// The "geodesics" config section: which method, and the heat method's settings (its keys heat_*).
struct GeodesicsOptions {
  Method method = Method::kHeat;
  HeatOptions heat;

  void declare(config::OptionSet& s) {
    s.add_enum("method", &method, method_names(), "exact | heat | heat-cgal | heat-cgal-idt (docs/geodesics.md compares them)");
    s.add("heat_time_factor", &heat.time_factor, "heat method: t = factor * (mean edge length)^2").above(0);
    s.add("heat_block_size", &heat.block_size, "heat method: sources per batched triangular solve").at_least(1);
    s.add("heat_intrinsic_delaunay", &heat.intrinsic_delaunay,
          "heat method: work on the intrinsic Delaunay triangulation (robust on obtuse triangles)");
  }
};

}  // namespace rfcorr::geodesic
