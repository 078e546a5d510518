#include "api/work_cache.hpp"

#include "io/output.hpp"

#include <cstdio>
#include <filesystem>

#include "forest/forest_io.hpp"
#include "io/artifact.hpp"
#include "mesh/read.hpp"
#include "mesh/stretch.hpp"
#include "symmetry/symmetry_io.hpp"
#include "util/error.hpp"
#include "util/log.hpp"
#include "wks/wks_io.hpp"

namespace rfcorr::api {
namespace fs = std::filesystem;

std::string text_key(const std::string& text) {
  uint64_t hash = 1469598103934665603ull;
  for (unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

namespace {

void ensure_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir + ": cannot create the work folder: " + ec.message());
}

template <class Options>
nlohmann::json section_json(const std::string& name, Options options) {
  return config::bind(name, &options).to_json();
}

}  // namespace

CachedShape cached_shape(const std::string& mesh_path, const spectral::SpectrumOptions& spectrum_options,
                         const wks::WksOptions& wks_options, CacheContext& context,
                         const std::array<double, 3>& stretch) {
  ensure_dir(context.work_dir);
  // The cache's files are read back within this call (and by the next): in place as soon as each is whole.
  io::ImmediateOutputs immediate;
  CachedShape s;
  s.mesh_path = mesh_path;
  const bool stretched = stretch != std::array<double, 3>{1, 1, 1};
  s.name = fs::path(mesh_path).stem().string() + (stretched ? ".stretch" + mesh::format_stretch(stretch) : "");
  const nlohmann::json spectrum_config = {{"spectrum", section_json("spectrum", spectrum_options)}};
  const nlohmann::json wks_config = {{"wks", section_json("wks", wks_options)}};
  const std::string content =
      io::describe_input(mesh_path)["hash64"].get<std::string>() + (stretched ? mesh::format_stretch(stretch) : "");
  const std::string spectrum_key = text_key(content + spectrum_config.dump());
  s.key = text_key(spectrum_key + wks_config.dump());
  s.spectrum_path = (fs::path(context.work_dir) / (s.name + "." + spectrum_key + ".spectrum.h5")).string();
  s.wks_path = (fs::path(context.work_dir) / (s.name + "." + s.key + ".wks.h5")).string();
  const bool have_spectrum = fs::exists(s.spectrum_path), have_wks = fs::exists(s.wks_path);
  context.reused = have_spectrum && have_wks;
  if (have_spectrum) {
    s.spectrum = spectral::read_spectrum(s.spectrum_path);
  } else {
    log::Timer t;
    mesh::TriMesh mesh = mesh::read_mesh(mesh_path);
    if (stretched) mesh::stretch_along_principal_axes(mesh.V, stretch);
    s.spectrum = stored_spectrum(mesh, spectrum_options, mesh_path);
    io::ArtifactWriter out(s.spectrum_path, {"spectrum", context.program, spectrum_config, {mesh_path}});
    spectral::write_spectrum(out.root(), s.spectrum);
    out.commit();
    log::info(mesh_path + ": spectrum of " + std::to_string(s.spectrum.num_vertices()) + " vertices in " +
              std::to_string(t.seconds()) + " s -> " + s.spectrum_path);
  }
  if (have_wks) {
    s.wks = wks::read_wks_table(s.wks_path);
  } else {
    s.wks = wks_table(s.spectrum, wks_options, s.spectrum_path);
    io::ArtifactWriter out(s.wks_path, {"wks", context.program, wks_config, {s.spectrum_path}});
    wks::write_wks_table(out.root(), s.wks);
    out.commit();
  }
  if (context.reused) log::info(mesh_path + ": reusing " + s.spectrum_path + " and its WKS table");
  return s;
}

forest::Forest cached_forest(const std::vector<const CachedShape*>& shapes, const std::vector<std::string>& labelling,
                             const TrainSection& section, CacheContext& context, std::string* forest_path) {
  ensure_dir(context.work_dir);
  if (shapes.empty()) throw UsageError("no training shapes given");
  if (!labelling.empty() && labelling.size() != shapes.size())
    throw UsageError("--labels names " + std::to_string(labelling.size()) + " labellings for " +
                     std::to_string(shapes.size()) + " training shapes (give one per shape, 'identity' for none)");
  forest::validate(section.forest);
  const nlohmann::json config = {{"train", section_json("train", section)}};
  std::string key_text = config.dump();
  std::vector<std::string> inputs;
  for (size_t i = 0; i < shapes.size(); ++i) {
    key_text += " " + shapes[i]->key;
    inputs.push_back(shapes[i]->wks_path);
    const std::string spec = labelling.empty() ? "identity" : labelling[i];
    if (spec != "identity") {
      key_text += ":" + std::string(io::describe_input(spec)["hash64"]);
      inputs.push_back(spec);
    }
  }
  const std::string path = (fs::path(context.work_dir) / ("forest." + text_key(key_text) + ".h5")).string();
  if (forest_path) *forest_path = path;
  context.reused = fs::exists(path);
  if (context.reused) {
    log::info("reusing the forest " + path);
    return forest::load_forest(path);
  }
  const int num_labels = section.resolved_num_labels(shapes.front()->wks.num_vertices());
  std::vector<forest::TrainingShape> training;
  for (size_t i = 0; i < shapes.size(); ++i) {
    forest::TrainingShape t{shapes[i]->name, &shapes[i]->wks, {}, "identity"};
    const std::string spec = labelling.empty() ? "identity" : labelling[i];
    t.labels = labelling_from(spec, shapes[i]->wks.num_vertices(), num_labels, section);
    t.labelling = spec;
    training.push_back(std::move(t));
  }
  log::Timer timer;
  forest::Forest f = forest::train(training, num_labels, section.forest);
  io::ImmediateOutputs immediate;  // a cached forest, in place as soon as it is whole
  log::info(std::to_string(f.trees.size()) + " trees in " + std::to_string(timer.seconds()) + " s -> " + path);
  forest::save_forest(path, f, {"forest", context.program, config, inputs});
  return f;
}

std::string cached_labelling(const std::string& mesh_path, const std::string& reference_path, int num_reference,
                             const CorrespondenceFiles& files, const correspondence::LabelsOptions& options,
                             CacheContext& context) {
  ensure_dir(context.work_dir);
  io::ImmediateOutputs immediate;  // rfcorr-train reads it within this call
  const nlohmann::json config = {{"labels", section_json("labels", options)}};
  std::string key_text = config.dump() + " " + std::to_string(num_reference);
  for (const std::string& f : {mesh_path, reference_path, files.points, files.reference_points, files.pairs})
    key_text += " " + (f.empty() ? std::string("-") : std::string(io::describe_input(f)["hash64"]));
  const std::string path = (fs::path(context.work_dir) /
                            (fs::path(mesh_path).stem().string() + "." + text_key(key_text) + ".labels.txt"))
                               .string();
  context.reused = fs::exists(path);
  if (context.reused) {
    log::info(mesh_path + ": reusing its labels " + path);
    return path;
  }
  const mesh::TriMesh shape = read_labelled_shape(mesh_path);
  const correspondence::PointPairs pairs = read_correspondence(files, shape.num_vertices(), num_reference, options);
  write_labelling(path, labels_from_correspondence(shape, pairs, options, mesh_path), context.program);
  return path;
}

std::string cached_symmetry(const CachedShape& shape, const symmetry::SymmetryOptions& options, CacheContext& context) {
  ensure_dir(context.work_dir);
  io::ImmediateOutputs immediate;  // read back within this call
  const nlohmann::json config = {{"symmetry", section_json("symmetry", options)}};
  // The spectrum's file name carries the key of the mesh and the spectrum section.
  const std::string key = text_key(fs::path(shape.spectrum_path).filename().string() + config.dump());
  const std::string path = (fs::path(context.work_dir) / (shape.name + "." + key + ".sym.h5")).string();
  context.reused = fs::exists(path);
  if (context.reused) {
    log::info(shape.mesh_path + ": reusing the symmetry map " + path);
    return path;
  }
  log::Timer t;
  const symmetry::SymmetryResult sym = symmetry::compute_symmetry(shape.spectrum.mesh, options);
  io::ArtifactWriter out(path, {"symmetry", context.program, config, {shape.spectrum_path}});
  symmetry::write_symmetry(out.root(), sym, shape.spectrum.num_vertices());
  out.commit();
  log::info(shape.mesh_path + ": symmetry map in " + std::to_string(t.seconds()) +
            " s, the reflected surface within " + std::to_string(sym.mean_residual) + " sqrt(area) on average -> " +
            path);
  return path;
}

}  // namespace rfcorr::api
