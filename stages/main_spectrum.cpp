// rfcorr-spectrum: mesh -> spectrum artifact (unit-area mesh, lumped mass, first k Laplace-Beltrami
// eigenpairs). docs/artifacts.md describes the output.
#include <sstream>

#include "io/artifact.hpp"
#include "mesh/orient.hpp"
#include "mesh/read.hpp"
#include "mesh/stretch.hpp"
#include "spectral/spectrum.hpp"
#include "stage/cli.hpp"
#include "util/log.hpp"

using namespace rfcorr;

int main(int argc, char** argv) {
  stage::tune_process(argv, /*passive_openmp_wait=*/true);
  std::string mesh_path, out_path, operators_path, stretch;
  spectral::SpectrumOptions options;
  stage::Cli cli(stage::stage_info("spectrum"),
                 "Scales a mesh to unit area and computes the first k eigenpairs of its Laplacian (W phi = lambda A "
                 "phi, lumped mass; cotangent, or the robust Laplacian for degenerate and non-manifold meshes), "
                 "writing them with the mesh and the mass. A point cloud (a file without faces) gets the "
                 "point-cloud Laplacian, and its local triangles are written as its mesh.");
  cli.add_path("--mesh", &mesh_path, "input mesh or point cloud (.off, .ply, .obj, .mat)");
  cli.add_output("--out", &out_path, "output spectrum artifact (.h5)");
  cli.add_output("--operators", &operators_path,
               "also write W and A of the unit-area mesh here (for running another solver on them)", false);
  cli.add_value("--stretch", &stretch,
                "A,B,C: first stretch the shape by these factors along its principal axes (a training copy of another "
                "build; train.augment makes the plans pass it)");
  cli.add_section("spectrum", &options);
  return stage::run(cli, argc, argv, [&] {
    const auto factors = stretch.empty() ? std::array<double, 3>{1, 1, 1} : mesh::parse_stretch(stretch, "--stretch");
    mesh::TriMesh mesh = mesh::read_mesh(mesh_path);
    if (!stretch.empty()) mesh::stretch_along_principal_axes(mesh.V, factors);
    options.laplacian = spectral::resolve_laplacian(mesh, options, mesh_path);
    mesh::OrientationReport oriented;
    if (options.orient) {
      oriented = spectral::orient_input(mesh, options);
      if (oriented.flipped_faces > 0 || oriented.conflicts > 0 || oriented.non_manifold_edges > 0) {
        std::ostringstream m;
        m << mesh_path << ": orientation: " << oriented.flipped_faces << " of " << mesh.num_faces()
          << " faces reversed (" << oriented.reversed_components << " of " << oriented.components
          << " patches turned as a whole, " << oriented.open_components << " open), " << oriented.non_manifold_edges
          << " non-manifold edges, " << oriented.conflicts << " edges left inconsistent";
        log::info(m.str());
      }
    }
    const spectral::LaplacianProblem problem =
        spectral::make_laplacian_problem(mesh, options, mesh_path);
    if (!operators_path.empty()) {
      io::ArtifactWriter ops(operators_path, cli.provenance("operators", {mesh_path}));
      spectral::write_operators(ops.root(), problem);
      ops.commit();
    }
    const spectral::Spectrum spectrum = spectral::solve_spectrum(problem, options, mesh_path);
    const auto& st = spectrum.stats;
    std::ostringstream m;
    m << mesh_path << ": " << spectrum.num_vertices() << " vertices, " << spectrum.num_eigenpairs()
      << " eigenpairs in " << st.factorize_seconds + st.lanczos_seconds + st.eigenvector_seconds
      << " s (factorise " << st.factorize_seconds << " s, " << st.solves << " solves " << st.solve_seconds
      << " s, orthogonalise " << st.orthogonalize_seconds << " s, restarts " << st.restarts << "), lambda_1 = "
      << (spectrum.num_eigenpairs() > 1 ? spectrum.eigenvalues(1) : 0.0) << ", residual " << st.max_residual;
    log::info(m.str());
    io::ArtifactWriter out(out_path, cli.provenance("spectrum", {mesh_path}));
    spectral::write_spectrum(out.root(), spectrum);
    io::write_attr(out.root(), "oriented", int64_t(options.orient));
    io::write_attr(out.root(), "flipped_faces", int64_t(oriented.flipped_faces));
    if (!stretch.empty()) io::write_attr(out.root(), "stretch", mesh::format_stretch(factors));
    out.commit();
  });
}
