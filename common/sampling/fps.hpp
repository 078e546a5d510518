#pragma once
// Farthest point sampling (paper Sec. 3.1, [11]): evenly spread samples, each the vertex farthest from those
// already taken. Euclidean distance in R^3 is the paper's choice; geodesic distance is an option (through any
// geodesic::DistanceSolver, one distance map per sample).
#include <cstdint>
#include <string>
#include <vector>

#include "config/options.hpp"
#include "geodesic/solver.hpp"
#include "mesh/mesh.hpp"

namespace rfcorr::sampling {

/// The samples in the order they were taken, with the distance at which each was taken.
struct FpsResult {
  std::vector<int> samples;
  /// radius[k] = distance from samples[k] to the nearest of samples[0..k-1] (+infinity for the first; the
  /// covering radius of the first k samples). Non-increasing.
  std::vector<double> radius;
};

/// The first sample of a seed: a vertex drawn uniformly (splitmix64 of the seed, so the same on every platform).
int first_sample(int num_vertices, uint64_t seed);

/// Euclidean farthest point sampling over the vertices.
/// @param[in] mesh  the mesh (only its vertices are used)
/// @param[in] count  number of samples, 1..#V
/// @param[in] seed  chooses the first sample (first_sample)
/// @return samples in order; ties go to the smaller vertex index
/// @throws UsageError when count is out of range
FpsResult farthest_points_euclidean(const mesh::TriMesh& mesh, int count, uint64_t seed);

/// Geodesic farthest point sampling: one distance map per sample from `solver`. Vertices another component
/// are at +infinity, so every component gets a sample before any gets a second one.
/// @param[in] solver  distance solver of the mesh
/// @param[in] count  number of samples, 1..#V
/// @param[in] seed  chooses the first sample
FpsResult farthest_points_geodesic(const geodesic::DistanceSolver& solver, int count, uint64_t seed);

/// The distance farthest point sampling spreads the samples by.
enum class Metric { kEuclidean, kGeodesic };
inline const config::EnumNames<Metric>& metric_names() {
  static const config::EnumNames<Metric> names = {{"euclidean", Metric::kEuclidean}, {"geodesic", Metric::kGeodesic}};
  return names;
}

/// The "fps" config section.
struct FpsOptions {
  int num_samples = 50;
  uint64_t seed = 0;
  Metric metric = Metric::kEuclidean;
  geodesic::Method geodesic_method = geodesic::Method::kHeat;

  void declare(config::OptionSet& s) {
    s.add("num_samples", &num_samples, "number of samples (the paper takes ~50)").at_least(1);
    s.add("seed", &seed, "chooses the first sample");
    s.add_enum("metric", &metric, metric_names(), "euclidean (the paper's choice) | geodesic");
    s.add_enum("geodesic_method", &geodesic_method, geodesic::method_names(),
               "metric = geodesic: exact | heat | heat-cgal | heat-cgal-idt");
  }
};

}  // namespace rfcorr::sampling
