// rfcorr-compose: a map A -> B through a reference R from the maps A -> R and B -> R (matching two shapes
// neither of which is the reference; docs/correspondence.md). rfcorr-refine then refines it between A and B.
#include "correspondence/correspondence.hpp"
#include "fmap/map_io.hpp"
#include "spectral/mesh_input.hpp"
#include "io/artifact.hpp"
#include "io/hdf5.hpp"
#include "stage/cli.hpp"
#include "util/error.hpp"

using namespace rfcorr;

int main(int argc, char** argv) {
  stage::tune_process(argv);
  std::string a_path, b_path, reference, out, a_dataset = "map", b_dataset = "map";
  stage::Cli cli(stage::stage_info("compose"),
                 "Composes a map A -> R with the inverse of a map B -> R into a map A -> B: each vertex x of A goes "
                 "to the vertex of B whose image on R lies nearest (in R's coordinates) to x's image. Writes /map "
                 "(int32 [|A|]).");
  cli.add_path("--map", &a_path, "the map A -> R (an HDF5 artifact with an int32 point map, e.g. rfcorr-fmap's)");
  cli.add_value("--map-dataset", &a_dataset, "dataset of --map holding the point map (default map)");
  cli.add_path("--inverse", &b_path, "the map B -> R whose inverse is applied");
  cli.add_value("--inverse-dataset", &b_dataset, "dataset of --inverse holding the point map (default map)");
  cli.add_path("--reference", &reference, "the reference R (mesh file or spectrum artifact)");
  cli.add_path("--out", &out, "output artifact (.h5)");
  return stage::run(cli, argc, argv, [&] {
    const mesh::TriMesh R = spectral::load_mesh(reference);
    const std::vector<int> a = fmap::read_point_map(a_path, a_dataset), b = fmap::read_point_map(b_path, b_dataset);
    const std::vector<int> ab = correspondence::compose_through(a, b, R.V);
    io::ArtifactWriter w(out, cli.provenance("map", {a_path, b_path, reference}));
    fmap::write_point_map(w.root(), "map", ab);
    w.commit();
  });
}
