// Benchmark driver of the forest library: trains on WKS tables, predicts test tables, prints JSON.
//
//   forest_bench --train A.h5 B.h5 ... [--test T.h5 ...] [--set key=value ...] [--save forest.h5]
//   forest_bench --forest forest.h5 --test T.h5 ...      (prediction only)
//
// Tables are WKS artifacts (rfcorr-wks; bench/forest/stage_tables.sh makes them). Labels are the identity
// (shapes sharing connectivity). For
// every test table it reports the hit ratio (true label in the support), the MAP accuracy, the hit ratio of the
// k most likely labels ("hit_at", ties split at random) and the largest
// and mean support for every forest prefix 1..T: trees depend only on (seed, tree index), so the first t trees
// of a forest are the forest of t trees.
#include <omp.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "forest/forest.hpp"
#include "forest/forest_io.hpp"
#include "io/hdf5.hpp"
#include "util/error.hpp"
#include "util/log.hpp"
#include "wks/wks_io.hpp"

using namespace rfcorr;

namespace {

wks::WksTable read_table(const std::string& path) { return wks::read_wks_table(path); }

std::string stem(const std::string& path) {
  std::string s = std::filesystem::path(path).stem().string();
  return s.size() > 4 && s.compare(s.size() - 4, 4, ".wks") == 0 ? s.substr(0, s.size() - 4) : s;
}

/// Hit ratio, MAP accuracy and support sizes of the first `num_trees` trees on a table (identity labels).
nlohmann::json evaluate(const forest::Forest& full, const wks::WksTable& table, int num_trees) {
  forest::Forest f = full;
  f.trees.resize(std::size_t(num_trees));
  const forest::Prediction p = forest::predict(f, table);
  const int n = table.num_vertices();
  std::vector<int> support(n, 0);
  std::vector<char> hit(n, 0);
  for (int l = 0; l < p.X.outerSize(); ++l)
    for (forest::LabelMatrix::InnerIterator it(p.X, l); it; ++it) {
      ++support[it.col()];
      if (it.row() == it.col()) hit[it.col()] = 1;
    }
  // Expected hit ratio of the k most likely labels (ties broken at random): the support pruned to k.
  const std::vector<int> ks = {1, 2, 3, 5, 8, 10, 12, 14, 15, 20, 30, 42};
  std::vector<float> truth_p(n, -1.0f);
  std::vector<int> greater(n, 0), equal(n, 0);
  for (int l = 0; l < p.X.outerSize(); ++l)
    for (forest::LabelMatrix::InnerIterator it(p.X, l); it; ++it)
      if (it.row() == it.col()) truth_p[it.col()] = it.value();
  for (int l = 0; l < p.X.outerSize(); ++l)
    for (forest::LabelMatrix::InnerIterator it(p.X, l); it; ++it) {
      const float t = truth_p[it.col()];
      if (t < 0) continue;
      greater[it.col()] += it.value() > t;
      equal[it.col()] += it.value() == t;
    }
  nlohmann::json hit_at = nlohmann::json::object();
  for (int k : ks) {
    double h = 0;
    for (int v = 0; v < n; ++v)
      if (truth_p[v] >= 0) h += std::clamp(double(k - greater[v]) / double(equal[v]), 0.0, 1.0);
    hit_at[std::to_string(k)] = h / n;
  }
  long hits = 0, map_hits = 0, max_support = 0;
  double mean_support = 0;
  for (int v = 0; v < n; ++v) {
    hits += hit[v];
    map_hits += p.label(v) == v;
    max_support = std::max<long>(max_support, support[v]);
    mean_support += support[v];
  }
  return {{"trees", num_trees},
          {"hit_ratio", double(hits) / n},
          {"map_accuracy", double(map_hits) / n},
          {"max_support", max_support},
          {"mean_support", mean_support / n},
          {"nnz", p.X.nonZeros()},
          {"hit_at", hit_at}};
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> train_paths, test_paths, sets;
  std::string save_path, forest_path;
  bool curve = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto take = [&](std::vector<std::string>& into) {
      while (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0) into.push_back(argv[++i]);
    };
    if (a == "--train") take(train_paths);
    else if (a == "--test") take(test_paths);
    else if (a == "--set") sets.push_back(argv[++i]);
    else if (a == "--save") save_path = argv[++i];
    else if (a == "--forest") forest_path = argv[++i];
    else if (a == "--no-curve") curve = false;
    else if (a == "--threads") omp_set_num_threads(std::stoi(argv[++i]));
    else {
      std::cerr << "unknown argument " << a << "\n";
      return 1;
    }
  }
  try {
    nlohmann::json opt = forest::to_json(forest::TrainOptions{});
    for (const auto& s : sets) {
      const auto eq = s.find('=');
      const std::string key = s.substr(0, eq), value = s.substr(eq + 1);
      if (!opt.contains(key)) throw UsageError("unknown option " + key);
      opt[key] = opt[key].is_string() ? nlohmann::json(value) : nlohmann::json::parse(value);
    }
    const forest::TrainOptions options = forest::options_from_json(opt, "--set");

    nlohmann::json out;
    forest::Forest forest;
    if (!forest_path.empty()) {
      log::Timer t;
      forest = forest::load_forest(forest_path);
      out["load_seconds"] = t.seconds();
      out["forest_bytes"] = std::filesystem::file_size(forest_path);
    }
    log::Timer read_timer;
    std::vector<wks::WksTable> tables;
    tables.reserve(train_paths.size());
    for (const auto& p : train_paths) tables.push_back(read_table(p));
    std::vector<forest::TrainingShape> shapes;
    for (std::size_t i = 0; i < tables.size(); ++i) shapes.push_back({stem(train_paths[i]), &tables[i], {}});
    const double read_seconds = read_timer.seconds();

    log::Timer train_timer;
    if (forest_path.empty()) forest = forest::train(shapes, tables.at(0).num_vertices(), options);
    const double train_seconds = train_timer.seconds();

    out["options"] = opt;
    out["threads"] = omp_get_max_threads();
    out["train_shapes"] = train_paths.size();
    out["read_seconds"] = read_seconds;
    out["train_seconds"] = train_seconds;
    nlohmann::json trees = nlohmann::json::array();
    for (const auto& s : forest.stats)
      trees.push_back({{"seconds", s.seconds}, {"nodes", s.num_nodes}, {"leaves", s.num_leaves},
                       {"depth", s.depth}, {"samples", s.num_samples}});
    out["trees"] = trees;
    if (!save_path.empty()) {
      io::Provenance prov;
      prov.stage = "forest_bench";
      prov.config = opt;
      log::Timer t;
      forest::save_forest(save_path, forest, prov);
      out["save_seconds"] = t.seconds();
      out["forest_bytes"] = std::filesystem::file_size(save_path);
    }
    tables.clear();  // the training tables are the bulk of the memory
    for (const auto& path : test_paths) {
      const wks::WksTable table = read_table(path);
      nlohmann::json test;
      test["table"] = stem(path);
      log::Timer t;
      const forest::Prediction p = forest::predict(forest, table);
      test["predict_seconds"] = t.seconds();
      test["nnz"] = p.X.nonZeros();
      test["vertices"] = table.num_vertices();
      nlohmann::json rows = nlohmann::json::array();
      if (curve)
        for (int k = 1; k <= int(forest.trees.size()); ++k) rows.push_back(evaluate(forest, table, k));
      else
        rows.push_back(evaluate(forest, table, int(forest.trees.size())));
      test["by_trees"] = rows;
      out["tests"].push_back(test);
    }
    std::cout << out.dump() << std::endl;
  } catch (const Error& e) {
    std::cerr << "forest_bench: " << e.what() << "\n";
    return int(e.code());
  }
  return 0;
}
