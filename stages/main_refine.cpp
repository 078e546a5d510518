// rfcorr-refine: ZoomOut refinement of a point map (Melzi et al. 2019), beyond the paper.
#include <algorithm>

#include "api/chain.hpp"
#include "api/steps.hpp"
#include "eval/inputs.hpp"
#include "fmap/map_io.hpp"
#include "fmap/orientation.hpp"
#include "fmap/zoomout.hpp"
#include "io/artifact.hpp"
#include "spectral/spectrum.hpp"
#include "stage/cli.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

using namespace rfcorr;

namespace {

int choose(int argc, char** argv) {
  std::vector<std::string> maps, labels;
  std::string reference, out;
  std::string tie_text = "0.05";
  stage::Cli cli(stage::stage_info("refine"), "choose",
                 "Keeps, of several maps M -> R of one matching (rfcorr-refine's, rfcorr-fmap unsupervised's), the one\n"
                 "its confidence trusts most: among the maps whose confidence is within --tie of the highest, the one\n"
                 "of the lowest distortion. Writes that /map with its confidence, and which map it is (attribute\n"
                 "chosen, the label).");
  cli.add_paths("--map", &maps, "the candidate maps (artifacts whose /map carries a confidence)");
  cli.add_values("--label", &labels, "one name per map, recorded for the one kept (default: map0, map1, ...)");
  cli.add_path("--reference", &reference, "spectrum artifact of R, the mesh the maps go to (recorded in the output)");
  cli.add_value("--tie", &tie_text, "confidences this close to the highest count as equal (default 0.05)");
  cli.add_path("--out", &out, "output map artifact (.h5)");
  return stage::run(cli, argc, argv, [&] {
    double tie = 0;
    try {
      size_t used = 0;
      tie = std::stod(tie_text, &used);
      if (used != tie_text.size() || !(tie >= 0 && tie <= 1)) throw std::invalid_argument("range");
    } catch (const std::exception&) {
      throw UsageError("--tie " + tie_text + ": must be a number in [0, 1]");
    }
    if (!labels.empty() && labels.size() != maps.size())
      throw UsageError("--label: " + std::to_string(labels.size()) + " labels for " + std::to_string(maps.size()) + " maps");
    std::vector<fmap::MapConfidence> confidences(maps.size());
    for (size_t i = 0; i < maps.size(); ++i)
      if (!fmap::read_map_confidence(maps[i], "map", confidences[i]))
        throw InputError(maps[i] + ": its /map carries no confidence (a map of rfcorr-refine, rfcorr-fmap or rfcorr-match)");
    const size_t best = fmap::most_trusted(confidences, tie);
    const std::string name = labels.empty() ? "map" + std::to_string(best) : labels[best];
    const spectral::Spectrum R = spectral::read_spectrum(reference);
    const std::vector<int> map = fmap::read_point_map(maps[best], "map", -1, R.num_vertices());
    for (size_t i = 0; i < maps.size(); ++i)
      log::info((labels.empty() ? "map" + std::to_string(i) : labels[i]) + ": " + fmap::describe(confidences[i]) +
                (i == best ? " (kept)" : ""));
    io::ArtifactWriter w(out, cli.provenance("map", maps));
    fmap::write_point_map(w.root(), "map", map);
    fmap::write_confidence(w.root(), confidences[best]);
    io::write_attr(w.root(), "chosen", name);
    io::write_attr(w.root(), "chosen_index", int64_t(best));
    fmap::write_map_target(w.root(), R.mesh);
    w.commit();
  });
}

}  // namespace

int main(int argc, char** argv) {
  stage::tune_process(argv);
  if (argc > 1 && std::string(argv[1]) == "choose") return choose(argc - 1, argv + 1);
  fmap::ZoomOutOptions options;
  std::string test, reference, map_file, dataset = "map", sym_file, out;
  stage::Cli cli(stage::stage_info("refine"),
                 "Refines a point map M -> R with ZoomOut: alternately the pull-back functional map of the current "
                 "map on the first k eigenpairs and the point map it encodes, k growing from refine.k_start to "
                 "refine.k_end. Writes /map (int32 [|M|]) and /C (the last pull-back map, float64 [k, k]).");
  cli.add_path("--test", &test, "spectrum artifact of the test shape M");
  cli.add_path("--reference", &reference, "spectrum artifact of the reference R");
  cli.add_path("--map", &map_file, "the map to refine: an HDF5 artifact with an int32 dataset (rfcorr-fmap's /map)");
  cli.add_value("--map-dataset", &dataset, "dataset of --map holding the point map (default map)");
  cli.add_path("--sym", &sym_file,
               "symmetry map of the reference (rfcorr-symmetry): keep the side the map's orientation says is right "
               "(refine.orientation, refine.orientation_at)", false);
  cli.add_path("--out", &out, "output artifact (.h5)");
  cli.add_section("refine", &options);
  return stage::run(cli, argc, argv, [&] {
    log::Timer total;
    auto M = spectral::read_spectrum(test);
    auto R = spectral::read_spectrum(reference);
    std::vector<int> T = fmap::read_point_map(map_file, dataset, M.num_vertices(), R.num_vertices());
    std::vector<int> sym;
    if (!sym_file.empty() && options.orientation.mode != fmap::OrientationMode::kNone)
      sym = eval::read_trusted_symmetry(sym_file, R.num_vertices(), options.orientation.max_symmetry_residual);
    const bool orient = !sym.empty();
    api::RefinedZoomOut result = api::refine_map(M, R, T, options, orient ? &sym : nullptr);
    api::ZoomOutMap& zoomed = result.zoomed;
    fmap::RefinedMap refined;
    refined.map = std::move(zoomed.map);
    refined.C = std::move(zoomed.C);
    refined.confidence = result.confidence;
    api::report_confidence(refined.confidence, options.confidence, "refine",
                           test + " -> " + reference + ": the refined map");
    refined.retried = result.retried;
    refined.took_local = result.took_local;
    log::info("ZoomOut " + std::to_string(std::min(options.k_start, zoomed.k_end)) + " -> " +
              std::to_string(zoomed.k_end) + " in " +
              std::to_string(total.seconds()) + " s");
    std::vector<std::string> inputs = {test, reference, map_file};
    if (!sym_file.empty()) inputs.push_back(sym_file);
    refined.oriented = orient;
    refined.before = zoomed.before;
    refined.after = zoomed.after;
    refined.seconds_total = total.seconds();
    io::ArtifactWriter w(out, cli.provenance("map", inputs));
    fmap::write_refined_map(w.root(), refined);
    fmap::write_map_target(w.root(), R.mesh);
    w.commit();
  });
}
