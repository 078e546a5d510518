#pragma once
// The forest artifact (kind "forest", docs/artifacts.md): the WKS grid, the training shapes with their
// labellings, the training options and seed, and every tree as flat arrays, so that h5py reads it as easily
// as rfcorr does.
#include <nlohmann/json.hpp>
#include <string>

#include "forest/forest.hpp"
#include "io/artifact.hpp"

namespace rfcorr::forest {

/// The options as a JSON object, through their declaration (TrainOptions::declare: the keys and values of
/// the "train" section's forest options, as --print-config shows them).
nlohmann::json to_json(const TrainOptions& options);
/// Inverse of to_json, through the same declaration; every declared key is required. Throws InputError
/// naming `origin` on a missing, unknown, mistyped or out-of-range key.
TrainOptions options_from_json(const nlohmann::json& j, const std::string& origin);

/// Writes the forest into the root of an artifact being written (the caller commits it).
/// @param[in] root    root group of an ArtifactWriter
/// @param[in] forest  the forest
void write_forest(const io::Group& root, const Forest& forest);

/// Reads a forest written by write_forest and checks its structure (tree links, leaf ranges, labels and
/// features in range). Throws InputError naming the file and the tree on a malformed forest.
/// @param[in] root  root group of an ArtifactReader of kind "forest"
Forest read_forest(const io::Group& root);

/// Writes `forest` to `path` atomically with `provenance` (its kind is set to "forest").
void save_forest(const std::string& path, const Forest& forest, io::Provenance provenance);

/// Reads the forest artifact at `path`; InputError when it is not a forest artifact.
Forest load_forest(const std::string& path);

}  // namespace rfcorr::forest
