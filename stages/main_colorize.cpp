// rfcorr-colorize: a point map M -> R shown as a pair of coloured meshes (paper Fig. 1): R coloured by
// position, each vertex of M in the colour of its image.
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "eval/colorize.hpp"
#include "eval/colorize_html.hpp"
#include "eval/inputs.hpp"
#include "spectral/mesh_input.hpp"
#include "mesh/write.hpp"
#include "stage/cli.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {

// Both files go through io::OutputFile: written under temporary names and renamed only once both are
// complete (stage::run commits them in the order they were written), so that a failed run leaves neither file
// under its final name; the test shape's file is renamed last, so its presence means the pair is complete (the
// generated Makefiles rely on it).
void write_pair(const std::string& out_test, const mesh::TriMesh& M, const std::string& out_reference,
                const mesh::TriMesh& R, const eval::ColoredPair& colors) {
  mesh::write_ply(out_reference, R, colors.reference);
  mesh::write_ply(out_test, M, colors.test);
}

}  // namespace

int main(int argc, char** argv) {
  stage::tune_process(argv);
  std::string test, reference, map_file, dataset = "map", out_test, out_reference, out_html, title;
  stage::Cli cli(
      stage::stage_info("colorize"),
      "Shows a point map T: M -> R as two coloured meshes (binary PLY with per-vertex RGB, as in the paper's\n"
      "Fig. 1): each vertex of the reference R is coloured by its position (x, y, z normalised to R's bounding\n"
      "box -> red, green, blue), each vertex m of the test shape M gets the colour of T(m). A good map paints\n"
      "the same body part in the same colour on both shapes; a left/right flip shows as swapped colours.\n"
      "Coordinates are those of the inputs (a spectrum artifact's mesh is scaled to unit area).\n"
      "With --html, also (or instead) one self-contained HTML page with both shapes side by side in those\n"
      "colours: drag to turn them, hover a vertex to see its image; three.js is inlined, the page opens offline.");
  cli.add_path("--test", &test, "the test shape M: spectrum artifact (.h5) or mesh file");
  cli.add_path("--reference", &reference, "the reference R: spectrum artifact (.h5) or mesh file");
  cli.add_path("--map", &map_file,
               "the point map M -> R: HDF5 artifact with an int32 dataset (rfcorr-fmap's /map or /map_forest, "
               "rfcorr-refine's /map), or text with one 0-based index per line");
  cli.add_value("--map-dataset", &dataset, "dataset of an HDF5 --map holding the point map (default map)");
  cli.add_path("--out-test", &out_test, "output: M with its colours (.ply)", false);
  cli.add_path("--out-reference", &out_reference, "output: R with its colours (.ply)", false);
  cli.add_output("--html", &out_html, "output: the viewer page (.html)", false);
  cli.add_value("--title", &title, "the viewer page's title (default: the test and reference names)");
  return stage::run(cli, argc, argv, [&] {
    if (out_test.empty() != out_reference.empty())
      throw UsageError("give both --out-test and --out-reference (the PLY pair), or neither");
    if (out_test.empty() && out_html.empty())
      throw UsageError("nothing to write: give --out-test and --out-reference (PLY pair) and/or --html");
    if (!out_test.empty() && fs::absolute(out_test).lexically_normal() == fs::absolute(out_reference).lexically_normal())
      throw UsageError("--out-test and --out-reference name the same file: " + out_test);
    const mesh::TriMesh M = spectral::load_mesh(test), R = spectral::load_mesh(reference);
    const eval::VertexMap T = eval::read_map(map_file, R.num_vertices(), 0, dataset);
    if (int(T.size()) != M.num_vertices())
      throw InputError(map_file, spectral::is_hdf5_path(map_file) ? "/" + dataset : "",
                       "has " + std::to_string(T.size()) + " entries, but the test shape " + test + " has " +
                           std::to_string(M.num_vertices()) + " vertices (one entry per vertex of M)");
    if (!out_html.empty()) {
      eval::write_viewer_page(out_html, M, R, T, title.empty() ? test + " -> " + reference : title);
      log::info("viewer page of " + std::to_string(M.num_vertices()) + " + " + std::to_string(R.num_vertices()) +
                " vertices -> " + out_html);
    }
    if (out_test.empty()) return;
    write_pair(out_test, M, out_reference, R, eval::colorize_pair(M, R, T));
    log::info("coloured " + std::to_string(M.num_vertices()) + " + " + std::to_string(R.num_vertices()) +
              " vertices -> " + out_test + ", " + out_reference);
  });
}
