#pragma once
// One HDF5 file per stage output. The writer works on a temporary name beside the target (io::OutputFile,
// io/output.hpp) and renames it on commit() (inside a stage call: when the call has finished every output),
// so a failed or interrupted stage never leaves a file that looks finished and never destroys the previous
// result. Every artifact records its provenance as root attributes.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/hdf5.hpp"
#include "io/output.hpp"

namespace rfcorr::io {

/// What made an artifact: stored as root attributes `kind`, `stage`, `rfcorr_version`, `config` (JSON text),
/// `inputs` (JSON text: [{path, bytes, hash64}], docs/artifacts.md) and `created` (UTC, ISO 8601).
struct Provenance {
  std::string kind;            ///< artifact kind, e.g. "spectrum", "wks", "forest" (checked by readers)
  std::string stage;           ///< executable that wrote it, e.g. "rfcorr-spectrum"
  nlohmann::json config;       ///< the resolved configuration sections the stage used
  std::vector<std::string> inputs;  ///< input files (sizes and checksums are recorded)
};

/// Size and 64-bit checksum of a file (hash64, defined in docs/artifacts.md), as recorded in `inputs`.
nlohmann::json describe_input(const std::string& path);

/// Writes an artifact: open, fill root() with datasets, commit(). Destroying an uncommitted writer removes
/// the temporary file.
class ArtifactWriter {
 public:
  /// @param[in] path  final file name
  /// @param[in] provenance  written as root attributes at once
  ArtifactWriter(std::string path, const Provenance& provenance);
  ~ArtifactWriter();
  ArtifactWriter(const ArtifactWriter&) = delete;
  ArtifactWriter& operator=(const ArtifactWriter&) = delete;

  Group root() const { return file_.root(); }
  /// Closes the file and renames it to its final name (at once, or with the call's other outputs).
  void commit();
  const std::string& path() const { return out_.path(); }

 private:
  OutputFile out_;  // declared before file_: the file is closed before its temporary is removed
  File file_;
  bool committed_ = false;
};

/// " (its point maps: /a, /b)" for an artifact's 1-D integer datasets, or " (it holds no point maps)": the
/// end of a message that a dataset asked for is not there, so that the user sees which ones are.
std::string point_maps_in(const Group& root);

/// Reads an int32 vector of vertex indices (`dataset`) of an artifact of any kind, e.g. a point map or a
/// symmetry map.
/// @param[in] num_target  every entry must be a vertex 0..num_target-1 (or -1, with allow_none)
/// @throws InputError "FILE: has no dataset 'X'", "FILE: /X[i]: vertex index V is outside 0..N-1"
std::vector<int> read_index_dataset(const std::string& path, const std::string& dataset, int num_target,
                                    bool allow_none);

/// Opens an artifact for reading and checks its kind, so that passing the wrong file gets a clear error.
class ArtifactReader {
 public:
  /// @param[in] path  the file
  /// @param[in] expected_kind  e.g. "spectrum"; empty accepts any kind
  ArtifactReader(const std::string& path, const std::string& expected_kind);
  Group root() const { return file_.root(); }
  const std::string& path() const { return file_.path(); }
  std::string kind() const;
  /// The `config` attribute of the stage that wrote it.
  nlohmann::json config() const;

 private:
  File file_;
};

}  // namespace rfcorr::io
