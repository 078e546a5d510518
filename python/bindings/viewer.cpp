// The module's pictures of a map: colorize (the colours rfcorr-colorize writes) and write_viewer (its page).
#include <string>
#include <vector>

#include "common.hpp"
#include "eval/colorize.hpp"
#include "eval/colorize_html.hpp"

using namespace pybind11::literals;

namespace rfcorr::python {

void bind_viewer(py::module_& m) {
  m.def("colorize", [](py::handle test_h, py::handle reference_h, py::handle map_h) {
    ShapePtr test = to_shape(test_h, "test"), reference = to_shape(reference_h, "reference");
    const eval::ColoredPair c = eval::colorize_pair(test->mesh, reference->mesh, to_index_list(map_h, "map"));
    return py::make_tuple(to_numpy(c.test), to_numpy(c.reference));
  }, "test"_a, "reference"_a, "map"_a);

  m.def("write_viewer", [](const std::string& path, py::handle test_h, py::handle reference_h, py::handle map_h,
                           const std::string& title) {
    ShapePtr test = to_shape(test_h, "test"), reference = to_shape(reference_h, "reference");
    std::vector<int> map = to_index_list(map_h, "map");
    py::gil_scoped_release release;
    eval::write_viewer_page(path, test->mesh, reference->mesh, map, title);
  }, "path"_a, "test"_a, "reference"_a, "map"_a, "title"_a = "rfcorr: test -> reference");
}

}  // namespace rfcorr::python
