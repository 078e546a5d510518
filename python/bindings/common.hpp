// What the parts of the Python module rfcorr._rfcorr (python/bindings/*.cpp) share: the errors, the long-call
// guard, the option sections of a function, the conversions between numpy arrays and the library's types,
// and the Shape a function takes (a mesh with its spectrum and WKS table computed on first use).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>  // in every part alike: the std::vector and std::string conversions

#include <cstring>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "api/steps.hpp"
#include "config/options.hpp"
#include "forest/forest.hpp"
#include "mesh/mesh.hpp"
#include "spectral/spectrum.hpp"
#include "symmetry/symmetry.hpp"
#include "wks/wks_table.hpp"

namespace py = pybind11;

namespace rfcorr::python {

// ---- the parts of the module, registered in this order by PYBIND11_MODULE (module.cpp) --------------------

/// rfcorr.Error and its subclasses UsageError, InputError, NumericalError, IoError, and the translation of
/// the library's errors into them.
void bind_errors(py::module_& m);
/// read_mesh, spectrum, WksTable, wks, fps, geodesics.
void bind_geometry(py::module_& m);
/// Shape (after WksTable: Shape.wks returns one).
void bind_shape(py::module_& m);
/// Forest (its train, load, save, predict).
void bind_forest(py::module_& m);
/// match, evaluate, labels_from_points (after Forest: match takes one).
void bind_match(py::module_& m);
/// colorize, write_viewer.
void bind_viewer(py::module_& m);

// ---- OpenBLAS on one thread during our calls, as the stages run (stage/cli.hpp tune_process) ---------------

/// OpenBLAS set to one thread while it lives (if the process has OpenBLAS loaded), its count restored after.
struct OpenBlasOneThread {
  using Set = void (*)(int);
  using Get = int (*)();
  Set set = nullptr;
  Get get = nullptr;
  int before = 0;
  /// Finds openblas_set_num_threads once per process and sets one thread.
  OpenBlasOneThread();
  /// Restores the thread count found.
  ~OpenBlasOneThread();
};

/// Released GIL and OpenBLAS on one thread, for the duration of a long library call.
struct LongCall {
  OpenBlasOneThread blas;
  py::gil_scoped_release release;
};

// ---- options ------------------------------------------------------------------------------------------

/// A Python option value as JSON (bool, int, float, str, numpy scalar, dict, sequence or array).
/// @param[in] what  the argument, for the UsageError of a value that cannot be one (None, out of range, ...)
nlohmann::json to_json(py::handle v, const std::string& what);

/// The sections one function reads, each bound to its options struct.
class Sections {
 public:
  /// @param[in] function  the Python function, as its messages name it (e.g. "rfcorr.match")
  explicit Sections(std::string function) : function_(std::move(function)) {}
  /// Binds section `name` to `options`; the primary section's keys may also be given as plain keywords.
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
  Sections& set(const std::string& key, py::handle value, const std::string& argument);
  /// Applies the keywords (and the keys set()) to the options structs, then checks every section's relations.
  void apply(const py::kwargs& kwargs);
  /// Every section with its options as they are now: {section: {key: value}}.
  nlohmann::json resolved() const;

 private:
  config::OptionSet* find(const std::string& name);
  std::string function_;
  nlohmann::json pending_ = nlohmann::json::object();
  std::vector<std::unique_ptr<config::OptionSet>> sets_;
  int primary_ = -1;
};

// ---- arrays -------------------------------------------------------------------------------------------

/// An (n, 3) array of vertex positions: any real dtype (float32 included), C or Fortran order.
mesh::Vertices to_vertices(py::handle h, const std::string& what);

/// An (m, 3) array of 0-based vertex indices: int32 or int64 (any integer dtype), C or Fortran order.
mesh::Faces to_faces(py::handle h, const std::string& what);

/// A mesh from its V and F arrays, checked as the stages check a mesh they read (errors raise, findings warn).
mesh::TriMesh to_mesh(py::handle V, py::handle F, const std::string& name);

/// A 1-D array (or sequence) of integer indices, each within int32; an empty list is an empty list.
std::vector<int> to_index_list(py::handle h, const std::string& what);

/// An Eigen vector as a 1-D array, an Eigen matrix as a 2-D (C order) array, of the same scalar type.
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

/// A list of ints as a 1-D int32 array.
py::array_t<int32_t> to_numpy(const std::vector<int>& v);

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

/// A Shape's keywords: spectrum={...} and wks={...}, applied to its options.
/// @param[in] function  the Python function, as its messages name it (e.g. "rfcorr.Shape")
void apply_shape_options(Shape& s, const py::kwargs& kwargs, const std::string& function);

/// A Shape from a mesh file, or from a spectrum artifact (.h5: its unit-area mesh and spectrum).
ShapePtr shape_from_path(const std::string& path, const py::kwargs& kwargs);

/// A Shape, a path (mesh file or spectrum artifact) or a (V, F) pair.
ShapePtr to_shape(py::handle h, const std::string& what);

// ---- paths --------------------------------------------------------------------------------------------

/// Whether an argument is a path: a str or an os.PathLike.
bool is_path(py::handle h);

/// A path argument as a string (os.fspath).
std::string fspath(py::handle h);

// ---- forest -------------------------------------------------------------------------------------------

/// The Python class rfcorr.Forest.
struct PyForest {
  forest::Forest forest;
};

/// One shape's labels: None the identity (an empty list), a labelling file as rfcorr-train's --labels reads
/// it, or an int array of one label per vertex.
/// @param[out] description  "identity", the file's path or "array"
std::vector<int> labels_of(py::handle h, int num_vertices, int num_labels, const api::TrainSection& section,
                           std::string* description, const std::string& what);

}  // namespace rfcorr::python
