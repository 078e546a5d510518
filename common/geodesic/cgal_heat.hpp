#pragma once
// CGAL's heat method (Heat_method_3, Eigen SimplicialLDLT), directly on the repaired mesh or on its intrinsic
// Delaunay triangulation. A CGAL heat-method object holds its source set and results, so every thread builds
// (and factorises) its own; it is here as the reference our heat method is compared with.
#include "geodesic/solver.hpp"

namespace rfcorr::geodesic {

class CgalHeatSolver : public DistanceSolver {
 public:
  /// @param[in] mesh  any soup; it is repaired, and faces of (numerically) zero area are left out because CGAL
  ///                  requires a mesh without degenerate faces (its intrinsic Delaunay flips loop on them)
  /// @param[in] intrinsic_delaunay  build the intrinsic Delaunay triangulation first
  CgalHeatSolver(const mesh::TriMesh& mesh, bool intrinsic_delaunay);
  ~CgalHeatSolver() override;

  int num_vertices() const override;
  Method method() const override;
  Eigen::MatrixXd distances(const std::vector<int>& sources) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rfcorr::geodesic
