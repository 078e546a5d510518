#include "pipeline/plan.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include "pipeline/validate.hpp"
#include "util/error.hpp"
#include "util/random.hpp"

namespace fs = std::filesystem;

namespace rfcorr::pipeline {
namespace {

const std::vector<std::string> kMeshExtensions = {".off", ".ply", ".obj", ".mat"};

// The value called `name` (config::parse_enum), or a UsageError "origin: `what`" naming the accepted names.
template <class E>
E parse_named(const config::EnumNames<E>& names, const std::string& name, const std::string& what) {
  try {
    return config::parse_enum(names, name);
  } catch (const std::invalid_argument&) {
    throw UsageError(what);
  }
}

bool is_mesh(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return std::find(kMeshExtensions.begin(), kMeshExtensions.end(), ext) != kMeshExtensions.end();
}

template <class T>
T get_or(const nlohmann::json& j, const std::string& key, T fallback, const std::string& origin) {
  if (!j.contains(key)) return fallback;
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw UsageError(origin + ": '" + key + "' has the wrong type: " + j.at(key).dump());
  }
}

// Meshes of the dataset folder: flat files (class from the name) or one folder per class (sequences).
std::vector<Shape> discover(const fs::path& dir, const std::string& origin) {
  std::vector<Shape> shapes;
  if (!fs::is_directory(dir)) throw InputError(dir.string(), "", "no such data folder (" + origin + ")");
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && is_mesh(e.path())) {
      std::string name = e.path().stem().string();
      shapes.push_back({name, e.path().string(), class_of(name), "", "", ""});
    } else if (e.is_directory() && e.path().filename().string()[0] != '.' && e.path().filename() != "archives") {
      for (const auto& f : fs::directory_iterator(e.path()))
        if (f.is_regular_file() && is_mesh(f.path())) {
          std::string klass = e.path().filename().string();
          shapes.push_back({klass + "-" + f.path().stem().string(), f.path().string(), klass, "", "", ""});
        }
    }
  }
  std::sort(shapes.begin(), shapes.end(), [](const Shape& a, const Shape& b) { return natural_less(a.name, b.name); });
  return shapes;
}

void deep_merge(nlohmann::json& base, const nlohmann::json& over) {
  for (auto it = over.begin(); it != over.end(); ++it) {
    if (it.value().is_object() && base.contains(it.key()) && base[it.key()].is_object())
      deep_merge(base[it.key()], it.value());
    else
      base[it.key()] = it.value();
  }
}

// A seeded choice of `count` shapes among `pool` (the same plan with every standard library).
std::vector<std::string> choose(std::vector<std::string> pool, size_t count, uint64_t seed) {
  std::mt19937_64 generator(seed);
  util::seeded_shuffle(pool, generator);
  pool.resize(std::min(count, pool.size()));
  return pool;
}

uint64_t hash_name(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (char c : s) h = (h ^ uint8_t(c)) * 1099511628211ull;
  return h;
}

// "export": [{"run", "test", "method"}]: each names a map the plan makes.
std::vector<Export> parse_exports(const nlohmann::json& p, const Plan& plan, const std::string& origin) {
  std::vector<Export> exports;
  if (!p.contains("export")) return exports;
  if (!p["export"].is_array()) throw UsageError(origin + ": 'export' is a list of {\"run\", \"test\", \"method\"}");
  std::set<std::string> names;
  for (const auto& j : p["export"]) {
    if (!j.is_object()) throw UsageError(origin + ": an export is {\"run\", \"test\", \"method\"}, not " + j.dump());
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key() != "run" && it.key() != "test" && it.key() != "method" && it.key()[0] != '_')
        throw UsageError(origin + ": export: unknown key '" + it.key() + "' (run, test, method)");
    Export e;
    e.run = get_or<std::string>(j, "run", "", origin);
    e.test = get_or<std::string>(j, "test", "", origin);
    const std::string method = get_or<std::string>(j, "method", "regularized", origin);
    auto run = std::find_if(plan.runs.begin(), plan.runs.end(), [&](const Run& r) { return r.id == e.run; });
    if (run == plan.runs.end()) throw UsageError(origin + ": export: no run called '" + e.run + "'");
    if (std::find(run->tests.begin(), run->tests.end(), e.test) == run->tests.end())
      throw UsageError(origin + ": export: '" + e.test + "' is not a test shape of run '" + e.run + "'");
    const std::string not_among = origin + ": export: method '" + method + "' is not among the pipeline's methods " +
                                  method_list(plan.methods);
    e.method = parse_named(method_names(), method, not_among);
    if (!plan.has(e.method)) throw UsageError(not_among);
    if (!names.insert(e.test + "." + method).second)
      throw UsageError(origin + ": export: '" + e.test + "' with method '" + method + "' is exported twice");
    exports.push_back(e);
  }
  return exports;
}

std::string substitute(std::string pattern, const std::string& key, const std::string& value) {
  for (size_t at = pattern.find(key); at != std::string::npos; at = pattern.find(key, at + value.size()))
    pattern.replace(at, key.size(), value);
  return pattern;
}

// "correspondence": "identity" | {"kind": "common_points", "points": "corres/{name}.vts", "sym": ..., "base": 1}
//                 | {"kind": "pairs", "pairs": "corr/{source}-{target}.txt", "sym": "sym/{name}.txt", "base": 1}
Correspondence parse_correspondence(const nlohmann::json& p, const std::string& origin) {
  Correspondence c;
  if (!p.contains("correspondence")) return c;
  const nlohmann::json& j = p["correspondence"];
  if (j.is_string()) {
    if (j.get<std::string>() != "identity")
      throw UsageError(origin + ": correspondence '" + j.get<std::string>() +
                       "': a string can only be \"identity\"; give {\"kind\": \"common_points\", \"points\": ...} or "
                       "{\"kind\": \"pairs\", \"pairs\": ...}");
    return c;
  }
  if (!j.is_object()) throw UsageError(origin + ": 'correspondence' is \"identity\" or an object (docs/correspondence.md)");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "kind" && it.key() != "points" && it.key() != "sym" && it.key() != "pairs" && it.key() != "base" &&
        it.key()[0] != '_')
      throw UsageError(origin + ": correspondence: unknown key '" + it.key() + "' (kind, points, sym, pairs, base)");
  const std::string kind = get_or<std::string>(j, "kind", "identity", origin);
  c.points = get_or<std::string>(j, "points", "", origin);
  c.sym = get_or<std::string>(j, "sym", "", origin);
  c.pairs = get_or<std::string>(j, "pairs", "", origin);
  c.base = get_or<int>(j, "base", 1, origin);
  if (c.base != 0 && c.base != 1) throw UsageError(origin + ": correspondence.base must be 0 or 1");
  c.kind = parse_named(correspondence_kind_names(), kind,
                       origin + ": correspondence: unknown kind '" + kind + "' (identity, common_points, pairs)");
  if (c.kind == CorrespondenceKind::kCommonPoints) {
    if (c.points.find("{name}") == std::string::npos)
      throw UsageError(origin + ": correspondence: common_points needs 'points', a path pattern with {name}");
    if (!c.pairs.empty()) throw UsageError(origin + ": correspondence: 'pairs' belongs to kind pairs");
  } else if (c.kind == CorrespondenceKind::kPairs) {
    if (c.pairs.find("{source}") == std::string::npos || c.pairs.find("{target}") == std::string::npos)
      throw UsageError(origin + ": correspondence: kind pairs needs 'pairs', a path pattern with {source} and {target}");
    if (!c.points.empty()) throw UsageError(origin + ": correspondence: 'points' belongs to kind common_points");
  }
  if (!c.sym.empty() && c.sym.find("{name}") == std::string::npos)
    throw UsageError(origin + ": correspondence: 'sym' is a path pattern with {name}");
  return c;
}

// A shape named twice in a run's training or test list, or both trained on and tested: the forest would have
// seen the test's labels (its results would not measure anything) or the shape would be made twice.
void check_run_shapes(const Run& r, const std::string& where) {
  auto duplicate = [&](const std::vector<std::string>& list, const char* key) {
    for (size_t i = 0; i < list.size(); ++i)
      for (size_t k = 0; k < i; ++k)
        if (list[i] == list[k])
          throw UsageError(where + ": " + key + "[" + std::to_string(i) + "]: shape '" + list[i] + "' is named twice (also " +
                           key + "[" + std::to_string(k) + "])");
  };
  duplicate(r.train, "train");
  duplicate(r.tests, "tests");
  for (size_t i = 0; i < r.tests.size(); ++i)
    for (size_t k = 0; k < r.train.size(); ++k)
      if (r.tests[i] == r.train[k])
        throw UsageError(where + ": tests[" + std::to_string(i) + "]: shape '" + r.tests[i] +
                         "' is also a training shape (train[" + std::to_string(k) +
                         "]): a test shape must be one the forest has not seen");
}

void require_file(const std::string& path, const std::string& what) {
  if (!fs::is_regular_file(path)) throw InputError(path, "", "no such file (" + what + ")");
}

}  // namespace

std::string Correspondence::pair_file(const std::string& source, const std::string& target) const {
  return substitute(substitute(pairs, "{source}", source), "{target}", target);
}

bool natural_less(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit((unsigned char)a[i]) && std::isdigit((unsigned char)b[j])) {
      size_t i2 = i, j2 = j;
      while (i2 < a.size() && std::isdigit((unsigned char)a[i2])) ++i2;
      while (j2 < b.size() && std::isdigit((unsigned char)b[j2])) ++j2;
      unsigned long long x = std::stoull(a.substr(i, i2 - i)), y = std::stoull(b.substr(j, j2 - j));
      if (x != y) return x < y;
      i = i2;
      j = j2;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

void keep_runs(Plan& plan, const std::vector<std::string>& ids) {
  for (const auto& id : ids)
    if (std::none_of(plan.runs.begin(), plan.runs.end(), [&](const Run& r) { return r.id == id; })) {
      std::string known;
      for (const auto& r : plan.runs) known += (known.empty() ? "" : ", ") + r.id;
      throw UsageError("pipeline " + plan.name + ": no run called '" + id + "' (the runs: " + known + ")");
    }
  auto kept = [&](const std::string& id) { return std::find(ids.begin(), ids.end(), id) != ids.end(); };
  plan.runs.erase(std::remove_if(plan.runs.begin(), plan.runs.end(), [&](const Run& r) { return !kept(r.id); }),
                  plan.runs.end());
  plan.exports.erase(std::remove_if(plan.exports.begin(), plan.exports.end(), [&](const Export& e) { return !kept(e.run); }),
                     plan.exports.end());
}

std::string class_of(const std::string& name) {
  size_t end = name.size();
  while (end > 0 && std::isdigit((unsigned char)name[end - 1])) --end;
  return end == 0 ? name : name.substr(0, end);
}

const config::EnumNames<Method>& method_names() {
  static const config::EnumNames<Method> names = {{"forest", Method::kForest},
                                                  {"regularized", Method::kRegularized},
                                                  {"zoomout", Method::kZoomOut},
                                                  {"wks", Method::kWks},
                                                  {"unsupervised", Method::kUnsupervised},
                                                  {"chosen", Method::kChosen}};
  return names;
}

const std::string& method_name(Method method) { return config::enum_name(method_names(), method); }

const config::EnumNames<CorrespondenceKind>& correspondence_kind_names() {
  static const config::EnumNames<CorrespondenceKind> names = {{"identity", CorrespondenceKind::kIdentity},
                                                              {"common_points", CorrespondenceKind::kCommonPoints},
                                                              {"pairs", CorrespondenceKind::kPairs}};
  return names;
}

const config::EnumNames<PairMatching>& pair_matching_names() {
  static const config::EnumNames<PairMatching> names = {{"direct", PairMatching::kDirect},
                                                        {"via_reference", PairMatching::kViaReference}};
  return names;
}

std::string method_list(const std::vector<Method>& methods) {
  nlohmann::json names = nlohmann::json::array();
  for (Method m : methods) names.push_back(method_name(m));
  return names.dump();
}

bool Plan::has(Method m) const { return std::find(methods.begin(), methods.end(), m) != methods.end(); }

const Shape& Plan::shape(const std::string& name) const {
  for (const auto& s : shapes)
    if (s.name == name) return s;
  throw UsageError("pipeline '" + this->name + "': no shape named '" + name + "'");
}

namespace {

// The correspondence files of every shape the runs use, checked to exist (a missing one is an input error
// before anything is written); their content is checked by the stages that read them.
void resolve_correspondence(Plan& plan, const std::string& origin) {
  const Correspondence& c = plan.correspondence;
  if (c.identity()) return;
  std::set<std::string> used;
  for (const auto& r : plan.runs) {
    used.insert(r.train.begin(), r.train.end());
    used.insert(r.tests.begin(), r.tests.end());
    for (const auto& [a, b] : r.pairs) used.insert({a, b});
  }
  const fs::path dir = plan.dataset_dir;
  for (auto& s : plan.shapes) {
    if (!used.count(s.name)) continue;
    if (c.kind == CorrespondenceKind::kCommonPoints) {
      s.points = (dir / substitute(c.points, "{name}", s.name)).string();
      require_file(s.points, origin + ": the common points of shape '" + s.name + "'");
      if (!c.sym.empty()) {
        s.sym_points = (dir / substitute(c.sym, "{name}", s.name)).string();
        require_file(s.sym_points, origin + ": the mirrored common points of shape '" + s.name + "'");
      }
    } else if (!c.sym.empty()) {
      s.symmetry = (dir / substitute(c.sym, "{name}", s.name)).string();
      require_file(s.symmetry, origin + ": the symmetry map of shape '" + s.name + "'");
    }
  }
  if (c.kind == CorrespondenceKind::kPairs) {
    auto need = [&](const std::string& a, const std::string& b) {
      require_file((dir / c.pair_file(a, b)).string(), origin + ": the vertex pairs of '" + a + "' -> '" + b + "'");
    };
    for (const auto& r : plan.runs) {
      for (const auto& t : r.train)
        if (t != r.reference) need(t, r.reference);
      for (const auto& t : r.tests) need(t, r.reference);
      for (const auto& [a, b] : r.pairs) need(a, b);
    }
  }
}

}  // namespace

Plan make_plan(const nlohmann::json& p, const std::string& data_dir, const nlohmann::json& defaults,
               const std::string& file) {
  check_pipeline_schema(p, file);  // keys and types at every level, before any value is read
  const std::string origin = (file.empty() ? "" : file + ": ") + "pipeline " +
                             get_or<std::string>(p, "name", "(unnamed)", file.empty() ? "pipeline" : file);
  if (!p.is_object()) throw UsageError("a pipeline is a JSON object");
  static const std::set<std::string> known = {"name", "description", "dataset", "classes", "protocol", "train_count",
                                              "min_class_size", "seed", "methods", "symmetry", "config", "runs",
                                              "counts", "test", "class", "report", "max_tests", "symmetry_shape",
                                              "export", "correspondence"};
  for (auto it = p.begin(); it != p.end(); ++it)
    if (!known.count(it.key()) && it.key()[0] != '_') throw UsageError(origin + ": unknown key '" + it.key() + "'");

  Plan plan;
  plan.name = get_or<std::string>(p, "name", "", origin);
  if (plan.name.empty()) throw UsageError(origin + ": 'name' is required");
  for (const auto& m : get_or<std::vector<std::string>>(p, "methods", {"forest", "regularized"}, origin)) {
    plan.methods.push_back(
        parse_named(method_names(), m, origin + ": unknown method '" + m + "' (methods: " + config::enum_choices(method_names()) + ")"));
  }
  if (plan.has(Method::kChosen) && !plan.has(Method::kZoomOut))
    throw UsageError(origin + ": method 'chosen' picks between the ZoomOut and the unsupervised maps: add 'zoomout' to methods");
  plan.symmetry = get_or<bool>(p, "symmetry", true, origin);
  plan.report = p.value("report", nlohmann::json::object());
  plan.symmetry_shape = get_or<std::string>(p, "symmetry_shape", "", origin);
  plan.config = defaults;
  plan.correspondence = parse_correspondence(p, origin);
  if (!plan.correspondence.identity()) {
    // The files' index base reaches the stages that read them through their sections (a pipeline's own
    // config can still override it).
    deep_merge(plan.config, {{"labels", {{"base", plan.correspondence.base}}}, {"eval", {{"truth_base", plan.correspondence.base}}}});
    if (plan.correspondence.kind == CorrespondenceKind::kPairs && !plan.correspondence.sym.empty())
      deep_merge(plan.config, {{"eval", {{"sym_base", plan.correspondence.base}}}});
  }
  if (p.contains("config")) deep_merge(plan.config, p["config"]);

  // The dataset: DATA/<dataset>/ when it holds meshes, else DATA itself (the embedded demo data is flat).
  std::string dataset = get_or<std::string>(p, "dataset", "", origin);
  fs::path dir = fs::path(data_dir) / dataset;
  if (dataset.empty() || !fs::is_directory(dir)) dir = data_dir;
  std::vector<Shape> all = discover(dir, origin);
  plan.dataset_dir = dir.string();
  auto wanted = get_or<std::vector<std::string>>(p, "classes", {}, origin);
  for (const auto& s : all)
    if (wanted.empty() || std::find(wanted.begin(), wanted.end(), s.klass) != wanted.end()) plan.shapes.push_back(s);
  for (size_t i = 0; i < wanted.size(); ++i)
    if (std::none_of(all.begin(), all.end(), [&](const Shape& s) { return s.klass == wanted[i]; })) {
      std::set<std::string> present;
      for (const auto& s : all) present.insert(s.klass);
      std::string list;
      for (const auto& k : present) list += (list.empty() ? "" : ", ") + k;
      throw InputError(dir.string(), "", origin + ": classes[" + std::to_string(i) + "]: no meshes of class '" +
                                             wanted[i] + "' here (the classes found: " +
                                             (list.empty() ? "none" : list) + ")");
    }
  if (plan.shapes.empty()) throw InputError(dir.string(), "", "no meshes (" + origin + ")");

  std::map<std::string, std::vector<std::string>> by_class;
  for (const auto& s : plan.shapes) by_class[s.klass].push_back(s.name);

  const std::string protocol = get_or<std::string>(p, "protocol", "explicit", origin);
  const uint64_t seed = get_or<uint64_t>(p, "seed", 1, origin);
  const size_t train_count = get_or<size_t>(p, "train_count", 6, origin);
  const size_t min_class = get_or<size_t>(p, "min_class_size", train_count + 1, origin);
  const size_t max_tests = get_or<size_t>(p, "max_tests", 0, origin);
  if (protocol == "leave_one_out") {
    // The paper's protocol (Sec. 4.1): each shape of a class with enough shapes is mapped to a reference
    // among 6 other shapes of its class picked at random, on which the forest is trained.
    for (const auto& [klass, names] : by_class) {
      if (names.size() < min_class) continue;
      size_t tests = 0;
      for (const auto& test : names) {
        if (max_tests && tests++ >= max_tests) break;
        std::vector<std::string> others;
        for (const auto& n : names)
          if (n != test) others.push_back(n);
        Run r;
        r.id = test;
        r.train = choose(others, train_count, seed ^ hash_name(test));
        r.reference = r.train.front();
        r.tests = {test};
        plan.runs.push_back(r);
      }
    }
  } else if (protocol == "per_class") {
    // One forest per class on its first train_count shapes; every other shape is a test.
    for (const auto& [klass, names] : by_class) {
      if (names.size() < min_class) continue;
      Run r;
      r.id = klass;
      r.train.assign(names.begin(), names.begin() + long(train_count));
      r.reference = r.train.front();
      for (size_t i = train_count; i < names.size() && (!max_tests || r.tests.size() < max_tests); ++i)
        r.tests.push_back(names[i]);
      plan.runs.push_back(r);
    }
  } else if (protocol == "train_count_sweep") {
    // Fig. 5 middle: one test shape, forests on 1..N other shapes of its class (nested random subsets).
    std::string test = get_or<std::string>(p, "test", "", origin);
    const Shape& t = plan.shape(test);
    std::vector<std::string> others;
    for (const auto& n : by_class[t.klass])
      if (n != test) others.push_back(n);
    auto order = choose(others, others.size(), seed);
    for (int n : get_or<std::vector<int>>(p, "counts", {1, 2, 3, 4, 5, 6}, origin)) {
      if (n < 1 || size_t(n) > order.size()) throw UsageError(origin + ": count " + std::to_string(n) + " is out of range 1.." + std::to_string(order.size()));
      Run r;
      char id[16];
      std::snprintf(id, sizeof id, "n%02d", n);
      r.id = id;
      r.train.assign(order.begin(), order.begin() + n);
      r.reference = r.train.front();
      r.tests = {test};
      r.group = id;
      plan.runs.push_back(r);
    }
  } else if (protocol == "explicit") {
    if (!p.contains("runs") || !p["runs"].is_array()) throw UsageError(origin + ": the explicit protocol needs 'runs'");
    for (size_t index = 0; index < p["runs"].size(); ++index) {
      const nlohmann::json& j = p["runs"][index];
      Run r;
      r.id = get_or<std::string>(j, "id", "", origin);
      r.train = get_or<std::vector<std::string>>(j, "train", {}, origin);
      r.tests = get_or<std::vector<std::string>>(j, "tests", {}, origin);
      r.reference = get_or<std::string>(j, "reference", r.train.empty() ? "" : r.train.front(), origin);
      r.group = get_or<std::string>(j, "group", "", origin);
      r.config = j.value("config", nlohmann::json::object());
      const nlohmann::json pairs = j.value("pairs", nlohmann::json::array());
      if (pairs.is_object()) {
        // {"all": [S1, S2, ...]}: every pair Si -> Sj with i < j (a benchmark's test set).
        if (pairs.size() != 1 || !pairs.contains("all") || !pairs["all"].is_array())
          throw UsageError(origin + ": run '" + r.id + "': pairs are [[M, N], ...] or {\"all\": [shapes]}");
        const auto shapes = get_or<std::vector<std::string>>(pairs, "all", {}, origin);
        for (size_t a = 0; a < shapes.size(); ++a)
          for (size_t b = a + 1; b < shapes.size(); ++b) r.pairs.emplace_back(shapes[a], shapes[b]);
      } else {
        if (!pairs.is_array()) throw UsageError(origin + ": run '" + r.id + "': pairs are [[M, N], ...] or {\"all\": [shapes]}");
        for (const auto& pr : pairs) {
          if (!pr.is_array() || pr.size() != 2 || !pr[0].is_string() || !pr[1].is_string())
            throw UsageError(origin + ": run '" + r.id + "': a pair is [M, N]");
          r.pairs.emplace_back(pr[0].get<std::string>(), pr[1].get<std::string>());
        }
      }
      const std::string matching = get_or<std::string>(j, "pair_matching", "direct", origin);
      r.pair_matching = parse_named(pair_matching_names(), matching,
                                    origin + ": run '" + r.id + "': pair_matching '" + matching + "' (direct, via_reference)");
      if (r.id.empty() || r.train.empty()) throw UsageError(origin + ": every run needs an 'id' and 'train' shapes");
      check_run_shapes(r, origin + ": runs[" + std::to_string(index) + "] ('" + r.id + "')");
      plan.runs.push_back(r);
    }
  } else {
    throw UsageError(origin + ": unknown protocol '" + protocol + "' (leave_one_out, per_class, train_count_sweep, explicit)");
  }
  if (plan.runs.empty()) throw UsageError(origin + ": the protocol produced no runs (classes too small for min_class_size?)");
  std::set<std::string> ids;
  for (const auto& r : plan.runs) {
    if (!ids.insert(r.id).second) throw UsageError(origin + ": two runs are called '" + r.id + "'");
    for (const auto& n : r.train) plan.shape(n);
    for (const auto& n : r.tests) plan.shape(n);
    for (const auto& [a, b] : r.pairs) plan.shape(a), plan.shape(b);
    plan.shape(r.reference);
    if (std::find(r.train.begin(), r.train.end(), r.reference) == r.train.end())
      throw UsageError(origin + ": run '" + r.id + "': the reference '" + r.reference + "' is not a training shape");
  }
  if (!plan.symmetry_shape.empty()) plan.shape(plan.symmetry_shape);
  plan.exports = parse_exports(p, plan, origin);
  resolve_correspondence(plan, origin);
  validate_plan(plan, defaults, origin);  // pipeline/validate.hpp: keys, types, plain names
  return plan;
}

}  // namespace rfcorr::pipeline
