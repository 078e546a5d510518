#include "geodesic/solver.hpp"

#include <cmath>

#include "geodesic/cgal_heat.hpp"
#include "geodesic/exact.hpp"
#include "geodesic/heat.hpp"
#include "geodesic/internal.hpp"
#include "mesh/neighbours.hpp"
#include "util/error.hpp"

namespace rfcorr::geodesic {

const config::EnumNames<Method>& method_names() {
  static const config::EnumNames<Method> names = {
      {"exact", Method::kExact}, {"heat", Method::kHeat}, {"heat-cgal", Method::kHeatCgal}, {"heat-cgal-idt", Method::kHeatCgalIdt}};
  return names;
}

Method parse_method(const std::string& name, const std::string& origin) {
  try {
    return config::parse_enum(method_names(), name);
  } catch (const std::invalid_argument& e) {
    throw UsageError(origin + " = " + e.what());
  }
}

const std::string& method_name(Method method) { return config::enum_name(method_names(), method); }

namespace {

// A solver on the mesh with its coincident vertices welded (cracks of duplicate vertices that share no face,
// which CGAL's repair would keep open), answering for the input's vertices: every copy takes the distances of
// its welded vertex. Our heat method welds by itself.
class WeldedSolver : public DistanceSolver {
 public:
  WeldedSolver(mesh::Welding welding, std::unique_ptr<DistanceSolver> inner)
      : welding_(std::move(welding)), inner_(std::move(inner)) {}
  int num_vertices() const override { return int(welding_.welded.size()); }
  Method method() const override { return inner_->method(); }
  Eigen::MatrixXd distances(const std::vector<int>& sources) const override {
    internal::check_sources(sources, num_vertices());
    return expand(inner_->distances(welded_sources(sources)));
  }
  void distances_by_block(const std::vector<int>& sources, const BlockConsumer& consume) const override {
    internal::check_sources(sources, num_vertices());
    inner_->distances_by_block(welded_sources(sources), [&](int first, const Eigen::Ref<const Eigen::MatrixXd>& block) {
      consume(first, expand(block));
    });
  }

 private:
  std::vector<int> welded_sources(const std::vector<int>& sources) const {
    std::vector<int> out;
    out.reserve(sources.size());
    for (int s : sources) out.push_back(welding_.welded[size_t(s)]);
    return out;
  }
  Eigen::MatrixXd expand(const Eigen::Ref<const Eigen::MatrixXd>& d) const {
    Eigen::MatrixXd out(num_vertices(), d.cols());
    for (int i = 0; i < num_vertices(); ++i) out.row(i) = d.row(welding_.welded[size_t(i)]);
    return out;
  }
  mesh::Welding welding_;
  std::unique_ptr<DistanceSolver> inner_;
};

std::unique_ptr<DistanceSolver> make_unwelded_solver(const mesh::TriMesh& mesh, Method method,
                                                     const HeatOptions& heat) {
  switch (method) {
    case Method::kExact: return std::make_unique<ExactSolver>(mesh);
    case Method::kHeat: return std::make_unique<HeatSolver>(mesh, heat);
    case Method::kHeatCgal: return std::make_unique<CgalHeatSolver>(mesh, false);
    case Method::kHeatCgalIdt: return std::make_unique<CgalHeatSolver>(mesh, true);
  }
  throw std::logic_error("make_solver: unknown method");
}

}  // namespace

std::unique_ptr<DistanceSolver> make_solver(const mesh::TriMesh& mesh, Method method, const HeatOptions& heat) {
  if (method != Method::kHeat) {
    mesh::Welding welding = mesh::weld_coincident(mesh.V, mesh::kDefaultWeldTolerance);
    if (welding.num_merged() > 0) {
      const mesh::TriMesh welded = mesh::apply_welding(mesh, welding);
      return std::make_unique<WeldedSolver>(std::move(welding), make_unwelded_solver(welded, method, heat));
    }
  }
  return make_unwelded_solver(mesh, method, heat);
}

Eigen::MatrixXd distance_maps(const mesh::TriMesh& mesh, const std::vector<int>& sources, Method method,
                              const HeatOptions& heat) {
  return make_solver(mesh, method, heat)->distances(sources);
}

Eigen::MatrixXd pairwise_distances(const DistanceSolver& solver, const std::vector<int>& points, bool symmetrize) {
  const Eigen::Index S = Eigen::Index(points.size());
  Eigen::MatrixXd d(S, S);
  solver.distances_by_block(points, [&](int first, const Eigen::Ref<const Eigen::MatrixXd>& maps) {
    for (Eigen::Index c = 0; c < maps.cols(); ++c)
      for (Eigen::Index j = 0; j < S; ++j) d(first + c, j) = maps(points[size_t(j)], c);
  });
  if (symmetrize) d = (0.5 * (d + d.transpose())).eval();
  for (Eigen::Index i = 0; i < S; ++i) d(i, i) = 0.0;
  return d;
}

std::vector<long> count_unreachable(const Eigen::MatrixXd& distances) {
  std::vector<long> counts(size_t(distances.cols()), 0);
  for (Eigen::Index j = 0; j < distances.cols(); ++j)
    for (Eigen::Index i = 0; i < distances.rows(); ++i)
      if (std::isinf(distances(i, j))) ++counts[size_t(j)];
  return counts;
}

}  // namespace rfcorr::geodesic
