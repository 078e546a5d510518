#include "wks/wks_io.hpp"

#include <cmath>

#include "io/artifact.hpp"
#include "util/error.hpp"

namespace rfcorr::wks {

void write_wks_table(const io::Group& root, const WksTable& t) {
  io::write_vector(root, "energies", t.energies);
  io::write_vector(root, "k_values", t.k_values);
  io::write_attr(root, "sigma", t.sigma);
  io::write_attr(root, "num_energies", int64_t(t.num_energies()));
  io::write_attr(root, "num_k", int64_t(t.num_k()));
  io::write_attr(root, "layout", std::string("feature-major: values[ik * num_energies + ie, vertex]"));
  io::write_attr(root, "normalisation", to_string(t.normalisation));
  if (t.weight_sums.size() > 0) io::write_vector(root, "weight_sums", t.weight_sums);
  io::write_attr(root, "formula",
                 std::string(t.normalisation == Normalisation::kNone
                                 ? "p(x;e,k) = sum_{i=c..k} w_e(l_i) phi_i(x)^2, "
                                 : "p(x;e,k) = sum_{i=c..k} w_e(l_i) phi_i(x)^2 / sum_{i=c..k} w_e(l_i), ") +
                     "w_e(l) = exp(-(log e - log l)^2 / (2 sigma^2)), c = number of zero eigenvalues");
  if (t.num_orientation_features() > 0) {
    io::write_matrix(root, "orientation_pairs", t.orientation_pairs);
    io::write_attr(root, "orientation_smoothing", int64_t(t.orientation_smoothing));
    io::write_attr(root, "orientation_rows",
                   std::string("values[num_k * num_energies + j] = <n, grad f_a x grad f_b>, (a, b) = "
                               "orientation_pairs[j] energy indices, f = the per_energy WKS at the largest k, "
                               "low-passed on orientation_smoothing eigenpairs"));
  }
  io::write_array<float>(root, "values", t.values.data(), {hsize_t(t.values.rows()), hsize_t(t.values.cols())});
}

WksTable read_wks_table(const std::string& path) {
  io::ArtifactReader reader(path, "wks");
  const io::Group root = reader.root();
  WksTable t;
  t.energies = io::read_vector<double>(root, "energies");
  t.k_values = io::read_vector<int32_t>(root, "k_values");
  t.sigma = io::read_attr_double(root, "sigma");
  if (io::has_attr(root, "normalisation")) {  // tables written before the option are per_energy
    const std::string name = io::read_attr_string(root, "normalisation");
    try {
      t.normalisation = parse_normalisation(name);
    } catch (const std::invalid_argument& e) {
      throw InputError(path, "normalisation", e.what());
    }
  }
  if (root.has("weight_sums")) {
    t.weight_sums = io::read_vector<double>(root, "weight_sums");
    if (t.weight_sums.size() != long(t.energies.size()) * long(t.k_values.size()))
      throw InputError(path, "/weight_sums", "expected one entry per feature row (num_k x num_energies)");
  }
  const auto dims = io::dataset_dims(root, "values");
  if (dims.size() != 2)
    throw InputError(path, "/values", "expected a 2-D dataset [num_k * num_energies, num_vertices]");
  if (root.has("orientation_pairs")) {  // tables written before orientation rows have none
    t.orientation_pairs = io::read_matrix<int32_t>(root, "orientation_pairs", -1, 2);
    t.orientation_smoothing = int(io::read_attr_int(root, "orientation_smoothing"));
    for (Eigen::Index j = 0; j < t.orientation_pairs.rows(); ++j)
      if (t.orientation_pairs(j, 0) < 0 || t.orientation_pairs(j, 1) < 0 ||
          t.orientation_pairs(j, 0) >= t.energies.size() || t.orientation_pairs(j, 1) >= t.energies.size())
        throw InputError(path, "/orientation_pairs", "row " + std::to_string(j) + " names an energy index outside 0.." +
                                                          std::to_string(t.energies.size() - 1));
    if (t.orientation_smoothing < 1) throw InputError(path, "orientation_smoothing", "must be positive");
  }
  const long features = long(t.energies.size()) * long(t.k_values.size()) + long(t.orientation_pairs.rows());
  if (long(dims[0]) != features)
    throw InputError(path, "/values", "has " + std::to_string(dims[0]) +
                                          " rows, expected num_k x num_energies + orientation rows = " +
                                          std::to_string(features));
  // Straight into the table's memory: a table is hundreds of MB, and io::read_matrix would hold it twice.
  t.values.resize(Eigen::Index(dims[0]), Eigen::Index(dims[1]));
  io::Handle dataset(H5Dopen2(root.id(), "values", H5P_DEFAULT));
  if (!dataset.valid() || H5Dread(dataset.id(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.values.data()) < 0)
    throw IoError(path + ": cannot read /values");
  if (!(t.sigma > 0) || !std::isfinite(t.sigma)) throw InputError(path, "sigma", "must be positive");
  for (Eigen::Index i = 0; i < t.energies.size(); ++i)
    if (!(t.energies(i) > 0) || (i > 0 && !(t.energies(i) > t.energies(i - 1))))
      throw InputError(path, "/energies", "must be positive and ascending (entry " + std::to_string(i) + ")");
  for (Eigen::Index i = 0; i < t.k_values.size(); ++i)
    if (t.k_values(i) < 1 || (i > 0 && t.k_values(i) <= t.k_values(i - 1)))
      throw InputError(path, "/k_values", "must be positive and ascending (entry " + std::to_string(i) + ")");
  if (!t.values.allFinite()) throw InputError(path, "/values", "non-finite values");
  return t;
}

}  // namespace rfcorr::wks
