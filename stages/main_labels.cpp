// rfcorr-labels: the forest's labels of a training shape that does not share the reference's mesh, from
// correspondence files (docs/correspondence.md): for each vertex of the shape, a vertex of the reference.
// Writes a text labelling for rfcorr-train --labels (one label per line, 0-based, -1 = unlabelled).

#include "correspondence/correspondence.hpp"
#include "geodesic/mesh_input.hpp"
#include "io/output.hpp"
#include "mesh/read.hpp"
#include "stage/cli.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

using namespace rfcorr;

namespace {

// Through io::TextOutput: a temporary of this process, a checked close, the rename at the end of the call.
void write_labels(const std::string& path, const std::vector<int>& labels) {
  io::TextOutput out(path);
  out << "# rfcorr-labels: label (0-based vertex of the reference) of each vertex, -1 = unlabelled\n";
  for (int l : labels) out << l << "\n";
  out.commit();
}

}  // namespace

int main(int argc, char** argv) {
  stage::tune_process(argv);
  std::string mesh_path, reference_path, points_path, reference_points_path, pairs_path, out_path;
  correspondence::LabelsOptions section;
  stage::Cli cli(stage::stage_info("labels"),
                 "Labels each vertex of a training shape by a vertex of the reference (the forest's label set) from "
                 "correspondence files: the two shapes' common-point files (line k of each names its vertex at "
                 "common point k) or a file of 'shape-vertex reference-vertex' pairs. A vertex named by several "
                 "points takes the first; vertices named by none follow labels.uncovered. Output: one label per "
                 "line, 0-based, -1 = unlabelled (rfcorr-train --labels with train.label_base 0).");
  cli.add_path("--mesh", &mesh_path, "the training shape (mesh file or spectrum artifact)");
  cli.add_path("--reference", &reference_path, "the reference shape (mesh or spectrum), for the range checks");
  cli.add_path("--points", &points_path, "the training shape's common points (e.g. FAUST_r NAME.vts)", false);
  cli.add_path("--reference-points", &reference_points_path, "the reference's common points", false);
  cli.add_path("--pairs", &pairs_path, "'shape-vertex reference-vertex' pairs, instead of common points", false);
  cli.add_path("--out", &out_path, "output labelling (text)");
  cli.add_section("labels", &section);
  return stage::run(cli, argc, argv, [&] {
    const bool points = !points_path.empty() || !reference_points_path.empty();
    if (points == !pairs_path.empty())
      throw UsageError("give --points and --reference-points, or --pairs");
    if (points && (points_path.empty() || reference_points_path.empty()))
      throw UsageError("--points and --reference-points go together");
    // A shape may be a point cloud (a file without faces): its labels need its points only.
    auto load_shape = [](const std::string& path) {
      if (!geodesic::is_hdf5_path(path)) {
        mesh::TriMesh m = mesh::read_mesh(path);
        if (m.is_point_cloud()) {
          if (!m.V.allFinite()) throw InputError(path, "", "a point cloud with non-finite coordinates");
          return m;
        }
      }
      return geodesic::load_mesh(path);
    };
    const mesh::TriMesh shape = load_shape(mesh_path);
    const int num_reference = load_shape(reference_path).num_vertices();
    correspondence::PointPairs pairs;
    if (points) {
      const auto a = correspondence::read_common_points(points_path, shape.num_vertices(), section.base);
      const auto r = correspondence::read_common_points(reference_points_path, num_reference, section.base, long(a.size()));
      pairs = correspondence::pair_common_points(a, r, {}, points_path, reference_points_path);
    } else {
      pairs = correspondence::read_vertex_pairs(pairs_path, shape.num_vertices(), num_reference, section.base);
    }
    std::vector<int> labels = correspondence::labels_from_pairs(pairs, shape.num_vertices());
    int covered = 0;
    for (int l : labels) covered += l >= 0;
    int filled = section.uncovered == correspondence::Uncovered::kNearest ? correspondence::fill_from_nearest(shape, labels) : 0;
    log::info(std::to_string(covered) + " of " + std::to_string(shape.num_vertices()) + " vertices named by " +
              std::to_string(pairs.size()) + " correspondences; " + std::to_string(filled) +
              " labelled from the nearest named vertex, " +
              std::to_string(shape.num_vertices() - covered - filled) + " unlabelled");
    write_labels(out_path, labels);
  });
}
