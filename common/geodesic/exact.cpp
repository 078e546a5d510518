#include "geodesic/exact.hpp"

#include <CGAL/Surface_mesh_shortest_path.h>

#include <limits>

#include "geodesic/internal.hpp"
#include "geodesic/surface.hpp"

namespace rfcorr::geodesic {

namespace {
using ShortestPathTraits = CGAL::Surface_mesh_shortest_path_traits<Kernel, SurfaceMesh>;
using ShortestPath = CGAL::Surface_mesh_shortest_path<ShortestPathTraits>;
}  // namespace

struct ExactSolver::Impl {
  int n = 0;
  RepairedSurface surface;
};

ExactSolver::ExactSolver(const mesh::TriMesh& mesh) : impl_(std::make_unique<Impl>()) {
  impl_->n = mesh.num_vertices();
  impl_->surface = repair_surface(mesh, true);
}

ExactSolver::~ExactSolver() = default;

int ExactSolver::num_vertices() const { return impl_->n; }

std::string ExactSolver::repair_summary() const {
  const auto& s = impl_->surface;
  return std::to_string(s.num_reversed_faces) + " faces reversed, " + std::to_string(s.num_split_vertices) +
         " vertices split, " + std::to_string(s.num_dropped_faces) + " degenerate faces left out";
}

Eigen::MatrixXd ExactSolver::distances(const std::vector<int>& sources) const {
  internal::check_sources(sources, impl_->n);
  const RepairedSurface& s = impl_->surface;
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd out = Eigen::MatrixXd::Constant(impl_->n, Eigen::Index(sources.size()), inf);
  internal::parallel_for(int(sources.size()), [&](int k) {
    const int source = sources[size_t(k)];
    auto column = out.col(k);
    column[source] = 0.0;
    const auto& starts = s.copies[size_t(source)];
    if (starts.empty()) return;  // on no face: every other vertex is unreachable
    ShortestPath path(s.mesh);
    for (int c : starts) path.add_source_point(SurfaceMesh::Vertex_index(uint32_t(c)));
    path.build_sequence_tree();
    for (size_t v = 0; v < s.original.size(); ++v) {
      double d = CGAL::to_double(path.shortest_distance_to_source_points(SurfaceMesh::Vertex_index(uint32_t(v))).first);
      if (d < 0) continue;  // CGAL's mark for a vertex the wavefront never reached
      double& o = column[s.original[v]];
      o = std::min(o, d);
    }
    column[source] = 0.0;
  });
  return out;
}

}  // namespace rfcorr::geodesic
