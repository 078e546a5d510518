#include "pipeline/makefile.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "api/steps.hpp"
#include "config/options.hpp"
#include "fmap/descriptor_map.hpp"
#include "fmap/zoomout.hpp"
#include "io/output.hpp"
#include "mesh/stretch.hpp"
#include "stage/registry.hpp"
#include "util/error.hpp"

namespace fs = std::filesystem;

namespace rfcorr::pipeline {
namespace {

std::string quote(const std::string& s) {
  // Make and the shell both see paths; our paths never hold spaces, but reject the ones that would break.
  if (s.find_first_of(" \t\n$#:'\"") != std::string::npos)
    throw UsageError("path '" + s + "' contains a character the generated Makefile cannot hold (space, $, #, :, quotes)");
  return s;
}

class Writer {
 public:
  Writer(const Plan& plan, const MakefileOptions& o) : plan_(plan), o_(o), work_((fs::path(o.out_dir) / "work").string()) {}

  std::string work() const { return work_; }
  std::string shape_file(const std::string& shape, const std::string& kind) const {
    return work_ + "/shapes/" + shape + "." + kind + ".h5";
  }
  std::string run_file(const Run& r, const std::string& name) const { return work_ + "/runs/" + r.id + "/" + name; }

  /// The artifact holding the point map `method` finds for a matching `stem` of run `r`, and its dataset.
  std::pair<std::string, std::string> map_of(const Run& r, const std::string& stem, Method method) const {
    switch (method) {
      case Method::kForest: return {run_file(r, stem + ".fmap.h5"), "map_forest"};
      case Method::kRegularized: return {run_file(r, stem + ".fmap.h5"), "map"};
      case Method::kZoomOut: return {run_file(r, stem + ".zoomout.h5"), "map"};
      case Method::kWks: return {run_file(r, stem + ".wks.fmap.h5"), "map"};
      case Method::kUnsupervised: return {unsupervised_file(r, stem, ""), "map"};
      case Method::kChosen: return {run_file(r, stem + ".chosen.h5"), "map"};
    }
    throw Error(ExitCode::kInternal, "no map artifact for method " + std::to_string(int(method)));
  }

  /// The unsupervised map of a matching (`part` "start": before ZoomOut). It does not depend on the forest, so
  /// the runs share one, unless a run's own config changes a section it reads.
  std::string unsupervised_file(const Run& r, const std::string& stem, const std::string& part) const {
    const std::string name = stem + ".unsupervised" + (part.empty() ? "" : "." + part) + ".h5";
    for (const char* section : {"spectrum", "wks", "unsupervised", "refine", "symmetry"})
      if (r.config.contains(section)) return run_file(r, name);
    return work_ + "/unsupervised/" + name;
  }

  /// The files of an export: the coloured PLY pair (test shape, then reference) and, with viewer pages, the
  /// page; the test shape's PLY first (what the rule's `$@` names).
  std::vector<std::string> export_files(const Export& e) const {
    const std::string stem = o_.out_dir + "/export/" + e.test + "." + method_name(e.method);
    std::vector<std::string> files = {stem + ".test.ply", stem + ".reference.ply"};
    if (o_.viewer_pages) files.push_back(stem + ".html");
    return files;
  }

  /// The config file of `section` as `run` sees it.
  std::string config_file(const std::string& section, const Run* run) const {
    if (run && run->config.contains(section)) return run_file(*run, "config/" + section + ".json");
    return work_ + "/config/" + section + ".json";
  }

  /// Adds a rule once (shared shapes appear in many runs); the stage writes its one output to `--out $@`.
  void rule(const std::string& target, std::vector<std::string> deps, const std::string& stage,
            const std::string& args, const Run* run = nullptr) {
    grouped_rule({target}, std::move(deps), stage, args + " --out $@", run);
  }

  /// Adds a rule once whose one command makes all of `targets` (a grouped target, GNU make >= 4.3); `args`
  /// name the outputs.
  void grouped_rule(const std::vector<std::string>& targets, std::vector<std::string> deps, const std::string& stage,
                    const std::string& args, const Run* run = nullptr) {
    const stage::StageInfo& info = stage::stage_info(stage);
    stage_rule(targets, std::move(deps), stage, info.executable(), info.sections, args, run);
  }

  /// Adds a rule once that runs one of a stage's commands (`rfcorr-fmap unsupervised ...`) with that
  /// command's sections.
  void command_rule(const std::string& target, std::vector<std::string> deps, const std::string& stage,
                    const std::string& command, const std::string& args, const Run* run = nullptr) {
    const stage::StageInfo& info = stage::stage_info(stage);
    const stage::CommandInfo* c = info.find_command(command);
    if (!c) throw Error(ExitCode::kInternal, "rfcorr-" + stage + " has no command '" + command + "'");
    stage_rule({target}, std::move(deps), stage, info.executable() + " " + command, c->sections, args + " --out $@", run);
  }

  /// Adds a rule with its recipe as written (make's $@, $^ and $(BIN) allowed): the plan's own steps.
  void raw_rule(const std::vector<std::string>& targets, std::vector<std::string> deps,
                std::vector<std::string> recipe, const std::string& stage = "", const Run* run = nullptr) {
    for (const auto& t : targets) quote(t);
    for (const auto& d : deps) quote(d);
    std::vector<std::string> shapes = shapes_of(deps);
    rules_.push_back({targets, std::move(deps), std::move(recipe), stage, std::move(shapes), run ? run->id : ""});
  }

  std::vector<Rule> take_rules() { return std::move(rules_); }

 private:
  void stage_rule(const std::vector<std::string>& targets, std::vector<std::string> deps, const std::string& stage,
                  const std::string& command_line, const std::vector<std::string>& sections, const std::string& args,
                  const Run* run) {
    if (!done_.insert(targets.front()).second) return;
    std::string configs;
    for (const auto& section : sections) {
      deps.push_back(config_file(section, run));
      configs += " --config " + config_file(section, run);
    }
    raw_rule(targets, std::move(deps), {"@mkdir -p $(@D)", "$(LAUNCH) $(BIN)/" + command_line + " --quiet" + configs + " " + args},
             stage, run);
  }

  /// The shapes a rule reads (their meshes or shape artifacts among its inputs): what its cost scales with.
  std::vector<std::string> shapes_of(const std::vector<std::string>& deps) const {
    const std::string prefix = work_ + "/shapes/";
    std::vector<std::string> names;
    for (const auto& d : deps) {
      std::string name;
      if (d.compare(0, prefix.size(), prefix) == 0 && d.size() > prefix.size() + 3) {
        name = d.substr(prefix.size(), d.size() - prefix.size() - 3);  // NAME.KIND of NAME.KIND.h5
        name = name.substr(0, name.rfind('.'));                        // names may hold dots (KIDS)
      } else {
        for (const auto& s : plan_.shapes)
          if (s.path == d) name = s.name;
      }
      if (!name.empty() && std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
    return names;
  }

  const Plan& plan_;
  const MakefileOptions& o_;
  std::string work_;
  std::set<std::string> done_;
  std::vector<Rule> rules_;
};

std::string join(const std::vector<std::string>& v, const std::string& sep = " ") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

}  // namespace

nlohmann::json run_section(const Plan& plan, const Run& r, const std::string& name) {
  nlohmann::json section = plan.config.value(name, nlohmann::json::object());
  if (r.config.contains(name)) section.update(r.config.at(name));
  return section;
}

namespace {

/// A run's section as its stages read it: the declared defaults, then the pipeline's and the run's values.
template <class Options>
Options run_options(const Plan& plan, const Run& r, const std::string& section) {
  Options options;
  config::bind(section, &options).apply_json(run_section(plan, r, section), "run '" + r.id + "'");
  return options;
}

}  // namespace

std::string training_of(const Plan& plan, const Run& r) {
  return nlohmann::json{r.train, r.reference, run_section(plan, r, "train"), run_section(plan, r, "labels")}.dump();
}

bool write_if_changed(const std::string& path, const std::string& text) {
  const fs::path folder = fs::path(path).parent_path();
  std::error_code ec;
  if (!folder.empty()) fs::create_directories(folder, ec);
  if (ec) throw IoError(folder.string() + ": cannot create the folder: " + ec.message());
  // io::OutputFile: inside rfcorr-plan's call every file is renamed into place at its end, or none is.
  return io::write_file_if_changed(path, text);
}

void write_config_files(const Plan& plan, const MakefileOptions& o) {
  const std::string work = (fs::path(o.out_dir) / "work").string();
  // Every section a stage reads gets its file, also one the defaults leave empty.
  std::set<std::string> sections;
  sections.insert(stage::known_sections().begin(), stage::known_sections().end());
  for (auto it = plan.config.begin(); it != plan.config.end(); ++it)
    if (it.key()[0] != '_') sections.insert(it.key());
  for (const auto& section : sections)
    write_if_changed(work + "/config/" + section + ".json",
                     nlohmann::json{{section, plan.config.value(section, nlohmann::json::object())}}.dump(2) + "\n");
  for (const auto& r : plan.runs)
    for (auto it = r.config.begin(); it != r.config.end(); ++it)
      write_if_changed(work + "/runs/" + r.id + "/config/" + it.key() + ".json",
                       nlohmann::json{{it.key(), run_section(plan, r, it.key())}}.dump(2) + "\n");
  for (const auto& [path, text] : plan_rules(plan, o).files) write_if_changed(path, text);
}

namespace {

/// The rules of one plan, made in the order the Makefile lists them: the shapes' artifacts, then per run its
/// forest, its tests' maps and evaluations and its pairs', then the exports and the summary. Rules shared by
/// several runs (a shape's spectrum, a class's symmetry map) are made once, where they are first needed.
class PlanRuleMaker {
 public:
  PlanRuleMaker(const Plan& plan, const MakefileOptions& o) : plan_(plan), o_(o), w_(plan, o), corr_(plan.correspondence) {}

  PlanRules make() {
    PlanRules result;
    result.all.push_back(o_.out_dir + "/summary.md");
    for (const auto& e : plan_.exports)
      for (const auto& file : w_.export_files(e)) result.all.push_back(quote(file));
    shape_rules();
    for (const auto& r : plan_.runs) {
      const std::string forest = forest_of(r);
      for (const auto& m : r.tests) {
        const MethodMaps maps = to_reference(r, forest, m);
        for (const auto& [name, method] : method_names())
          if (plan_.has(method)) eval(name, maps.at(method).first, maps.at(method).second);
        flush_evals(r, m, m, r.reference);
      }
      if (r.pair_matching == PairMatching::kViaReference)
        for (const auto& [a, b] : r.pairs) pair_via_reference(r, forest, a, b);
      if (r.pair_matching == PairMatching::kDirect)
        for (const auto& [a, b] : r.pairs) pair_direct(r, forest, a, b);
    }
    export_rules();
    summary_rules();
    result.rules = w_.take_rules();
    result.files = std::move(files_);
    return result;
  }

 private:
  /// The artifact and dataset of each method's map of one matching.
  using MethodMaps = std::map<Method, std::pair<std::string, std::string>>;

  /// Per shape: spectrum, WKS table, and farthest point samples for the shapes that are matched.
  void shape_rules() {
    std::set<std::string> used, tested;
    for (const auto& r : plan_.runs) {
      used.insert(r.train.begin(), r.train.end());
      used.insert(r.tests.begin(), r.tests.end());
      tested.insert(r.tests.begin(), r.tests.end());
      for (const auto& [a, b] : r.pairs) {
        used.insert({a, b});
        tested.insert(a);
        if (r.pair_matching == PairMatching::kViaReference) tested.insert(b);
      }
    }
    for (const auto& name : used) {
      const Shape& s = plan_.shape(name);
      w_.rule(w_.shape_file(name, "spectrum"), {s.path}, "spectrum", "--mesh " + quote(s.path));
      w_.rule(w_.shape_file(name, "wks"), {w_.shape_file(name, "spectrum")}, "wks", "--spectrum " + w_.shape_file(name, "spectrum"));
      if (tested.count(name))
        w_.rule(w_.shape_file(name, "fps"), {w_.shape_file(name, "spectrum")}, "fps", "--mesh " + w_.shape_file(name, "spectrum"));
    }
  }

  /// The symmetry map of a target (for symmetry-aware errors and the side decision): one per class on its
  /// first shape (or one for all) for shapes in vertex correspondence, else the target's own; "" without.
  std::string symmetry_of(const std::string& shape) {
    if (!plan_.symmetry) return "";
    if (!corr_.identity()) {
      // Shapes with their own meshes: the symmetry map of the target itself, shipped or computed on it.
      const Shape& s = plan_.shape(shape);
      if (!s.symmetry.empty()) return s.symmetry;
      // On the spectrum artifact's mesh: a point cloud has no faces of its own but its spectrum holds the
      // points' local triangles, and the method is scale-covariant, so the unit-area copy gives the same map.
      const std::string file = w_.work() + "/symmetry/" + shape + ".sym.h5", spectrum = w_.shape_file(shape, "spectrum");
      w_.rule(file, {spectrum}, "symmetry", "--mesh " + spectrum);
      return file;
    }
    std::string source = plan_.symmetry_shape;
    if (source.empty())
      for (const auto& s : plan_.shapes)
        if (s.klass == plan_.shape(shape).klass) {
          source = s.name;
          break;
        }
    std::string file = w_.work() + "/symmetry/" + source + ".sym.h5";
    const Shape& s = plan_.shape(source);
    w_.rule(file, {s.path}, "symmetry", "--mesh " + quote(s.path));
    return file;
  }

  // The maps of one matching (one per method) are evaluated by one rfcorr-eval: the same sampled vertices,
  // and each geodesic solve from the truth side serves every method (about the cost of the worst map instead
  // of the sum). A changed map therefore re-evaluates its matching's other maps too.
  struct PendingEval {
    std::string group, map_file, dataset;
  };

  /// Queues a map for the matching's evaluation.
  void eval(const std::string& group, const std::string& map_file, const std::string& dataset) {
    pending_.push_back({group, map_file, dataset});
  }

  /// The one rfcorr-eval of the queued maps of a matching source -> target.
  void flush_evals(const Run& r, const std::string& stem, const std::string& source_shape,
                   const std::string& target_shape) {
    if (pending_.empty()) return;
    std::vector<std::string> outs, deps, maps, datasets, labels;
    for (const auto& e : pending_) {
      outs.push_back(w_.run_file(r, stem + "." + e.group + ".eval.h5"));
      if (std::find(deps.begin(), deps.end(), e.map_file) == deps.end()) deps.push_back(e.map_file);
      maps.push_back(e.map_file);
      datasets.push_back(e.dataset);
      labels.push_back(r.group.empty() ? e.group : r.group + "/" + e.group);
      evals_.emplace_back(labels.back(), outs.back());
    }
    deps.push_back(w_.shape_file(target_shape, "spectrum"));
    std::string args = "--map " + join(maps) + " --map-dataset " + join(datasets) + " --label " + join(labels) +
                       " --target " + w_.shape_file(target_shape, "spectrum");
    const Shape& src = plan_.shape(source_shape);
    const Shape& tgt = plan_.shape(target_shape);
    if (corr_.kind == CorrespondenceKind::kCommonPoints) {
      deps.push_back(quote(src.points));
      deps.push_back(quote(tgt.points));
      args += " --points " + src.points + " " + tgt.points;
    } else if (corr_.kind == CorrespondenceKind::kPairs) {
      const std::string pairs = quote((fs::path(plan_.dataset_dir) / corr_.pair_file(source_shape, target_shape)).string());
      deps.push_back(pairs);
      args += " --truth-pairs " + pairs;
    }
    if (plan_.symmetry && !tgt.sym_points.empty()) {
      deps.push_back(quote(tgt.sym_points));
      args += " --sym-points " + tgt.sym_points;
    } else {
      std::string sym = symmetry_of(target_shape);
      if (!sym.empty()) {
        deps.push_back(sym);
        args += " --sym " + sym;
      }
    }
    w_.grouped_rule(outs, deps, "eval", args + " --out " + join(outs), &r);
    pending_.clear();
  }

  /// The forest of a run, with its rules when it is the first run of its training: runs with the same training
  /// share one forest (an experiment that maps several sets of tests with one forest, each set its own curve,
  /// trains it once).
  std::string forest_of(const Run& r) {
    const auto [known, fresh] = forests_.emplace(training_of(plan_, r), w_.run_file(r, "forest.h5"));
    const std::string forest = known->second;
    if (!fresh) return forest;
    std::vector<std::string> train_wks;
    // The training set: the WKS tables and, for shapes with their own meshes, the labellings derived from
    // their correspondence files; with train.augment, stretched copies of each shape with its labels.
    const auto train = run_options<api::TrainSection>(plan_, r, "train");
    const auto copies = [&](const std::string& t) { return stretched_copies(t, train); };
    std::vector<std::string> train_deps;
    std::string train_args;
    if (corr_.identity()) {
      for (const auto& t : r.train) {
        train_wks.push_back(w_.shape_file(t, "wks"));
        for (const auto& c : copies(t)) train_wks.push_back(c);
      }
      train_deps = train_wks;
      train_args = "--wks " + join(train_wks);
    } else {
      // Labels are the reference's vertices: the reference first (it sets the label count) with the identity
      // labelling, every other training shape with the labels its correspondence files give.
      std::vector<std::string> order = {r.reference}, labels = {"identity"}, deps;
      for (const auto& t : r.train)
        if (t != r.reference) order.push_back(t);
      const Shape& ref = plan_.shape(r.reference);
      for (const auto& t : order) {
        train_wks.push_back(w_.shape_file(t, "wks"));
        const std::vector<std::string> stretched = copies(t);
        if (t == r.reference) {
          for (const auto& c : stretched) train_wks.push_back(c), labels.push_back("identity");
          continue;
        }
        const Shape& s = plan_.shape(t);
        const std::string file = w_.run_file(r, "labels/" + t + ".labels.txt");
        std::string args = "--mesh " + quote(s.path) + " --reference " + quote(ref.path);
        std::vector<std::string> ldeps = {s.path, ref.path};
        if (corr_.kind == CorrespondenceKind::kCommonPoints) {
          args += " --points " + quote(s.points) + " --reference-points " + quote(ref.points);
          ldeps.insert(ldeps.end(), {s.points, ref.points});
        } else {
          const std::string pairs = quote((fs::path(plan_.dataset_dir) / corr_.pair_file(t, r.reference)).string());
          args += " --pairs " + pairs;
          ldeps.push_back(pairs);
        }
        w_.rule(file, ldeps, "labels", args, &r);
        labels.push_back(file);
        deps.push_back(file);
        for (const auto& c : stretched) train_wks.push_back(c), labels.push_back(file);
      }
      deps.insert(deps.begin(), train_wks.begin(), train_wks.end());
      train_deps = deps;
      train_args = "--wks " + join(train_wks) + " --labels " + join(labels);
    }
    // train.pieces > 1: the trees train in that many calls (on several machines), joined by --merge.
    const int trees = train.forest.num_trees, pieces = std::min(train.pieces, trees);
    if (pieces <= 1) {
      w_.rule(forest, train_deps, "train", train_args, &r);
    } else {
      std::vector<std::string> piece_files;
      for (int p = 0, first = 0; p < pieces; ++p) {
        const int count = trees / pieces + (p < trees % pieces ? 1 : 0);
        piece_files.push_back(w_.run_file(r, "forest.piece" + std::to_string(p) + ".h5"));
        w_.rule(piece_files.back(), train_deps, "train",
                train_args + " --trees " + std::to_string(first) + ":" + std::to_string(count), &r);
        first += count;
      }
      w_.rule(forest, piece_files, "train", "--merge " + join(piece_files), &r);
    }
    return forest;
  }

  /// The WKS tables of the stretched copies of a training shape (train.augment of them), with their rules. A
  /// copy's files are named by its factors, so runs that draw the same copy share it.
  std::vector<std::string> stretched_copies(const std::string& t, const api::TrainSection& train) {
    std::vector<std::string> out;
    const Shape& s = plan_.shape(t);
    for (int c = 1; c <= train.augment; ++c) {
      const std::string factors = mesh::format_stretch(train.copy_factors(t, c));
      std::string tag = factors;
      std::replace(tag.begin(), tag.end(), ',', 'x');
      const std::string stem = w_.work() + "/augment/" + t + ".stretch" + tag;
      w_.rule(stem + ".spectrum.h5", {s.path}, "spectrum", "--mesh " + quote(s.path) + " --stretch " + factors);
      w_.rule(stem + ".wks.h5", {stem + ".spectrum.h5"}, "wks", "--spectrum " + stem + ".spectrum.h5");
      out.push_back(stem + ".wks.h5");
    }
    return out;
  }

  /// The rules of the maps of a shape m to the run's reference, by method: (artifact, dataset).
  MethodMaps to_reference(const Run& r, const std::string& forest, const std::string& m) {
    const std::string R = w_.shape_file(r.reference, "spectrum");
    MethodMaps maps;
    const std::string M = w_.shape_file(m, "spectrum"), pred = w_.run_file(r, m + ".pred.h5");
    w_.rule(pred, {forest, w_.shape_file(m, "wks")}, "predict", "--forest " + forest + " --wks " + w_.shape_file(m, "wks"), &r);
    const std::string matches = w_.run_file(r, m + ".matches.h5"), fmap = w_.run_file(r, m + ".fmap.h5");
    const std::string common = "--test " + M + " --reference " + R + " --prediction " + pred;
    w_.rule(matches, {M, R, pred, w_.shape_file(m, "fps")}, "gtmatch", common + " --samples " + w_.shape_file(m, "fps"), &r);
    // The reference's symmetry map lets fmap and refine keep the side the orientation says.
    const std::string sym = symmetry_of(r.reference), with_sym = sym.empty() ? "" : " --sym " + sym;
    std::vector<std::string> fmap_deps = {M, R, pred, matches}, refine_deps = {M, R, fmap};
    if (!sym.empty()) fmap_deps.push_back(sym), refine_deps.push_back(sym);
    w_.rule(fmap, fmap_deps, "fmap", common + " --matches " + matches + with_sym, &r);
    maps[Method::kForest] = w_.map_of(r, m, Method::kForest);
    maps[Method::kRegularized] = w_.map_of(r, m, Method::kRegularized);
    if (plan_.has(Method::kZoomOut)) {
      const std::string refined = w_.map_of(r, m, Method::kZoomOut).first;
      w_.rule(refined, refine_deps, "refine", "--test " + M + " --reference " + R + " --map " + fmap + with_sym, &r);
      maps[Method::kZoomOut] = {refined, "map"};
    }
    if (plan_.has(Method::kWks)) {
      const std::string aff = w_.run_file(r, m + ".affinity.h5");
      w_.rule(aff, {w_.shape_file(m, "wks"), w_.shape_file(r.reference, "wks")}, "affinity",
              "--test " + w_.shape_file(m, "wks") + " --reference " + w_.shape_file(r.reference, "wks"), &r);
      const std::string wm = w_.run_file(r, m + ".wks.matches.h5"), wf = w_.map_of(r, m, Method::kWks).first;
      const std::string wc = "--test " + M + " --reference " + R + " --prediction " + aff;
      w_.rule(wm, {M, R, aff, w_.shape_file(m, "fps")}, "gtmatch", wc + " --samples " + w_.shape_file(m, "fps"), &r);
      w_.rule(wf, {M, R, aff, wm}, "fmap", wc + " --matches " + wm, &r);
      maps[Method::kWks] = {wf, "map"};
    }
    unsupervised_rules(r, m, m, r.reference, maps);
    return maps;
  }

  /// The unsupervised map of a matching A -> B (B the reference, or the pair's second shape) and the chosen
  /// one, when the plan has them: rfcorr-fmap unsupervised, rfcorr-refine on its map (with B's symmetry map),
  /// and rfcorr-refine choose between it and maps[kZoomOut].
  void unsupervised_rules(const Run& r, const std::string& stem, const std::string& a, const std::string& b,
                          MethodMaps& maps) {
    if (!plan_.has(Method::kUnsupervised) && !plan_.has(Method::kChosen)) return;
    const std::string A = w_.shape_file(a, "spectrum"), B = w_.shape_file(b, "spectrum");
    const std::string start = w_.unsupervised_file(r, stem, "start"), refined = w_.unsupervised_file(r, stem, "");
    w_.command_rule(start, {A, B, w_.shape_file(a, "wks"), w_.shape_file(b, "wks")}, "fmap", "unsupervised",
                    "--test " + A + " --reference " + B + " --test-wks " + w_.shape_file(a, "wks") +
                        " --reference-wks " + w_.shape_file(b, "wks"),
                    &r);
    const std::string sym = symmetry_of(b), with_sym = sym.empty() ? "" : " --sym " + sym;
    std::vector<std::string> deps = {A, B, start};
    if (!sym.empty()) deps.push_back(sym);
    const auto method = run_options<fmap::UnsupervisedOptions>(plan_, r, "unsupervised");
    const int k_start = std::min(method.zoomout_k_start, run_options<fmap::ZoomOutOptions>(plan_, r, "refine").k_end);
    const std::string zoomout_keys = " --set refine.k_start=" + std::to_string(k_start) +
                                     " --set refine.keep_input_within=" +
                                     nlohmann::json(method.zoomout_keep_input_within).dump();
    w_.rule(refined, deps, "refine", "--test " + A + " --reference " + B + " --map " + start + with_sym + zoomout_keys, &r);
    maps[Method::kUnsupervised] = {refined, "map"};
    if (plan_.has(Method::kChosen)) {
      const std::string learned = maps.at(Method::kZoomOut).first, chosen = w_.run_file(r, stem + ".chosen.h5");
      w_.command_rule(chosen, {learned, refined, B}, "refine", "choose",
                      "--map " + learned + " " + refined + " --label zoomout unsupervised --reference " + B, &r);
      maps[Method::kChosen] = {chosen, "map"};
    }
  }

  /// Queues the evaluations of the unsupervised and chosen maps of `maps`, as the plan has them.
  void eval_unsupervised(const MethodMaps& maps) {
    for (Method method : {Method::kUnsupervised, Method::kChosen})
      if (plan_.has(method)) eval(method_name(method), maps.at(method).first, maps.at(method).second);
  }

  /// A pair through the reference: both shapes mapped to R, each method's maps composed (A -> R -> B);
  /// ZoomOut refines the composed regularised map between A and B.
  void pair_via_reference(const Run& r, const std::string& forest, const std::string& a, const std::string& b) {
    const std::string R = w_.shape_file(r.reference, "spectrum");
    const MethodMaps ma = to_reference(r, forest, a), mb = to_reference(r, forest, b);
    const std::string A = w_.shape_file(a, "spectrum"), B = w_.shape_file(b, "spectrum"), stem = a + "~" + b;
    for (const auto& [name, method] : method_names()) {
      if (method == Method::kZoomOut || method == Method::kUnsupervised || method == Method::kChosen || !plan_.has(method))
        continue;
      const std::string out = w_.run_file(r, stem + "." + name + ".via.h5");
      const auto& [fa, da] = ma.at(method);
      const auto& [fb, db] = mb.at(method);
      w_.rule(out, {fa, fb, R}, "compose",
              "--map " + fa + " --map-dataset " + da + " --inverse " + fb + " --inverse-dataset " + db + " --reference " + R, &r);
      eval(name, out, "map");
    }
    // The unsupervised map needs no reference: between A and B directly.
    MethodMaps pair_maps;
    if (plan_.has(Method::kZoomOut)) pair_maps[Method::kZoomOut] = {w_.run_file(r, stem + ".zoomout.via.h5"), "map"};
    unsupervised_rules(r, stem, a, b, pair_maps);
    eval_unsupervised(pair_maps);
    if (plan_.has(Method::kZoomOut)) {
      const std::string composed = w_.run_file(r, stem + ".regularized.via.h5"), refined = w_.run_file(r, stem + ".zoomout.via.h5");
      if (!plan_.has(Method::kRegularized)) {
        const auto& [fa, da] = ma.at(Method::kRegularized);
        const auto& [fb, db] = mb.at(Method::kRegularized);
        w_.rule(composed, {fa, fb, R}, "compose",
                "--map " + fa + " --map-dataset " + da + " --inverse " + fb + " --inverse-dataset " + db + " --reference " + R, &r);
      }
      w_.rule(refined, {A, B, composed}, "refine", "--test " + A + " --reference " + B + " --map " + composed, &r);
      // Keep the methods' order in the evaluation (and so in the curves).
      std::vector<PendingEval> ordered;
      for (const auto& [name, method] : method_names())
        if (!plan_.has(method)) continue;
        else if (method == Method::kZoomOut) ordered.push_back({name, refined, "map"});
        else
          for (const auto& e : pending_)
            if (e.group == name) ordered.push_back(e);
      pending_ = ordered;
    }
    flush_evals(r, stem, a, b);
  }

  /// A pair matched without a reference: both shapes are predicted, N plays the reference's part.
  void pair_direct(const Run& r, const std::string& forest, const std::string& a, const std::string& b) {
    const std::string pa = w_.run_file(r, a + ".pred.h5"), pb = w_.run_file(r, b + ".pred.h5");
    w_.rule(pa, {forest, w_.shape_file(a, "wks")}, "predict", "--forest " + forest + " --wks " + w_.shape_file(a, "wks"), &r);
    w_.rule(pb, {forest, w_.shape_file(b, "wks")}, "predict", "--forest " + forest + " --wks " + w_.shape_file(b, "wks"), &r);
    const std::string A = w_.shape_file(a, "spectrum"), B = w_.shape_file(b, "spectrum"), stem = a + "~" + b;
    const std::string common = "--test " + A + " --reference " + B + " --prediction " + pa + " --reference-prediction " + pb;
    const std::string matches = w_.run_file(r, stem + ".matches.h5"), fmap = w_.run_file(r, stem + ".fmap.h5");
    w_.rule(matches, {A, B, pa, pb, w_.shape_file(a, "fps")}, "gtmatch", common + " --samples " + w_.shape_file(a, "fps"), &r);
    const std::string sym = symmetry_of(b), with_sym = sym.empty() ? "" : " --sym " + sym;
    std::vector<std::string> fmap_deps = {A, B, pa, pb, matches}, refine_deps = {A, B, fmap};
    if (!sym.empty()) fmap_deps.push_back(sym), refine_deps.push_back(sym);
    w_.rule(fmap, fmap_deps, "fmap", common + " --matches " + matches + with_sym, &r);
    if (plan_.has(Method::kForest)) eval(method_name(Method::kForest), fmap, "map_forest");
    if (plan_.has(Method::kRegularized)) eval(method_name(Method::kRegularized), fmap, "map");
    if (plan_.has(Method::kZoomOut)) {
      const std::string refined = w_.run_file(r, stem + ".zoomout.h5");
      w_.rule(refined, refine_deps, "refine", "--test " + A + " --reference " + B + " --map " + fmap + with_sym, &r);
      eval(method_name(Method::kZoomOut), refined, "map");
    }
    if (plan_.has(Method::kWks)) {
      // The WKS baseline between the two shapes: B plays the reference's part.
      const std::string aff = w_.run_file(r, stem + ".affinity.h5");
      w_.rule(aff, {w_.shape_file(a, "wks"), w_.shape_file(b, "wks")}, "affinity",
              "--test " + w_.shape_file(a, "wks") + " --reference " + w_.shape_file(b, "wks"), &r);
      const std::string wm = w_.run_file(r, stem + ".wks.matches.h5"), wf = w_.run_file(r, stem + ".wks.fmap.h5");
      const std::string wc = "--test " + A + " --reference " + B + " --prediction " + aff;
      w_.rule(wm, {A, B, aff, w_.shape_file(a, "fps")}, "gtmatch", wc + " --samples " + w_.shape_file(a, "fps"), &r);
      w_.rule(wf, {A, B, aff, wm}, "fmap", wc + " --matches " + wm, &r);
      eval(method_name(Method::kWks), wf, "map");
    }
    MethodMaps pair_maps;
    if (plan_.has(Method::kZoomOut)) pair_maps[Method::kZoomOut] = {w_.run_file(r, stem + ".zoomout.h5"), "map"};
    unsupervised_rules(r, stem, a, b, pair_maps);
    eval_unsupervised(pair_maps);
    flush_evals(r, stem, a, b);
  }

  /// Coloured PLY pairs (paper Fig. 1) and their viewer pages. One rule makes the files (a grouped target, GNU
  /// make >= 4.3); rfcorr-colorize renames the test shape's file last, so the export is complete when it exists.
  void export_rules() {
    for (const auto& e : plan_.exports) {
      const Run& r = *std::find_if(plan_.runs.begin(), plan_.runs.end(), [&](const Run& x) { return x.id == e.run; });
      const auto [map, dataset] = w_.map_of(r, e.test, e.method);
      const std::string M = w_.shape_file(e.test, "spectrum"), R = w_.shape_file(r.reference, "spectrum");
      const std::vector<std::string> files = w_.export_files(e);
      std::string command = "$(LAUNCH) $(BIN)/rfcorr-colorize --quiet --test " + M + " --reference " + R + " --map " + map +
                            " --map-dataset " + dataset + " --out-test " + files[0] + " --out-reference " + files[1];
      // In the shell's single quotes: the pipeline's name is a plain name (make_plan) and shape names hold no
      // quote (quote() refuses them in the paths they are part of).
      if (o_.viewer_pages)
        command += " --html " + files[2] + " --title '" + plan_.name + ": " + e.test + " -> " + r.reference + " (" +
                   method_name(e.method) + ")'";
      w_.raw_rule(files, {map, M, R}, {"@mkdir -p $(@D)", command}, "colorize");
    }
  }

  /// The curves of every method (pooled over the matchings), their table, plot and the summary.
  void summary_rules() {
    const std::string out = o_.out_dir;
    std::vector<std::string> files;
    for (const auto& e : evals_) files.push_back(e.second);
    const std::string eval_config = w_.config_file("eval", nullptr), list = w_.work() + "/evaluations.txt";
    std::string text;
    for (const auto& f : files) text += f + "\n";
    files_[list] = text;
    files.push_back(list);
    files.push_back(eval_config);
    w_.raw_rule({out + "/table.csv"}, files,
                {"$(BIN)/rfcorr-eval combine --quiet --config " + eval_config + " --list " + list + " --out " + out +
                 "/curves.h5 --csv " + out + "/curves.csv --table $@.tmp --plot " + out + "/curves.png --title " +
                 plan_.name + " && mv $@.tmp $@"});
    w_.raw_rule({out + "/summary.md"}, {out + "/table.csv", o_.pipeline, eval_config},
                {"$(BIN)/rfcorr-plan summary --quiet --pipeline " + o_.pipeline + " --curves " + out +
                 "/table.csv --eval-config " + eval_config + (o_.viewer_pages && !plan_.exports.empty() ? " --viewer-pages" : "") +
                 " --out $@"});
  }

  const Plan& plan_;
  const MakefileOptions& o_;
  Writer w_;
  const Correspondence& corr_;
  std::vector<PendingEval> pending_;
  std::vector<std::pair<std::string, std::string>> evals_;  // (curve, eval file)
  std::map<std::string, std::string> forests_;             // training_of(run) -> its forest file
  std::map<std::string, std::string> files_;               // PlanRules::files
};

}  // namespace

PlanRules plan_rules(const Plan& plan, const MakefileOptions& o) { return PlanRuleMaker(plan, o).make(); }

std::string makefile(const Plan& plan, const MakefileOptions& o) {
  const PlanRules rules = plan_rules(plan, o);
  std::ostringstream text;
  text << "# Generated by rfcorr-plan from " << o.pipeline << "; edit the pipeline, not this file.\n"
       << "BIN := " << quote(o.bin_dir) << "\n"
       << "# A launcher for every stage call, e.g. make LAUNCH=srun inside a Slurm allocation.\nLAUNCH ?=\n"
       << ".DELETE_ON_ERROR:\n.SUFFIXES:\n.PHONY: all\n"
       << "all: " << join(rules.all) << "\n";
  for (const Rule& r : rules.rules) {
    text << "\n" << join(r.targets) << (r.targets.size() > 1 ? " &:" : ":");
    for (const auto& d : r.deps) text << " " << d;
    text << "\n";
    for (const auto& line : r.recipe) text << "\t" << line << "\n";
  }
  return text.str();
}

}  // namespace rfcorr::pipeline
