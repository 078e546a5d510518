// rfcorr-geodesics: geodesic distance maps from a set of source vertices to every vertex.
#include <cmath>

#include "geodesic/exact.hpp"
#include "geodesic/heat.hpp"
#include "spectral/mesh_input.hpp"
#include "geodesic/solver.hpp"
#include "io/artifact.hpp"
#include "io/output.hpp"
#include "sampling/index_list.hpp"
#include "spectral/spectrum.hpp"
#include "stage/cli.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

using namespace rfcorr;

int main(int argc, char** argv) {
  stage::tune_process(argv);
  stage::Cli cli(stage::stage_info("geodesics"),
                 "Distance maps from source vertices to every vertex, exact (CGAL shortest paths) or by the heat\n"
                 "method. Writes a 'geodesics' artifact: /distances float32 [S, #V] (+inf where a vertex cannot\n"
                 "be reached from the source), /sources int32 [S], /unreachable int64 [S].");
  std::string mesh_path, sources_path, out_path;
  geodesic::GeodesicsOptions options;
  cli.add_path("--mesh", &mesh_path, "mesh file (OFF, PLY, OBJ, MAT) or spectrum artifact (.h5)");
  cli.add_path("--sources", &sources_path, "source vertices: an fps artifact (.h5) or a text file of 0-based indices");
  cli.add_output("--out", &out_path, "output artifact (.h5)");
  cli.add_section("geodesics", &options);
  return stage::run(cli, argc, argv, [&] {
    const geodesic::Method method = options.method;
    if (method != geodesic::Method::kHeat)
      spectral::refuse_point_cloud(mesh_path, "geodesics.method = " + geodesic::method_name(method) + " (CGAL)",
                                   "use geodesics.method = heat");
    mesh::TriMesh mesh = spectral::load_mesh(mesh_path);
    std::vector<int> sources = sampling::read_samples(sources_path, mesh, mesh_path);
    if (sources.empty()) throw InputError(sources_path, "", "no source vertices");
    // Held as double while computed, written as float32.
    io::check_output_size(8.0 * double(sources.size()) * double(mesh.num_vertices()),
                          "the distance maps (" + std::to_string(sources.size()) + " sources x " +
                              std::to_string(mesh.num_vertices()) + " vertices, in memory as double)",
                          "the number of --sources");

    log::Timer timer;
    auto solver = geodesic::make_solver(mesh, method, options.heat);
    const double setup = timer.seconds();
    if (auto* exact = dynamic_cast<const geodesic::ExactSolver*>(solver.get()))
      log::info("half-edge mesh: " + exact->repair_summary());
    timer.reset();
    Eigen::MatrixXd d = solver->distances(sources);
    const double query = timer.seconds();
    log::info(geodesic::method_name(method) + ": set-up " + std::to_string(setup) + " s, " +
              std::to_string(sources.size()) + " sources in " + std::to_string(query) + " s (" +
              std::to_string(1e3 * query / double(sources.size())) + " ms per source)");

    std::vector<long> unreachable = geodesic::count_unreachable(d);
    Eigen::Matrix<int64_t, Eigen::Dynamic, 1> unreachable_v(Eigen::Index(unreachable.size()));
    long worst = 0;
    for (size_t s = 0; s < unreachable.size(); ++s) {
      unreachable_v[Eigen::Index(s)] = unreachable[s];
      worst = std::max(worst, unreachable[s]);
    }
    if (worst > 0)
      log::warn(mesh_path + ": up to " + std::to_string(worst) + " of " + std::to_string(mesh.num_vertices()) +
                " vertices cannot be reached from a source (another component); their distance is +inf and "
                "/unreachable counts them per source");

    io::ArtifactWriter writer(out_path, cli.provenance("geodesics", {mesh_path, sources_path}));
    io::write_matrix(writer.root(), "distances", d.transpose().cast<float>().eval());
    Eigen::VectorXi src = Eigen::Map<const Eigen::VectorXi>(sources.data(), Eigen::Index(sources.size()));
    io::write_vector(writer.root(), "sources", src);
    io::write_vector(writer.root(), "unreachable", unreachable_v);
    io::write_attr(writer.root(), "method", geodesic::method_name(method));
    io::write_attr(writer.root(), "num_vertices", int64_t(mesh.num_vertices()));
    io::write_attr(writer.root(), "setup_seconds", setup);
    io::write_attr(writer.root(), "query_seconds", query);
    if (auto* heat = dynamic_cast<const geodesic::HeatSolver*>(solver.get()))
      io::write_attr(writer.root(), "heat_time_step", heat->time_step());
    writer.commit();
  });
}
