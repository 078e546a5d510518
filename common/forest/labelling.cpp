#include "forest/labelling.hpp"

#include "sampling/index_list.hpp"
#include "util/error.hpp"

namespace rfcorr::forest {

std::vector<int> read_labelling(const std::string& path, int num_vertices, int num_labels, int base) {
  if (base != 0 && base != 1) throw UsageError("label base must be 0 or 1, got " + std::to_string(base));
  const sampling::IndexTable table = sampling::read_index_table(path);
  auto check_label = [&](long long value, int line, bool allow_none) -> int {
    const long long label = value - base;
    if (allow_none && label == -1) return -1;
    if (label < 0 || label >= num_labels)
      throw InputError(path, "line " + std::to_string(line),
                       "label " + std::to_string(value) + " is outside " + std::to_string(base) + ".." +
                           std::to_string(num_labels - 1 + base) + " (the label set has " +
                           std::to_string(num_labels) + " labels, base " + std::to_string(base) + ")");
    return int(label);
  };
  bool pairs = !table.rows.empty();
  for (const auto& row : table.rows) pairs = pairs && row.size() == 2;
  std::vector<int> labels(std::size_t(num_vertices), -1);
  if (pairs && !(table.rows.size() == 1 && num_vertices == 2)) {
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      const long long vertex = table.rows[r][0] - base;
      const int line = table.line[r];
      if (vertex < 0 || vertex >= num_vertices)
        throw InputError(path, "line " + std::to_string(line),
                         "vertex " + std::to_string(table.rows[r][0]) + " is outside " + std::to_string(base) +
                             ".." + std::to_string(num_vertices - 1 + base) + " (the shape has " +
                             std::to_string(num_vertices) + " vertices)");
      if (labels[std::size_t(vertex)] != -1)
        throw InputError(path, "line " + std::to_string(line),
                         "vertex " + std::to_string(table.rows[r][0]) + " is labelled twice");
      labels[std::size_t(vertex)] = check_label(table.rows[r][1], line, false);
    }
    return labels;
  }
  // One label per vertex: entry i labels vertex i, whatever the line layout.
  std::size_t count = 0;
  for (const auto& row : table.rows) count += row.size();
  if (count != std::size_t(num_vertices))
    throw InputError(path, "",
                     "has " + std::to_string(count) + " labels for a shape of " + std::to_string(num_vertices) +
                         " vertices (expected one label per vertex, or 'vertex label' pairs)");
  std::size_t v = 0;
  for (std::size_t r = 0; r < table.rows.size(); ++r)
    for (long long value : table.rows[r]) labels[v++] = check_label(value, table.line[r], true);
  return labels;
}

}  // namespace rfcorr::forest
