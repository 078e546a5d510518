// rfcorr-fps: farthest point samples of a mesh (paper Sec. 3.1), in the order they were taken.
#include "api/steps.hpp"
#include "spectral/mesh_input.hpp"
#include "io/artifact.hpp"
#include "sampling/fps.hpp"
#include "sampling/index_list.hpp"
#include "spectral/spectrum.hpp"
#include "stage/cli.hpp"
#include "util/log.hpp"

using namespace rfcorr;

int main(int argc, char** argv) {
  stage::tune_process(argv);
  stage::Cli cli(stage::stage_info("fps"),
                 "Farthest point sampling of a mesh's vertices: Euclidean (the paper's choice) or geodesic.\n"
                 "Writes an 'fps' artifact: /samples int32 [S] in the order taken, /radius float64 [S].");
  std::string mesh_path, out_path;
  sampling::FpsOptions options;
  cli.add_path("--mesh", &mesh_path, "mesh file (OFF, PLY, OBJ, MAT) or spectrum artifact (.h5)");
  cli.add_output("--out", &out_path, "output artifact (.h5)");
  cli.add_section("fps", &options);
  return stage::run(cli, argc, argv, [&] {
    if (options.metric == sampling::Metric::kGeodesic && options.geodesic_method != geodesic::Method::kHeat)
      spectral::refuse_point_cloud(mesh_path,
                                   "fps.geodesic_method = " + geodesic::method_name(options.geodesic_method) + " (CGAL)",
                                   "use fps.geodesic_method = heat or fps.metric = euclidean");
    mesh::TriMesh mesh = spectral::load_mesh(mesh_path);
    log::Timer timer;
    const sampling::FpsResult fps = api::farthest_points(mesh, options);
    const std::string& metric = config::enum_name(sampling::metric_names(), options.metric);
    log::info(std::to_string(fps.samples.size()) + " samples (" + metric + ") in " +
              std::to_string(timer.seconds()) + " s; covering radius " +
              std::to_string(fps.samples.size() > 1 ? fps.radius.back() : 0.0));
    io::ArtifactWriter writer(out_path, cli.provenance("fps", {mesh_path}));
    Eigen::VectorXi samples = Eigen::Map<const Eigen::VectorXi>(fps.samples.data(), Eigen::Index(fps.samples.size()));
    Eigen::VectorXd radius = Eigen::Map<const Eigen::VectorXd>(fps.radius.data(), Eigen::Index(fps.radius.size()));
    io::write_vector(writer.root(), "samples", samples);
    io::write_vector(writer.root(), "radius", radius);
    io::write_attr(writer.root(), "metric", metric);
    sampling::write_sampled_mesh(writer.root(), mesh);  // checked where the samples are read
    writer.commit();
  });
}
