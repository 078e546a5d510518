// The module's matching and evaluation: match (as rfcorr-match), evaluate (as rfcorr-eval) and
// labels_from_points (labels of a shape from common points with a reference).
#include <optional>
#include <string>
#include <vector>

#include "api/match.hpp"
#include "api/steps.hpp"
#include "common.hpp"
#include "correspondence/correspondence.hpp"
#include "eval/evaluate.hpp"
#include "eval/inputs.hpp"
#include "fmap/confidence.hpp"
#include "io/output.hpp"
#include "symmetry/symmetry.hpp"
#include "util/error.hpp"

using namespace pybind11::literals;

namespace rfcorr::python {

namespace {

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
    match::Prediction X = forest::predict(forest.forest, test->get_wks(), predict, test->name);
    std::optional<match::Prediction> X_R;
    if (reference_free) X_R = forest::predict(forest.forest, reference->get_wks(), predict, reference->name);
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
  // refine.orientation_retry: ZoomOut ran again with the side decided vertex by vertex, and its map was kept.
  d["side_retried"] = r.side_retried_zoomout;
  d["side_local"] = r.side_local_zoomout;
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

void bind_match(py::module_& m) {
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
}

}  // namespace rfcorr::python
