#pragma once
// Small pieces the geodesic solvers share (not part of the module's interface).
#include <exception>
#include <mutex>
#include <string>
#include <vector>

#include "util/error.hpp"
#include "util/parallel.hpp"

namespace rfcorr::geodesic::internal {

/// Throws InputError naming the first source that is not a vertex index of a mesh with `n` vertices.
inline void check_sources(const std::vector<int>& sources, int n) {
  for (size_t k = 0; k < sources.size(); ++k)
    if (sources[k] < 0 || sources[k] >= n)
      throw InputError("sources", "source " + std::to_string(k),
                       "vertex index " + std::to_string(sources[k]) + " is outside 0.." + std::to_string(n - 1));
}

/// Runs body(i) for i in [0, count) over the OpenMP threads (dynamic schedule, one item at a time); the
/// first exception thrown by any item is rethrown here once all threads have stopped.
template <class Body>
void parallel_for(int count, const Body& body) {
  util::ParallelErrors errors;
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < count; ++i) errors.run([&] { body(i); });
  errors.rethrow();
}

}  // namespace rfcorr::geodesic::internal
