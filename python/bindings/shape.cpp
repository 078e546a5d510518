// The module's Shape: a mesh whose spectrum and WKS table are computed on first use and kept.
#include <memory>
#include <string>

#include "common.hpp"

using namespace pybind11::literals;

namespace rfcorr::python {

void bind_shape(py::module_& m) {
  py::class_<Shape, ShapePtr>(m, "Shape")
      .def(py::init([](py::handle V, py::handle F, const std::string& name, py::kwargs kwargs) {
             auto s = std::make_shared<Shape>();
             s->name = name;
             apply_shape_options(*s, kwargs, "rfcorr.Shape");
             s->mesh = to_mesh(V, F, name);
             return s;
           }),
           "V"_a, "F"_a, "name"_a = "shape",
           "A mesh whose spectrum and WKS table are computed on first use, as rfcorr-spectrum and rfcorr-wks\n"
           "compute them, and kept. Options as dicts: spectrum={...}, wks={...}.")
      .def_static("read", [](const std::string& path, py::kwargs kwargs) { return shape_from_path(path, kwargs); }, "path"_a,
                  "A Shape from a mesh file or a spectrum artifact (.h5: its unit-area mesh and spectrum).")
      .def_readonly("name", &Shape::name)
      .def_property_readonly("V", [](const Shape& s) { return to_numpy(s.mesh.V); })
      .def_property_readonly("F", [](const Shape& s) { return to_numpy(s.mesh.F); })
      .def_property_readonly("num_vertices", [](const Shape& s) { return s.mesh.num_vertices(); })
      .def("spectrum", [](Shape& s) {
        const spectral::Spectrum* sp;
        {
          LongCall call;
          sp = &s.get_spectrum();
        }
        return py::make_tuple(to_numpy(sp->eigenvalues), to_numpy(sp->eigenvectors), to_numpy(sp->mass));
      })
      .def_property_readonly("unit_area_V", [](Shape& s) {
        const spectral::Spectrum* sp;
        {
          LongCall call;
          sp = &s.get_spectrum();
        }
        return to_numpy(sp->mesh.V);
      })
      .def("wks", [](Shape& s) {
        const wks::WksTable* t;
        {
          LongCall call;
          t = &s.get_wks();
        }
        return *t;
      })
      .def("__repr__", [](const Shape& s) {
        return "<rfcorr.Shape '" + s.name + "': " + std::to_string(s.mesh.num_vertices()) + " vertices, " +
               std::to_string(s.mesh.num_faces()) + " faces>";
      });
}

}  // namespace rfcorr::python
