#include "geodesic/cgal_heat.hpp"

#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>

#include <limits>

#include "geodesic/internal.hpp"
#include "geodesic/surface.hpp"
#include "mesh/topology.hpp"
#include "util/parallel.hpp"

namespace rfcorr::geodesic {

namespace {

// Writes CGAL's per-vertex result into a plain vector (a property map of the mesh itself would be shared by
// the threads).
struct VectorDistanceMap {
  using key_type = SurfaceMesh::Vertex_index;
  using value_type = double;
  using reference = double&;
  using category = boost::read_write_property_map_tag;
  std::vector<double>* values;
  friend void put(const VectorDistanceMap& m, key_type v, double d) { (*m.values)[v.idx()] = d; }
  friend double get(const VectorDistanceMap& m, key_type v) { return (*m.values)[v.idx()]; }
};

template <class Mode>
using HeatMethod = CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<SurfaceMesh, Mode>;

// Components of the repaired mesh (its vertices), to tell unreachable vertices from CGAL's numbers there.
Eigen::VectorXi surface_components(const RepairedSurface& s) {
  mesh::TriMesh soup;
  soup.V.setZero(Eigen::Index(s.original.size()), 3);
  soup.F.resize(Eigen::Index(s.mesh.number_of_faces()), 3);
  int f = 0;
  for (auto face : s.mesh.faces()) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(s.mesh.halfedge(face), s.mesh)) soup.F(f, k++) = int(v.idx());
    ++f;
  }
  Eigen::VectorXi component;
  mesh::connected_components(soup, component);
  return component;
}

}  // namespace

struct CgalHeatSolver::Impl {
  int n = 0;
  bool idt = false;
  RepairedSurface surface;
  Eigen::VectorXi component;  // per Surface_mesh vertex, -1 on no face

  template <class Mode>
  void run(const std::vector<int>& sources, Eigen::MatrixXd& out) const;
};

template <class Mode>
void CgalHeatSolver::Impl::run(const std::vector<int>& sources, Eigen::MatrixXd& out) const {
  const RepairedSurface& s = surface;
  const size_t nv = s.original.size();
  const int S = int(sources.size());
  util::ParallelErrors errors;
#pragma omp parallel
  {
    // One CGAL object per thread: it factorises on construction and keeps its source set.
    std::unique_ptr<HeatMethod<Mode>> heat;
    std::vector<double> values;
    errors.run([&] {
      heat = std::make_unique<HeatMethod<Mode>>(s.mesh);
      values.resize(nv);
    });
#pragma omp for schedule(dynamic, 1)
    for (int k = 0; k < S; ++k)
      errors.run([&] {
        const int source = sources[size_t(k)];
        auto column = out.col(k);
        column[source] = 0.0;
        const auto& starts = s.copies[size_t(source)];
        if (starts.empty()) return;
        heat->clear_sources();
        for (int c : starts) heat->add_source(SurfaceMesh::Vertex_index(uint32_t(c)));
        heat->estimate_geodesic_distances(VectorDistanceMap{&values});
        const int comp = component[starts.front()];
        for (size_t v = 0; v < nv; ++v) {
          if (component[Eigen::Index(v)] != comp) continue;
          double& o = column[s.original[v]];
          o = std::min(o, std::max(0.0, values[v]));
        }
        column[source] = 0.0;
      });
  }
  errors.rethrow();
}

CgalHeatSolver::CgalHeatSolver(const mesh::TriMesh& mesh, bool intrinsic_delaunay)
    : impl_(std::make_unique<Impl>()) {
  impl_->n = mesh.num_vertices();
  impl_->idt = intrinsic_delaunay;
  impl_->surface = repair_surface(mesh, true);
  impl_->component = surface_components(impl_->surface);
}

CgalHeatSolver::~CgalHeatSolver() = default;

int CgalHeatSolver::num_vertices() const { return impl_->n; }

Method CgalHeatSolver::method() const { return impl_->idt ? Method::kHeatCgalIdt : Method::kHeatCgal; }

Eigen::MatrixXd CgalHeatSolver::distances(const std::vector<int>& sources) const {
  internal::check_sources(sources, impl_->n);
  Eigen::MatrixXd out = Eigen::MatrixXd::Constant(impl_->n, Eigen::Index(sources.size()),
                                                  std::numeric_limits<double>::infinity());
  if (impl_->idt)
    impl_->run<CGAL::Heat_method_3::Intrinsic_Delaunay>(sources, out);
  else
    impl_->run<CGAL::Heat_method_3::Direct>(sources, out);
  return out;
}

}  // namespace rfcorr::geodesic
