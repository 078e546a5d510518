#include "eval/inputs.hpp"

#include "correspondence/correspondence.hpp"
#include "spectral/mesh_input.hpp"
#include "io/artifact.hpp"
#include "io/hdf5.hpp"
#include "sampling/index_list.hpp"
#include "symmetry/symmetry_io.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

namespace rfcorr::eval {

VertexMap read_map(const std::string& path, int num_target, int base, const std::string& dataset) {
  if (spectral::is_hdf5_path(path)) return io::read_index_dataset(path, dataset, num_target, false);
  return sampling::read_vertex_list(path, base, num_target);
}

VertexMap identity_truth(int num_source, int num_target, const std::string& hint) {
  if (num_source != num_target)
    throw InputError("ground truth", "", "the identity needs equal vertex counts, but the map has " +
                                             std::to_string(num_source) + " entries and the target " +
                                             std::to_string(num_target) + " vertices (" + hint + ")");
  VertexMap g(static_cast<size_t>(num_source));
  for (int i = 0; i < num_source; ++i) g[size_t(i)] = i;
  return g;
}

VertexMap read_truth(const std::string& path, int num_source, int num_target, int base) {
  VertexMap g;
  if (spectral::is_hdf5_path(path)) {
    g = io::read_index_dataset(path, "map", num_target, true);
  } else {
    sampling::IndexTable table = sampling::read_index_table(path);
    bool pairs = !table.rows.empty();
    for (const auto& r : table.rows) pairs = pairs && r.size() == 2;
    if (pairs && table.rows.size() > 1) {
      g.assign(size_t(num_source), -1);
      for (size_t r = 0; r < table.rows.size(); ++r) {
        long long m = table.rows[r][0] - base, n = table.rows[r][1] - base;
        std::string where = "line " + std::to_string(table.line[r]);
        if (m < 0 || m >= num_source)
          throw InputError(path, where, "source vertex " + std::to_string(table.rows[r][0]) + " is outside " +
                                            std::to_string(base) + ".." + std::to_string(num_source - 1 + base));
        if (n < 0 || n >= num_target)
          throw InputError(path, where, "target vertex " + std::to_string(table.rows[r][1]) + " is outside " +
                                            std::to_string(base) + ".." + std::to_string(num_target - 1 + base));
        if (g[size_t(m)] >= 0) throw InputError(path, where, "source vertex " + std::to_string(table.rows[r][0]) + " is listed twice");
        g[size_t(m)] = int(n);
      }
      return g;
    }
    g = sampling::read_vertex_list(path, base, num_target, true);
  }
  if (int(g.size()) != num_source)
    throw InputError(path, "", "has " + std::to_string(g.size()) + " entries, but the map has " +
                                   std::to_string(num_source) + " (one per source vertex)");
  return g;
}

VertexMap read_symmetry(const std::string& path, int num_vertices, int base) {
  VertexMap s = spectral::is_hdf5_path(path) ? symmetry::read_symmetry_map(path, num_vertices)
                                             : sampling::read_vertex_list(path, base, num_vertices, true);
  if (int(s.size()) != num_vertices)
    throw InputError(path, "", "has " + std::to_string(s.size()) + " entries, but the target has " +
                                   std::to_string(num_vertices) + " vertices");
  return s;
}

SymmetryWithQuality read_symmetry_with_quality(const std::string& path, int num_vertices) {
  SymmetryWithQuality s{read_symmetry(path, num_vertices, 0), std::nullopt};
  if (!spectral::is_hdf5_path(path)) return s;
  io::ArtifactReader reader(path, "symmetry");
  if (io::has_attr(reader.root(), "mean_residual"))
    s.mean_residual = io::read_attr_double(reader.root(), "mean_residual");
  return s;
}

std::string untrusted_symmetry_message(const std::string& what, double residual, double max_residual) {
  return what + ": the reflected surface lies " + std::to_string(residual) +
         " sqrt(area) from the surface on average (orientation_max_residual " + std::to_string(max_residual) +
         "): this symmetry map is not used, and no side is decided";
}

VertexMap read_trusted_symmetry(const std::string& path, int num_vertices, double max_residual) {
  SymmetryWithQuality s = read_symmetry_with_quality(path, num_vertices);
  if (s.mean_residual && !(*s.mean_residual <= max_residual)) {
    log::warn(untrusted_symmetry_message(path, *s.mean_residual, max_residual));
    return {};
  }
  return std::move(s.map);
}

TruthPoints read_truth_pairs(const std::string& path, int num_source, int num_target, int base) {
  correspondence::PointPairs pairs = correspondence::read_vertex_pairs(path, num_source, num_target, base);
  return TruthPoints{std::move(pairs.source), std::move(pairs.target), {}};
}

TruthPoints read_common_point_truth(const std::string& source_points, const std::string& target_points,
                                    const std::string& target_mirror_points, int num_source, int num_target, int base) {
  using namespace correspondence;
  const CommonPoints a = read_common_points(source_points, num_source, base);
  const CommonPoints b = read_common_points(target_points, num_target, base, long(a.size()));
  const CommonPoints s = target_mirror_points.empty()
                             ? CommonPoints()
                             : read_common_points(target_mirror_points, num_target, base, long(a.size()));
  PointPairs pairs = pair_common_points(a, b, s, source_points, target_points, target_mirror_points);
  return TruthPoints{std::move(pairs.source), std::move(pairs.target), std::move(pairs.mirror)};
}

void mirror_by_symmetry(TruthPoints& points, const VertexMap& symmetry, int num_target) {
  if (int(symmetry.size()) != num_target)
    throw InputError("symmetry map", "", "has " + std::to_string(symmetry.size()) + " entries for " +
                                             std::to_string(num_target) + " target vertices");
  points.mirror.resize(points.target.size());
  for (size_t k = 0; k < points.target.size(); ++k) points.mirror[k] = symmetry[size_t(points.target[k])];
}

}  // namespace rfcorr::eval
