#include <catch2/catch.hpp>

#include "forest/fixtures.hpp"
#include "forest/forest_io.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;
using namespace rfcorr::forest;

namespace {

Forest small_forest(std::vector<wks::WksTable>& tables) {
  const auto field = test::random_field(2 * 3, 80, 11);
  for (int i = 0; i < 3; ++i) tables.push_back(test::noisy_table(field, 2, 3, 0.02, 40 + i));
  std::vector<TrainingShape> shapes;
  for (int i = 0; i < 3; ++i) shapes.push_back({"cat" + std::to_string(i), &tables[i], {}, "identity"});
  std::vector<int> reversed(80);
  for (int v = 0; v < 80; ++v) reversed[v] = 79 - v;
  shapes[2].labels = reversed;
  shapes[2].labelling = "cat2_to_cat0.txt";
  TrainOptions o;
  o.num_trees = 3;
  o.seed = 12345678901234ULL;
  o.threshold_sampling = ThresholdSampling::kSampleValue;
  o.sample_fraction = 0.9;
  return train(shapes, 80, o);
}

}  // namespace

TEST_CASE("a forest survives the round trip through its artifact", "[forest][io]") {
  std::vector<wks::WksTable> tables;
  const Forest forest = small_forest(tables);
  const auto dir = test::scratch_dir("forest_io_round_trip");
  const std::string path = (dir / "forest.h5").string();
  io::Provenance prov;
  prov.stage = "test";
  save_forest(path, forest, prov);
  const Forest back = load_forest(path);

  CHECK(test::same_trees(forest, back));
  CHECK(back.num_labels == 80);
  CHECK(to_json(back.options) == to_json(forest.options));
  CHECK(back.options.seed == 12345678901234ULL);
  CHECK(back.grid.energies == forest.grid.energies);
  CHECK(back.grid.k_values == forest.grid.k_values);
  CHECK(back.grid.sigma == forest.grid.sigma);
  CHECK(back.grid.normalisation == forest.grid.normalisation);
  CHECK(back.training_shapes == std::vector<std::string>{"cat0", "cat1", "cat2"});
  CHECK(back.training_labellings == std::vector<std::string>{"identity", "identity", "cat2_to_cat0.txt"});
  CHECK(back.training_vertices == std::vector<int>{80, 80, 80});
  REQUIRE(back.stats.size() == 3);
  CHECK(back.stats[1].depth == forest.stats[1].depth);
  CHECK(back.stats[1].num_samples == forest.stats[1].num_samples);

  const Prediction a = predict(forest, tables[0]), b = predict(back, tables[0]);
  CHECK(LabelMatrix(a.X - b.X).norm() == 0.0f);
  CHECK((a.label.array() == b.label.array()).all());
}

TEST_CASE("the stored training options are the declaration's, and read back as forests before it wrote them",
          "[forest][io]") {
  TrainOptions o;
  o.num_trees = 7;
  o.threshold_sampling = ThresholdSampling::kSampleValue;
  o.seed = 18446744073709551615ULL;
  TrainOptions copy = o;
  CHECK(to_json(o) == config::bind("train", &copy).to_json());
  // The attribute as the hand-written writer stored it (every forest artifact before the declaration did).
  const auto stored = nlohmann::json::parse(
      R"({"features_per_node":30,"max_depth":64,"min_entropy":0.0,"min_samples_split":4,"num_trees":7,)"
      R"("sample_fraction":1.0,"seed":18446744073709551615,"threshold_sampling":"sample_value",)"
      R"("thresholds_per_feature":16})");
  CHECK(to_json(o).dump() == stored.dump());
  const TrainOptions back = options_from_json(stored, "f.h5");
  CHECK(to_json(back) == to_json(o));
  CHECK(back.threshold_sampling == ThresholdSampling::kSampleValue);
  auto message = [](const nlohmann::json& j) {
    try {
      options_from_json(j, "f.h5");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no InputError)");
  };
  auto without = stored;
  without.erase("seed");
  CHECK_THAT(message(without), Catch::Contains("f.h5") && Catch::Contains("no 'seed'"));
  auto bad = stored;
  bad["threshold_sampling"] = "median";
  CHECK_THAT(message(bad), Catch::Contains("must be one of uniform_range | sample_value"));
  bad = stored;
  bad["num_trees"] = 0;
  CHECK_THAT(message(bad), Catch::Contains("train.num_trees"));
  CHECK_THAT(message(nlohmann::json::array()), Catch::Contains("not a JSON object"));
}

TEST_CASE("a malformed or foreign forest artifact is rejected", "[forest][io]") {
  std::vector<wks::WksTable> tables;
  Forest forest = small_forest(tables);
  const auto dir = test::scratch_dir("forest_io_bad");
  io::Provenance prov;
  prov.stage = "test";

  SECTION("a child link out of range") {
    for (auto& node : forest.trees[1].nodes)
      if (!node.is_leaf()) {
        node.child = int(forest.trees[1].nodes.size());
        break;
      }
    save_forest((dir / "bad.h5").string(), forest, prov);
    CHECK_THROWS_AS(load_forest((dir / "bad.h5").string()), InputError);
    CHECK_THROWS_WITH(load_forest((dir / "bad.h5").string()), Catch::Matchers::Contains("tree 1"));
  }
  SECTION("a label out of range") {
    forest.trees[0].leaf_labels[0] = 80;
    save_forest((dir / "bad.h5").string(), forest, prov);
    CHECK_THROWS_WITH(load_forest((dir / "bad.h5").string()), Catch::Matchers::Contains("label 80"));
  }
  SECTION("another kind of artifact") {
    prov.kind = "spectrum";
    io::ArtifactWriter w((dir / "other.h5").string(), prov);
    w.commit();
    CHECK_THROWS_AS(load_forest((dir / "other.h5").string()), InputError);
  }
}
