#pragma once
// Exact geodesic distances on the polyhedral surface: CGAL Surface_mesh_shortest_path (the Xin-Wang variant of
// Chen-Han) on the repaired half-edge copy of the soup (geodesic/surface.hpp), one shortest-path instance per
// thread, sources spread over the threads.
#include "geodesic/solver.hpp"

namespace rfcorr::geodesic {

class ExactSolver : public DistanceSolver {
 public:
  /// Repairs the soup into a half-edge mesh (faces of zero area are left out).
  explicit ExactSolver(const mesh::TriMesh& mesh);
  ~ExactSolver() override;

  int num_vertices() const override;
  Method method() const override { return Method::kExact; }
  Eigen::MatrixXd distances(const std::vector<int>& sources) const override;

  /// What the repair had to do (faces reversed, vertices split, faces dropped), for reports.
  std::string repair_summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rfcorr::geodesic
