// The Python module rfcorr (its compiled part, rfcorr._rfcorr): numpy in and out over the library in common/,
// the same calls the stages make (common/api/steps.hpp, common/api/match.hpp), the same option keys and
// defaults (each keyword is a key of the stage's config section, applied through its OptionSet declaration),
// the same error messages (raised as rfcorr.InputError, UsageError, NumericalError, IoError). Long work runs
// with the GIL released.
//
// This file is the module itself; its parts are python/bindings/*.cpp, each binding one topic, and
// common.hpp what they share.
#include <omp.h>

#include <string>

#include "api/sections.hpp"
#include "common.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

using namespace rfcorr;
using namespace rfcorr::python;
using namespace pybind11::literals;

PYBIND11_MODULE(_rfcorr, m) {
  m.doc() = "rfcorr's compiled core; use the package rfcorr (python/rfcorr/__init__.py documents it).";
  bind_errors(m);
  log::set_program("rfcorr");
  log::set_quiet(true);

  m.def("set_quiet", &log::set_quiet, "quiet"_a = true,
        "Progress and information on stderr off (True, the default in Python) or on (False), as a stage's --quiet.");
  m.def("set_threads", [](int n) {
    if (n < 1) throw UsageError("set_threads(" + std::to_string(n) + "): expected a positive integer");
    omp_set_num_threads(n);
  }, "n"_a, "Worker threads of the library (as a stage's --threads; results do not depend on it).");
  m.def("defaults", [](const std::string& section) {
    return py::module_::import("json").attr("loads")(api::section_defaults(section).dump());
  }, "section"_a, "The defaults of a config section, as the stages declare them (dict).");

  // In this order: a class is registered before the functions that take or return it.
  bind_geometry(m);
  bind_shape(m);
  bind_forest(m);
  bind_match(m);
  bind_viewer(m);
}
