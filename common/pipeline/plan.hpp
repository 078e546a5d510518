#pragma once
// Experiments described as data (pipelines/*.json) expanded into the files to make and the stage commands
// that make them; makefile.hpp writes them as a Makefile so that make runs the stages file to file, in
// parallel, resumes after an interruption and redoes only what a changed input or config section affects.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/options.hpp"

namespace rfcorr::pipeline {

/// A map an experiment makes and evaluates (pipeline key "methods").
/// kUnsupervised: the map without training (rfcorr-fmap unsupervised, then rfcorr-refine); kChosen: per
/// matching, the ZoomOut map or the unsupervised one, whichever its confidence trusts more (rfcorr-refine
/// choose).
enum class Method { kForest, kRegularized, kZoomOut, kWks, kUnsupervised, kChosen };

/// The methods' names (in pipelines, artifact names and curves), in the order a matching's maps are evaluated
/// and listed: forest, regularized, zoomout, wks, unsupervised, chosen.
const config::EnumNames<Method>& method_names();

/// The name of a method ("regularized").
const std::string& method_name(Method method);

/// The names of `methods` as a JSON list, for messages: ["forest","regularized"].
std::string method_list(const std::vector<Method>& methods);

/// How the shapes of an experiment correspond (pipeline key "correspondence.kind").
enum class CorrespondenceKind { kIdentity, kCommonPoints, kPairs };
const config::EnumNames<CorrespondenceKind>& correspondence_kind_names();  ///< identity, common_points, pairs

/// How a pair of unseen shapes is matched (a run's "pair_matching").
enum class PairMatching { kDirect, kViaReference };
const config::EnumNames<PairMatching>& pair_matching_names();  ///< direct, via_reference

/// A shape of the experiment's dataset.
struct Shape {
  std::string name;   ///< unique within the experiment, e.g. "cat3" or "crane/mesh_0010"
  std::string path;   ///< mesh file
  std::string klass;  ///< class (its symmetry map and ground truth are per class)
  /// Correspondence files (correspondence "common_points"): the shape's common points and, if the data has
  /// them, its mirrored common points (docs/correspondence.md); empty otherwise.
  std::string points, sym_points;
  /// Its per-vertex symmetry map file (correspondence "pairs" with a "sym" pattern); empty otherwise.
  std::string symmetry;
};

/// How the shapes of an experiment correspond (pipeline key "correspondence"; docs/correspondence.md).
struct Correspondence {
  /// identity: vertex i is the same point on every shape (TOSCA within a class, KIDS, Vlasic);
  /// common_points: one file per shape, line k its vertex at common point k (FAUST_r NAME.vts);
  /// pairs: one file per (source, target) pair of shapes, "a b" per line.
  CorrespondenceKind kind = CorrespondenceKind::kIdentity;
  std::string points;  ///< common_points: path pattern, "{name}" = the shape, relative to the dataset folder
  std::string sym;     ///< common_points: mirrored common points' pattern; pairs: per-vertex symmetry maps' ("")
  std::string pairs;   ///< pairs: path pattern with "{source}" and "{target}"
  int base = 1;        ///< index base of the files
  bool identity() const { return kind == CorrespondenceKind::kIdentity; }
  /// The pair file of (source, target), for kind "pairs".
  std::string pair_file(const std::string& source, const std::string& target) const;
};

/// One forest and what is matched with it.
struct Run {
  std::string id;                  ///< folder name of the run
  std::vector<std::string> train;  ///< shapes the forest is trained on
  std::string reference;           ///< shape the tests are mapped to (one of the training shapes)
  std::vector<std::string> tests;  ///< shapes mapped to the reference
  /// Pairs (M, N) of unseen shapes matched to each other (paper Sec. 3.2), M -> N. Written
  /// [[M, N], ...] or {"all": [S1, S2, ...]} (every pair Si -> Sj, i < j).
  std::vector<std::pair<std::string, std::string>> pairs;
  /// How a pair is matched: direct (Eq. 18 without a reference, ZoomOut between the two shapes) or
  /// via_reference (both mapped to the reference, composed, ZoomOut between the two shapes).
  PairMatching pair_matching = PairMatching::kDirect;
  std::string group;               ///< curve the run's evaluations join (default: the method name)
  /// Per-run config overrides (e.g. train.num_trees), on top of the pipeline's; an object (the protocols that
  /// make their runs give none, which validation must see as no overrides, not as a malformed value).
  nlohmann::json config = nlohmann::json::object();
};

/// A coloured PLY pair to export (paper Fig. 1): the map one method found for one test shape of a run,
/// written as OUT/export/<test>.<method>.test.ply and .reference.ply by rfcorr-colorize.
struct Export {
  std::string run;     ///< id of the run
  std::string test;    ///< one of the run's tests
  Method method = Method::kRegularized;  ///< one of the plan's methods
};

/// An expanded experiment.
struct Plan {
  std::string name;
  std::vector<Shape> shapes;
  std::vector<Run> runs;
  std::vector<Method> methods;       ///< in the pipeline's order
  bool has(Method m) const;          ///< whether `methods` holds m
  bool symmetry = true;              ///< evaluate symmetry-aware errors too (per-class maps)
  /// Shape whose symmetry map serves every shape of the experiment (datasets with one connectivity, e.g.
  /// KIDS); empty: one map per class, computed on the class's first shape (its null pose).
  std::string symmetry_shape;
  nlohmann::json config;             ///< the resolved config (defaults + pipeline overrides), all sections
  nlohmann::json report;             ///< what the summary compares with (the paper's figures)
  std::vector<Export> exports;       ///< coloured PLY pairs made as part of `all`
  Correspondence correspondence;     ///< how the shapes correspond (labels, ground truth, symmetric truth)
  std::string dataset_dir;           ///< the folder the shapes were found in (correspondence patterns start there)
  const Shape& shape(const std::string& name) const;
};

/// Expands a pipeline description.
/// @param[in] pipeline  the JSON description (keys: pipelines/README.md)
/// @param[in] data_dir  folder holding the dataset's meshes (searched as data_dir/<dataset>/ then data_dir/)
/// @param[in] defaults  configs/default.json
/// @param[in] file      the description's file, which every message names first (empty: the name alone)
/// Throws UsageError for a malformed description, InputError when shapes it names are missing.
Plan make_plan(const nlohmann::json& pipeline, const std::string& data_dir, const nlohmann::json& defaults,
               const std::string& file = "");

/// Keeps only the runs named, in the plan's order, and the exports of those runs (rfcorr-plan --runs: the
/// runs of an experiment that can be made while others cannot yet).
/// @param[in,out] plan  an expanded plan
/// @param[in] ids       run ids, each a run of the plan
/// @throws UsageError naming an id that is no run of the plan, and listing the runs
void keep_runs(Plan& plan, const std::vector<std::string>& ids);

/// The class of a shape file name: the name without its trailing digits ("cat10" -> "cat").
std::string class_of(const std::string& name);

/// Shape names in the planner's order: digit runs compare by value ("cat2" before "cat10").
bool natural_less(const std::string& a, const std::string& b);

}  // namespace rfcorr::pipeline
