#include "stage/cli.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <sstream>

#include "config/json_file.hpp"
#include "io/hdf5.hpp"
#include "io/output.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

namespace rfcorr::stage {

Cli::Cli(std::string program, std::string summary) : program_(std::move(program)), summary_(std::move(summary)) {}

Cli::Cli(const StageInfo& stage, std::string summary)
    : program_(stage.executable()), summary_(std::move(summary)), stage_(&stage) {}

Cli::Cli(const StageInfo& stage, const std::string& command, std::string summary)
    : program_(stage.executable() + " " + command), summary_(std::move(summary)), stage_(&stage),
      command_(stage.find_command(command)) {
  if (!command_)
    throw std::logic_error(stage.executable() + " has no command '" + command +
                           "' in the stage registry (common/stage/registry.cpp)");
}

const std::vector<std::string>& Cli::registered_sections() const {
  return command_ ? command_->sections : stage_->sections;
}

const std::vector<std::string>& Cli::registered_outputs() const {
  return command_ ? command_->outputs : stage_->outputs;
}

void Cli::check_registered_section(const std::string& name) const {
  if (!stage_) return;
  const auto& sections = registered_sections();
  if (std::find(sections.begin(), sections.end(), name) == sections.end())
    throw std::logic_error(program_ + " binds config section '" + name +
                           "', which the stage registry does not list for it (common/stage/registry.cpp)");
}

void Cli::add_action(const std::string& flag, const std::string& help, std::function<void()> action) {
  actions_.push_back({flag, help, std::move(action)});
}

void Cli::add_path(const std::string& flag, std::string* value, const std::string& help, bool required) {
  files_.push_back({flag, help, value, nullptr, required, false, true});
  if (flag.rfind("--out", 0) == 0) files_.back().output = 1;
}

void Cli::add_output(const std::string& flag, std::string* value, const std::string& help, bool required) {
  files_.push_back({flag, help, value, nullptr, required, false, true});
  files_.back().output = 2;
}

void Cli::add_paths(const std::string& flag, std::vector<std::string>* values, const std::string& help,
                    bool required) {
  files_.push_back({flag, help, nullptr, values, required, false, true});
  if (flag.rfind("--out", 0) == 0) files_.back().output = 1;
}

void Cli::add_positional_paths(const std::string& name, std::vector<std::string>* values, const std::string& help,
                               bool required) {
  for (const auto& f : files_)
    if (f.positional) throw std::logic_error(program_ + ": a second list of positional files (" + name + ")");
  files_.push_back({name, help, nullptr, values, required, false, true});
  files_.back().positional = true;
}

void Cli::add_values(const std::string& flag, std::vector<std::string>* values, const std::string& help,
                     bool required) {
  files_.push_back({flag, help, nullptr, values, required, false, false});
}

void Cli::add_value(const std::string& flag, std::string* value, const std::string& help, bool required) {
  files_.push_back({flag, help, value, nullptr, required, false, false});
}

void Cli::add_flag(const std::string& flag, bool* value, const std::string& help) {
  FileOption f{flag, help, nullptr, nullptr, false, false, false};
  f.flag_value = value;
  files_.push_back(f);
}

Cli::FileOption* Cli::find_option(const std::string& flag) {
  for (auto& f : files_)
    if (f.flag == flag && !f.positional) return &f;
  return nullptr;
}

config::OptionSet* Cli::find_section(const std::string& name) {
  for (auto& s : sections_)
    if (s->section() == name) return s.get();
  return nullptr;
}

void Cli::apply_config_file(const std::string& path) {
  const nlohmann::json j = config::read_json_file(path, "the config file");
  if (!j.is_object()) throw UsageError(path + ": a config file is a JSON object of sections");
  const auto& known = known_sections();
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!it.key().empty() && it.key()[0] == '_') continue;
    if (std::find(known.begin(), known.end(), it.key()) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw UsageError(path + ": unknown section '" + it.key() + "' (the sections are: " + list + ")");
    }
    // Sections of other stages are checked by those stages; a shared config file serves them all.
    if (auto* s = find_section(it.key())) s->apply_json(it.value(), path);
  }
}

bool Cli::parse(int argc, char** argv) {
  if (stage_)
    for (const auto& name : registered_sections())
      if (!find_section(name))
        throw std::logic_error(program_ + " does not bind config section '" + name +
                               "', which the stage registry lists for it (common/stage/registry.cpp)");
  std::vector<std::string> args(argv + 1, argv + argc);
  std::vector<std::string> config_files;
  std::vector<std::string> sets;
  bool print_config = false;
  for (size_t i = 0; i < args.size(); ++i) {
    std::string a = args[i];
    std::string inline_value;
    bool has_inline = false;
    if (a.rfind("--", 0) == 0) {
      auto eq = a.find('=');
      if (eq != std::string::npos && a.rfind("--set", 0) != 0) {
        inline_value = a.substr(eq + 1);
        a = a.substr(0, eq);
        has_inline = true;
      }
    }
    auto next_value = [&](const std::string& flag) -> std::string {
      if (has_inline) return inline_value;
      if (i + 1 >= args.size()) throw UsageError(flag + " needs a value (see --help)");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << help();
      return false;
    } else if (a == "--print-config") {
      print_config = true;
    } else if (auto action = std::find_if(actions_.begin(), actions_.end(), [&](const Action& x) { return x.flag == a; });
               action != actions_.end()) {
      if (has_inline) throw UsageError(a + " takes no value");
      action->run();
      return false;
    } else if (a == "--quiet" || a == "-q") {
      log::set_quiet(true);
    } else if (a == "--force") {
      io::set_force_size(true);
    } else if (a == "--config") {
      config_files.push_back(next_value(a));
    } else if (a == "--set" || a.rfind("--set=", 0) == 0) {
      sets.push_back(a == "--set" ? next_value(a) : a.substr(6));
    } else if (a == "--threads") {
      const std::string v = next_value(a);
      // The whole word must be the number: std::stoi would take "1.5" as 1 and "4x" as 4.
      int n = 0;
      size_t used = 0;
      try {
        n = std::stoi(v, &used);
      } catch (...) {
        used = 0;
      }
      if (used == 0 || used != v.size() || n < 1) throw UsageError("--threads " + v + ": expected a positive integer");
      omp_set_num_threads(n);
    } else if (FileOption* f = find_option(a)) {
      f->seen = true;
      if (f->flag_value) {
        if (has_inline) throw UsageError(a + " takes no value");
        *f->flag_value = true;
      } else if (f->value) {
        // A second value would silently replace the first: `--out a.h5 --out b.h5` names two outputs.
        if (f->seen_value)
          throw UsageError(a + " given twice (" + *f->value + " and " + (has_inline ? inline_value : i + 1 < args.size() ? args[i + 1] : "") +
                           "): it takes one " + (f->is_path ? "file" : "value"));
        f->seen_value = true;
        *f->value = next_value(a);
      } else if (has_inline) {
        f->values->push_back(inline_value);
      } else {
        size_t before = f->values->size();
        while (i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0) f->values->push_back(args[++i]);
        if (f->values->size() == before)
          throw UsageError(a + " needs at least one " + (f->is_path ? "file" : "value") + " (see --help)");
      }
    } else if (auto positional = std::find_if(files_.begin(), files_.end(), [](const FileOption& x) { return x.positional; });
               positional != files_.end() && args[i].rfind("-", 0) != 0) {
      positional->seen = true;
      positional->values->push_back(args[i]);
    } else if (stage_ && !command_ && a.rfind("--", 0) == 0 && stage_->find_command(a.substr(2))) {
      // The jobs that were modes (--combine, --summary) are commands of their own.
      const std::string command = stage_->executable() + " " + a.substr(2);
      throw UsageError(a + " is the command `" + command + "` (see " + command + " --help)");
    } else {
      throw UsageError("unknown option '" + args[i] + "' (see " + program_ + " --help)");
    }
  }
  for (const auto& path : config_files) apply_config_file(path);
  for (const auto& s : sets) {
    auto eq = s.find('=');
    auto dot = s.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq)
      throw UsageError("--set " + s + ": expected section.key=value");
    std::string section = s.substr(0, dot), key = s.substr(dot + 1, eq - dot - 1), value = s.substr(eq + 1);
    config::OptionSet* set = find_section(section);
    if (!set) {
      std::string list;
      for (const auto& x : sections_) list += (list.empty() ? "" : ", ") + x->section();
      throw UsageError("--set " + s + ": " + program_ + " has no config section '" + section + "' (its sections: " +
                       (list.empty() ? "none" : list) + ")");
    }
    set->apply_text(key, value, "--set");
  }
  // Rules between options once every value is in (a --set may mend what the config file set).
  for (const auto& s : sections_) s->check_relations(config_files.empty() ? "--set" : "--config/--set");
  if (print_config) {
    std::cout << resolved_config().dump(2) << "\n";
    return false;
  }
  for (const auto& f : files_)
    if (f.required && !f.seen) throw UsageError("missing " + f.flag + " (" + f.help + "; see " + program_ + " --help)");
  return true;
}

nlohmann::json Cli::resolved_config() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& s : sections_) j[s->section()] = s->to_json();
  return j;
}

std::vector<io::CallPath> Cli::call_paths() const {
  std::vector<io::CallPath> out;
  for (const auto& f : files_) {
    if (!f.is_path || f.flag_value) continue;
    const bool output = f.output != 0;
    if (f.value && !f.value->empty()) out.push_back({f.flag, *f.value, output});
    if (f.values)
      for (const auto& v : *f.values)
        if (!v.empty()) out.push_back({f.flag, v, output});
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> Cli::paths() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& f : files_) {
    if (!f.is_path || f.flag_value) continue;
    if (f.value && !f.value->empty()) out.emplace_back(f.flag, *f.value);
    if (f.values)
      for (const auto& v : *f.values)
        if (!v.empty()) out.emplace_back(f.flag, v);
  }
  return out;
}

void Cli::check_paths() const {
  std::vector<std::pair<const FileOption*, std::string>> all;
  for (const auto& f : files_) {
    if (!f.is_path || f.flag_value) continue;
    if (f.value && !f.value->empty()) all.emplace_back(&f, *f.value);
    if (f.values)
      for (const auto& v : *f.values)
        if (!v.empty()) all.emplace_back(&f, v);
  }
  for (size_t i = 0; i < all.size(); ++i) {
    const auto& [f, path] = all[i];
    if (f->output == 0) {
      io::check_input_path(path, f->flag);
      continue;
    }
    if (f->output == 2) io::check_output_path(path, f->flag);
    for (size_t j = 0; j < all.size(); ++j)
      if (j != i && io::same_file(path, all[j].second))
        throw UsageError(f->flag + " " + path + ": the same file as " + all[j].first->flag + " " + all[j].second +
                         ": an output cannot also be an input (or another output) of the same call");
  }
}

void Cli::check_output(const std::string& path, const std::string& flag) const {
  io::check_output_path(path, flag);
  for (const auto& c : call_paths())
    if (!c.output && c.flag != flag && io::same_file(path, c.path))
      throw UsageError(flag + " writes " + path + ", the same file as " + c.flag + " " + c.path +
                       ": an output cannot also be an input (or another output) of the same call");
}

io::Provenance Cli::provenance(const std::string& kind, const std::vector<std::string>& inputs) const {
  if (stage_ && std::find(registered_outputs().begin(), registered_outputs().end(), kind) == registered_outputs().end())
    throw std::logic_error(program_ + " writes a '" + kind +
                           "' artifact, which the stage registry does not list among its outputs");
  return io::Provenance{kind, program_, resolved_config(), inputs};
}

std::string Cli::help() const {
  std::ostringstream out;
  auto shown = [](const FileOption& f) {
    if (f.positional) return f.flag + "...";
    return f.flag + (f.flag_value ? "" : f.values ? (f.is_path ? " FILE..." : " VALUE...") : (f.is_path ? " FILE" : " VALUE"));
  };
  out << "usage: " << program_;
  for (const auto& f : files_) out << " " << (f.required ? shown(f) : "[" + shown(f) + "]");
  out << " [options]\n\n" << summary_ << "\n\n";
  if (stage_ && !command_ && !stage_->commands.empty()) {
    out << "other commands (each with its own --help):\n";
    for (const auto& c : stage_->commands) {
      std::string lhs = "  " + stage_->executable() + " " + c.name;
      out << lhs << std::string(lhs.size() < 28 ? 28 - lhs.size() : 1, ' ') << c.summary << "\n";
    }
    out << "\n";
  }
  if (!files_.empty() || !actions_.empty()) {
    out << "arguments:\n";
    for (const auto& f : files_) {
      std::string lhs = "  " + shown(f);
      out << lhs << std::string(lhs.size() < 28 ? 28 - lhs.size() : 1, ' ') << f.help
          << (f.required ? "" : " (optional)") << "\n";
    }
    for (const auto& a : actions_)
      out << "  " << a.flag << std::string(a.flag.size() + 2 < 28 ? 26 - a.flag.size() : 1, ' ') << a.help << "\n";
    out << "\n";
  }
  out << "common options:\n"
         "  --config FILE               JSON config, one section per stage (configs/default.json lists all);\n"
         "                              sections of other stages are ignored, unknown keys are errors\n"
         "  --set SECTION.KEY=VALUE     override one config value (after --config; repeatable)\n"
         "  --print-config              print this stage's resolved config as JSON and exit\n"
         "  --threads N                 worker threads (default: all cores; results do not depend on it)\n"
         "  --quiet                     no progress or information on stderr\n"
         "  --force                     write outputs larger than RFCORR_MAX_OUTPUT_GB (default 8)\n"
         "  --help                      this text\n";
  for (const auto& s : sections_) out << "\nconfig section '" << s->section() << "' (default values shown):\n" << s->help();
  out << "\nexit codes: 0 ok, 1 usage or config, 2 bad input, 3 numerical failure, 4 I/O failure, 5 internal error\n";
  return out.str();
}

namespace {
int run_checked(Cli& cli, int argc, char** argv, const std::function<void()>& body) {
  try {
    if (!cli.parse(argc, argv)) return 0;
    cli.check_paths();
    io::OutputTransaction outputs(cli.call_paths());
    body();
    outputs.commit();
    return 0;
  } catch (const Error& e) {
    log::error(e.what());
    return int(e.code());
  } catch (const std::bad_alloc&) {
    // Also from inside a parallel region (util::ParallelErrors carries it out).
    log::error("out of memory: an allocation failed (the process's memory limit, e.g. ulimit -v, or the "
               "machine's memory); lower the options that size the result");
    return int(ExitCode::kNumerical);
  } catch (const std::filesystem::filesystem_error& e) {
    // A folder that cannot be made or listed (a path that is a file, no permission): the user's files, not a bug.
    log::error(e.path1().string() + ": " + e.code().message() +
               (e.path2().empty() ? std::string() : " (" + e.path2().string() + ")"));
    return int(ExitCode::kIo);
  } catch (const std::exception& e) {
    log::error(std::string("internal error: ") + e.what());
    return int(ExitCode::kInternal);
  }
}
}  // namespace

int run(Cli& cli, int argc, char** argv, const std::function<void()>& body) {
  log::set_program(cli.program());
  const int code = run_checked(cli, argc, argv, body);
  if (io::hdf5_left_open()) {
    // HDF5 could not close a file even when told to discard it: its shutdown at exit would crash on it.
    std::fflush(nullptr);
    ::_exit(code == 0 ? int(ExitCode::kIo) : code);
  }
  return code;
}

void tune_process(char** argv, bool passive_openmp_wait) {
  const char* off = std::getenv("RFCORR_NO_TUNING");
  if (argv == nullptr || argv[0] == nullptr || (off != nullptr && *off != '\0' && std::string(off) != "0")) return;
  bool changed = false;
  auto set_unless_given = [&](const char* name, const char* value) {
    if (std::getenv(name) != nullptr) return;
    if (setenv(name, value, 1) == 0) changed = true;
  };
  set_unless_given("GLIBC_TUNABLES",
                   "glibc.malloc.hugetlb=1:glibc.malloc.mmap_threshold=4000000000:"
                   "glibc.malloc.trim_threshold=4000000000");
  set_unless_given("OPENBLAS_NUM_THREADS", "1");
  if (passive_openmp_wait && std::getenv("GOMP_SPINCOUNT") == nullptr) set_unless_given("OMP_WAIT_POLICY", "passive");
  if (!changed) return;
  execv("/proc/self/exe", argv);
  // Only reached when the exec failed: carry on as we are (the variables are set for any child).
}

}  // namespace rfcorr::stage
