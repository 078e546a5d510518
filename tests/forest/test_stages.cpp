// rfcorr-train and rfcorr-predict as built, on synthetic WKS artifacts: the same forest and prediction as the
// library, whatever the number of threads, and bad inputs refused with their exit code.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "forest/fixtures.hpp"
#include "forest/forest_io.hpp"
#include "io/artifact.hpp"
#include "match/prediction_file.hpp"
#include "test_support.hpp"
#include "wks/wks_io.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {

using test::q;
using test::run;
using test::slurp;

/// Writes `tables` as WKS artifacts dir/s<i>.wks.h5 and returns the paths, quoted and joined.
std::string write_tables(const fs::path& dir, const std::vector<wks::WksTable>& tables) {
  std::string list;
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const fs::path p = dir / ("s" + std::to_string(i) + ".wks.h5");
    io::Provenance prov{"wks", "test", {}, {}};
    io::ArtifactWriter w(p.string(), prov);
    wks::write_wks_table(w.root(), tables[i]);
    w.commit();
    list += " " + q(p);
  }
  return list;
}

std::vector<wks::WksTable> toy_tables(int num_shapes, int num_vertices) {
  const auto field = test::random_field(2 * 4, num_vertices, 5);
  std::vector<wks::WksTable> tables;
  for (int i = 0; i < num_shapes; ++i) tables.push_back(test::noisy_table(field, 2, 4, 0.01, 60 + i));
  return tables;
}

}  // namespace

TEST_CASE("rfcorr-train and rfcorr-predict give the library's forest and prediction for 1 and 2 threads",
          "[forest][stages]") {
  const fs::path dir = test::scratch_dir("forest_stages");
  const fs::path err = dir / "err.txt";
  const auto tables = toy_tables(4, 600);
  const std::string wks = write_tables(dir, tables);
  const std::string train = q(test::stage("train")) + " --wks" + wks + " --set train.num_trees=3";
  REQUIRE(run(train + " --threads 1 --out " + q(dir / "f1.h5"), err) == 0);
  REQUIRE(run(train + " --threads 2 --out " + q(dir / "f2.h5"), err) == 0);
  const forest::Forest f1 = forest::load_forest((dir / "f1.h5").string());
  const forest::Forest f2 = forest::load_forest((dir / "f2.h5").string());
  CHECK(test::same_trees(f1, f2));
  CHECK(f1.training_shapes == std::vector<std::string>{"s0", "s1", "s2", "s3"});
  CHECK(f1.num_labels == 600);

  // The stage reads the artifacts back as written and trains with the config's options.
  std::vector<wks::WksTable> read;
  std::vector<forest::TrainingShape> shapes;
  for (int i = 0; i < 4; ++i) read.push_back(wks::read_wks_table((dir / ("s" + std::to_string(i) + ".wks.h5")).string()));
  for (int i = 0; i < 4; ++i) shapes.push_back({"s" + std::to_string(i), &read[i], {}});
  forest::TrainOptions o;
  o.num_trees = 3;
  CHECK(test::same_trees(f1, forest::train(shapes, 600, o)));

  const fs::path pred = dir / "p.h5";
  REQUIRE(run(q(test::stage("predict")) + " --forest " + q(dir / "f1.h5") + " --wks " + q(dir / "s0.wks.h5") +
                  " --out " + q(pred),
              err) == 0);
  const match::Prediction p = match::read_prediction(pred.string());
  const forest::Prediction expected = forest::predict(f1, read[0]);
  CHECK(forest::LabelMatrix(p.X - expected.X).norm() == 0.0f);
  CHECK((p.label.array() == expected.label.array()).all());
  CHECK((p.probability.array() == expected.probability.array()).all());
}

TEST_CASE("rfcorr-train reads labelling files and records them", "[forest][stages]") {
  const fs::path dir = test::scratch_dir("forest_stages_labels");
  const fs::path err = dir / "err.txt";
  const auto tables = toy_tables(3, 100);
  const std::string wks = write_tables(dir, tables);
  {
    std::ofstream pairs(dir / "pairs.txt");  // 1-based: vertices 1..50 of s1 keep their labels
    for (int v = 1; v <= 50; ++v) pairs << v << " " << v << "\n";
    std::ofstream per_vertex(dir / "all.txt");
    for (int v = 1; v <= 100; ++v) per_vertex << v << "\n";
  }
  REQUIRE(run(q(test::stage("train")) + " --wks" + wks + " --labels identity " + q(dir / "pairs.txt") + " " +
                  q(dir / "all.txt") + " --set train.num_trees=1 --set train.label_base=1 --out " + q(dir / "f.h5"),
              err) == 0);
  const forest::Forest f = forest::load_forest((dir / "f.h5").string());
  CHECK(f.training_labellings == std::vector<std::string>{"identity", (dir / "pairs.txt").string(), (dir / "all.txt").string()});
  CHECK(f.stats.at(0).num_samples == 250);
}

TEST_CASE("rfcorr-train refuses labellings and tables that do not fit, with the bad-input code", "[forest][stages]") {
  const fs::path dir = test::scratch_dir("forest_stages_bad");
  const fs::path err = dir / "err.txt", out = dir / "f.h5";
  const auto tables = toy_tables(2, 50);
  const std::string wks = write_tables(dir, tables);
  const std::string train = q(test::stage("train")) + " --set train.num_trees=1 --out " + q(out);
  {
    std::ofstream(dir / "short.txt") << "0\n1\n";
    std::ofstream big(dir / "big.txt");
    for (int v = 0; v < 50; ++v) big << (v == 7 ? 50 : v) << "\n";
  }
  CHECK(run(train + " --wks" + wks + " --labels identity " + q(dir / "short.txt"), err) == 2);
  CHECK_THAT(slurp(err), Catch::Matchers::Contains("short.txt") && Catch::Matchers::Contains("2 labels for a shape of 50"));
  CHECK(run(train + " --wks" + wks + " --labels identity " + q(dir / "big.txt"), err) == 2);
  CHECK_THAT(slurp(err), Catch::Matchers::Contains("big.txt: line 8: label 50 is outside 0..49"));
  CHECK(run(train + " --wks" + wks + " --labels identity", err) == 1);
  CHECK_THAT(slurp(err), Catch::Matchers::Contains("1 labellings for 2"));

  auto other = toy_tables(1, 50);
  other[0].sigma *= 2;  // another filter width: another grid
  const fs::path odd = dir / "odd";
  fs::create_directories(odd);
  const std::string odd_wks = write_tables(odd, other);
  CHECK(run(train + " --wks" + wks + odd_wks, err) == 2);
  CHECK_THAT(slurp(err), Catch::Matchers::Contains("grid"));
  CHECK_FALSE(fs::exists(out));
}
