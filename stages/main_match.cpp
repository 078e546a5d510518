// rfcorr-match: one command from meshes to point maps for a user's own data: training shapes (with their
// labellings), a reference and test meshes -> one map M -> R per test (text and HDF5), through the same
// library calls as the stages, with the intermediate artifacts cached in a work folder.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include "fmap/map_io.hpp"
#include "api/match.hpp"
#include "api/steps.hpp"
#include "api/work_cache.hpp"
#include "eval/inputs.hpp"
#include "forest/forest.hpp"
#include "io/artifact.hpp"
#include "io/output.hpp"
#include "match/prediction_file.hpp"
#include "stage/cli.hpp"
#include "symmetry/symmetry.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {

// One index per line, through io::TextOutput (renamed with the call's other outputs).
void write_text_map(const std::string& path, const std::vector<int>& map) {
  io::TextOutput out(path);
  for (int v : map) out << v << '\n';
  out.commit();
}

Eigen::Map<const Eigen::VectorXi> as_vector(const std::vector<int>& v) {
  return Eigen::Map<const Eigen::VectorXi>(v.data(), Eigen::Index(v.size()));
}

}  // namespace

int main(int argc, char** argv) {
  stage::tune_process(argv);
  std::vector<std::string> train_paths, label_specs, test_paths, train_points, train_pairs;
  std::string reference_points;
  std::string reference_path, reference_labels, work_dir, out_dir, method_text = "regularized", sym_text = "auto";
  bool reference_free = false;
  spectral::SpectrumOptions spectrum_options;
  wks::WksOptions wks_options;
  api::TrainSection train;
  forest::PredictOptions predict;
  api::MatchOptions match_options;
  symmetry::SymmetryOptions symmetry_options;
  correspondence::LabelsOptions labels_options;
  stage::Cli cli(
      stage::stage_info("match"),
      "Matches test meshes to a reference in one call: spectra and WKS tables of every shape, a forest on the\n"
      "training shapes (their labellings: 'identity' for shapes in vertex correspondence with the first, or a\n"
      "labelling / correspondence file as rfcorr-train reads it), its prediction for each test shape, then the\n"
      "regularisation (and ZoomOut) as rfcorr-gtmatch, rfcorr-fmap and rfcorr-refine do it. Writes, per test T,\n"
      "OUT/T.map.txt (one 0-based reference vertex per line: line m is the image of test vertex m) and\n"
      "OUT/T.map.h5 (kind 'map': /map, /map_forest, /map_regularized, /map_zoomout as computed). The spectra,\n"
      "WKS tables and the forest are cached in the work folder under keys of their inputs and options: a\n"
      "second call reuses them. Tests whose stems coincide (a/T.off, b/T.off) are named by their path relative\n"
      "to the deepest folder holding them, without the extension (OUT/a/T.map.txt, OUT/b/T.map.txt); two tests\n"
      "that would still share a name (one file given twice, T.off and T.ply in one folder) are refused.\n"
      "With --reference-free, the --reference is a shape the forest need not know (paper Sec. 3.2): it is\n"
      "predicted like the tests, and each test is matched to it through the functional map of both predictions\n"
      "(Eq. 18), as the vlasic experiment matches its pairs (rfcorr-gtmatch and rfcorr-fmap with\n"
      "--reference-prediction); the maps still go test -> reference.\n"
      "The side: the regularised map, and the map before and after ZoomOut, keep the side their orientation\n"
      "says is right (fmap.orientation, refine.orientation), as the pipelines run rfcorr-fmap and rfcorr-refine\n"
      "with --sym: by default with the reference's own symmetry map, computed as rfcorr-symmetry computes it on\n"
      "its spectrum and cached in the work folder (not used, with a warning, when the reflected surface lies\n"
      "farther than fmap.orientation_max_residual from the surface: a pose that is not mirror-symmetric).\n"
      "OUT/T.map.h5 records whether the side was decided (attribute side_decided).\n"
      "Training shapes that do not share the reference's mesh (scans, remeshes, FAUST_r): --train-points with\n"
      "--reference-points (common-point files such as NAME.vts: line k of each names the shape's vertex at common\n"
      "point k), or --train-pairs ('shape-vertex reference-vertex' per line), label each training mesh by the\n"
      "reference's vertices as rfcorr-labels does (labels section; cached in the work folder); the label set is\n"
      "then the reference's vertices.");
  cli.add_paths("--train", &train_paths, "training meshes; the first is the canonical shape (its vertices are the labels)");
  cli.add_paths("--labels", &label_specs,
                "one labelling per --train mesh, in order: 'identity' or a file (one label per vertex, or 'vertex "
                "label' pairs; train.label_base)",
                false);
  cli.add_paths("--train-points", &train_points,
                "one common-point file per --train mesh, in order (e.g. FAUST_r NAME.vts; labels.base), or 'identity' "
                "for a mesh in vertex correspondence with the reference; with --reference-points",
                false);
  cli.add_path("--reference-points", &reference_points, "the reference's common-point file (with --train-points)", false);
  cli.add_paths("--train-pairs", &train_pairs,
                "one 'shape-vertex reference-vertex' pair file per --train mesh, in order (labels.base), or 'identity'",
                false);
  cli.add_path("--reference", &reference_path, "the reference mesh R (carries the forest's labels: usually the first training mesh; with "
               "--reference-free, any shape)");
  cli.add_path("--reference-labels", &reference_labels,
               "R's labelling when R is not a training mesh and not in vertex correspondence with the first (default: "
               "its --labels entry when it is a training mesh, else identity)",
               false);
  cli.add_flag("--reference-free", &reference_free,
               "match without a reference (Eq. 18): R is predicted by the forest too and needs no labels "
               "(--reference-labels does not apply)");
  cli.add_paths("--test", &test_paths, "test meshes to match to R");
  cli.add_path("--work", &work_dir, "work folder for the cached spectra, WKS tables and forest (created)");
  cli.add_path("--out", &out_dir, "output folder for the maps (created)");
  cli.add_value("--method", &method_text, "forest | regularized | zoomout (default regularized)");
  cli.add_value("--sym", &sym_text,
                "the reference's symmetry map for the side decision: auto (default: computed on the reference), "
                "none (no side decision), or a file as rfcorr-fmap --sym reads it (an rfcorr-symmetry artifact, "
                "or text: one 0-based vertex per line)");
  cli.add_section("spectrum", &spectrum_options);
  cli.add_section("wks", &wks_options);
  cli.add_section("train", &train);
  cli.add_section("predict", &predict);
  match_options.for_each_section([&](const char* name, auto& section) { cli.add_section(name, &section); });
  cli.add_section("symmetry", &symmetry_options);
  cli.add_section("labels", &labels_options);
  return stage::run(cli, argc, argv, [&] {
    const api::MatchMethod method = api::parse_match_method(method_text, "--method");
    forest::validate(predict);
    if (reference_free && !reference_labels.empty())
      throw UsageError("--reference-labels with --reference-free: without a reference the labels relate the two "
                       "predictions, and no vertex of " + reference_path + " carries one");
    if (!label_specs.empty() && label_specs.size() != train_paths.size())
      throw UsageError("--labels names " + std::to_string(label_specs.size()) + " labellings for " +
                       std::to_string(train_paths.size()) + " --train meshes (give one per mesh, 'identity' for none)");
    for (const std::string& spec : label_specs)
      if (api::is_common_point_file(spec))
        throw UsageError("--labels " + spec + ": a common-point file (line k names the shape's own vertex at common "
                         "point k), not a labelling (one label per vertex): give it to --train-points, with the "
                         "reference's to --reference-points");
    if (api::is_common_point_file(reference_labels))
      throw UsageError("--reference-labels " + reference_labels + ": a common-point file, not a labelling: give "
                       "it to --reference-points, with the training meshes' to --train-points");
    // Correspondence files: each training mesh labelled by the reference's vertices, as rfcorr-labels does.
    const bool by_points = !train_points.empty() || !reference_points.empty(), by_pairs = !train_pairs.empty();
    if (by_points && by_pairs) throw UsageError("give --train-points (with --reference-points) or --train-pairs, not both");
    if (by_points && (train_points.empty() || reference_points.empty()))
      throw UsageError("--train-points and --reference-points go together (the training meshes' common points and "
                       "the reference's)");
    const std::vector<std::string>& correspondence_files = by_points ? train_points : train_pairs;
    if (by_points || by_pairs) {
      const std::string flag = by_points ? "--train-points" : "--train-pairs";
      if (!label_specs.empty())
        throw UsageError("give --labels or " + flag + ", not both (" + flag + " makes the labels of the training meshes)");
      if (correspondence_files.size() != train_paths.size())
        throw UsageError(flag + " names " + std::to_string(correspondence_files.size()) + " files for " +
                         std::to_string(train_paths.size()) + " --train meshes (give one per mesh, 'identity' for a mesh "
                         "in vertex correspondence with the reference)");
      if (!reference_labels.empty())
        throw UsageError("--reference-labels with " + flag + ": the labels are then the reference's own vertices");
      if (reference_free)
        throw UsageError(flag + " with --reference-free: the correspondence files label the training meshes by the "
                         "reference's vertices, and without a reference no vertex carries a label");
      if (train.label_base != 0)
        throw UsageError("train.label_base applies to --labels files; the labels " + flag +
                         " makes are 0-based (labels.base is the index base of the correspondence files)");
    }
    const std::vector<std::string> names = api::map_output_names(test_paths);  // before any work
    // Every file the call reads, and the folders it writes, before any spectrum is computed: a typo in the
    // last --test costs nothing.
    auto readable = [](const std::vector<std::string>& paths, const std::string& flag) {
      for (const std::string& p : paths)
        if (p != "identity") io::require_readable(p, flag);
    };
    readable(train_paths, "--train");
    readable(label_specs, "--labels");
    readable({reference_path}, "--reference");
    if (!reference_labels.empty() && reference_labels != "identity") readable({reference_labels}, "--reference-labels");
    readable(train_points, "--train-points");
    if (!reference_points.empty()) readable({reference_points}, "--reference-points");
    readable(train_pairs, "--train-pairs");
    readable(test_paths, "--test");
    if (sym_text != "auto" && sym_text != "none") readable({sym_text}, "--sym");
    io::require_writable_folder(work_dir, "--work");
    io::require_writable_folder(out_dir, "--out");
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) throw IoError(out_dir + ": cannot create the output folder: " + ec.message());
    api::CacheContext cache{work_dir, cli.program()};
    log::Timer total;

    std::vector<api::CachedShape> training;
    for (const auto& p : train_paths) training.push_back(api::cached_shape(p, spectrum_options, wks_options, cache));
    std::vector<const api::CachedShape*> shapes;
    for (const auto& s : training) shapes.push_back(&s);
    api::CachedShape reference = api::cached_shape(reference_path, spectrum_options, wks_options, cache);
    auto same_file = [](const std::string& a, const std::string& b) {
      return fs::weakly_canonical(a) == fs::weakly_canonical(b);
    };
    if (!correspondence_files.empty()) {
      // The label set is the reference's vertices; the reference itself, and 'identity' entries, are the identity.
      const int num_R = reference.spectrum.num_vertices();
      if (train.num_labels == 0) train.num_labels = num_R;
      if (train.num_labels != num_R)
        throw UsageError("train.num_labels = " + std::to_string(train.num_labels) + " with correspondence files: the "
                         "labels are the reference's " + std::to_string(num_R) + " vertices");
      for (size_t i = 0; i < train_paths.size(); ++i) {
        const std::string& f = correspondence_files[i];
        if (f == "identity" || same_file(train_paths[i], reference_path)) {
          label_specs.push_back("identity");
          continue;
        }
        const api::CorrespondenceFiles files =
            by_points ? api::CorrespondenceFiles{f, reference_points, ""} : api::CorrespondenceFiles{"", "", f};
        label_specs.push_back(api::cached_labelling(train_paths[i], reference_path, num_R, files, labels_options, cache));
      }
    }
    // train.augment: each training mesh followed by its stretched copies, with its labelling, as the plans
    // train (the copies drawn from the same seed and the mesh's name, so the forest is the pipeline's).
    if (train.augment > 0) {
      std::vector<api::CachedShape> with_copies;
      std::vector<std::string> labels_with_copies;
      for (size_t i = 0; i < training.size(); ++i) {
        with_copies.push_back(training[i]);
        if (!label_specs.empty()) labels_with_copies.push_back(label_specs[i]);
        for (int c = 1; c <= train.augment; ++c) {
          with_copies.push_back(api::cached_shape(train_paths[i], spectrum_options, wks_options, cache,
                                                  train.copy_factors(training[i].name, c)));
          if (!label_specs.empty()) labels_with_copies.push_back(label_specs[i]);
        }
      }
      training = std::move(with_copies);
      label_specs = std::move(labels_with_copies);
      shapes.clear();
      for (const auto& s : training) shapes.push_back(&s);
    }
    std::string forest_path;
    const forest::Forest forest = api::cached_forest(shapes, label_specs, train, cache, &forest_path);

    // With a reference, R's labels: its own file, else its --labels entry as a training mesh, else the
    // identity. Without one, R's prediction instead.
    std::vector<int> label_of_R;
    std::optional<match::Prediction> X_R;
    if (reference_free) {
      X_R = forest::predict(forest, reference.wks, predict, reference.wks_path);
    } else {
      std::string reference_spec = reference_labels;
      for (size_t i = 0; reference_spec.empty() && i < train_paths.size(); ++i)
        if (same_file(train_paths[i], reference_path) && !label_specs.empty())
          reference_spec = label_specs[i];
      label_of_R = api::labelling_from(reference_spec, reference.spectrum.num_vertices(), forest.num_labels, train);
    }
    // R's symmetry map, as the plans give rfcorr-fmap and rfcorr-refine theirs (--sym).
    api::ReferenceSymmetry sym;
    if (sym_text != "none") {
      sym.source = sym_text == "auto" ? api::cached_symmetry(reference, symmetry_options, cache) : sym_text;
      eval::SymmetryWithQuality s = eval::read_symmetry_with_quality(sym.source, reference.spectrum.num_vertices());
      sym.map = std::move(s.map);
      sym.mean_residual = s.mean_residual;
    }

    for (size_t t = 0; t < test_paths.size(); ++t) {
      const std::string& test_path = test_paths[t];
      api::CachedShape test = api::cached_shape(test_path, spectrum_options, wks_options, cache);
      match::Prediction X = forest::predict(forest, test.wks, predict, test.wks_path);
      const auto problem = api::make_problem(std::move(test.spectrum), reference.spectrum, std::move(X), label_of_R,
                                             test_path, reference_path, X_R);
      const api::MatchResult r =
          api::match_to_reference(problem, method, match_options, test_path + " -> " + reference_path, sym);

      const std::string stem = (fs::path(out_dir) / names[t]).string();
      fs::create_directories(fs::path(stem).parent_path(), ec);
      if (ec) throw IoError(fs::path(stem).parent_path().string() + ": cannot create the output folder: " + ec.message());
      std::vector<std::string> inputs = {test_path, reference_path, forest_path};
      if (!sym.source.empty()) inputs.push_back(sym.source);
      io::ArtifactWriter w(stem + ".map.h5", cli.provenance("map", inputs));
      io::write_vector(w.root(), "map", as_vector(r.map));
      io::write_vector(w.root(), "map_forest", as_vector(r.map_forest));
      if (!r.map_regularized.empty()) io::write_vector(w.root(), "map_regularized", as_vector(r.map_regularized));
      if (!r.map_zoomout.empty()) io::write_vector(w.root(), "map_zoomout", as_vector(r.map_zoomout));
      if (r.C.size()) io::write_matrix(w.root(), "C", r.C);
      io::write_attr(w.root(), "method", api::method_name(method));
      io::write_attr(w.root(), "reference_free", int64_t(reference_free));
      io::write_attr(w.root(), "num_matches", int64_t(r.matches.p.size()));
      io::write_attr(w.root(), "test_spectrum", test.spectrum_path);
      io::write_attr(w.root(), "reference_spectrum", reference.spectrum_path);
      io::write_attr(w.root(), "forest", forest_path);
      // Whether a symmetry map decided the side (of the regularised map; around ZoomOut with zoomout), and
      // the orientation scores as rfcorr-fmap and rfcorr-refine record them.
      io::write_attr(w.root(), "symmetry", sym.source.empty() ? std::string("none") : sym.source);
      io::write_attr(w.root(), "side_decided", int64_t(r.side_decided || r.side_decided_zoomout));
      if (r.side_decided) {
        io::write_attr(w.root(), "orientation_before", r.side.score_before);
        io::write_attr(w.root(), "orientation_after", r.side.score_after);
        io::write_attr(w.root(), "orientation_mirrored_whole", int64_t(r.side.mirrored_whole));
      }
      if (r.side_decided_zoomout) {
        io::write_attr(w.root(), "orientation_zoomout_before", r.side_after_zoomout.score_before);
        io::write_attr(w.root(), "orientation_zoomout_after", r.side_after_zoomout.score_after);
        io::write_attr(w.root(), "orientation_retried", int64_t(r.side_retried_zoomout));
        io::write_attr(w.root(), "orientation_took_local", int64_t(r.side_local_zoomout));
      }
      fmap::write_confidence(w.root(), r.confidence);
      fmap::write_map_target(w.root(), reference.spectrum.mesh);
      w.commit();
      write_text_map(stem + ".map.txt", r.map);  // last: its presence means both files are complete
      log::info(test_path + " -> " + reference_path + " (" + api::method_name(method) + "): " + stem + ".map.txt, " +
                stem + ".map.h5");
    }
    log::info(std::to_string(test_paths.size()) + " maps in " + std::to_string(total.seconds()) + " s");
  });
}
