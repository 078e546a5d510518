// Pipelines whose shapes do not share a mesh (pipeline key "correspondence"), and the guarantee that the
// identity convention plans exactly what it planned before correspondences existed.
#include <catch2/catch.hpp>

#include <fstream>
#include <regex>
#include <sstream>

#include "geodesic/shapes.hpp"
#include "mesh/write.hpp"
#include "pipeline/makefile.hpp"
#include "pipeline/plan.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

// The Makefile rfcorr-plan writes for a pipeline, with the data and results folders as @DATA@ and @OUT@.
std::string planned(const std::string& pipeline, const fs::path& data, const fs::path& out) {
  auto plan = pipeline::make_plan(read_json(test::source_file(pipeline)), data.string(),
                                  read_json(test::source_file("configs/default.json")));
  std::string text = pipeline::makefile(plan, {"BIN", out.string(), pipeline});
  return replace_all(replace_all(text, data.string(), "@DATA@"), out.string(), "@OUT@");
}

template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the identity convention plans the same Makefile as before correspondences existed", "[pipeline][correspondence]") {
  // Golden files: written by rfcorr-plan before the "correspondence" key existed for the demo on the
  // embedded data and for vlasic (pairs without a reference) on empty stand-in files. A deliberate change of
  // what the identity pipelines plan must regenerate them (the pooled evaluations since come from a list file).
  auto out = test::scratch_dir("plan_golden");
  const fs::path demo_data = test::source_file("data/demo");
  CHECK(planned("pipelines/demo.json", demo_data, out / "demo") == test::slurp(test::source_file("tests/pipeline/golden/demo.plan.mk")));

  auto vlasic = read_json(test::source_file("pipelines/vlasic.json"));
  const fs::path fake = out / "data";
  for (const auto& r : vlasic["runs"]) {
    std::vector<std::string> names = r["train"];
    for (const auto& p : r["pairs"]) names.insert(names.end(), {p[0], p[1]});
    for (const std::string& n : names) {
      const auto dash = n.find('-');
      fs::create_directories(fake / "vlasic" / n.substr(0, dash));
      std::ofstream(fake / "vlasic" / n.substr(0, dash) / (n.substr(dash + 1) + ".off")) << "OFF\n";
    }
  }
  CHECK(planned("pipelines/vlasic.json", fake, out / "vlasic") == test::slurp(test::source_file("tests/pipeline/golden/vlasic.plan.mk")));
}

namespace {

// A dataset of three meshings of the unit square (grid_square of 4, 6 and 8 cells a side) whose common
// points are the 3 x 3 lattice (vertices of all three), plus the mirror x -> 1 - x of each.
struct SquareData {
  fs::path dir;
  static int at(int k, int i, int j) { return j * (k + 1) + i; }
  explicit SquareData(const fs::path& root) : dir(root / "squares") {
    fs::create_directories(dir / "corres");
    for (int k : {4, 6, 8}) {
      const std::string name = "sq" + std::to_string(k);
      mesh::write_off((dir / (name + ".off")).string(), test::grid_square(k));
      std::ofstream pts(dir / "corres" / (name + ".vts")), sym(dir / "corres" / (name + ".sym.vts"));
      for (int j = 0; j <= 2; ++j)
        for (int i = 0; i <= 2; ++i) {
          pts << at(k, i * k / 2, j * k / 2) + 1 << "\n";
          sym << at(k, (2 - i) * k / 2, j * k / 2) + 1 << "\n";
        }
    }
  }
};

nlohmann::json square_pipeline() {
  return {{"name", "squares"},
          {"dataset", "squares"},
          {"correspondence", {{"kind", "common_points"}, {"points", "corres/{name}.vts"}, {"sym", "corres/{name}.sym.vts"}}},
          {"runs", nlohmann::json::array({{{"id", "r"},
                                           {"train", nlohmann::json::array({"sq4", "sq6"})},
                                           {"tests", nlohmann::json::array({"sq8"})},
                                           {"pairs", nlohmann::json::array({nlohmann::json::array({"sq6", "sq8"})})}}})},
          {"methods", nlohmann::json::array({"forest", "regularized", "zoomout", "wks"})}};
}

}  // namespace

TEST_CASE("common points: labels, ground truth and symmetric truth come from the files", "[pipeline][correspondence]") {
  auto root = test::scratch_dir("plan_common_points");
  SquareData data(root);
  auto plan = pipeline::make_plan(square_pipeline(), root.string(), read_json(test::source_file("configs/default.json")));
  CHECK(plan.correspondence.kind == pipeline::CorrespondenceKind::kCommonPoints);
  CHECK(plan.shape("sq6").points == (data.dir / "corres/sq6.vts").string());
  CHECK(plan.shape("sq8").sym_points == (data.dir / "corres/sq8.sym.vts").string());
  CHECK(plan.config["labels"]["base"] == 1);
  const fs::path out = root / "out";
  const std::string mk = pipeline::makefile(plan, {test::stage("x").parent_path().string(), out.string(), "squares.json"});
  // The reference trains with its own vertices as labels, sq6 with the labels rfcorr-labels derives.
  const std::string labels = (out / "work/runs/r/labels/sq6.labels.txt").string();
  CHECK(mk.find("--labels identity " + labels) != std::string::npos);
  CHECK(mk.find("rfcorr-labels --quiet --config " + (out / "work/config/labels.json").string() + " --mesh " +
                (data.dir / "sq6.off").string() + " --reference " + (data.dir / "sq4.off").string() + " --points " +
                (data.dir / "corres/sq6.vts").string() + " --reference-points " + (data.dir / "corres/sq4.vts").string()) !=
        std::string::npos);
  // Evaluations at the common points, mirrored by the target's sym file; no symmetry map computed.
  CHECK(mk.find("--points " + (data.dir / "corres/sq8.vts").string() + " " + (data.dir / "corres/sq4.vts").string() +
                " --sym-points " + (data.dir / "corres/sq4.sym.vts").string()) != std::string::npos);
  CHECK(mk.find("--points " + (data.dir / "corres/sq6.vts").string() + " " + (data.dir / "corres/sq8.vts").string() +
                " --sym-points " + (data.dir / "corres/sq8.sym.vts").string()) != std::string::npos);
  // The evaluations take the mirror from the sym files; a symmetry map is computed only on the shapes that
  // fmap and refine keep the side against (the reference, and N of a pair: docs/orientation.md).
  std::istringstream lines(mk);
  for (std::string line; std::getline(lines, line);)
    if (line.find("rfcorr-eval --quiet") != std::string::npos && line.find("rfcorr-eval combine") == std::string::npos)
      CHECK(line.find(" --sym ") == std::string::npos);
  // On the target's spectrum artifact (a point cloud's local triangles; the same map for a mesh).
  CHECK(mk.find("rfcorr-symmetry --quiet --config " + (out / "work/config/symmetry.json").string() + " --mesh " +
                (out / "work/shapes/sq4.spectrum.h5").string()) != std::string::npos);

  SECTION("the labels the plan's rule derives are those written by hand") {
    pipeline::write_config_files(plan, {test::stage("x").parent_path().string(), out.string(), "squares.json"});
    std::ofstream(root / "plan.mk") << mk;
    auto err = root / "err.txt";
    REQUIRE(test::run("make -s -f " + test::q(root / "plan.mk") + " " + test::q(labels), err) == 0);
    // By hand: the lattice point (i, j) is vertex at(6, 3i, 3j) of sq6 and at(4, 2i, 2j) of sq4; every other
    // vertex of sq6 takes the label of the nearest lattice vertex along the edges.
    std::vector<int> expected(49, -1);
    for (int j = 0; j <= 2; ++j)
      for (int i = 0; i <= 2; ++i) expected[size_t(SquareData::at(6, 3 * i, 3 * j))] = SquareData::at(4, 2 * i, 2 * j);
    std::ifstream in(labels);
    std::string line;
    std::vector<int> got;
    while (std::getline(in, line))
      if (!line.empty() && line[0] != '#') got.push_back(std::stoi(line));
    REQUIRE(got.size() == 49);
    for (int v = 0; v < 49; ++v) {
      if (expected[size_t(v)] >= 0) {
        CHECK(got[size_t(v)] == expected[size_t(v)]);
      } else {
        // A grid vertex (x, y) = (a/6, b/6) off the lattice: its label is a lattice vertex of sq4 at most two
        // grid steps away in each direction (the nearest lattice vertex is within half a lattice cell).
        const int a = v % 7, b = v / 7, label = got[size_t(v)];
        const int li = label % 5, lj = label / 5;
        INFO("vertex " << v << " label " << label);
        CHECK(li % 2 == 0);
        CHECK(lj % 2 == 0);
        CHECK(std::abs(li / 2 * 3 - a) <= 2);
        CHECK(std::abs(lj / 2 * 3 - b) <= 2);
      }
    }
  }
}

TEST_CASE("bad correspondence descriptions and missing files are named before anything is written", "[pipeline][correspondence]") {
  auto root = test::scratch_dir("plan_correspondence_errors");
  SquareData data(root);
  const auto defaults = read_json(test::source_file("configs/default.json"));
  auto p = square_pipeline();
  fs::remove(data.dir / "corres/sq8.sym.vts");
  auto msg = error_of([&] { pipeline::make_plan(p, root.string(), defaults); });
  CHECK(msg.find((data.dir / "corres/sq8.sym.vts").string() + ": no such file") != std::string::npos);
  CHECK(msg.find("mirrored common points of shape 'sq8'") != std::string::npos);
  p["correspondence"].erase("sym");
  CHECK_NOTHROW(pipeline::make_plan(p, root.string(), defaults));
  fs::remove(data.dir / "corres/sq4.vts");
  msg = error_of([&] { pipeline::make_plan(p, root.string(), defaults); });
  CHECK(msg.find("sq4.vts: no such file (pipeline squares: the common points of shape 'sq4')") != std::string::npos);

  auto bad = square_pipeline();
  bad["correspondence"] = "vts";
  CHECK(error_of([&] { pipeline::make_plan(bad, root.string(), defaults); }).find("a string can only be \"identity\"") != std::string::npos);
  bad["correspondence"] = {{"kind", "common_points"}, {"points", "corres/x.vts"}};
  CHECK(error_of([&] { pipeline::make_plan(bad, root.string(), defaults); }).find("with {name}") != std::string::npos);
  bad["correspondence"] = {{"kind", "common_points"}, {"points", "corres/{name}.vts"}, {"sim", "x"}};
  CHECK(error_of([&] { pipeline::make_plan(bad, root.string(), defaults); }).find("unknown key 'sim'") != std::string::npos);
  bad["correspondence"] = {{"kind", "pairs"}, {"pairs", "corr/{source}.txt"}};
  CHECK(error_of([&] { pipeline::make_plan(bad, root.string(), defaults); }).find("{source} and {target}") != std::string::npos);
  bad["correspondence"] = {{"kind", "pairs"}, {"pairs", "corr/{source}-{target}.txt"}};
  msg = error_of([&] { pipeline::make_plan(bad, root.string(), defaults); });
  CHECK(msg.find("corr/sq6-sq4.txt: no such file") != std::string::npos);
  bad["runs"][0]["pair_matching"] = "through";
  CHECK(error_of([&] { pipeline::make_plan(bad, root.string(), defaults); }).find("pair_matching 'through'") != std::string::npos);
}

TEST_CASE("pairs {\"all\": [...]} are every pair i < j, and via_reference composes the maps to the reference", "[pipeline][correspondence]") {
  auto root = test::scratch_dir("plan_pairs_all");
  SquareData data(root);
  auto p = square_pipeline();
  p["runs"][0]["tests"] = nlohmann::json::array();
  p["runs"][0]["pairs"] = {{"all", nlohmann::json::array({"sq8", "sq6", "sq4"})}};
  auto plan = pipeline::make_plan(p, root.string(), read_json(test::source_file("configs/default.json")));
  REQUIRE(plan.runs[0].pairs.size() == 3);
  CHECK(plan.runs[0].pairs[0] == std::make_pair(std::string("sq8"), std::string("sq6")));
  CHECK(plan.runs[0].pairs[2] == std::make_pair(std::string("sq6"), std::string("sq4")));
  p["runs"][0]["pair_matching"] = "via_reference";
  plan = pipeline::make_plan(p, root.string(), read_json(test::source_file("configs/default.json")));
  const fs::path out = root / "out";
  const std::string mk = pipeline::makefile(plan, {"BIN", out.string(), "p.json"});
  const std::string run = (out / "work/runs/r").string();
  // Each method's pair map is its two maps to the reference composed; ZoomOut refines the composed
  // regularised map between the two shapes.
  CHECK(mk.find("rfcorr-compose --quiet --map " + run + "/sq8.fmap.h5 --map-dataset map_forest --inverse " + run +
                "/sq6.fmap.h5 --inverse-dataset map_forest") != std::string::npos);
  CHECK(mk.find("rfcorr-refine --quiet --config " + (out / "work/config/refine.json").string() + " --test " +
                (out / "work/shapes/sq8.spectrum.h5").string() + " --reference " + (out / "work/shapes/sq6.spectrum.h5").string() +
                " --map " + run + "/sq8~sq6.regularized.via.h5") != std::string::npos);
  CHECK(mk.find("--label forest regularized zoomout wks") != std::string::npos);
  CHECK(mk.find("--reference-prediction") == std::string::npos);
}
