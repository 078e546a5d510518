#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>

#include "io/artifact.hpp"
#include "mesh/geometry.hpp"
#include "mesh/read.hpp"
#include "spectral/spectrum.hpp"
#include "spectral_test_util.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;

namespace {

spectral::SpectrumOptions options_with_k(int k) {
  spectral::SpectrumOptions o;
  o.num_eigenpairs = k;
  return o;
}

std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

io::Provenance provenance(const std::string& kind) { return {kind, "rfcorr-test", nlohmann::json::object(), {}}; }

/// Same eigenvalues and, column by column, the same eigenvectors up to sign after applying `perm` to b's rows.
void check_same_spectrum(const spectral::Spectrum& a, const spectral::Spectrum& b, const Eigen::VectorXi& perm,
                         double tolerance) {
  REQUIRE(a.num_eigenpairs() == b.num_eigenpairs());
  for (int i = 1; i < a.num_eigenpairs(); ++i) CHECK(b.eigenvalues(i) == Approx(a.eigenvalues(i)).epsilon(tolerance));
  for (int i = 0; i < a.num_eigenpairs(); ++i) {
    Eigen::VectorXd bi(a.num_vertices());
    for (int v = 0; v < a.num_vertices(); ++v) bi(perm(v)) = b.eigenvectors(v, i);
    const double sign = a.eigenvectors.col(i).dot(bi) > 0 ? 1 : -1;
    INFO("eigenvector " << i);
    CHECK((a.eigenvectors.col(i) - sign * bi).cwiseAbs().maxCoeff() < 1e3 * tolerance);
  }
}

}  // namespace

TEST_CASE("the spectrum is of the unit-area mesh and records the scale", "[spectral]") {
  const mesh::TriMesh m = test::rigidly_moved(test::perturbed(test::icosphere(3), 0.05, 7), 3.5, 8);
  const spectral::Spectrum s = spectral::compute_spectrum(m, options_with_k(20), "moved.off");
  CHECK(mesh::surface_area(s.mesh) == Approx(1).epsilon(1e-12));
  CHECK(s.mass.sum() == Approx(1).epsilon(1e-12));
  CHECK(s.area == Approx(mesh::surface_area(m)).epsilon(1e-12));
  CHECK(s.scale == Approx(1 / std::sqrt(s.area)).epsilon(1e-12));
  CHECK((s.mesh.V / s.scale - m.V).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(s.mesh.F == m.F);
  CHECK(s.num_components == 1);
  CHECK(s.eigenvalues.size() == 20);
  CHECK(s.eigenvectors.rows() == m.num_vertices());
}

TEST_CASE("the spectrum is invariant to rigid motion and uniform scale, and equivariant to renumbering",
          "[spectral]") {
  const mesh::TriMesh m = test::perturbed(test::icosphere(3), 0.05, 9);
  const spectral::Spectrum ref = spectral::compute_spectrum(m, options_with_k(20), "ref.off");
  const Eigen::VectorXi identity = Eigen::VectorXi::LinSpaced(m.num_vertices(), 0, m.num_vertices() - 1);
  SECTION("rigid motion and scale") {
    const auto moved = spectral::compute_spectrum(test::rigidly_moved(m, 0.01, 10), options_with_k(20), "moved.off");
    check_same_spectrum(ref, moved, identity, 1e-9);
  }
  SECTION("vertex renumbering") {
    const Eigen::VectorXi perm = test::random_permutation(m.num_vertices(), 11);
    const auto renum = spectral::compute_spectrum(test::renumbered(m, perm), options_with_k(20), "renum.off");
    // new vertex v is old vertex perm(v)
    check_same_spectrum(ref, renum, perm, 1e-9);
  }
}

namespace {

// `m` with a small closed tetrahedron (edge `edge`) beside the vertex `near`, pushed outward by `gap`: a
// separate component, as marching cubes leaves islands.
mesh::TriMesh with_speck(const mesh::TriMesh& m, int near, double edge, double gap) {
  mesh::TriMesh out;
  const int n = m.num_vertices();
  out.V.resize(n + 4, 3);
  out.V.topRows(n) = m.V;
  const Eigen::RowVector3d c = m.V.row(near) * (1 + gap);
  const Eigen::Matrix<double, 4, 3> t = (Eigen::Matrix<double, 4, 3>() << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1)
                                            .finished() * (edge / std::sqrt(8.0));
  for (int i = 0; i < 4; ++i) out.V.row(n + i) = c + t.row(i);
  out.F.resize(m.num_faces() + 4, 3);
  out.F.topRows(m.num_faces()) = m.F;
  const int tf[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  for (int f = 0; f < 4; ++f)
    for (int j = 0; j < 3; ++j) out.F(m.num_faces() + f, j) = n + tf[f][j];
  return out;
}

}  // namespace

TEST_CASE("a speck of a surface gets no eigenpairs: its vertices take their nearest vertex's values",
          "[spectral]") {
  const mesh::TriMesh sphere = test::perturbed(test::icosphere(3), 0.02, 21);
  const int near = 17, n = sphere.num_vertices();
  const mesh::TriMesh specked = with_speck(sphere, near, 0.01, 0.01);
  const double share = 1 - mesh::surface_area(sphere) / mesh::surface_area(specked);
  REQUIRE(share > 0);
  REQUIRE(share < 1e-4);
  const spectral::Spectrum alone = spectral::compute_spectrum(sphere, options_with_k(20), "sphere.off");
  SECTION("below spectrum.min_component_share: the sphere's own spectrum") {
    const spectral::Spectrum s = spectral::compute_spectrum(specked, options_with_k(20), "specked.off");
    CHECK(s.num_components == 1);
    CHECK(s.small_component_vertices == 4);
    CHECK(std::abs(s.eigenvalues(0)) < 1e-8);
    // The same surface at a (1 - share) of unit area: eigenvalues larger by 1 / (1 - share).
    for (int i = 1; i < 20; ++i) CHECK(s.eigenvalues(i) * (1 - share) == Approx(alone.eigenvalues(i)).epsilon(1e-8));
    const Eigen::VectorXi identity = Eigen::VectorXi::LinSpaced(n, 0, n - 1);
    spectral::Spectrum sphere_part = s;
    sphere_part.mesh = sphere;
    sphere_part.eigenvectors = s.eigenvectors.topRows(n) * std::sqrt(1 - share);
    sphere_part.eigenvalues = s.eigenvalues * (1 - share);
    check_same_spectrum(alone, sphere_part, identity, 1e-7);
    for (int i = n; i < n + 4; ++i) CHECK(s.eigenvectors.row(i) == s.eigenvectors.row(near));
  }
  SECTION("spectrum.min_component_share = 0: a zero eigenvalue for the speck") {
    spectral::SpectrumOptions o = options_with_k(20);
    o.min_component_share = 0;
    const spectral::Spectrum s = spectral::compute_spectrum(specked, o, "specked.off");
    CHECK(s.num_components == 2);
    CHECK(s.small_component_vertices == 0);
    CHECK(std::abs(s.eigenvalues(1)) < 1e-8);
  }
  SECTION("a component above the share keeps its eigenpairs") {
    mesh::TriMesh two = with_speck(sphere, near, 0.01, 0.01);
    two.V.bottomRows(4) = two.V.bottomRows(4) * 1.0;  // the same speck, grown to a third of the area
    const Eigen::RowVector3d c = two.V.bottomRows(4).colwise().mean();
    for (int i = n; i < n + 4; ++i) two.V.row(i) = c + (two.V.row(i) - c) * 300.0;
    const spectral::Spectrum s = spectral::compute_spectrum(two, options_with_k(20), "two.off");
    CHECK(s.num_components == 2);
    CHECK(s.small_component_vertices == 0);
  }
}

TEST_CASE("a spectrum survives writing and reading, eigenvectors as float32", "[spectral]") {
  const spectral::Spectrum s =
      spectral::compute_spectrum(test::perturbed(test::icosphere(2), 0.05, 12), options_with_k(12), "s.off");
  const auto dir = test::scratch_dir("spectrum_io");
  const std::string path = (dir / "s.h5").string();
  {
    io::ArtifactWriter w(path, provenance("spectrum"));
    spectral::write_spectrum(w.root(), s);
    w.commit();
  }
  const spectral::Spectrum r = spectral::read_spectrum(path);
  CHECK(r.mesh.V == s.mesh.V);
  CHECK(r.mesh.F == s.mesh.F);
  CHECK(r.scale == s.scale);
  CHECK(r.area == s.area);
  CHECK(r.num_components == 1);
  CHECK(r.eigenvalues == s.eigenvalues);
  CHECK(r.mass == s.mass);
  CHECK(r.eigenvectors == s.eigenvectors.cast<float>().cast<double>());
  // float32 keeps the basis A-orthonormal to ~1e-7.
  const Eigen::MatrixXd G = r.eigenvectors.transpose() * r.mass.asDiagonal() * r.eigenvectors;
  CHECK((G - Eigen::MatrixXd::Identity(12, 12)).cwiseAbs().maxCoeff() < 1e-6);
  {
    auto f = io::File::open_read(path);
    H5T_class_t cls;
    hid_t ds = H5Dopen2(f.root().id(), "eigenvectors", H5P_DEFAULT);
    hid_t type = H5Dget_type(ds);
    cls = H5Tget_class(type);
    CHECK(cls == H5T_FLOAT);
    CHECK(H5Tget_size(type) == 4);
    H5Tclose(type);
    H5Dclose(ds);
  }
}

TEST_CASE("malformed spectrum files are input errors naming the file and dataset", "[spectral]") {
  const auto dir = test::scratch_dir("spectrum_bad");
  const spectral::Spectrum s =
      spectral::compute_spectrum(test::perturbed(test::icosphere(1), 0.05, 13), options_with_k(5), "s.off");
  auto write = [&](const std::string& name, const std::string& kind, const std::function<void(spectral::Spectrum&)>& edit) {
    spectral::Spectrum copy = s;
    edit(copy);
    const std::string path = (dir / name).string();
    io::ArtifactWriter w(path, provenance(kind));
    spectral::write_spectrum(w.root(), copy);
    w.commit();
    return path;
  };
  const auto wrong_kind = write("kind.h5", "wks", [](spectral::Spectrum&) {});
  CHECK_THAT(input_error_of([&] { spectral::read_spectrum(wrong_kind); }),
             Catch::Contains("kind.h5") && Catch::Contains("spectrum"));
  const auto nan = write("nan.h5", "spectrum", [](spectral::Spectrum& c) { c.eigenvectors(3, 2) = NAN; });
  CHECK_THAT(input_error_of([&] { spectral::read_spectrum(nan); }),
             Catch::Contains("nan.h5") && Catch::Contains("eigenvectors"));
  const auto unordered = write("order.h5", "spectrum", [](spectral::Spectrum& c) { std::swap(c.eigenvalues(1), c.eigenvalues(3)); });
  CHECK_THAT(input_error_of([&] { spectral::read_spectrum(unordered); }),
             Catch::Contains("order.h5") && Catch::Contains("eigenvalues"));
  const auto short_mass = write("mass.h5", "spectrum", [](spectral::Spectrum& c) { c.mass.conservativeResize(3); });
  CHECK_THAT(input_error_of([&] { spectral::read_spectrum(short_mass); }),
             Catch::Contains("mass.h5") && Catch::Contains("mass"));
  const auto bad_face = write("face.h5", "spectrum", [](spectral::Spectrum& c) { c.mesh.F(0, 0) = 1000; });
  CHECK_THAT(input_error_of([&] { spectral::read_spectrum(bad_face); }),
             Catch::Contains("face.h5") && Catch::Contains("faces"));
}

TEST_CASE("bad meshes get their errors from compute_spectrum", "[spectral]") {
  const mesh::TriMesh sphere = test::icosphere(1);  // 42 vertices
  CHECK_THAT(input_error_of([&] { spectral::compute_spectrum(sphere, options_with_k(42), "small.off"); }),
             Catch::Contains("small.off") && Catch::Contains("42 vertices") && Catch::Contains("too few"));
  mesh::TriMesh nan = sphere;
  nan.V(3, 0) = std::numeric_limits<double>::infinity();
  CHECK_THAT(input_error_of([&] { spectral::compute_spectrum(nan, options_with_k(5), "inf.off"); }),
             Catch::Contains("inf.off"));
  mesh::TriMesh flat = sphere;
  flat.V.setZero();
  auto cotangent = options_with_k(5);
  cotangent.laplacian = spectral::LaplacianType::kCotangent;
  CHECK_THAT(input_error_of([&] { spectral::compute_spectrum(flat, cotangent, "flat.off"); }),
             Catch::Contains("flat.off") && Catch::Contains("zero area"));
  // auto takes the robust Laplacian for zero-area faces, which still has nothing to stand on: every vertex
  // is one point of no area.
  CHECK_THAT(input_error_of([&] { spectral::compute_spectrum(flat, options_with_k(5), "flat.off"); }),
             Catch::Contains("flat.off") && Catch::Contains("mass is zero"));
  const mesh::TriMesh two = test::two_copies(sphere, 3);
  auto o = options_with_k(5);
  const auto warned = spectral::compute_spectrum(two, o, "two.off");
  CHECK(warned.num_components == 2);
  CHECK(std::abs(warned.eigenvalues(1)) < 1e-8);
  o.disconnected = spectral::Disconnected::kError;
  CHECK_THAT(input_error_of([&] { spectral::compute_spectrum(two, o, "two.off"); }),
             Catch::Contains("two.off") && Catch::Contains("2 connected components"));
  // Another value is refused when the config is read, with the accepted names.
  auto set = config::bind("spectrum", &o);
  CHECK_THROWS_WITH(set.apply_text("disconnected", "ignore", "--set"),
                    Catch::Contains("spectrum.disconnected = \"ignore\": must be one of warn | error"));
  CHECK(o.disconnected == spectral::Disconnected::kError);
}

TEST_CASE("TOSCA wolf0: residuals, orthonormality, and the same spectrum from its .mat twin", "[spectral][data]") {
  RFCORR_REQUIRE_DATA("tosca/wolf0.off");
  RFCORR_REQUIRE_DATA("tosca_mat/wolf0.mat");
  const std::string off = test::data_file("tosca/wolf0.off").string();
  const spectral::Spectrum s = spectral::compute_spectrum(mesh::read_mesh(off), {}, off);
  REQUIRE(s.num_eigenpairs() == 100);
  CHECK(std::abs(s.eigenvalues(0)) < 1e-8);
  CHECK(s.eigenvalues(1) > 1);
  CHECK(s.stats.max_residual < 1e-9);
  const spectral::SparseMatrix W = spectral::cotangent_stiffness(s.mesh);
  const Eigen::MatrixXd R = W * s.eigenvectors - s.mass.asDiagonal() * s.eigenvectors * s.eigenvalues.asDiagonal();
  CHECK(R.norm() < 1e-8 * s.eigenvalues(99));
  const Eigen::MatrixXd G = s.eigenvectors.transpose() * s.mass.asDiagonal() * s.eigenvectors;
  CHECK((G - Eigen::MatrixXd::Identity(100, 100)).cwiseAbs().maxCoeff() < 1e-10);
  // The .mat file holds the coordinates the OFF rounds to 5 decimals: eigenvalues within 1e-4 relative.
  const std::string mat = test::data_file("tosca_mat/wolf0.mat").string();
  const spectral::Spectrum t = spectral::compute_spectrum(mesh::read_mesh(mat), {}, mat);
  for (int i = 1; i < 100; ++i) CHECK(t.eigenvalues(i) == Approx(s.eigenvalues(i)).epsilon(1e-4));
}

TEST_CASE("scipy's eigsh on our exported operators finds our eigenvalues (peer check)", "[spectral][peer]") {
  if (std::system("/usr/bin/python3 -c 'import h5py, scipy.sparse.linalg' 2>/dev/null") != 0) {
    std::cout << "RFCORR-SKIP: /usr/bin/python3 with h5py and scipy is not installed\n";
    return;
  }
  const auto dir = test::scratch_dir("spectrum_peer");
  const mesh::TriMesh m = test::perturbed(test::icosphere(3), 0.05, 14);
  const auto problem = spectral::make_laplacian_problem(m, spectral::MassType::kBarycentric, "peer.off");
  const spectral::Spectrum s = spectral::solve_spectrum(problem, options_with_k(30), "peer.off");
  const std::string ops = (dir / "ops.h5").string();
  {
    io::ArtifactWriter w(ops, provenance("operators"));
    spectral::write_operators(w.root(), problem);
    w.commit();
  }
  const auto script = dir / "eigsh.py";
  std::ofstream(script) << "import h5py, numpy as np, scipy.sparse as sp, scipy.sparse.linalg as sla, sys\n"
                           "f = h5py.File(sys.argv[1], 'r'); g = f['stiffness']; n = int(g.attrs['shape'][0])\n"
                           "W = sp.csr_matrix((g['data'][()], g['indices'][()], g['indptr'][()]), shape=(n, n))\n"
                           "A = sp.diags(f['mass'][()])\n"
                           "w = np.sort(sla.eigsh(W, k=30, M=A, sigma=-0.01, which='LM')[0])\n"
                           "print(' '.join(repr(x) for x in w))\n";
  const auto out = dir / "out.txt";
  REQUIRE(std::system(("/usr/bin/python3 '" + script.string() + "' '" + ops + "' > '" + out.string() + "'").c_str()) == 0);
  std::ifstream in(out);
  std::vector<double> peer;
  double x;
  while (in >> x) peer.push_back(x);
  REQUIRE(peer.size() == 30);
  CHECK(std::abs(peer[0]) < 1e-8);
  for (int i = 1; i < 30; ++i) CHECK(s.eigenvalues(i) == Approx(peer[size_t(i)]).epsilon(1e-9));
}
