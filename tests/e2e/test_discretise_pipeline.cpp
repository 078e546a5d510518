// faust_r-discretisation in small (pipelines/faust_r-discretisation-quick.json): rfcorr-discretise-dataset
// meshes two FAUST_r test shapes in every variant, checked against brute force; then the variants through plan,
// labels, forest, maps to the reference, pairs and evaluation, one curve per variant and method.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <sstream>

#include "correspondence/correspondence.hpp"
#include "discretise/variants.hpp"
#include "mesh/read.hpp"
#include "pipeline/summary.hpp"
#include "test_support.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {

const char* kShapes[] = {"tr_reg_080", "tr_reg_081"};

// The variants of tr_reg_080 and tr_reg_081 into DIR/data/faust_r_discretised; the tool's exit code.
int make_dataset(const fs::path& dir, const std::string& variants) {
  const fs::path tool = fs::path(RFCORR_EXPERIMENTS_DIR) / "rfcorr-discretise-dataset";
  return test::run(test::q(tool) + " --input " + test::q(test::data_file("faust_r")) + " --out " +
                       test::q(dir / "data" / "faust_r_discretised") + " --shapes tr_reg_080..tr_reg_081 --variants " + variants,
                   dir / ("dataset." + variants + ".log"));
}

// Plans the quick pipeline's runs of `variants` (each with its pairs) and makes them; make's exit code.
int plan_and_make(const fs::path& dir, const std::vector<std::string>& variants) {
  std::string runs;
  for (const auto& v : variants) runs += " " + v + " " + v + "-pairs";
  const fs::path out = dir / "out";
  const std::string plan = test::q(test::stage("plan")) + " --quiet --pipeline " +
                           test::q(test::source_file("pipelines/faust_r-discretisation-quick.json")) + " --data " +
                           test::q(dir / "data") + " --out " + test::q(out) + " --bin " + test::q(RFCORR_BIN_DIR) +
                           " --defaults " + test::q(test::source_file("configs/default.json")) + " --runs" + runs;
  if (test::run(plan, dir / "plan.log") != 0) return -1;
  return test::run("make -s -j2 -f " + test::q(out / "plan.mk") + " all > " + test::q(dir / "make.log"), dir / "make.log.err");
}

// The summary's rows by "curve errors", e.g. "iso13/zoomout symmetric".
std::map<std::string, pipeline::CurveRow> curves(const fs::path& dir) {
  std::map<std::string, pipeline::CurveRow> rows;
  for (const auto& r : pipeline::read_curve_table((dir / "out" / "table.csv").string())) rows[r.curve + " " + r.errors] = r;
  return rows;
}

// Every curve of the variants: each shape to the reference and the pair evaluated at 300 points each.
void check_curves(const fs::path& dir, const std::vector<std::string>& variants) {
  auto rows = curves(dir);
  for (const auto& v : variants)
    for (std::string m : {"forest", "regularized", "zoomout"}) {
      INFO(v << ", " << m);
      REQUIRE(rows.count(v + "/" + m + " plain"));
      REQUIRE(rows.count(v + "/" + m + " symmetric"));
      REQUIRE(rows.count(v + "-pairs/" + m + " plain"));
      CHECK(rows[v + "/" + m + " plain"].evaluations == 2);
      CHECK(rows[v + "/" + m + " plain"].vertices == 600);
      CHECK(rows[v + "-pairs/" + m + " plain"].evaluations == 1);
      CHECK(rows[v + "-pairs/" + m + " plain"].vertices == 300);
      CHECK(rows[v + "/" + m + " symmetric"].within_005 >= rows[v + "/" + m + " plain"].within_005);
    }
}

// A binary PLY point cloud as the tool writes it: its header lines and its rows of x y z nx ny nz.
std::vector<std::string> read_cloud(const fs::path& path, std::vector<std::array<float, 6>>& rows) {
  const std::string bytes = test::slurp(path);
  const size_t end = bytes.find("end_header\n");
  REQUIRE(end != std::string::npos);
  std::vector<std::string> header;
  std::istringstream lines(bytes.substr(0, end));
  for (std::string line; std::getline(lines, line);) header.push_back(line);
  const size_t body = end + std::strlen("end_header\n");
  rows.resize((bytes.size() - body) / 24);
  REQUIRE(body + 24 * rows.size() == bytes.size());
  std::memcpy(rows.data(), bytes.data() + body, 24 * rows.size());
  return header;
}

}  // namespace

TEST_CASE("faust_r-discretisation in small: every variant made as the tool says, and every meshing mapped, matched in "
          "pairs and evaluated", "[e2e][data]") {
  RFCORR_REQUIRE_DATA("faust_r/corres/tr_reg_081.sym.vts");
  auto dir = test::scratch_dir("e2e_discretise");
  INFO("see " << dir.string());
  REQUIRE(make_dataset(dir, "iso13,iso30,uneven,decim04,mc,cloud") == 0);
  const fs::path data = dir / "data" / "faust_r_discretised";
  CHECK(fs::exists(data / "variants.csv"));
  // The dataset's own shapes beside the variants (the training shapes and the reference).
  CHECK(fs::is_symlink(data / "tr_reg_042.off"));
  CHECK(fs::is_symlink(data / "corres" / "tr_reg_000.sym.vts"));

  for (const char* shape : kShapes) {
    const mesh::TriMesh orig = mesh::read_mesh(test::data_file(std::string("faust_r/") + shape + ".off").string());
    const auto points = correspondence::read_common_points(
        test::data_file(std::string("faust_r/corres/") + shape + ".vts").string(), orig.num_vertices(), 1);
    for (const std::string variant : {"iso13", "iso30", "uneven", "decim04", "mc", "cloud"}) {
      INFO(shape << "." << variant);
      const std::string stem = std::string(shape) + "." + variant;
      mesh::Vertices V;
      if (variant == "cloud") {
        std::vector<std::array<float, 6>> rows;
        const auto header = read_cloud(data / (stem + ".ply"), rows);
        CHECK(std::find(header.begin(), header.end(), "element vertex 6000") != header.end());
        CHECK(std::none_of(header.begin(), header.end(), [](const std::string& l) { return l.rfind("element face", 0) == 0; }));
        REQUIRE(rows.size() == 6000);
        V.resize(6000, 3);
        for (size_t s = 0; s < rows.size(); ++s) {
          V.row(long(s)) << rows[s][0], rows[s][1], rows[s][2];
          REQUIRE(std::abs(Eigen::Vector3d(rows[s][3], rows[s][4], rows[s][5]).norm() - 1) < 1e-5);
        }
      } else {
        const mesh::TriMesh m = mesh::read_mesh((data / (stem + ".off")).string());
        V = m.V;
        const double ratio = double(m.num_vertices()) / orig.num_vertices();
        const auto d = experiments::discretise::count_degeneracies(m);
        if (variant == "iso13") CHECK(std::abs(ratio - 1.3) < 0.05);
        if (variant == "iso30") CHECK(std::abs(ratio - 3.0) < 0.1);
        if (variant == "decim04") CHECK(std::abs(ratio - 0.4) < 0.02);
        if (variant == "uneven") CHECK(ratio > 1.5);
        if (variant == "mc") {
          // Marching cubes as they come: closed, but with coincident vertices and faces of zero area.
          CHECK(std::abs(m.num_vertices() - 12500) < 0.05 * 12500);
          CHECK(d.duplicate_vertices > 0);
          CHECK(d.zero_area_faces > 0);
          CHECK(d.boundary_edges == 0);
        } else {
          CHECK(d.duplicate_vertices == 0);
          CHECK(d.zero_area_faces == 0);
        }
      }
      // Line k names the variant's vertex nearest to common point k's vertex: brute force on every 25th.
      const auto vts = correspondence::read_common_points((data / "corres" / (stem + ".vts")).string(), int(V.rows()), 1,
                                                          long(points.size()));
      correspondence::read_common_points((data / "corres" / (stem + ".sym.vts")).string(), int(V.rows()), 1, long(points.size()));
      for (size_t k = 0; k < points.size(); k += 25) {
        const double best = (V.rowwise() - orig.V.row(points[k])).rowwise().squaredNorm().minCoeff();
        REQUIRE((V.row(vts[k]) - orig.V.row(points[k])).squaredNorm() == Approx(best).margin(1e-15));
      }
    }
  }

  // Deterministic: the seeded variants again, byte for byte.
  auto again = test::scratch_dir("e2e_discretise_again");
  REQUIRE(make_dataset(again, "uneven,cloud") == 0);
  for (const std::string file : {"tr_reg_081.uneven.off", "tr_reg_081.cloud.ply", "corres/tr_reg_081.uneven.vts"})
    CHECK(test::slurp(again / "data" / "faust_r_discretised" / file) == test::slurp(data / file));

  // Every meshing through one plan (one forest): the marching-cubes mesh (its degenerate faces and islands)
  // and the point cloud too, through spectrum.laplacian = auto and the point-cloud Laplacian.
  const std::vector<std::string> variants = {"orig", "iso13", "iso30", "uneven", "decim04", "mc", "cloud"};
  REQUIRE(plan_and_make(dir, variants) == 0);
  check_curves(dir, variants);
  // FAUST_r's own meshes with this small forest: ZoomOut finds most of the body (symmetric), as in
  // faust_r in small.
  auto rows = curves(dir);
  CHECK(rows["orig/zoomout symmetric"].within_010 >= 0.8);
  CHECK(rows["orig/zoomout symmetric"].mean < rows["orig/forest symmetric"].mean);
}
