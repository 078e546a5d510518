// rfcorr-affinity: the paper's WKS-affinity baseline (Sec. 4.2, Fig. 4): a soft correspondence from
// descriptor affinity, in the layout of a prediction, so that the same regularisation runs on it.
#include "io/artifact.hpp"
#include "match/descriptor_affinity.hpp"
#include "match/prediction_file.hpp"
#include "stage/cli.hpp"
#include "util/error.hpp"
#include "util/log.hpp"
#include "wks/wks.hpp"
#include "wks/wks_io.hpp"

using namespace rfcorr;

namespace {
// The standard WKS (all eigenpairs: the table's largest k, Aubry's per-energy form whatever the table's),
// one L2-normalised descriptor per vertex.
fmap::RowMatrixXf standard_wks(const wks::WksTable& t, const std::string& name) {
  const int ik = t.num_k() - 1;
  fmap::RowMatrixXf d(t.num_vertices(), t.num_energies());
  for (int e = 0; e < t.num_energies(); ++e) d.col(e) = wks::per_energy_row(t, t.feature_index(ik, e), name);
  for (Eigen::Index v = 0; v < d.rows(); ++v) {
    float n = d.row(v).norm();
    if (n > 0) d.row(v) /= n;
  }
  return d;
}
}  // namespace

int main(int argc, char** argv) {
  stage::tune_process(argv);
  match::AffinityOptions options;
  std::string test, reference, out;
  stage::Cli cli(stage::stage_info("affinity"),
                 "The WKS-affinity baseline of the paper: for each vertex of M, its nearest vertices of R in "
                 "standard-WKS space (all eigenpairs, L2-normalised) share its probability by Gaussian affinity. "
                 "Writes a 'prediction' artifact whose labels are the vertices of R, so rfcorr-gtmatch and "
                 "rfcorr-fmap regularise it as they do the forest's.");
  cli.add_path("--test", &test, "WKS artifact of the test shape M");
  cli.add_path("--reference", &reference, "WKS artifact of the reference R");
  cli.add_output("--out", &out, "output prediction artifact (.h5)");
  cli.add_section("affinity", &options);
  return stage::run(cli, argc, argv, [&] {
    log::Timer total;
    auto tm = wks::read_wks_table(test), tr = wks::read_wks_table(reference);
    if (tm.num_energies() != tr.num_energies() || !tm.energies.isApprox(tr.energies, 1e-9))
      throw InputError(reference, "", "its WKS energies differ from " + test + "'s (compute both tables alike)");
    double explained = 1;
    auto X = match::descriptor_affinity(standard_wks(tm, test), standard_wks(tr, reference), options.neighbours,
                                        options.dimensions, &explained);
    io::ArtifactWriter w(out, cli.provenance("prediction", {test, reference}));
    match::write_prediction(w.root(), X);
    io::write_attr(w.root(), "source", std::string("wks-affinity"));
    w.commit();
    log::info(std::to_string(X.cols()) + " vertices, " + std::to_string(options.neighbours) + " neighbours each (" +
              std::to_string(options.dimensions) + " principal components, " + std::to_string(100 * explained) +
              "% of the variance), in " + std::to_string(total.seconds()) + " s");
  });
}
