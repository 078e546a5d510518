#include <catch2/catch.hpp>

#include "spectral/mesh_input.hpp"
#include "geodesic/shapes.hpp"
#include "io/artifact.hpp"
#include "mesh/write.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;

TEST_CASE("the mesh input is a mesh file or the mesh of a spectrum artifact", "[geodesic]") {
  auto dir = test::scratch_dir("mesh_input");
  auto sphere = test::icosphere(1);
  // The spectrum stage's layout: /mesh/vertices float64 [n,3], /mesh/faces int32 [m,3].
  {
    io::ArtifactWriter w((dir / "spectrum.h5").string(), io::Provenance{"spectrum", "test", {}, {}});
    auto [h, g] = w.root().create_group("mesh");
    io::write_matrix(g, "vertices", sphere.V);
    io::write_matrix(g, "faces", sphere.F);
    w.commit();
  }
  auto from_h5 = spectral::load_mesh((dir / "spectrum.h5").string());
  CHECK(from_h5.V == sphere.V);
  CHECK(from_h5.F == sphere.F);
  mesh::write_off((dir / "sphere.off").string(), sphere);
  auto from_off = spectral::load_mesh((dir / "sphere.off").string());
  CHECK((from_off.V - sphere.V).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(from_off.F == sphere.F);
  // Another artifact kind is named in the error.
  {
    io::ArtifactWriter w((dir / "fps.h5").string(), io::Provenance{"fps", "test", {}, {}});
    w.commit();
  }
  CHECK_THROWS_AS(spectral::load_mesh((dir / "fps.h5").string()), InputError);
}
