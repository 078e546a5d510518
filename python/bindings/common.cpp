// The shared part of the Python module rfcorr._rfcorr (common.hpp): errors, option sections, array
// conversions, shapes.
#include "common.hpp"

#include <dlfcn.h>

#include <cstring>
#include <memory>
#include <mutex>

#include "mesh/validate.hpp"
#include "spectral/mesh_input.hpp"
#include "spectral/spectrum.hpp"
#include "util/error.hpp"

namespace rfcorr::python {

namespace {

// ---- errors -------------------------------------------------------------------------------------------

PyObject* g_error = nullptr;
PyObject* g_usage = nullptr;
PyObject* g_input = nullptr;
PyObject* g_numerical = nullptr;
PyObject* g_io = nullptr;

PyObject* new_exception(py::module_& m, const char* name, PyObject* bases, const char* doc) {
  std::string full = std::string("rfcorr.") + name;
  PyObject* e = PyErr_NewExceptionWithDoc(full.c_str(), doc, bases, nullptr);
  if (!e) throw py::error_already_set();
  Py_INCREF(e);
  m.add_object(name, py::handle(e));
  return e;
}

}  // namespace

void bind_errors(py::module_& m) {
  g_error = new_exception(m, "Error", PyExc_Exception, "Any error rfcorr reports (the stages' messages).");
  auto bases = [](PyObject* a, PyObject* b) { return py::make_tuple(py::handle(a), py::handle(b)).release().ptr(); };
  g_usage = new_exception(m, "UsageError", bases(g_error, PyExc_ValueError),
                          "An option or argument that cannot be used as given (a stage's exit code 1).");
  g_input = new_exception(m, "InputError", bases(g_error, PyExc_ValueError),
                          "Malformed or unfitting input data, naming the file or array, element and problem (exit code 2).");
  g_numerical = new_exception(m, "NumericalError", bases(g_error, PyExc_ArithmeticError),
                              "A solver failed or a result is not finite (exit code 3).");
  g_io = new_exception(m, "IoError", bases(g_error, PyExc_OSError), "A file could not be read or written (exit code 4).");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const UsageError& e) {
      PyErr_SetString(g_usage, e.what());
    } catch (const InputError& e) {
      PyErr_SetString(g_input, e.what());
    } catch (const NumericalError& e) {
      PyErr_SetString(g_numerical, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(g_io, e.what());
    } catch (const Error& e) {
      PyErr_SetString(g_error, e.what());
    }
  });
}

// ---- OpenBLAS on one thread during our calls, as the stages run (stage/cli.hpp tune_process) ---------------

OpenBlasOneThread::OpenBlasOneThread() {
  static std::once_flag once;
  static Set s_set = nullptr;
  static Get s_get = nullptr;
  std::call_once(once, [] {
    for (const char* lib : {"libopenblas.so.0", "libblas.so.3", "libopenblas.so"}) {
      void* h = dlopen(lib, RTLD_LAZY | RTLD_NOLOAD);
      if (!h) continue;
      s_set = reinterpret_cast<Set>(dlsym(h, "openblas_set_num_threads"));
      s_get = reinterpret_cast<Get>(dlsym(h, "openblas_get_num_threads"));
      if (s_set && s_get) break;
      s_set = nullptr;
      s_get = nullptr;
    }
  });
  set = s_set;
  get = s_get;
  if (set && get) {
    before = get();
    if (before != 1) set(1);
  }
}

OpenBlasOneThread::~OpenBlasOneThread() {
  if (set && before != 1 && before > 0) set(before);
}

// ---- options ------------------------------------------------------------------------------------------

nlohmann::json to_json(py::handle v, const std::string& what) {
  if (v.is_none()) throw UsageError(what + ": None is not a value");
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) {
    int overflow = 0;
    const long long x = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
    if (overflow != 0) throw UsageError(what + ": " + std::string(py::str(v)) + " is out of range");
    return x < 0 ? nlohmann::json(int64_t(x)) : nlohmann::json(uint64_t(x));
  }
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::hasattr(v, "dtype") && py::hasattr(v, "item") && py::len(v.attr("shape")) == 0)
    return to_json(v.attr("item")(), what);  // numpy scalars
  if (py::isinstance<py::dict>(v)) {
    nlohmann::json j = nlohmann::json::object();
    for (auto item : py::reinterpret_borrow<py::dict>(v)) j[py::str(item.first).cast<std::string>()] = to_json(item.second, what);
    return j;
  }
  if (py::isinstance<py::sequence>(v) || py::hasattr(v, "tolist")) {
    py::object seq = py::hasattr(v, "tolist") ? v.attr("tolist")() : py::reinterpret_borrow<py::object>(v);
    nlohmann::json j = nlohmann::json::array();
    for (auto x : seq) j.push_back(to_json(x, what));
    return j;
  }
  throw UsageError(what + ": cannot use a " + std::string(py::str(v.get_type().attr("__name__"))) + " as an option value");
}

Sections& Sections::set(const std::string& key, py::handle value, const std::string& argument) {
  if (!value.is_none()) pending_[key] = to_json(value, function_ + "(" + argument + "=...)");
  return *this;
}

void Sections::apply(const py::kwargs& kwargs) {
  nlohmann::json primary = pending_;
  for (auto item : kwargs) {
    const std::string key = py::str(item.first);
    config::OptionSet* section = find(key);
    if (section && py::isinstance<py::dict>(item.second)) {
      section->apply_json(to_json(item.second, function_ + "(" + key + "=...)"), function_ + "(" + key + "=...)");
    } else if (section && (primary_ < 0 || section != sets_[size_t(primary_)].get())) {
      throw UsageError(function_ + "(" + key + "=...): " + key + " must be a dict of " + key +
                       " options, e.g. " + key + "={\"" + section->to_json().begin().key() + "\": ...} (" +
                       function_ + " got " + std::string(py::str(py::type::of(item.second).attr("__name__"))) + ")");
    } else if (primary_ >= 0) {
      primary[key] = to_json(item.second, function_ + "(" + key + "=...)");
    } else {
      std::string list;
      for (const auto& s : sets_) list += (list.empty() ? "" : ", ") + s->section();
      throw UsageError(function_ + "(): unknown keyword '" + key + "' (options go by section, as dicts: " + list + ")");
    }
  }
  if (primary_ >= 0) sets_[size_t(primary_)]->apply_json(primary, function_ + "()");
  for (const auto& s : sets_) s->check_relations(function_ + "()");
}

nlohmann::json Sections::resolved() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& s : sets_) j[s->section()] = s->to_json();
  return j;
}

config::OptionSet* Sections::find(const std::string& name) {
  for (auto& s : sets_)
    if (s->section() == name) return s.get();
  return nullptr;
}

// ---- arrays -------------------------------------------------------------------------------------------

namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

py::array as_array(py::handle h, const std::string& what) {
  py::array a = py::array::ensure(h);
  if (!a) throw InputError(what, "", "expected an array");
  return a;
}

}  // namespace

/// An (n, 3) array of vertex positions: any real dtype (float32 included), C or Fortran order.
mesh::Vertices to_vertices(py::handle h, const std::string& what) {
  py::array a = as_array(h, what);
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw InputError(what, "", "vertex positions must be real numbers, got dtype " + std::string(py::str(a.dtype())));
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw InputError(what, "", "expected an (n, 3) array of vertex positions, got shape " + shape_text(a));
  auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  mesh::Vertices V(a.shape(0), 3);
  if (V.size()) std::memcpy(V.data(), d.data(), sizeof(double) * size_t(V.size()));
  return V;
}

/// An (m, 3) array of 0-based vertex indices: int32 or int64 (any integer dtype), C or Fortran order.
mesh::Faces to_faces(py::handle h, const std::string& what) {
  py::array a = as_array(h, what);
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw InputError(what, "", "faces must be an integer array (int32 or int64), got dtype " + std::string(py::str(a.dtype())));
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw InputError(what, "", "expected an (m, 3) array of triangles, got shape " + shape_text(a));
  auto d = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  mesh::Faces F(a.shape(0), 3);
  const int64_t* p = d.data();
  for (Eigen::Index i = 0; i < F.size(); ++i) {
    if (p[i] < INT32_MIN || p[i] > INT32_MAX)
      throw InputError(what, "face " + std::to_string(i / 3), "vertex index " + std::to_string(p[i]) + " is out of range");
    F.data()[i] = int(p[i]);
  }
  return F;
}

mesh::TriMesh to_mesh(py::handle V, py::handle F, const std::string& name) {
  mesh::TriMesh m;
  m.V = to_vertices(V, name + ": V");
  m.F = to_faces(F, name + ": F");
  mesh::check_mesh(m, name);  // what the stages do with a mesh they read: errors raise, findings warn
  return m;
}

std::vector<int> to_index_list(py::handle h, const std::string& what) {
  py::array a = as_array(h, what);
  // An empty Python list becomes a float64 array: no index of any type, so no type to complain about.
  if (a.size() == 0 && a.ndim() == 1) return {};
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw InputError(what, "", "expected integer indices, got dtype " + std::string(py::str(a.dtype())));
  if (a.ndim() != 1) throw InputError(what, "", "expected a 1-D array of indices, got shape " + shape_text(a));
  auto d = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  std::vector<int> out(size_t(a.shape(0)));
  for (size_t i = 0; i < out.size(); ++i) {
    if (d.data()[i] < INT32_MIN || d.data()[i] > INT32_MAX)
      throw InputError(what, "entry " + std::to_string(i), std::to_string(d.data()[i]) + " is out of range");
    out[i] = int(d.data()[i]);
  }
  return out;
}

py::array_t<int32_t> to_numpy(const std::vector<int>& v) {
  py::array_t<int32_t> out(py::ssize_t(v.size()));
  if (!v.empty()) std::memcpy(out.mutable_data(), v.data(), sizeof(int) * v.size());
  return out;
}

// ---- shapes -------------------------------------------------------------------------------------------

void apply_shape_options(Shape& s, const py::kwargs& kwargs, const std::string& function) {
  Sections sections(function);
  sections.add("spectrum", &s.spectrum_options).add("wks", &s.wks_options);
  sections.apply(kwargs);
}

ShapePtr shape_from_path(const std::string& path, const py::kwargs& kwargs) {
  auto s = std::make_shared<Shape>();
  s->name = path;
  apply_shape_options(*s, kwargs, "rfcorr.Shape.read");
  if (spectral::is_hdf5_path(path)) {
    auto spectrum = std::make_shared<spectral::Spectrum>(spectral::read_spectrum(path));
    s->mesh = spectrum->mesh;
    s->spectrum = spectrum;
  } else {
    py::gil_scoped_release release;
    s->mesh = spectral::load_mesh(path);
  }
  return s;
}

/// A Shape, a path (mesh file or spectrum artifact) or a (V, F) pair.
ShapePtr to_shape(py::handle h, const std::string& what) {
  if (py::isinstance<Shape>(h)) return h.cast<ShapePtr>();
  if (py::isinstance<py::str>(h) || py::hasattr(h, "__fspath__"))
    return shape_from_path(py::str(py::module_::import("os").attr("fspath")(h)), py::kwargs());
  if (py::isinstance<py::tuple>(h) || py::isinstance<py::list>(h)) {
    py::sequence seq = py::reinterpret_borrow<py::sequence>(h);
    if (py::len(seq) == 2) {
      auto s = std::make_shared<Shape>();
      s->name = what;
      s->mesh = to_mesh(seq[0], seq[1], what);
      return s;
    }
  }
  // A trimesh.Trimesh, or any object with .vertices and .faces (meshio's Mesh has .points and .cells instead).
  if (py::hasattr(h, "vertices") && py::hasattr(h, "faces")) {
    auto s = std::make_shared<Shape>();
    s->name = what;
    s->mesh = to_mesh(h.attr("vertices"), h.attr("faces"), what);
    return s;
  }
  throw InputError(what, "", "expected an rfcorr.Shape, a mesh file's path, a (V, F) pair or an object with "
                             ".vertices and .faces (e.g. a trimesh.Trimesh)");
}

// ---- paths --------------------------------------------------------------------------------------------

bool is_path(py::handle h) { return py::isinstance<py::str>(h) || py::hasattr(h, "__fspath__"); }
std::string fspath(py::handle h) { return py::str(py::module_::import("os").attr("fspath")(h)); }

// ---- forest -------------------------------------------------------------------------------------------

std::vector<int> labels_of(py::handle h, int num_vertices, int num_labels, const api::TrainSection& section,
                           std::string* description, const std::string& what) {
  if (h.is_none()) {
    *description = "identity";
    return {};
  }
  if (py::isinstance<py::str>(h) || py::hasattr(h, "__fspath__")) {
    *description = py::str(py::module_::import("os").attr("fspath")(h));
    return api::labelling_from(*description, num_vertices, num_labels, section,
                               "label the shape from it with rfcorr.labels_from_points(shape, reference, points=..., "
                               "reference_points=...) and give its result as the shape's labels");
  }
  *description = "array";
  return to_index_list(h, what);
}

}  // namespace rfcorr::python
