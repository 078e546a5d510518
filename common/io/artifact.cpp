#include "io/artifact.hpp"

#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <cstring>
#include <fstream>

#include "config/json_file.hpp"
#include "util/error.hpp"

namespace rfcorr::io {
namespace {

std::string utc_now() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

size_t hash_words(const char* data, size_t size, uint64_t lanes[4]) {
  // Four interleaved FNV-1a 64 lanes over little-endian 64-bit words: the byte-wise FNV-1a this replaced
  // spent a dependent multiply per byte (about 0.7 GB/s; a training run hashes 750 MB of WKS tables).
  constexpr uint64_t kPrime = 1099511628211ull;
  size_t i = 0;
  for (; i + 32 <= size; i += 32)
    for (int l = 0; l < 4; ++l) {
      uint64_t w;
      std::memcpy(&w, data + i + 8 * size_t(l), 8);
      lanes[l] = (lanes[l] ^ w) * kPrime;
    }
  return i;  // bytes consumed; the caller keeps the rest for the next buffer or the tail
}

}  // namespace

nlohmann::json describe_input(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open for reading");
  constexpr uint64_t kBasis = 1469598103934665603ull, kPrime = 1099511628211ull;
  uint64_t lanes[4] = {kBasis, kBasis ^ 1, kBasis ^ 2, kBasis ^ 3};
  uint64_t bytes = 0;
  std::vector<char> buf(1 << 20);
  size_t kept = 0;  // bytes of an unfinished 32-byte group at the front of buf
  while (in) {
    in.read(buf.data() + kept, std::streamsize(buf.size() - kept));
    const size_t n = size_t(in.gcount());
    bytes += n;
    const size_t filled = kept + n, used = hash_words(buf.data(), filled, lanes);
    kept = filled - used;
    std::memmove(buf.data(), buf.data() + used, kept);
  }
  uint64_t hash = kBasis;  // FNV-1a 64 over the lanes' bytes, the tail's bytes and the length
  auto mix = [&](const void* p, size_t count) {
    for (size_t i = 0; i < count; ++i) hash = (hash ^ static_cast<const uint8_t*>(p)[i]) * kPrime;
  };
  mix(lanes, sizeof lanes);
  mix(buf.data(), kept);
  mix(&bytes, sizeof bytes);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return {{"path", path}, {"bytes", bytes}, {"hash64", hex}};
}

ArtifactWriter::ArtifactWriter(std::string path, const Provenance& p)
    : out_(path), file_(File::create(out_.temp(), out_.path())) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& in : p.inputs) inputs.push_back(describe_input(in));
  Group r = file_.root();
  write_attr(r, "kind", p.kind);
  write_attr(r, "stage", p.stage);
  write_attr(r, "rfcorr_version", std::string(RFCORR_VERSION));
  write_attr(r, "config", p.config.dump());
  write_attr(r, "inputs", inputs.dump());
  write_attr(r, "created", utc_now());
}

ArtifactWriter::~ArtifactWriter() {
  if (committed_) return;
  file_.abandon();  // out_ then removes the temporary
}

void ArtifactWriter::commit() {
  file_.close();
  out_.complete();
  committed_ = true;
}

ArtifactReader::ArtifactReader(const std::string& path, const std::string& expected_kind)
    : file_(File::open_read(path)) {
  if (expected_kind.empty()) return;
  Group r = file_.root();
  if (!has_attr(r, "kind"))
    throw InputError(path, "", "not an rfcorr artifact (no 'kind' attribute); expected a '" + expected_kind + "' file");
  std::string k = read_attr_string(r, "kind");
  if (k != expected_kind)
    throw InputError(path, "", "is a '" + k + "' artifact, expected a '" + expected_kind + "' artifact");
}

std::string ArtifactReader::kind() const { return read_attr_string(file_.root(), "kind"); }

nlohmann::json ArtifactReader::config() const {
  try {
    return config::parse_json(read_attr_string(file_.root(), "config"), "its JSON");
  } catch (const UsageError& e) {
    throw InputError(path(), "attribute config", e.what());
  }
}

std::string point_maps_in(const Group& root) {
  const std::vector<std::string> names = integer_vector_names(root);
  if (names.empty()) return " (it holds no point maps)";
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + std::string("/") + n;
  return " (its point maps: " + list + ")";
}

std::vector<int> read_index_dataset(const std::string& path, const std::string& dataset, int num_target,
                                    bool allow_none) {
  ArtifactReader reader(path, "");
  if (!reader.root().has(dataset)) throw InputError(path, "", "has no dataset '" + dataset + "'" + point_maps_in(reader.root()));
  Eigen::VectorXi m = read_vector<int32_t>(reader.root(), dataset);
  for (Eigen::Index i = 0; i < m.size(); ++i)
    if ((m[i] < 0 && !(allow_none && m[i] == -1)) || m[i] >= num_target)
      throw InputError(path, "/" + dataset + "[" + std::to_string(i) + "]",
                       "vertex index " + std::to_string(m[i]) + " is outside 0.." + std::to_string(num_target - 1));
  return std::vector<int>(m.data(), m.data() + m.size());
}

}  // namespace rfcorr::io
