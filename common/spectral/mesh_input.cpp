#include "spectral/mesh_input.hpp"

#include <algorithm>
#include <cctype>

#include "io/artifact.hpp"
#include "mesh/read.hpp"
#include "mesh/validate.hpp"
#include "util/error.hpp"

namespace rfcorr::spectral {

bool is_hdf5_path(const std::string& path) {
  auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return false;
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == "h5" || ext == "hdf5";
}

mesh::TriMesh load_mesh(const std::string& path) {
  mesh::TriMesh m;
  if (is_hdf5_path(path)) {
    io::ArtifactReader reader(path, "spectrum");
    if (!reader.root().has("mesh")) throw InputError(path, "/mesh", "the spectrum artifact has no mesh group");
    auto [handle, group] = reader.root().open_group("mesh");
    m.V = io::read_matrix<double>(group, "vertices", -1, 3);
    m.F = io::read_matrix<int32_t>(group, "faces", -1, 3);
  } else {
    m = mesh::read_mesh(path);
  }
  mesh::check_mesh(m, path);
  return m;
}

}  // namespace rfcorr::spectral
