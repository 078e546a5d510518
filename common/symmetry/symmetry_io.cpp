#include "symmetry/symmetry_io.hpp"

#include "io/artifact.hpp"

namespace rfcorr::symmetry {

void write_symmetry(const io::Group& root, const SymmetryResult& sym, int num_vertices) {
  io::write_vector(root, "symmetry", Eigen::Map<const Eigen::VectorXi>(sym.map.data(), Eigen::Index(sym.map.size())));
  io::write_vector(root, "residual",
                   Eigen::Map<const Eigen::VectorXd>(sym.residual.data(), Eigen::Index(sym.residual.size())).cast<float>().eval());
  const Eigen::Vector4d plane(sym.normal.x(), sym.normal.y(), sym.normal.z(), sym.offset);
  io::write_vector(root, "plane", plane);
  io::write_attr(root, "mean_residual", sym.mean_residual);
  io::write_attr(root, "max_residual", sym.max_residual);
  io::write_attr(root, "involution", sym.involution);
  io::write_attr(root, "sqrt_area", sym.sqrt_area);
  io::write_attr(root, "num_vertices", int64_t(num_vertices));
}

void write_comparison(const io::Group& root, const SymmetryComparison& c) {
  io::write_attr(root, "compare_file", c.file);
  io::write_attr(root, "compare_vertices", int64_t(c.vertices));
  io::write_attr(root, "compare_identical", c.identical);
  io::write_attr(root, "compare_mean", c.mean);
  io::write_attr(root, "compare_median", c.median);
  io::write_attr(root, "compare_max", c.max);
  io::write_attr(root, "compare_within_005", c.within_005);
  io::write_attr(root, "compare_within_010", c.within_010);
}

std::vector<int> read_symmetry_map(const std::string& path, int num_vertices) {
  return io::read_index_dataset(path, "symmetry", num_vertices, true);
}

}  // namespace rfcorr::symmetry
