#include "sampling/index_list.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "spectral/mesh_input.hpp"
#include "io/artifact.hpp"
#include "util/error.hpp"
#include "util/random.hpp"

namespace rfcorr::sampling {

std::vector<long long> IndexTable::flat() const {
  std::vector<long long> all;
  for (const auto& r : rows) all.insert(all.end(), r.begin(), r.end());
  return all;
}

IndexTable read_index_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open the file");
  IndexTable table;
  std::string text;
  int number = 0;
  while (std::getline(in, text)) {
    ++number;
    auto hash = text.find('#');
    if (hash != std::string::npos) {
      std::string comment = text.substr(hash + 1);
      const auto first = comment.find_first_not_of(" \t\r");
      const auto last = comment.find_last_not_of(" \t\r");
      table.comments.push_back(first == std::string::npos ? std::string() : comment.substr(first, last - first + 1));
      text.resize(hash);
    }
    std::istringstream tokens(text);
    std::string token;
    std::vector<long long> row;
    while (tokens >> token) {
      char* end = nullptr;
      double value = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0' || !std::isfinite(value) || value != std::floor(value) ||
          std::abs(value) > 9e15)
        throw InputError(path, "line " + std::to_string(number),
                         "'" + token + "' is not an index (an integral number)");
      row.push_back((long long)value);
    }
    if (!row.empty()) {
      table.rows.push_back(std::move(row));
      table.line.push_back(number);
    }
  }
  if (in.bad()) throw IoError(path + ": read error");
  return table;
}

std::vector<int> read_vertex_list(const std::string& path, int base, int num_vertices, bool allow_none) {
  IndexTable table = read_index_table(path);
  std::vector<int> out;
  for (size_t r = 0; r < table.rows.size(); ++r)
    for (size_t c = 0; c < table.rows[r].size(); ++c) {
      long long v = table.rows[r][c] - base;
      if (allow_none && v == -1) {
        out.push_back(-1);
        continue;
      }
      if (v < 0 || (num_vertices >= 0 && v >= num_vertices))
        throw InputError(path, "line " + std::to_string(table.line[r]) + ", entry " + std::to_string(out.size() + 1),
                         "index " + std::to_string(table.rows[r][c]) + " is outside " + std::to_string(base) + ".." +
                             std::to_string(num_vertices - 1 + base) + (base ? " (1-based)" : " (0-based)"));
      out.push_back(int(v));
    }
  return out;
}

namespace {

std::string hex(std::uint64_t x) {
  char text[20];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(x));
  return text;
}

/// The samples (and, for an artifact, what it records of the mesh it sampled), checked against `num_vertices`.
std::vector<int> read_checked(const std::string& path, int num_vertices, const mesh::TriMesh* mesh,
                              const std::string& mesh_name) {
  std::vector<int> samples;
  if (!spectral::is_hdf5_path(path)) {
    samples = read_vertex_list(path, 0, num_vertices);
  } else {
    io::ArtifactReader reader(path, "fps");
    const io::Group root = reader.root();
    const std::string on = mesh_name.empty() ? std::string("the mesh") : mesh_name;
    if (io::has_attr(root, "num_vertices") && num_vertices >= 0 && io::read_attr_int(root, "num_vertices") != num_vertices)
      throw InputError(path, "", "the samples were taken on a mesh of " +
                                     std::to_string(io::read_attr_int(root, "num_vertices")) + " vertices, but " + on +
                                     " has " + std::to_string(num_vertices) + ": samples of another shape");
    if (mesh && io::has_attr(root, "num_faces") && io::has_attr(root, "connectivity")) {
      const int64_t faces = io::read_attr_int(root, "num_faces");
      const std::string recorded = io::read_attr_string(root, "connectivity");
      if (faces != mesh->num_faces() || recorded != hex(connectivity_fingerprint(*mesh)))
        throw InputError(path, "", "the samples were taken on another mesh (" + std::to_string(faces) +
                                       " faces, connectivity " + recorded + ") than " + on + " (" +
                                       std::to_string(mesh->num_faces()) + " faces, connectivity " +
                                       hex(connectivity_fingerprint(*mesh)) + "): samples of another shape");
    }
    Eigen::VectorXi s = io::read_vector<int32_t>(root, "samples");
    for (Eigen::Index k = 0; k < s.size(); ++k)
      if (s[k] < 0 || (num_vertices >= 0 && s[k] >= num_vertices))
        throw InputError(path, "/samples[" + std::to_string(k) + "]",
                         "vertex index " + std::to_string(s[k]) + " is outside 0.." + std::to_string(num_vertices - 1));
    samples.assign(s.data(), s.data() + s.size());
  }
  if (samples.empty()) throw InputError(path, "", "holds no samples (at least one vertex is needed)");
  return samples;
}

}  // namespace

std::uint64_t connectivity_fingerprint(const mesh::TriMesh& mesh) {
  // A sum over faces of a hash of the face's sorted vertices: independent of face order and orientation.
  std::uint64_t sum = util::splitmix64_finalize(std::uint64_t(mesh.num_vertices()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    std::uint64_t v[3] = {std::uint64_t(std::uint32_t(mesh.F(f, 0))), std::uint64_t(std::uint32_t(mesh.F(f, 1))),
                          std::uint64_t(std::uint32_t(mesh.F(f, 2)))};
    if (v[0] > v[1]) std::swap(v[0], v[1]);
    if (v[1] > v[2]) std::swap(v[1], v[2]);
    if (v[0] > v[1]) std::swap(v[0], v[1]);
    sum += util::splitmix64_finalize(util::splitmix64_finalize(util::splitmix64_finalize(v[0]) ^ v[1]) ^ v[2]);
  }
  return sum;
}

void write_sampled_mesh(const io::Group& root, const mesh::TriMesh& mesh) {
  io::write_attr(root, "num_vertices", int64_t(mesh.num_vertices()));
  io::write_attr(root, "num_faces", int64_t(mesh.num_faces()));
  io::write_attr(root, "connectivity", hex(connectivity_fingerprint(mesh)));
}

std::vector<int> read_samples(const std::string& path, int num_vertices) {
  return read_checked(path, num_vertices, nullptr, "");
}

std::vector<int> read_samples(const std::string& path, const mesh::TriMesh& mesh, const std::string& mesh_name) {
  return read_checked(path, mesh.num_vertices(), &mesh, mesh_name);
}

}  // namespace rfcorr::sampling
