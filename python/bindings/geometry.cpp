// The module's geometry: read_mesh, spectrum, WksTable, wks, fps, geodesics.
#include <string>
#include <vector>

#include "api/steps.hpp"
#include "common.hpp"
#include "geodesic/solver.hpp"
#include "mesh/geometry.hpp"
#include "mesh/orient.hpp"
#include "sampling/fps.hpp"
#include "spectral/mesh_input.hpp"
#include "spectral/spectrum.hpp"
#include "util/error.hpp"
#include "wks/wks.hpp"
#include "wks/wks_io.hpp"

using namespace pybind11::literals;

namespace rfcorr::python {

void bind_geometry(py::module_& m) {
  m.def("read_mesh", [](py::handle h) {
    if (!is_path(h)) {
      const ShapePtr shape = to_shape(h, "mesh");  // arrays checked as a Shape's
      return py::make_tuple(to_numpy(shape->mesh.V), to_numpy(shape->mesh.F));
    }
    const std::string path = fspath(h);
    mesh::TriMesh mesh;
    {
      py::gil_scoped_release release;
      mesh = spectral::load_mesh(path);
    }
    return py::make_tuple(to_numpy(mesh.V), to_numpy(mesh.F));
  }, "mesh"_a);

  m.def("spectrum", [](py::handle V, py::handle F, py::object k, py::kwargs kwargs) {
    spectral::SpectrumOptions options;
    Sections sections("rfcorr.spectrum");
    sections.add("spectrum", &options, true);
    sections.set("num_eigenpairs", k, "k").apply(kwargs);
    mesh::TriMesh mesh = to_mesh(V, F, "mesh");
    spectral::Spectrum s;
    {
      LongCall call;
      s = api::stored_spectrum(mesh, options, "mesh");
    }
    return py::make_tuple(to_numpy(s.eigenvalues), to_numpy(s.eigenvectors), to_numpy(s.mass));
  }, "V"_a, "F"_a, "k"_a = py::none());

  py::class_<wks::WksTable>(m, "WksTable")
      .def_property_readonly("values", [](const wks::WksTable& t) { return to_numpy(t.values); })
      .def_property_readonly("energies", [](const wks::WksTable& t) { return to_numpy(t.energies); })
      .def_property_readonly("k_values", [](const wks::WksTable& t) { return to_numpy(t.k_values); })
      .def_property_readonly("sigma", [](const wks::WksTable& t) { return t.sigma; })
      .def_property_readonly("normalisation", [](const wks::WksTable& t) { return wks::to_string(t.normalisation); })
      .def_property_readonly("num_vertices", &wks::WksTable::num_vertices)
      .def_property_readonly("num_features", &wks::WksTable::num_features)
      .def_static("read", [](const std::string& path) { return wks::read_wks_table(path); }, "path"_a);

  m.def("wks", [](py::handle evals, py::handle evecs, int num_components, py::object V, py::object F,
                  py::object mass, py::kwargs kwargs) {
    wks::WksOptions options;
    Sections sections("rfcorr.wks");
    sections.add("wks", &options, true);
    sections.apply(kwargs);
    spectral::Spectrum s;
    auto e = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(evals);
    auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(evecs);
    if (!e || e.ndim() != 1) throw InputError("evals", "", "expected a 1-D array of eigenvalues");
    if (!v || v.ndim() != 2 || v.shape(1) != e.shape(0))
      throw InputError("evecs", "", "expected an (n, k) array with one column per eigenvalue");
    s.eigenvalues = Eigen::Map<const Eigen::VectorXd>(e.data(), e.shape(0));
    s.eigenvectors = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        v.data(), v.shape(0), v.shape(1));
    s.num_components = num_components;
    if (!V.is_none() && F.is_none())
      throw UsageError("rfcorr.wks: V without F: the orientation rows need V, F and mass (the third result of "
                       "rfcorr.spectrum); give all three, or none for the WKS rows alone");
    if (!mass.is_none() && F.is_none()) {
      auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(mass);
      if (!a || a.ndim() != 1) throw InputError("mass", "", "expected a 1-D array of one mass per vertex");
      s.mass = Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
    }
    if (!F.is_none()) {
      // The orientation rows need the surface the spectrum was computed on: the mesh as rfcorr.spectrum
      // takes it, oriented and scaled to unit area as the spectrum stage does before its eigenproblem.
      if (V.is_none() || mass.is_none())
        throw UsageError("rfcorr.wks: the orientation rows need V, F and mass (the third result of rfcorr.spectrum)");
      s.mesh = to_mesh(V, F, "rfcorr.wks");
      if (s.mesh.num_vertices() != s.eigenvectors.rows())
        throw InputError("V", "", std::to_string(s.mesh.num_vertices()) + " vertices, but evecs has " +
                                      std::to_string(s.eigenvectors.rows()) + " rows");
      mesh::orient_faces(s.mesh);
      mesh::scale_to_unit_area(s.mesh);
      auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(mass);
      if (!a || a.ndim() != 1 || a.shape(0) != s.eigenvectors.rows())
        throw InputError("mass", "", "expected a 1-D array of one mass per vertex");
      s.mass = Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
    }
    // The checks a spectrum artifact passes when a stage reads it.
    spectral::validate_spectrum(s, "rfcorr.wks", {"evals", "evecs", "mass", "num_components"});
    LongCall call;
    return api::wks_table(s, options, "spectrum");
  }, "evals"_a, "evecs"_a, "num_components"_a = 1, "V"_a = py::none(), "F"_a = py::none(), "mass"_a = py::none());

  m.def("fps", [](py::handle V, py::handle F, py::object n, bool return_radius, py::kwargs kwargs) -> py::object {
    sampling::FpsOptions options;
    Sections sections("rfcorr.fps");
    sections.add("fps", &options, true);
    sections.set("num_samples", n, "n").apply(kwargs);
    mesh::TriMesh mesh = to_mesh(V, F, "mesh");
    sampling::FpsResult r;
    {
      LongCall call;
      r = api::farthest_points(mesh, options);
    }
    py::array_t<int32_t> samples = to_numpy(r.samples);
    if (!return_radius) return samples;
    return py::make_tuple(samples, py::array_t<double>(py::ssize_t(r.radius.size()), r.radius.data()));
  }, "V"_a, "F"_a, "n"_a = py::none(), "return_radius"_a = false);

  m.def("geodesics", [](py::handle V, py::handle F, py::object sources_h, py::object method, py::kwargs kwargs) {
    geodesic::GeodesicsOptions options;
    Sections sections("rfcorr.geodesics");
    sections.add("geodesics", &options, true);
    sections.set("method", method, "method").apply(kwargs);
    const geodesic::Method m = options.method;
    mesh::TriMesh mesh = to_mesh(V, F, "mesh");
    std::vector<int> sources;
    if (sources_h.is_none()) {
      sources.resize(size_t(mesh.num_vertices()));
      for (int i = 0; i < mesh.num_vertices(); ++i) sources[size_t(i)] = i;
    } else if (py::isinstance<py::int_>(sources_h) && !py::isinstance<py::bool_>(sources_h)) {
      sources = to_index_list(py::make_tuple(sources_h), "sources");
    } else {
      sources = to_index_list(sources_h, "sources");
    }
    if (sources.empty()) throw InputError("sources", "", "an empty list: give at least one vertex (or None for all)");
    for (size_t i = 0; i < sources.size(); ++i)
      if (sources[i] < 0 || sources[i] >= mesh.num_vertices())
        throw InputError("sources", "entry " + std::to_string(i), "vertex " + std::to_string(sources[i]) +
                                                                     " is outside 0.." + std::to_string(mesh.num_vertices() - 1));
    if (sources.empty()) throw InputError("sources", "", "no source vertices");
    py::array_t<double> out({py::ssize_t(sources.size()), py::ssize_t(mesh.num_vertices())});
    double* dst = out.mutable_data();
    {
      LongCall call;
      auto solver = geodesic::make_solver(mesh, m, options.heat);
      // Handed over by blocks straight into the (S x n) result: never a second n x S copy.
      const Eigen::Index n = mesh.num_vertices();
      solver->distances_by_block(sources, [&](int first, const Eigen::Ref<const Eigen::MatrixXd>& block) {
        for (Eigen::Index c = 0; c < block.cols(); ++c)
          Eigen::Map<Eigen::VectorXd>(dst + (first + c) * n, n) = block.col(c);
      });
    }
    return out;
  }, "V"_a, "F"_a, "sources"_a = py::none(), "method"_a = py::none());
}

}  // namespace rfcorr::python
