// The Python module rfcorr (its compiled part, rfcorr._rfcorr): numpy in and out over the library in common/,
// the same calls the stages make (common/api/steps.hpp, common/api/match.hpp), the same option keys and
// defaults (each keyword is a key of the stage's config section, applied through its OptionSet declaration),
// the same error messages (raised as rfcorr.InputError, UsageError, NumericalError, IoError). Long work runs
// with the GIL released.
#include <dlfcn.h>
#include <omp.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <memory>
#include <mutex>

#include "api/match.hpp"
#include "api/sections.hpp"
#include "api/steps.hpp"
#include "eval/colorize.hpp"
#include "eval/colorize_html.hpp"
#include "eval/evaluate.hpp"
#include "eval/inputs.hpp"
#include "correspondence/correspondence.hpp"
#include "forest/forest_io.hpp"
#include "geodesic/mesh_input.hpp"
#include "io/artifact.hpp"
#include "io/output.hpp"
#include "mesh/geometry.hpp"
#include "mesh/orient.hpp"
#include "mesh/read.hpp"
#include "mesh/validate.hpp"
#include "util/error.hpp"
#include "symmetry/symmetry.hpp"
#include "util/log.hpp"
#include "wks/wks_io.hpp"

namespace py = pybind11;
using namespace rfcorr;
using namespace pybind11::literals;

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

void register_errors(py::module_& m) {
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

struct OpenBlasOneThread {
  using Set = void (*)(int);
  using Get = int (*)();
  Set set = nullptr;
  Get get = nullptr;
  int before = 0;
  OpenBlasOneThread() {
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
  ~OpenBlasOneThread() {
    if (set && before != 1 && before > 0) set(before);
  }
};

/// Released GIL and OpenBLAS on one thread, for the duration of a long library call.
struct LongCall {
  OpenBlasOneThread blas;
  py::gil_scoped_release release;
};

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

/// The sections one function reads, each bound to its options struct.
class Sections {
 public:
  explicit Sections(std::string function) : function_(std::move(function)) {}
  template <class Options>
  Sections& add(const std::string& name, Options* options, bool primary = false) {
    sets_.push_back(std::make_unique<config::OptionSet>(config::bind(name, options)));
    if (primary) primary_ = int(sets_.size()) - 1;
    return *this;
  }
  /// Keywords: a key of the primary section (e.g. num_trees=10), or a section's name with a dict of its keys
  /// (e.g. refine={"k_end": 60}). Anything else is the UsageError of the primary section's unknown key.
  /// A key of the primary section given as a named argument of its own (rfcorr.spectrum's k): checked as the
  /// keyword and the config file are, by the option's declaration. None leaves the default.
  Sections& set(const std::string& key, py::handle value, const std::string& argument) {
    if (!value.is_none()) pending_[key] = to_json(value, function_ + "(" + argument + "=...)");
    return *this;
  }
  void apply(const py::kwargs& kwargs) {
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
  nlohmann::json resolved() const {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& s : sets_) j[s->section()] = s->to_json();
    return j;
  }

 private:
  config::OptionSet* find(const std::string& name) {
    for (auto& s : sets_)
      if (s->section() == name) return s.get();
    return nullptr;
  }
  std::string function_;
  nlohmann::json pending_ = nlohmann::json::object();
  std::vector<std::unique_ptr<config::OptionSet>> sets_;
  int primary_ = -1;
};

// ---- arrays -------------------------------------------------------------------------------------------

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

template <class Derived>
py::array_t<typename Derived::Scalar> to_numpy(const Eigen::PlainObjectBase<Derived>& m) {
  using T = typename Derived::Scalar;
  if (Derived::IsVectorAtCompileTime) {
    py::array_t<T> out(m.size());
    if (m.size()) std::memcpy(out.mutable_data(), m.data(), sizeof(T) * size_t(m.size()));
    return out;
  }
  py::array_t<T> out({m.rows(), m.cols()});
  auto r = out.template mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) r(i, j) = m(i, j);
  return out;
}

py::array_t<int32_t> to_numpy(const std::vector<int>& v) {
  py::array_t<int32_t> out(py::ssize_t(v.size()));
  if (!v.empty()) std::memcpy(out.mutable_data(), v.data(), sizeof(int) * v.size());
  return out;
}

// ---- shapes -------------------------------------------------------------------------------------------

/// A mesh with its spectrum and WKS table, computed on first use (as the stages compute them) and kept.
struct Shape {
  std::string name;
  mesh::TriMesh mesh;  ///< as given (a spectrum artifact's: unit area)
  spectral::SpectrumOptions spectrum_options;
  wks::WksOptions wks_options;
  std::shared_ptr<const spectral::Spectrum> spectrum;
  std::shared_ptr<const wks::WksTable> table;
  std::shared_ptr<const symmetry::SymmetryResult> symmetry;  ///< of the spectrum's mesh, for symmetry_key
  std::string symmetry_key;                                  ///< the "symmetry" section it was computed with
  std::mutex mutex;  // two threads asking for the same spectrum compute it once

  const spectral::Spectrum& get_spectrum() {
    std::lock_guard<std::mutex> lock(mutex);
    if (!spectrum) spectrum = std::make_shared<spectral::Spectrum>(api::stored_spectrum(mesh, spectrum_options, name));
    return *spectrum;
  }
  const wks::WksTable& get_wks() {
    const spectral::Spectrum& s = get_spectrum();
    std::lock_guard<std::mutex> lock(mutex);
    if (!table) table = std::make_shared<wks::WksTable>(api::wks_table(s, wks_options, name));
    return *table;
  }
  /// The shape's own symmetry map as rfcorr-match computes it (api::cached_symmetry: on the spectrum's mesh).
  const symmetry::SymmetryResult& get_symmetry(symmetry::SymmetryOptions options) {
    const spectral::Spectrum& s = get_spectrum();
    const std::string key = config::bind("symmetry", &options).to_json().dump();
    std::lock_guard<std::mutex> lock(mutex);
    if (!symmetry || symmetry_key != key) {
      symmetry = std::make_shared<symmetry::SymmetryResult>(symmetry::compute_symmetry(s.mesh, options));
      symmetry_key = key;
    }
    return *symmetry;
  }
};
using ShapePtr = std::shared_ptr<Shape>;

void apply_shape_options(Shape& s, const py::kwargs& kwargs, const std::string& function) {
  Sections sections(function);
  sections.add("spectrum", &s.spectrum_options).add("wks", &s.wks_options);
  sections.apply(kwargs);
}

ShapePtr shape_from_path(const std::string& path, const py::kwargs& kwargs) {
  auto s = std::make_shared<Shape>();
  s->name = path;
  apply_shape_options(*s, kwargs, "rfcorr.Shape.read");
  if (geodesic::is_hdf5_path(path)) {
    auto spectrum = std::make_shared<spectral::Spectrum>(spectral::read_spectrum(path));
    s->mesh = spectrum->mesh;
    s->spectrum = spectrum;
  } else {
    py::gil_scoped_release release;
    s->mesh = geodesic::load_mesh(path);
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

// ---- forest -------------------------------------------------------------------------------------------

struct PyForest {
  forest::Forest forest;
};

py::object csr_of(const forest::LabelMatrix& X) {
  forest::LabelMatrix C = X;
  C.makeCompressed();
  py::array_t<float> data(C.nonZeros());
  py::array_t<int32_t> indices(C.nonZeros());
  py::array_t<int64_t> indptr(C.outerSize() + 1);
  if (C.nonZeros()) {
    std::memcpy(data.mutable_data(), C.valuePtr(), sizeof(float) * size_t(C.nonZeros()));
    std::memcpy(indices.mutable_data(), C.innerIndexPtr(), sizeof(int32_t) * size_t(C.nonZeros()));
  }
  for (Eigen::Index i = 0; i <= C.outerSize(); ++i) indptr.mutable_data()[i] = C.outerIndexPtr()[i];
  py::object csr_matrix = py::module_::import("scipy.sparse").attr("csr_matrix");
  return csr_matrix(py::make_tuple(data, indices, indptr), "shape"_a = py::make_tuple(C.rows(), C.cols()));
}

bool is_path(py::handle h) { return py::isinstance<py::str>(h) || py::hasattr(h, "__fspath__"); }
std::string fspath(py::handle h) { return py::str(py::module_::import("os").attr("fspath")(h)); }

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

PyForest train_forest(py::sequence shapes, py::object labels, py::kwargs kwargs) {
  api::TrainSection section;
  Sections sections("rfcorr.Forest.train");
  sections.add("train", &section, true);
  sections.apply(kwargs);
  forest::validate(section.forest);
  // Shapes (their WKS tables computed here) or WKS tables as they are.
  std::vector<ShapePtr> list;
  std::vector<const wks::WksTable*> tables;
  std::vector<std::string> names;
  for (size_t i = 0; i < py::len(shapes); ++i) {
    const std::string what = "shapes[" + std::to_string(i) + "]";
    if (py::isinstance<wks::WksTable>(shapes[i])) {
      list.push_back(nullptr);
      tables.push_back(shapes[i].cast<const wks::WksTable*>());
      names.push_back(what);
    } else {
      list.push_back(to_shape(shapes[i], what));
      tables.push_back(nullptr);
      names.push_back(list.back()->name);
    }
  }
  if (list.empty()) throw InputError("training set", "", "no reference shapes given");
  if (!labels.is_none() && py::len(labels) != list.size())
    throw UsageError("rfcorr.Forest.train: labels names " + std::to_string(py::len(labels)) + " labellings for " +
                     std::to_string(list.size()) + " shapes (give one per shape, None for the identity)");
  // The labelling files before any WKS table is computed.
  if (!labels.is_none())
    for (size_t i = 0; i < list.size(); ++i) {
      py::handle l = py::reinterpret_borrow<py::sequence>(labels)[i];
      if (is_path(l) && fspath(l) != "identity")
        io::require_readable(fspath(l), "rfcorr.Forest.train(labels[" + std::to_string(i) + "]=...)");
    }
  {
    LongCall call;
    for (size_t i = 0; i < list.size(); ++i)
      if (list[i]) tables[i] = &list[i]->get_wks();
  }
  const int num_labels = section.resolved_num_labels(tables.front()->num_vertices());
  std::vector<forest::TrainingShape> training;
  for (size_t i = 0; i < list.size(); ++i) {
    forest::TrainingShape t{names[i], tables[i], {}, "identity"};
    if (!labels.is_none())
      t.labels = labels_of(py::reinterpret_borrow<py::sequence>(labels)[i], t.table->num_vertices(), num_labels, section, &t.labelling,
                           "labels[" + std::to_string(i) + "]");
    training.push_back(std::move(t));
  }
  PyForest f;
  LongCall call;
  f.forest = forest::train(training, num_labels, section.forest);
  return f;
}

// ---- match and evaluate --------------------------------------------------------------------------------

py::object match_shapes(py::handle test_h, py::handle reference_h, const PyForest& forest, const std::string& method_name,
                        py::object reference_labels, bool reference_free, py::object sym_h, bool return_details,
                        py::kwargs kwargs) {
  const api::MatchMethod method = api::parse_match_method(method_name, "rfcorr.match(method=...)");
  api::MatchOptions options;
  forest::PredictOptions predict;
  symmetry::SymmetryOptions symmetry_options;
  Sections sections("rfcorr.match");
  sections.add("predict", &predict);
  options.for_each_section([&](const char* name, auto& s) { sections.add(name, &s); });
  sections.add("symmetry", &symmetry_options);
  sections.apply(kwargs);
  // sym: None / "auto" / True the reference's own (as rfcorr-match --sym auto), False none, else a path or an array.
  enum class SymFrom { kAuto, kNone, kPath, kArray } sym_from = SymFrom::kAuto;
  if (py::isinstance<py::bool_>(sym_h)) {
    sym_from = sym_h.cast<bool>() ? SymFrom::kAuto : SymFrom::kNone;
  } else if (py::isinstance<py::str>(sym_h) && sym_h.cast<std::string>() == "auto") {
    sym_from = SymFrom::kAuto;
  } else if (py::isinstance<py::str>(sym_h) || py::hasattr(sym_h, "__fspath__")) {
    sym_from = SymFrom::kPath;
  } else if (!sym_h.is_none()) {
    sym_from = SymFrom::kArray;
  }
  forest::validate(predict);
  ShapePtr test = to_shape(test_h, "test"), reference = to_shape(reference_h, "reference");
  std::vector<int> label_of_R;
  std::string description;
  api::TrainSection section;
  if (reference_free && !reference_labels.is_none())
    throw UsageError("rfcorr.match: reference_labels with reference_free=True: without a reference the labels relate "
                     "the two predictions, and no vertex of the reference carries one");
  // The files before any spectrum is computed.
  if (sym_from == SymFrom::kPath) io::require_readable(fspath(sym_h), "rfcorr.match(sym=...)");
  if (is_path(reference_labels) && fspath(reference_labels) != "identity")
    io::require_readable(fspath(reference_labels), "rfcorr.match(reference_labels=...)");
  {
    LongCall call;
    test->get_wks();
    if (reference_free) reference->get_wks();
    reference->get_spectrum();
  }
  if (!reference_labels.is_none())
    label_of_R = labels_of(reference_labels, reference->get_spectrum().num_vertices(), forest.forest.num_labels, section,
                           &description, "reference_labels");
  api::ReferenceSymmetry sym;
  const int num_R = reference->get_spectrum().num_vertices();
  if (sym_from == SymFrom::kPath) {
    sym.source = py::str(py::module_::import("os").attr("fspath")(sym_h));
    eval::SymmetryWithQuality q = eval::read_symmetry_with_quality(sym.source, num_R);
    sym.map = std::move(q.map);
    sym.mean_residual = q.mean_residual;
  } else if (sym_from == SymFrom::kArray) {
    sym.source = "sym";
    sym.map = to_index_list(sym_h, "sym");
    if (int(sym.map.size()) != num_R)
      throw InputError("sym", "", "has " + std::to_string(sym.map.size()) + " entries, but the reference has " +
                                      std::to_string(num_R) + " vertices (one mirror vertex per reference vertex)");
    for (size_t i = 0; i < sym.map.size(); ++i)
      if (sym.map[i] < -1 || sym.map[i] >= num_R)
        throw InputError("sym", "entry " + std::to_string(i),
                         std::to_string(sym.map[i]) + " is not a vertex of the reference (0.." +
                             std::to_string(num_R - 1) + ", or -1 for none)");
  }
  api::MatchResult r;
  {
    LongCall call;
    if (sym_from == SymFrom::kAuto) {
      const symmetry::SymmetryResult& own = reference->get_symmetry(symmetry_options);
      sym.source = reference->name + "'s symmetry map";
      sym.map = own.map;
      sym.mean_residual = own.mean_residual;
    }
    forest::Prediction p = forest::predict(forest.forest, test->get_wks(), predict, test->name);
    match::PredictionFile X{std::move(p.X), std::move(p.label), std::move(p.probability)};
    std::optional<match::PredictionFile> X_R;
    if (reference_free) {
      forest::Prediction q = forest::predict(forest.forest, reference->get_wks(), predict, reference->name);
      X_R = match::PredictionFile{std::move(q.X), std::move(q.label), std::move(q.probability)};
    }
    const auto problem = api::make_problem(test->get_spectrum(), reference->get_spectrum(), std::move(X),
                                           std::move(label_of_R), test->name, reference->name, std::move(X_R));
    r = api::match_to_reference(problem, method, options, test->name + " -> " + reference->name, sym);
  }
  for (const std::string& w : r.warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();
  // The stages warn on stderr, which Python's quiet default silences: a map that is probably wrong says so
  // here through Python's warnings, which a caller can catch, filter or turn into errors.
  const fmap::ConfidenceOptions& confidence =
      method == api::MatchMethod::kZoomOut ? options.refine.confidence : options.fmap.confidence;
  if (r.confidence.value < confidence.warn_below) {
    const std::string message = test->name + " -> " + reference->name + ": the map is probably wrong: " +
                                fmap::describe(r.confidence) + " is below confidence_warn_below = " +
                                std::to_string(confidence.warn_below);
    if (PyErr_WarnEx(PyExc_UserWarning, message.c_str(), 1) != 0) throw py::error_already_set();
  }
  py::array_t<int32_t> map = to_numpy(r.map);
  if (!return_details) return map;
  py::dict d;
  d["map"] = map;
  d["map_forest"] = to_numpy(r.map_forest);
  d["map_pred"] = to_numpy(r.map_pred);
  d["map_regularized"] = to_numpy(r.map_regularized);
  d["map_zoomout"] = to_numpy(r.map_zoomout);
  d["samples"] = to_numpy(r.samples);
  d["matches"] = py::dict("p"_a = to_numpy(r.matches.p), "q"_a = to_numpy(r.matches.q),
                          "weight"_a = py::array_t<double>(py::ssize_t(r.matches.weight.size()), r.matches.weight.data()));
  d["C_pred"] = to_numpy(r.C_pred);
  d["C"] = to_numpy(r.C);
  d["confidence"] = py::dict("value"_a = r.confidence.value, "consistency"_a = r.confidence.consistency,
                             "pair_agreement"_a = r.confidence.pair_agreement,
                             "distortion"_a = r.confidence.distortion, "orientation"_a = r.confidence.orientation,
                             "samples"_a = r.confidence.num_samples);
  d["seconds"] = py::dict("matching"_a = r.seconds_matching, "regularization"_a = r.seconds_regularization,
                          "zoomout"_a = r.seconds_zoomout);
  d["side_decided"] = r.side_decided || r.side_decided_zoomout;
  // The reference's symmetry map the side was decided with: evaluate(..., symmetry=d["sym"]) scores it.
  d["sym"] = sym.map.empty() ? py::object(py::none()) : py::object(to_numpy(sym.map));
  d["config"] = py::module_::import("json").attr("loads")(sections.resolved().dump());
  return d;
}

py::dict summary_dict(const eval::Summary& s) {
  return py::dict("count"_a = s.count, "unreachable"_a = s.unreachable, "mean"_a = s.mean,
                  "within_005"_a = s.within_005, "within_010"_a = s.within_010, "auc"_a = s.auc);
}

// Common points given as arrays (0-based) or files (eval.truth_base / labels.base), checked as the files are.
correspondence::CommonPoints common_points_of(py::handle h, int num_vertices, int base, long expected,
                                              const std::string& what) {
  if (is_path(h)) return correspondence::read_common_points(fspath(h), num_vertices, base, expected);
  correspondence::CommonPoints p = to_index_list(h, what);
  for (size_t k = 0; k < p.size(); ++k)
    if (p[k] < 0 || p[k] >= num_vertices)
      throw InputError(what, "entry " + std::to_string(k), "vertex " + std::to_string(p[k]) + " is outside 0.." +
                                                               std::to_string(num_vertices - 1) + " of the shape");
  if (expected >= 0 && long(p.size()) != expected)
    throw InputError(what, "", "has " + std::to_string(p.size()) + " common points, but the other shape's have " +
                                   std::to_string(expected));
  return p;
}

std::string name_of(py::handle h, const std::string& what) { return is_path(h) ? fspath(h) : what; }

py::dict evaluate_map(py::handle map_h, py::handle target_h, py::object truth_h, py::object symmetry_h,
                      py::object points_h, py::object sym_points_h, py::object truth_pairs_h, py::kwargs kwargs) {
  eval::EvalOptions options;
  Sections sections("rfcorr.evaluate");
  sections.add("eval", &options, true);
  sections.apply(kwargs);
  ShapePtr target = to_shape(target_h, "target");
  const int n = target->mesh.num_vertices();
  eval::VertexMap map = to_index_list(map_h, "map");
  for (size_t m = 0; m < map.size(); ++m)
    if (map[m] < -1 || map[m] >= n)
      throw InputError("map", "entry " + std::to_string(m), "vertex " + std::to_string(map[m]) + " is outside 0.." +
                                                               std::to_string(n - 1) + " of the target");
  const int num_source = int(map.size());
  const bool by_points = !points_h.is_none(), by_pairs = !truth_pairs_h.is_none();
  if (int(by_points) + int(by_pairs) + int(!truth_h.is_none()) > 1)
    throw UsageError("rfcorr.evaluate: give one ground truth: truth=, truth_pairs= or points=");
  if (!sym_points_h.is_none() && !by_points) throw UsageError("rfcorr.evaluate: sym_points= belongs to points=");
  if (!sym_points_h.is_none() && !symmetry_h.is_none())
    throw UsageError("rfcorr.evaluate: give symmetry= or sym_points=, not both");
  eval::VertexMap sym = symmetry_h.is_none() ? eval::VertexMap()
                        : is_path(symmetry_h) ? eval::read_symmetry(fspath(symmetry_h), n, options.sym_base)
                                              : to_index_list(symmetry_h, "symmetry");
  if (!sym.empty() && int(sym.size()) != n)
    throw InputError("symmetry", "", "has " + std::to_string(sym.size()) + " entries, but the target has " +
                                         std::to_string(n) + " vertices");
  eval::EvalResult r;
  bool with_sym = !sym.empty();
  if (by_points || by_pairs) {
    eval::TruthPoints points;
    if (by_points) {
      if (!py::isinstance<py::tuple>(points_h) && !py::isinstance<py::list>(points_h))
        throw UsageError("rfcorr.evaluate: points= takes two common-point files or arrays, (test's, target's)");
      py::sequence pair = py::reinterpret_borrow<py::sequence>(points_h);
      if (py::len(pair) != 2)
        throw UsageError("rfcorr.evaluate: points= takes two common-point files or arrays, (test's, target's), got " +
                         std::to_string(py::len(pair)));
      const auto a = common_points_of(pair[0], num_source, options.truth_base, -1, "points[0]");
      const auto b = common_points_of(pair[1], n, options.truth_base, long(a.size()), "points[1]");
      const auto m = sym_points_h.is_none()
                         ? correspondence::CommonPoints()
                         : common_points_of(sym_points_h, n, options.truth_base, long(a.size()), "sym_points");
      correspondence::PointPairs pp = correspondence::pair_common_points(
          a, b, m, name_of(pair[0], "points[0]"), name_of(pair[1], "points[1]"),
          sym_points_h.is_none() ? "" : name_of(sym_points_h, "sym_points"));
      points = eval::TruthPoints{std::move(pp.source), std::move(pp.target), std::move(pp.mirror)};
    } else {
      if (!is_path(truth_pairs_h)) throw UsageError("rfcorr.evaluate: truth_pairs= takes a file of 'm n' pairs");
      points = eval::read_truth_pairs(fspath(truth_pairs_h), num_source, n, options.truth_base);
    }
    if (!sym.empty()) eval::mirror_by_symmetry(points, sym, n);
    {
      LongCall call;
      r = eval::evaluate_points(target->mesh, {map}, points, options)[0];
    }
    with_sym = !points.mirror.empty();
  } else {
    eval::VertexMap truth = truth_h.is_none()
                                ? eval::identity_truth(num_source, n, "give truth=, truth_pairs= or points=")
                            : is_path(truth_h) ? eval::read_truth(fspath(truth_h), num_source, n, options.truth_base)
                                               : to_index_list(truth_h, "truth");
    LongCall call;
    r = eval::evaluate(target->mesh, map, truth, sym, options);
  }
  py::dict d = summary_dict(r.summary);
  d["vertices"] = to_numpy(r.vertices);
  d["errors"] = py::array_t<double>(py::ssize_t(r.error.size()), r.error.data());
  if (with_sym) {
    d["symmetric"] = summary_dict(r.summary_sym);
    d["errors_symmetric"] = py::array_t<double>(py::ssize_t(r.error_sym.size()), r.error_sym.data());
  }
  d["sampled"] = r.sampled;
  d["seconds"] = r.seconds;
  return d;
}

}  // namespace

PYBIND11_MODULE(_rfcorr, m) {
  m.doc() = "rfcorr's compiled core; use the package rfcorr (python/rfcorr/__init__.py documents it).";
  register_errors(m);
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

  m.def("read_mesh", [](py::handle h) {
    if (!is_path(h)) {
      const ShapePtr shape = to_shape(h, "mesh");  // arrays checked as a Shape's
      return py::make_tuple(to_numpy(shape->mesh.V), to_numpy(shape->mesh.F));
    }
    const std::string path = fspath(h);
    mesh::TriMesh mesh;
    {
      py::gil_scoped_release release;
      mesh = geodesic::load_mesh(path);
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

  py::class_<PyForest>(m, "Forest")
      .def_static("train", &train_forest, "shapes"_a, "labels"_a = py::none(),
                  "Trains the forest of rfcorr-train on training shapes (Shapes, mesh paths or (V, F) pairs; the first\n"
                  "is the canonical shape, whose vertices are the labels unless train.num_labels says otherwise).\n"
                  "labels: None (every shape in vertex correspondence with the first) or one entry per shape: None,\n"
                  "an int array of one label per vertex (-1 = not trained on), or a labelling file as rfcorr-train's\n"
                  "--labels reads it. Keywords: the 'train' section's keys (num_trees, seed, ...).")
      .def_static("load", [](const std::string& path) {
        PyForest f;
        py::gil_scoped_release release;
        f.forest = forest::load_forest(path);
        return f;
      }, "path"_a, "Reads a forest artifact (written by rfcorr-train or Forest.save).")
      .def("save", [](const PyForest& f, const std::string& path) {
        api::TrainSection section;
        section.forest = f.forest.options;
        section.num_labels = f.forest.num_labels;
        nlohmann::json config = {{"train", config::bind("train", &section).to_json()}};
        py::gil_scoped_release release;
        forest::save_forest(path, f.forest, {"forest", "rfcorr.Forest.save", config, {}});
      }, "path"_a, "Writes the forest artifact rfcorr-train writes (rfcorr-predict reads it).")
      .def("predict", [](const PyForest& f, py::handle shape_h, py::kwargs kwargs) {
        forest::PredictOptions options;
        Sections sections("rfcorr.Forest.predict");
        sections.add("predict", &options, true);
        sections.apply(kwargs);
        forest::validate(options);
        ShapePtr shape = py::isinstance<wks::WksTable>(shape_h) ? nullptr : to_shape(shape_h, "shape");
        const wks::WksTable* table = shape ? nullptr : shape_h.cast<const wks::WksTable*>();
        forest::Prediction p;
        {
          LongCall call;
          if (shape) table = &shape->get_wks();
          p = forest::predict(f.forest, *table, options, shape ? shape->name : "table");
        }
        return csr_of(p.X);
      }, "shape"_a,
         "X_M of rfcorr-predict (paper Eqs. 1-2) for a Shape, path, (V, F) pair or WksTable: a scipy.sparse\n"
         "csr_matrix of labels x test vertices, float32, every column a distribution over the labels (the\n"
         "vertices of the canonical shape). Keywords: the 'predict' section's keys.")
      .def("__repr__", [](const PyForest& f) {
        std::string shapes;
        for (const auto& n : f.forest.training_shapes) shapes += (shapes.empty() ? "" : ", ") + n;
        return "<rfcorr.Forest: " + std::to_string(f.forest.trees.size()) + " trees, " +
               std::to_string(f.forest.num_labels) + " labels, " + std::to_string(f.forest.num_features()) +
               " features" + (shapes.empty() ? "" : ", trained on " + shapes) + ">";
      })
      .def_property_readonly("num_trees", [](const PyForest& f) { return int(f.forest.trees.size()); })
      .def_property_readonly("num_labels", [](const PyForest& f) { return f.forest.num_labels; })
      .def_property_readonly("training_shapes", [](const PyForest& f) { return f.forest.training_shapes; })
      .def_property_readonly("options", [](const PyForest& f) {
        return py::module_::import("json").attr("loads")(forest::to_json(f.forest.options).dump());
      });

  m.def("match", &match_shapes, "test"_a, "reference"_a, "forest"_a, "method"_a = "regularized",
        "reference_labels"_a = py::none(), "reference_free"_a = false, "sym"_a = py::none(),
        "return_details"_a = false);
  m.def("evaluate", &evaluate_map, "map"_a, "target"_a, "truth"_a = py::none(), "symmetry"_a = py::none(),
        "points"_a = py::none(), "sym_points"_a = py::none(), "truth_pairs"_a = py::none());

  m.def("labels_from_points", [](py::handle shape_h, py::handle reference_h, py::object points_h,
                                 py::object reference_points_h, py::object pairs_h, py::kwargs kwargs) {
    correspondence::LabelsOptions options;
    Sections sections("rfcorr.labels_from_points");
    sections.add("labels", &options, true);
    sections.apply(kwargs);
    const bool by_points = !points_h.is_none() || !reference_points_h.is_none();
    if (by_points == !pairs_h.is_none())
      throw UsageError("rfcorr.labels_from_points: give points= and reference_points=, or pairs=");
    if (by_points && (points_h.is_none() || reference_points_h.is_none()))
      throw UsageError("rfcorr.labels_from_points: points= and reference_points= go together");
    ShapePtr shape = to_shape(shape_h, "shape"), reference = to_shape(reference_h, "reference");
    const int n = shape->mesh.num_vertices(), num_R = reference->mesh.num_vertices();
    correspondence::PointPairs pairs;
    if (by_points) {
      const auto a = common_points_of(points_h, n, options.base, -1, "points");
      const auto b = common_points_of(reference_points_h, num_R, options.base, long(a.size()), "reference_points");
      pairs = correspondence::pair_common_points(a, b, {}, name_of(points_h, "points"),
                                                 name_of(reference_points_h, "reference_points"));
    } else {
      if (!is_path(pairs_h)) throw UsageError("rfcorr.labels_from_points: pairs= takes a file of 'shape-vertex reference-vertex' pairs");
      pairs = correspondence::read_vertex_pairs(fspath(pairs_h), n, num_R, options.base);
    }
    std::vector<int> labels;
    {
      LongCall call;
      labels = api::labels_from_correspondence(shape->mesh, pairs, options, shape->name);
    }
    return to_numpy(labels);
  }, "shape"_a, "reference"_a, "points"_a = py::none(), "reference_points"_a = py::none(), "pairs"_a = py::none());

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
