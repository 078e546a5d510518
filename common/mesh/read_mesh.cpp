#include <algorithm>
#include <cctype>
#include <filesystem>

#include "mesh/read.hpp"
#include "util/error.hpp"

namespace rfcorr::mesh {

TriMesh read_mesh(const std::string& path, const ReadOptions& options) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".off") return read_off(path, options);
  if (ext == ".ply") return read_ply(path, options);
  if (ext == ".obj") return read_obj(path, options);
  if (ext == ".mat") return read_mat(path, options);
  throw InputError(path, "",
                   "unknown mesh format " + (ext.empty() ? std::string("(no extension)") : "'" + ext + "'") +
                       "; accepted: .off, .ply, .obj, .mat (TOSCA MATLAB)");
}

}  // namespace rfcorr::mesh
