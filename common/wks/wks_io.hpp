#pragma once
// The WKS artifact (docs/artifacts.md, "wks"): the table of wave kernel signatures in WksTable's layout,
// feature-major float32 [n_k * n_e, #V], row ik * n_e + ie = p(.; energies[ie], k_values[ik]).
#include <string>

#include "io/hdf5.hpp"
#include "wks/wks_table.hpp"

namespace rfcorr::wks {

/// Writes the table's datasets and attributes into `root` (an ArtifactWriter's root).
/// @param[in] root   where to write
/// @param[in] table  the table
void write_wks_table(const io::Group& root, const WksTable& table);

/// Reads a WKS artifact, checking its kind, that energies ascend, k_values ascend, and that the table has
/// n_k * n_e rows of finite values.
/// @param[in] path  the file
/// @throws IoError when it cannot be read, InputError naming the file and dataset when it is malformed
WksTable read_wks_table(const std::string& path);

}  // namespace rfcorr::wks
