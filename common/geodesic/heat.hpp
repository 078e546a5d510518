#pragma once
// The heat method (Crane, Weischedel, Wardetzky, "Geodesics in heat", 2013), with every operator built from
// edge lengths (each triangle laid out in its own plane), so that it runs unchanged on the intrinsic Delaunay
// triangulation (geodesic/intrinsic.hpp; the default) or on the soup as it is. Set-up: the cotangent
// stiffness L = G^T A G and the lumped mass M, then two CHOLMOD factorisations, M + tL (heat flow) and
// L + eps M (Poisson; eps = 1e-10 of the mean diagonal ratio removes the constant null space without a
// measurable effect). A query is two batched triangular solves and one pass over the faces per source.
// Neither needs the CGAL repair: per-face operators ignore orientation, and the intrinsic triangulation is
// built on the soup's own vertices after a breadth-first reorientation (geodesic/intrinsic.hpp), so singular
// vertices keep their connectivity and distances come back per input vertex directly.
#include "geodesic/solver.hpp"

namespace rfcorr::geodesic {

class HeatSolver : public DistanceSolver {
 public:
  /// Builds the operators and factorises both systems.
  /// @param[in] mesh  any triangle soup; faces of (numerically) zero area are left out of the operators
  /// @param[in] options  time step factor and block size
  /// @throws NumericalError when a factorisation fails
  explicit HeatSolver(const mesh::TriMesh& mesh, const HeatOptions& options = {});
  ~HeatSolver() override;

  int num_vertices() const override;
  Method method() const override { return Method::kHeat; }
  Eigen::MatrixXd distances(const std::vector<int>& sources) const override;
  /// Blocks of heat_block_size columns, solved in parallel; each column equals distances()'s.
  void distances_by_block(const std::vector<int>& sources, const BlockConsumer& consume) const override;

  /// The time step t actually used.
  double time_step() const;
  /// Faces left out of the operators because their area is (numerically) zero.
  int num_degenerate_faces() const;
  /// Edge flips done to reach the intrinsic Delaunay triangulation (0 without it).
  long num_flips() const;
  /// Non-zeros of the two Cholesky factors together (memory: 12 bytes each).
  long factor_nonzeros() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rfcorr::geodesic
