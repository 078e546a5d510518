// The module's Forest: trained (as rfcorr-train trains it), read, written and run (as rfcorr-predict runs it).
#include <cstring>
#include <string>
#include <vector>

#include "api/steps.hpp"
#include "common.hpp"
#include "forest/forest.hpp"
#include "forest/forest_io.hpp"
#include "io/artifact.hpp"
#include "io/output.hpp"
#include "util/error.hpp"

using namespace pybind11::literals;

namespace rfcorr::python {

namespace {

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

}  // namespace

void bind_forest(py::module_& m) {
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
}

}  // namespace rfcorr::python
