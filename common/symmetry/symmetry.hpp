#pragma once
// The left/right symmetry map of a shape, computed once per class on its null pose (TOSCA ships none; the
// paper counts symmetric matches as correct). Within a class vertex i is the same point of the body in every
// pose, so the map of the null pose serves all poses.
//
// Method (extrinsic): the candidate planes are the three principal planes through the area-weighted centroid;
// each is refined by trimmed ICP (reflect, match every vertex to the nearest vertex, refit the plane to the
// matched pairs: normal = main direction of p - q, offset = mean of the midpoints), and the plane whose
// reflection lies closest to the surface wins. Each vertex maps to the vertex nearest to its reflection.
// Null poses are (nearly) mirror-symmetric: on TOSCA the reflected surface lies within 0.0003 sqrt(area) of
// the surface (michael0: 0.003, an asymmetric triangulation); docs/evaluation.md (rfcorr-symmetry) has the figures.
#include <Eigen/Core>
#include <vector>

#include "config/options.hpp"
#include "mesh/mesh.hpp"

namespace rfcorr::symmetry {

/// The "symmetry" config section.
struct SymmetryOptions {
  int iterations = 50;
  double trim = 0.9;

  void declare(config::OptionSet& s) {
    s.add("iterations", &iterations, "ICP refinements of each candidate plane").at_least(0);
    s.add("trim", &trim, "fraction of matched pairs (the closest) that refit the plane")
        .above(0)
        .at_most(1);
  }
};

struct SymmetryResult {
  std::vector<int> map;            ///< sym(v), 0-based, one per vertex
  Eigen::Vector3d normal;          ///< the symmetry plane: {x : normal . x = offset}, |normal| = 1
  double offset = 0;
  std::vector<double> residual;    ///< |reflect(v) - v_sym| / sqrt(area), per vertex
  double mean_residual = 0;        ///< the quality check: mean distance of the reflected surface
  double max_residual = 0;
  double involution = 0;           ///< fraction of v with sym(sym(v)) = v
  double sqrt_area = 0;
  int chosen_axis = 0;             ///< principal axis (0 = largest variance) whose plane won
};

/// Computes the symmetry map of a (null-pose) mesh.
/// @throws UsageError for bad options
SymmetryResult compute_symmetry(const mesh::TriMesh& mesh, const SymmetryOptions& options = {});

/// Reflection of p across the plane {x : n . x = offset}.
inline Eigen::Vector3d reflect(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double offset) {
  return p - 2.0 * (n.dot(p) - offset) * n;
}

}  // namespace rfcorr::symmetry
