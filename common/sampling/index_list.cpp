#include "sampling/index_list.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "geodesic/mesh_input.hpp"
#include "io/artifact.hpp"
#include "util/error.hpp"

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
    if (hash != std::string::npos) text.resize(hash);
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

std::vector<int> read_samples(const std::string& path, int num_vertices) {
  if (!geodesic::is_hdf5_path(path)) return read_vertex_list(path, 0, num_vertices);
  io::ArtifactReader reader(path, "fps");
  Eigen::VectorXi s = io::read_vector<int32_t>(reader.root(), "samples");
  for (Eigen::Index k = 0; k < s.size(); ++k)
    if (s[k] < 0 || (num_vertices >= 0 && s[k] >= num_vertices))
      throw InputError(path, "/samples[" + std::to_string(k) + "]",
                       "vertex index " + std::to_string(s[k]) + " is outside 0.." + std::to_string(num_vertices - 1));
  return std::vector<int>(s.data(), s.data() + s.size());
}

}  // namespace rfcorr::sampling
