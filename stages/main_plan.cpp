// rfcorr-plan: expands an experiment described as data (pipelines/*.json) into a Makefile that runs the
// stages file to file (Makefile.experiments calls it, then make). rfcorr-plan summary: an experiment's
// summary from its curves.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "api/sections.hpp"
#include "config/json_file.hpp"
#include "eval/colorize_html.hpp"
#include "pipeline/makefile.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/snakefile.hpp"
#include "pipeline/summary.hpp"
#include "pipeline/validate.hpp"
#include "stage/cli.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {
// Every JSON file rfcorr-plan reads goes through the bounded reader (config/json_file.hpp): a folder, a file
// that is not JSON, a number beyond a double or nesting 100,000 deep are usage errors naming the file.
nlohmann::json read_json(const std::string& path, const std::string& what) { return config::read_json_file(path, what); }

/// The folder options are checked before anything is read: a folder that is missing or a file would be found
/// by make, at the first rule (--bin), or fail inside a folder creation (--out).
void check_folders(const std::string& bin_dir, const std::string& out_dir) {
  std::error_code ec;
  if (!fs::is_directory(bin_dir, ec))
    throw UsageError("--bin " + bin_dir + ": " + (fs::exists(bin_dir, ec) ? "not a folder" : "no such folder") +
                     " (the folder of the rfcorr-* executables, e.g. build/bin)");
  if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec))
    throw UsageError("--out " + out_dir + ": is a file; --out is the experiment's results folder");
}

bool has_meshes(const fs::path& dir) {
  if (!fs::is_directory(dir)) return false;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    auto ext = e.path().extension().string();
    if (ext == ".off" || ext == ".obj" || ext == ".ply") return true;
  }
  return false;
}

int summary(int argc, char** argv) {
  std::string pipeline_file, curves, eval_config, out;
  bool viewer_pages = false;
  stage::Cli cli(stage::stage_info("plan"), "summary",
                 "Writes an experiment's summary (Markdown): its description, how its errors were measured, one table "
                 "row per method and error kind from the curves table (rfcorr-eval combine --table), the paper's "
                 "figures beside them and the curves' plot.");
  cli.add_path("--pipeline", &pipeline_file, "the experiment description (JSON)");
  cli.add_path("--curves", &curves, "the curves table written by rfcorr-eval combine --table");
  cli.add_path("--eval-config", &eval_config,
               "the resolved eval section the evaluations ran with (work/config/eval.json; stated in the summary)", false);
  cli.add_flag("--viewer-pages", &viewer_pages,
               "the exports include their viewer pages (export/TEST.METHOD.html), which the summary links; the plan "
               "passes it when this build writes them");
  cli.add_path("--out", &out, "the summary file (.md)");
  return stage::run(cli, argc, argv, [&] {
    const nlohmann::json pipeline = read_json(pipeline_file, "the pipeline");
    pipeline::check_pipeline_schema(pipeline, pipeline_file);
    // The evaluations' settings as they ran: the resolved section the plan wrote (work/config/eval.json).
    const nlohmann::json eval_file =
        eval_config.empty() ? nlohmann::json::object() : read_json(eval_config, "the eval config");
    if (!eval_file.is_object()) throw UsageError(eval_config + ": a config file is a JSON object of sections");
    const nlohmann::json eval = eval_file.value("eval", nlohmann::json::object());
    pipeline::write_summary(pipeline, pipeline_file, curves, out, eval, viewer_pages);
  });
}

}  // namespace

int main(int argc, char** argv) {
  stage::tune_process(argv);
  if (argc > 1 && std::string(argv[1]) == "summary") return summary(argc - 1, argv + 1);
  // --set section.key=value: rfcorr-plan reads no section itself, so its settings go into the pipeline's
  // top-level "config" (every run's stages), checked there as the pipeline's own values are.
  std::vector<std::string> settings;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--set" && i + 1 < argc) {
      settings.push_back(argv[++i]);
    } else if (a.rfind("--set=", 0) == 0) {
      settings.push_back(a.substr(6));
    } else {
      args.push_back(argv[i]);
    }
  }
  argc = int(args.size());
  args.push_back(nullptr);
  argv = args.data();
  std::string pipeline_file, data_dir, out_dir, makefile_path, defaults_file, bin_dir = "build/bin";
  std::string format = "make", stage_threads = "1";
  stage::Cli cli(stage::stage_info("plan"),
                 "Expands an experiment (pipelines/NAME.json) over a data folder into a Makefile that drives the "
                 "stages file to file, and writes one config file per section so that make redoes only what a "
                 "changed section affects. Where DATA holds the compressed datasets (with their `unpack` script) "
                 "rather than meshes, they are unpacked beside the results first. --set section.key=value sets a "
                 "config key for every run, as the pipeline's \"config\" does (a run's own \"config\" still wins).");
  cli.add_path("--pipeline", &pipeline_file, "the experiment description (JSON)");
  cli.add_path("--data", &data_dir, "the data folder (e.g. data/demo or ../shared/data)");
  cli.add_path("--out", &out_dir, "the experiment's results folder");
  cli.add_output("--makefile", &makefile_path,
               "where to write the Makefile or Snakefile (default OUT/plan.mk or OUT/Snakefile)", false);
  cli.add_value("--format", &format,
                "plan mode: 'make' (a Makefile, default) or 'snakemake' (a Snakefile of the same rules, with "
                "threads and measured mem_mb/runtime per rule, for a cluster: docs/cluster.md)");
  cli.add_value("--stage-threads", &stage_threads, "snakemake format: OpenMP threads per stage call (default 1)");
  cli.add_path("--defaults", &defaults_file,
               "the default configuration (default: configs/default.json when run in the checkout, else the defaults "
               "compiled in, which that file holds)",
               false);
  cli.add_path("--bin", &bin_dir, "folder of the rfcorr-* executables (default build/bin)", false);
  std::vector<std::string> only_runs;
  cli.add_values("--runs", &only_runs,
                 "only these runs of the pipeline (their ids; default all): the experiment without runs that cannot be "
                 "made yet, its summary with their curves left out");
  // rfcorr-plan prints the defaults because it is the program that reads them (--defaults): the one place
  // where every stage's sections come together.
  cli.add_action("--print-default-config",
                 "print the defaults of every config section from the code's declarations (configs/default.json) and exit",
                 [] { std::cout << api::default_config_text(); });
  return stage::run(cli, argc, argv, [&] {
    check_folders(bin_dir, out_dir);
    nlohmann::json pipeline = read_json(pipeline_file, "the pipeline");
    for (const std::string& setting : settings) {
      const size_t eq = setting.find('='), dot = setting.find('.');
      if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq)
        throw UsageError("--set " + setting + ": expected section.key=value (e.g. train.num_trees=3)");
      const std::string section = setting.substr(0, dot), key = setting.substr(dot + 1, eq - dot - 1);
      const std::string text = setting.substr(eq + 1);
      nlohmann::json value = nlohmann::json::parse(text, nullptr, false);
      if (value.is_discarded()) value = text;  // a word: the option's text value (e.g. fmap.orientation=none)
      api::check_config_values({{section, {{key, value}}}}, "--set " + setting);
      if (!pipeline.is_object()) break;  // the schema check names the problem
      pipeline["config"][section][key] = value;
    }
    pipeline::check_pipeline_schema(pipeline, pipeline_file);
    std::string dataset = pipeline.value("dataset", "");
    fs::path data = data_dir;
    if (!dataset.empty() && !has_meshes(data / dataset) && fs::exists(data / "unpack")) {
      fs::path dest = fs::absolute(out_dir).parent_path() / "data";
      std::string cmd = "'" + (data / "unpack").string() + "' '" + dest.string() + "' " + dataset;
      log::info("unpacking " + dataset + " into " + dest.string());
      if (std::system(cmd.c_str()) != 0) throw IoError("cannot unpack " + dataset + ": " + cmd + " failed");
      data = dest;
    }
    // Everything is checked before anything is written: the command line, then the whole pipeline.
    if (format != "make" && format != "snakemake")
      throw UsageError("--format '" + format + "': expected 'make' or 'snakemake'");
    pipeline::SnakefileOptions snake;
    if (format == "snakemake") {
      try {
        snake.threads = std::stoi(stage_threads);
      } catch (const std::exception&) {
        snake.threads = 0;
      }
      if (snake.threads < 1 || std::to_string(snake.threads) != stage_threads)
        throw UsageError("--stage-threads '" + stage_threads + "': expected a positive integer");
    }
    // Outside the checkout there is no configs/default.json: the code's declarations are the same defaults.
    if (defaults_file.empty() && std::filesystem::exists("configs/default.json")) defaults_file = "configs/default.json";
    const nlohmann::json defaults = defaults_file.empty() ? nlohmann::json::parse(api::default_config_text())
                                                          : read_json(defaults_file, "the defaults");
    if (!defaults.is_object()) throw UsageError(defaults_file + ": the defaults are a JSON object of sections");
    auto plan = pipeline::make_plan(pipeline, fs::absolute(data).lexically_normal().string(), defaults, pipeline_file);
    if (!only_runs.empty()) pipeline::keep_runs(plan, only_runs);
    // Absolute, so that the Makefile runs from any folder (make -f OUT/plan.mk).
    const auto absolute = [](const std::string& path) { return fs::absolute(path).lexically_normal().string(); };
    pipeline::MakefileOptions options{absolute(bin_dir), absolute(out_dir), absolute(pipeline_file)};
    // rfcorr-colorize inlines three.js into each page: without it in this build, the exports are PLY pairs only.
    options.viewer_pages = !eval::default_three_js_path().empty() && fs::exists(eval::default_three_js_path());
    if (!options.viewer_pages && !plan.exports.empty())
      log::warn("this build has no three.js (scripts/install-deps.sh fetches it, then cmake again): the exports are "
                "PLY pairs without viewer pages");
    pipeline::write_config_files(plan, options);
    if (format == "snakemake") {
      if (makefile_path.empty()) makefile_path = (fs::path(out_dir) / "Snakefile").string();
      pipeline::write_if_changed(makefile_path,
                                 pipeline::snakefile(plan, options, pipeline::shape_vertices(plan), snake));
    } else {
      if (makefile_path.empty()) makefile_path = (fs::path(out_dir) / "plan.mk").string();
      pipeline::write_if_changed(makefile_path, pipeline::makefile(plan, options));
    }
    size_t tests = 0;
    std::set<std::string> forests;  // runs of one training share a forest
    for (const auto& r : plan.runs) {
      tests += r.tests.size() + r.pairs.size();
      forests.insert(pipeline::training_of(plan, r));
    }
    log::info(plan.name + ": " + std::to_string(plan.runs.size()) + " runs, " + std::to_string(forests.size()) +
              " forests, " + std::to_string(tests) +
              " matchings, methods " + pipeline::method_list(plan.methods) + " -> " + makefile_path);
  });
}
