#include "pipeline/makefile.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "io/output.hpp"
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
    }
    throw Error(ExitCode::kInternal, "no map artifact for method " + std::to_string(int(method)));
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
    if (!done_.insert(targets.front()).second) return;
    std::string configs;
    const stage::StageInfo& info = stage::stage_info(stage);
    for (const auto& section : info.sections) {
      deps.push_back(config_file(section, run));
      configs += " --config " + config_file(section, run);
    }
    raw_rule(targets, std::move(deps),
             {"@mkdir -p $(@D)", "$(LAUNCH) $(BIN)/" + info.executable() + " --quiet" + configs + " " + args}, stage, run);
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
}

PlanRules plan_rules(const Plan& plan, const MakefileOptions& o) {
  Writer w(plan, o);
  const std::string out = o.out_dir;
  auto has = [&](Method m) { return plan.has(m); };
  PlanRules result;
  result.all.push_back(out + "/summary.md");
  for (const auto& e : plan.exports)
    for (const auto& file : w.export_files(e)) result.all.push_back(quote(file));

  // Per shape: spectrum, WKS table, farthest point samples.
  std::set<std::string> used, tested;
  for (const auto& r : plan.runs) {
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
    const Shape& s = plan.shape(name);
    w.rule(w.shape_file(name, "spectrum"), {s.path}, "spectrum", "--mesh " + quote(s.path));
    w.rule(w.shape_file(name, "wks"), {w.shape_file(name, "spectrum")}, "wks", "--spectrum " + w.shape_file(name, "spectrum"));
    if (tested.count(name))
      w.rule(w.shape_file(name, "fps"), {w.shape_file(name, "spectrum")}, "fps", "--mesh " + w.shape_file(name, "spectrum"));
  }
  // Symmetry maps: one per class on its first shape (or one for all), for symmetry-aware errors.
  const Correspondence& corr = plan.correspondence;
  auto symmetry_of = [&](const std::string& shape) -> std::string {
    if (!plan.symmetry) return "";
    if (!corr.identity()) {
      // Shapes with their own meshes: the symmetry map of the target itself, shipped or computed on it.
      const Shape& s = plan.shape(shape);
      if (!s.symmetry.empty()) return s.symmetry;
      // On the spectrum artifact's mesh: a point cloud has no faces of its own but its spectrum holds the
      // points' local triangles, and the method is scale-covariant, so the unit-area copy gives the same map.
      const std::string file = w.work() + "/symmetry/" + shape + ".sym.h5", spectrum = w.shape_file(shape, "spectrum");
      w.rule(file, {spectrum}, "symmetry", "--mesh " + spectrum);
      return file;
    }
    std::string source = plan.symmetry_shape;
    if (source.empty())
      for (const auto& s : plan.shapes)
        if (s.klass == plan.shape(shape).klass) {
          source = s.name;
          break;
        }
    std::string file = w.work() + "/symmetry/" + source + ".sym.h5";
    const Shape& s = plan.shape(source);
    w.rule(file, {s.path}, "symmetry", "--mesh " + quote(s.path));
    return file;
  };

  // The maps of one matching (one per method) are evaluated by one rfcorr-eval: the same sampled vertices,
  // and each geodesic solve from the truth side serves every method (about the cost of the worst map instead
  // of the sum). A changed map therefore re-evaluates its matching's other maps too.
  std::vector<std::pair<std::string, std::string>> evals;  // (curve, eval file)
  struct PendingEval {
    std::string group, map_file, dataset;
  };
  std::vector<PendingEval> pending;
  auto eval = [&](const std::string& group, const std::string& map_file, const std::string& dataset) {
    pending.push_back({group, map_file, dataset});
  };
  auto flush_evals = [&](const Run& r, const std::string& stem, const std::string& source_shape,
                         const std::string& target_shape) {
    if (pending.empty()) return;
    std::vector<std::string> outs, deps, maps, datasets, labels;
    for (const auto& e : pending) {
      outs.push_back(w.run_file(r, stem + "." + e.group + ".eval.h5"));
      if (std::find(deps.begin(), deps.end(), e.map_file) == deps.end()) deps.push_back(e.map_file);
      maps.push_back(e.map_file);
      datasets.push_back(e.dataset);
      labels.push_back(r.group.empty() ? e.group : r.group + "/" + e.group);
      evals.emplace_back(labels.back(), outs.back());
    }
    deps.push_back(w.shape_file(target_shape, "spectrum"));
    std::string args = "--map " + join(maps) + " --map-dataset " + join(datasets) + " --label " + join(labels) +
                       " --target " + w.shape_file(target_shape, "spectrum");
    const Shape& src = plan.shape(source_shape);
    const Shape& tgt = plan.shape(target_shape);
    if (corr.kind == CorrespondenceKind::kCommonPoints) {
      deps.push_back(quote(src.points));
      deps.push_back(quote(tgt.points));
      args += " --points " + src.points + " " + tgt.points;
    } else if (corr.kind == CorrespondenceKind::kPairs) {
      const std::string pairs = quote((fs::path(plan.dataset_dir) / corr.pair_file(source_shape, target_shape)).string());
      deps.push_back(pairs);
      args += " --truth-pairs " + pairs;
    }
    if (plan.symmetry && !tgt.sym_points.empty()) {
      deps.push_back(quote(tgt.sym_points));
      args += " --sym-points " + tgt.sym_points;
    } else {
      std::string sym = symmetry_of(target_shape);
      if (!sym.empty()) {
        deps.push_back(sym);
        args += " --sym " + sym;
      }
    }
    w.grouped_rule(outs, deps, "eval", args + " --out " + join(outs), &r);
    pending.clear();
  };

  // Runs with the same training share one forest, the first such run's (an experiment that maps several sets of
  // tests with one forest, each set its own curve, trains it once).
  std::map<std::string, std::string> forests;  // training_of(run) -> its forest file
  for (const auto& r : plan.runs) {
    const auto [known, fresh] = forests.emplace(training_of(plan, r), w.run_file(r, "forest.h5"));
    const std::string forest = known->second;
    if (fresh) {
      std::vector<std::string> train_wks;
      // The training set: the WKS tables and, for shapes with their own meshes, the labellings derived from
      // their correspondence files.
      std::vector<std::string> train_deps;
      std::string train_args;
      if (corr.identity()) {
        for (const auto& t : r.train) train_wks.push_back(w.shape_file(t, "wks"));
        train_deps = train_wks;
        train_args = "--wks " + join(train_wks);
      } else {
        // Labels are the reference's vertices: the reference first (it sets the label count) with the identity
        // labelling, every other training shape with the labels its correspondence files give.
        std::vector<std::string> order = {r.reference}, labels = {"identity"}, deps;
        for (const auto& t : r.train)
          if (t != r.reference) order.push_back(t);
        const Shape& ref = plan.shape(r.reference);
        for (const auto& t : order) {
          train_wks.push_back(w.shape_file(t, "wks"));
          if (t == r.reference) continue;
          const Shape& s = plan.shape(t);
          const std::string file = w.run_file(r, "labels/" + t + ".labels.txt");
          std::string args = "--mesh " + quote(s.path) + " --reference " + quote(ref.path);
          std::vector<std::string> ldeps = {s.path, ref.path};
          if (corr.kind == CorrespondenceKind::kCommonPoints) {
            args += " --points " + quote(s.points) + " --reference-points " + quote(ref.points);
            ldeps.insert(ldeps.end(), {s.points, ref.points});
          } else {
            const std::string pairs = quote((fs::path(plan.dataset_dir) / corr.pair_file(t, r.reference)).string());
            args += " --pairs " + pairs;
            ldeps.push_back(pairs);
          }
          w.rule(file, ldeps, "labels", args, &r);
          labels.push_back(file);
          deps.push_back(file);
        }
        deps.insert(deps.begin(), train_wks.begin(), train_wks.end());
        train_deps = deps;
        train_args = "--wks " + join(train_wks) + " --labels " + join(labels);
      }
      // train.pieces > 1: the trees train in that many calls (on several machines), joined by --merge.
      const nlohmann::json train = run_section(plan, r, "train");
      const int trees = train.value("num_trees", 15), pieces = std::min(train.value("pieces", 1), trees);
      if (pieces <= 1) {
        w.rule(forest, train_deps, "train", train_args, &r);
      } else {
        std::vector<std::string> piece_files;
        for (int p = 0, first = 0; p < pieces; ++p) {
          const int count = trees / pieces + (p < trees % pieces ? 1 : 0);
          piece_files.push_back(w.run_file(r, "forest.piece" + std::to_string(p) + ".h5"));
          w.rule(piece_files.back(), train_deps, "train",
                 train_args + " --trees " + std::to_string(first) + ":" + std::to_string(count), &r);
          first += count;
        }
        w.rule(forest, piece_files, "train", "--merge " + join(piece_files), &r);
      }
    }
    const std::string R = w.shape_file(r.reference, "spectrum");
    // The rules of the maps of a shape m to the reference, by method: (artifact, dataset).
    auto to_reference = [&](const std::string& m) {
      std::map<Method, std::pair<std::string, std::string>> maps;
      const std::string M = w.shape_file(m, "spectrum"), pred = w.run_file(r, m + ".pred.h5");
      w.rule(pred, {forest, w.shape_file(m, "wks")}, "predict", "--forest " + forest + " --wks " + w.shape_file(m, "wks"), &r);
      const std::string matches = w.run_file(r, m + ".matches.h5"), fmap = w.run_file(r, m + ".fmap.h5");
      const std::string common = "--test " + M + " --reference " + R + " --prediction " + pred;
      w.rule(matches, {M, R, pred, w.shape_file(m, "fps")}, "gtmatch", common + " --samples " + w.shape_file(m, "fps"), &r);
      // The reference's symmetry map lets fmap and refine keep the side the orientation says.
      const std::string sym = symmetry_of(r.reference), with_sym = sym.empty() ? "" : " --sym " + sym;
      std::vector<std::string> fmap_deps = {M, R, pred, matches}, refine_deps = {M, R, fmap};
      if (!sym.empty()) fmap_deps.push_back(sym), refine_deps.push_back(sym);
      w.rule(fmap, fmap_deps, "fmap", common + " --matches " + matches + with_sym, &r);
      maps[Method::kForest] = w.map_of(r, m, Method::kForest);
      maps[Method::kRegularized] = w.map_of(r, m, Method::kRegularized);
      if (has(Method::kZoomOut)) {
        const std::string refined = w.map_of(r, m, Method::kZoomOut).first;
        w.rule(refined, refine_deps, "refine", "--test " + M + " --reference " + R + " --map " + fmap + with_sym, &r);
        maps[Method::kZoomOut] = {refined, "map"};
      }
      if (has(Method::kWks)) {
        const std::string aff = w.run_file(r, m + ".affinity.h5");
        w.rule(aff, {w.shape_file(m, "wks"), w.shape_file(r.reference, "wks")}, "affinity",
               "--test " + w.shape_file(m, "wks") + " --reference " + w.shape_file(r.reference, "wks"), &r);
        const std::string wm = w.run_file(r, m + ".wks.matches.h5"), wf = w.map_of(r, m, Method::kWks).first;
        const std::string wc = "--test " + M + " --reference " + R + " --prediction " + aff;
        w.rule(wm, {M, R, aff, w.shape_file(m, "fps")}, "gtmatch", wc + " --samples " + w.shape_file(m, "fps"), &r);
        w.rule(wf, {M, R, aff, wm}, "fmap", wc + " --matches " + wm, &r);
        maps[Method::kWks] = {wf, "map"};
      }
      return maps;
    };
    for (const auto& m : r.tests) {
      const auto maps = to_reference(m);
      for (const auto& [name, method] : method_names())
        if (has(method)) eval(name, maps.at(method).first, maps.at(method).second);
      flush_evals(r, m, m, r.reference);
    }
    if (r.pair_matching == PairMatching::kViaReference)
      for (const auto& [a, b] : r.pairs) {
        // Through the reference: both shapes mapped to R, each method's maps composed (A -> R -> B); ZoomOut
        // refines the composed regularised map between A and B.
        const auto ma = to_reference(a), mb = to_reference(b);
        const std::string A = w.shape_file(a, "spectrum"), B = w.shape_file(b, "spectrum"), stem = a + "~" + b;
        for (const auto& [name, method] : method_names()) {
          if (method == Method::kZoomOut || !has(method)) continue;
          const std::string out = w.run_file(r, stem + "." + name + ".via.h5");
          const auto& [fa, da] = ma.at(method);
          const auto& [fb, db] = mb.at(method);
          w.rule(out, {fa, fb, R}, "compose",
                 "--map " + fa + " --map-dataset " + da + " --inverse " + fb + " --inverse-dataset " + db + " --reference " + R, &r);
          eval(name, out, "map");
        }
        if (has(Method::kZoomOut)) {
          const std::string composed = w.run_file(r, stem + ".regularized.via.h5"), refined = w.run_file(r, stem + ".zoomout.via.h5");
          if (!has(Method::kRegularized)) {
            const auto& [fa, da] = ma.at(Method::kRegularized);
            const auto& [fb, db] = mb.at(Method::kRegularized);
            w.rule(composed, {fa, fb, R}, "compose",
                   "--map " + fa + " --map-dataset " + da + " --inverse " + fb + " --inverse-dataset " + db + " --reference " + R, &r);
          }
          w.rule(refined, {A, B, composed}, "refine", "--test " + A + " --reference " + B + " --map " + composed, &r);
          // Keep the methods' order in the evaluation (and so in the curves).
          std::vector<PendingEval> ordered;
          for (const auto& [name, method] : method_names())
            if (!has(method)) continue;
            else if (method == Method::kZoomOut) ordered.push_back({name, refined, "map"});
            else
              for (const auto& e : pending)
                if (e.group == name) ordered.push_back(e);
          pending = ordered;
        }
        flush_evals(r, stem, a, b);
      }
    for (const auto& [a, b] : r.pairs) {
      if (r.pair_matching != PairMatching::kDirect) break;
      // Matching without a reference: both shapes are predicted, N plays the reference's part.
      const std::string pa = w.run_file(r, a + ".pred.h5"), pb = w.run_file(r, b + ".pred.h5");
      w.rule(pa, {forest, w.shape_file(a, "wks")}, "predict", "--forest " + forest + " --wks " + w.shape_file(a, "wks"), &r);
      w.rule(pb, {forest, w.shape_file(b, "wks")}, "predict", "--forest " + forest + " --wks " + w.shape_file(b, "wks"), &r);
      const std::string A = w.shape_file(a, "spectrum"), B = w.shape_file(b, "spectrum"), stem = a + "~" + b;
      const std::string common = "--test " + A + " --reference " + B + " --prediction " + pa + " --reference-prediction " + pb;
      const std::string matches = w.run_file(r, stem + ".matches.h5"), fmap = w.run_file(r, stem + ".fmap.h5");
      w.rule(matches, {A, B, pa, pb, w.shape_file(a, "fps")}, "gtmatch", common + " --samples " + w.shape_file(a, "fps"), &r);
      const std::string sym = symmetry_of(b), with_sym = sym.empty() ? "" : " --sym " + sym;
      std::vector<std::string> fmap_deps = {A, B, pa, pb, matches}, refine_deps = {A, B, fmap};
      if (!sym.empty()) fmap_deps.push_back(sym), refine_deps.push_back(sym);
      w.rule(fmap, fmap_deps, "fmap", common + " --matches " + matches + with_sym, &r);
      if (has(Method::kForest)) eval(method_name(Method::kForest), fmap, "map_forest");
      if (has(Method::kRegularized)) eval(method_name(Method::kRegularized), fmap, "map");
      if (has(Method::kZoomOut)) {
        const std::string refined = w.run_file(r, stem + ".zoomout.h5");
        w.rule(refined, refine_deps, "refine", "--test " + A + " --reference " + B + " --map " + fmap + with_sym, &r);
        eval(method_name(Method::kZoomOut), refined, "map");
      }
      if (has(Method::kWks)) {
        // The WKS baseline between the two shapes: B plays the reference's part.
        const std::string aff = w.run_file(r, stem + ".affinity.h5");
        w.rule(aff, {w.shape_file(a, "wks"), w.shape_file(b, "wks")}, "affinity",
               "--test " + w.shape_file(a, "wks") + " --reference " + w.shape_file(b, "wks"), &r);
        const std::string wm = w.run_file(r, stem + ".wks.matches.h5"), wf = w.run_file(r, stem + ".wks.fmap.h5");
        const std::string wc = "--test " + A + " --reference " + B + " --prediction " + aff;
        w.rule(wm, {A, B, aff, w.shape_file(a, "fps")}, "gtmatch", wc + " --samples " + w.shape_file(a, "fps"), &r);
        w.rule(wf, {A, B, aff, wm}, "fmap", wc + " --matches " + wm, &r);
        eval(method_name(Method::kWks), wf, "map");
      }
      flush_evals(r, stem, a, b);
    }
  }

  // Coloured PLY pairs (paper Fig. 1) and their viewer pages. One rule makes the files (a grouped target, GNU
  // make >= 4.3); rfcorr-colorize renames the test shape's file last, so the export is complete when it exists.
  for (const auto& e : plan.exports) {
    const Run& r = *std::find_if(plan.runs.begin(), plan.runs.end(), [&](const Run& x) { return x.id == e.run; });
    const auto [map, dataset] = w.map_of(r, e.test, e.method);
    const std::string M = w.shape_file(e.test, "spectrum"), R = w.shape_file(r.reference, "spectrum");
    const std::vector<std::string> files = w.export_files(e);
    std::string command = "$(LAUNCH) $(BIN)/rfcorr-colorize --quiet --test " + M + " --reference " + R + " --map " + map +
                          " --map-dataset " + dataset + " --out-test " + files[0] + " --out-reference " + files[1];
    // In the shell's single quotes: the pipeline's name is a plain name (make_plan) and shape names hold no
    // quote (quote() refuses them in the paths they are part of).
    if (o.viewer_pages)
      command += " --html " + files[2] + " --title '" + plan.name + ": " + e.test + " -> " + r.reference + " (" +
                 method_name(e.method) + ")'";
    w.raw_rule(files, {map, M, R}, {"@mkdir -p $(@D)", command}, "colorize");
  }

  // The curves of every method (pooled over the matchings), their table, plot and the summary.
  std::vector<std::string> files;
  for (const auto& e : evals) files.push_back(e.second);
  const std::string eval_config = w.config_file("eval", nullptr);
  files.push_back(eval_config);
  w.raw_rule({out + "/table.csv"}, files,
             {"$(BIN)/rfcorr-eval combine --quiet --config " + eval_config + " $(filter %.eval.h5,$^) --out " + out +
              "/curves.h5 --csv " + out + "/curves.csv --table $@.tmp --plot " + out + "/curves.png --title " +
              plan.name + " && mv $@.tmp $@"});
  w.raw_rule({out + "/summary.md"}, {out + "/table.csv", o.pipeline, eval_config},
             {"$(BIN)/rfcorr-plan summary --quiet --pipeline " + o.pipeline + " --curves " + out +
              "/table.csv --eval-config " + eval_config + (o.viewer_pages && !plan.exports.empty() ? " --viewer-pages" : "") +
              " --out $@"});
  result.rules = w.take_rules();
  return result;
}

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
