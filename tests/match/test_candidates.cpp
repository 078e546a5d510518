#include <catch2/catch.hpp>

#include "match/candidates.hpp"
#include "util/error.hpp"

using namespace rfcorr::match;

namespace {
PredictionMatrix prediction() {
  // 4 labels x 3 vertices of M; columns sum to 1
  PredictionMatrix X(4, 3);
  std::vector<Eigen::Triplet<float>> t = {{0, 0, 0.5f}, {2, 0, 0.3f}, {3, 0, 0.2f}, {1, 1, 1.0f}, {2, 2, 0.6f}, {0, 2, 0.4f}};
  X.setFromTriplets(t.begin(), t.end());
  return X;
}
}  // namespace

TEST_CASE("X_MR re-indexes the prediction's labels by the reference's vertices (Eq. 7)", "[match]") {
  auto X = prediction();
  SoftMap identity = soft_map_to_reference(X, {}, 4);
  CHECK(Eigen::MatrixXd(identity).isApprox(Eigen::MatrixXf(X).cast<double>()));
  // R's vertex r carries label label_of_R[r]
  std::vector<int> label_of_R = {3, 0, 2, 1};
  SoftMap XR = soft_map_to_reference(X, label_of_R, 4);
  for (int r = 0; r < 4; ++r)
    for (int m = 0; m < 3; ++m) CHECK(XR.coeff(r, m) == Approx(X.coeff(label_of_R[size_t(r)], m)));
  CHECK_THROWS_AS(soft_map_to_reference(X, {}, 5), rfcorr::InputError);
  CHECK_THROWS_AS(soft_map_to_reference(X, {0, 1, 9, 2}, 4), rfcorr::InputError);
  CHECK_THROWS_AS(soft_map_to_reference(X, {0, 1}, 4), rfcorr::InputError);
}

TEST_CASE("candidates are the support at the samples, most probable first, capped and compacted", "[match]") {
  SoftMap XR = soft_map_to_reference(prediction(), {}, 4);
  auto c = candidates_at_samples(XR, {0, 2}, 2, 0.0);
  REQUIRE(c.size() == 4);
  CHECK((c[0].p == 0 && c[0].q == 0 && c[0].prior == Approx(0.5)));
  CHECK((c[1].p == 0 && c[1].q == 2 && c[1].prior == Approx(0.3)));
  CHECK((c[2].p == 1 && c[2].q == 2));
  CHECK((c[3].p == 1 && c[3].q == 0));
  auto targets = compact_targets(c);
  CHECK(targets == std::vector<int>{0, 2});
  CHECK(c[1].q == 1);
  CHECK(c[2].q == 1);
  CHECK(candidates_at_samples(XR, {0}, 0, 0.25).size() == 2);
}
