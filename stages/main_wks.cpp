// rfcorr-wks: spectrum artifact -> WKS table artifact (paper Eq. 5 over a grid of energies and eigenpair
// counts, the split features of the forest). docs/artifacts.md describes the output.
#include <sstream>

#include "api/steps.hpp"
#include "io/artifact.hpp"
#include "spectral/spectrum.hpp"
#include "stage/cli.hpp"
#include "util/log.hpp"
#include "wks/wks.hpp"
#include "wks/wks_io.hpp"

using namespace rfcorr;

int main(int argc, char** argv) {
  stage::tune_process(argv, /*passive_openmp_wait=*/true);
  std::string spectrum_path, out_path;
  wks::WksOptions options;
  stage::Cli cli(stage::stage_info("wks"),
                 "Computes the wave kernel signatures p(x; e, k) of a spectrum over a grid of energies e and "
                 "eigenpair counts k (plus the standard WKS, all k), as the forest's feature table.");
  cli.add_path("--spectrum", &spectrum_path, "input spectrum artifact (from rfcorr-spectrum)");
  cli.add_output("--out", &out_path, "output WKS artifact (.h5)");
  cli.add_section("wks", &options);
  return stage::run(cli, argc, argv, [&] {
    const spectral::Spectrum spectrum = spectral::read_spectrum(spectrum_path);
    log::Timer timer;
    const wks::WksTable table = api::wks_table(spectrum, options, spectrum_path);
    std::ostringstream m;
    m << spectrum_path << ": " << table.num_features() << " features (" << table.num_k() << " k x "
      << table.num_energies() << " energies + " << table.num_orientation_features() << " orientation) x " << table.num_vertices() << " vertices in " << timer.seconds()
      << " s";
    log::info(m.str());
    io::ArtifactWriter out(out_path, cli.provenance("wks", {spectrum_path}));
    wks::write_wks_table(out.root(), table);
    out.commit();
  });
}
