// rfcorr-labels: the forest's labels of a training shape that does not share the reference's mesh, from
// correspondence files (docs/correspondence.md): for each vertex of the shape, a vertex of the reference.
// Writes a text labelling for rfcorr-train --labels (one label per line, 0-based, -1 = unlabelled).

#include "api/steps.hpp"
#include "correspondence/correspondence.hpp"
#include "stage/cli.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

using namespace rfcorr;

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
    const mesh::TriMesh shape = api::read_labelled_shape(mesh_path);
    const int num_reference = api::read_labelled_shape(reference_path).num_vertices();
    const correspondence::PointPairs pairs = api::read_correspondence(
        {points_path, reference_points_path, pairs_path}, shape.num_vertices(), num_reference, section);
    api::write_labelling(out_path, api::labels_from_correspondence(shape, pairs, section, mesh_path), cli.program());
  });
}
