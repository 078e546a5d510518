// TOSCA's MATLAB files, read with libmatio: a struct `surface` with fields X, Y, Z (coordinate vectors) and
// TRIV (triangles, 1-based, stored as double or as an integer class).
#include <matio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>

#include "mesh/parse_util.hpp"
#include "mesh/read.hpp"
#include "util/error.hpp"

namespace rfcorr::mesh {
namespace {

using detail::fail;

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};

template <class T>
void append_as_double(const void* data, size_t n, std::vector<double>& out) {
  const T* p = static_cast<const T*>(data);
  for (size_t i = 0; i < n; ++i) out.push_back(double(p[i]));
}

/// The elements of a real numeric array, column-major, as doubles; false for any other kind of variable.
bool numeric_values(const matvar_t* v, std::vector<double>& out) {
  if (v == nullptr || v->isComplex || v->data == nullptr) return false;
  size_t n = 1;
  for (int d = 0; d < v->rank; ++d) n *= v->dims[d];
  if (v->data_size <= 0 || v->nbytes < n * size_t(v->data_size)) return false;
  out.clear();
  out.reserve(n);
  switch (v->class_type) {
    case MAT_C_DOUBLE: append_as_double<double>(v->data, n, out); break;
    case MAT_C_SINGLE: append_as_double<float>(v->data, n, out); break;
    case MAT_C_INT8: append_as_double<int8_t>(v->data, n, out); break;
    case MAT_C_UINT8: append_as_double<uint8_t>(v->data, n, out); break;
    case MAT_C_INT16: append_as_double<int16_t>(v->data, n, out); break;
    case MAT_C_UINT16: append_as_double<uint16_t>(v->data, n, out); break;
    case MAT_C_INT32: append_as_double<int32_t>(v->data, n, out); break;
    case MAT_C_UINT32: append_as_double<uint32_t>(v->data, n, out); break;
    case MAT_C_INT64: append_as_double<int64_t>(v->data, n, out); break;
    case MAT_C_UINT64: append_as_double<uint64_t>(v->data, n, out); break;
    default: return false;
  }
  return true;
}

/// True when `path` starts like a MATLAB v7.3 file (a MAT header in front of an HDF5 container).
bool looks_like_v73(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  char header[128] = {};
  const size_t n = std::fread(header, 1, sizeof header, f);
  std::fclose(f);
  return std::string_view(header, n).find("MATLAB 7.3 MAT-file") != std::string_view::npos;
}

/// A MATLAB v5/v7 file (128-byte header, then data elements, each an 8-byte tag of type and byte count and
/// that many bytes) whose last element ends beyond the end of the file: cut short in a copy or a download.
/// matio reads such a file without a word, the missing bytes as zeros (8 bytes short: the last z is 0), so
/// the sizes are checked here, before any value is read. Other versions are left to matio.
void check_not_truncated(const std::string& path, std::uint64_t bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return;
  unsigned char header[128];
  const bool has_header = std::fread(header, 1, sizeof header, f) == sizeof header;
  const bool v5 = has_header && ((header[126] == 'I' && header[127] == 'M') || (header[126] == 'M' && header[127] == 'I')) &&
                  std::memcmp(header, "MATLAB 7.3", 10) != 0;
  const bool swap = has_header && header[126] == 'M';  // written big-endian
  auto u32 = [swap](const unsigned char* b) {
    return swap ? (std::uint32_t(b[0]) << 24 | std::uint32_t(b[1]) << 16 | std::uint32_t(b[2]) << 8 | b[3])
                : (std::uint32_t(b[3]) << 24 | std::uint32_t(b[2]) << 16 | std::uint32_t(b[1]) << 8 | b[0]);
  };
  std::uint64_t at = 128;
  std::string problem;
  while (v5 && at < bytes) {
    unsigned char tag[8];
    if (std::fseek(f, long(at), SEEK_SET) != 0) break;
    if (bytes - at < 8 || std::fread(tag, 1, 8, f) != 8) {
      problem = "it ends " + std::to_string(bytes - at) + " bytes into the tag of a data element at byte " + std::to_string(at);
      break;
    }
    const std::uint32_t type = u32(tag), size = u32(tag + 4);
    if ((type >> 16) != 0) {  // a small element: its data are in the tag
      at += 8;
      continue;
    }
    const std::uint64_t end = at + 8 + size;
    if (end > bytes) {
      problem = "the data element at byte " + std::to_string(at) + " declares " + std::to_string(size) +
                " bytes, but the file ends " + std::to_string(end - bytes) + " bytes before its end";
      break;
    }
    at = type == 15 ? end : std::min<std::uint64_t>(bytes, (end + 7) / 8 * 8);  // 15: compressed, not padded
  }
  std::fclose(f);
  if (!problem.empty())
    fail(path, "truncated (" + std::to_string(bytes) + " bytes): " + problem + "; the file is incomplete, copy it again");
}

const char* version_name(mat_ft v) {
  switch (v) {
    case MAT_FT_MAT73: return "v7.3 (HDF5-based)";
    case MAT_FT_MAT5: return "v5/v7";
    case MAT_FT_MAT4: return "v4";
    default: return "of unknown version";
  }
}

std::string format_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string rows_by_cols(const matvar_t* v) {
  std::string s;
  for (int d = 0; d < v->rank; ++d) s += (d ? " x " : "") + std::to_string(v->dims[d]);
  return s;
}

}  // namespace

TriMesh read_mat(const std::string& path, const ReadOptions&) {
  detail::check_readable(path);
  {
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(path, ec);
    // matio opens an empty (or very short) file as a MATLAB v4 file with no variables.
    if (!ec && bytes < 128) fail(path, bytes == 0 ? "is empty, not a MATLAB .mat file"
                                                  : "is " + std::to_string(bytes) + " bytes: not a MATLAB .mat file (too short for its header)");
    if (!ec) check_not_truncated(path, bytes);
  }
  std::unique_ptr<mat_t, MatCloser> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) {
    if (looks_like_v73(path))
      fail(path, "a MATLAB v7.3 (HDF5-based) file that matio cannot open: either the file is damaged or "
                 "this matio was built without HDF5; save it with save(..., '-v7') or convert it to OFF/PLY");
    fail(path, "not a MATLAB .mat file that matio can read");
  }
  const std::string kind = std::string("MATLAB ") + version_name(Mat_GetVersion(mat.get())) + " file";
  std::unique_ptr<matvar_t, VarFreer> surface(Mat_VarRead(mat.get(), "surface"));
  if (!surface) fail(path, kind + " without a variable 'surface' (TOSCA layout: surface.X, .Y, .Z, .TRIV)");
  if (surface->class_type != MAT_C_STRUCT) fail(path, "the variable 'surface' is not a struct");

  auto field = [&](const char* name) {
    matvar_t* v = Mat_VarGetStructFieldByName(surface.get(), name, 0);
    if (!v) fail(path, std::string("the struct 'surface' has no field '") + name + "'");
    return v;
  };
  std::vector<double> coords[3];
  const char* axes[3] = {"X", "Y", "Z"};
  long long n = -1;
  for (int a = 0; a < 3; ++a) {
    const matvar_t* v = field(axes[a]);
    if (!numeric_values(v, coords[a]))
      fail(path, std::string("surface.") + axes[a] + " is not a real numeric array");
    if (v->rank != 2 || (v->dims[0] != 1 && v->dims[1] != 1))
      fail(path, std::string("surface.") + axes[a] + " is " + rows_by_cols(v) + ", expected a vector");
    if (n >= 0 && (long long)coords[a].size() != n)
      fail(path, std::string("surface.") + axes[a] + " has " + std::to_string(coords[a].size()) +
                     " elements, surface.X has " + std::to_string(n));
    n = (long long)coords[a].size();
  }
  TriMesh mesh;
  mesh.V.resize(n, 3);
  for (long long i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(coords[a][i]))
        fail(path, std::string("surface.") + axes[a] + "(" + std::to_string(i + 1) + ") is not finite");
      mesh.V(i, a) = coords[a][i];
    }

  const matvar_t* triv = field("TRIV");
  std::vector<double> t;
  if (!numeric_values(triv, t)) fail(path, "surface.TRIV is not a real numeric array");
  if (triv->rank != 2 || (triv->dims[1] != 3 && triv->dims[0] != 3))
    fail(path, "surface.TRIV is " + rows_by_cols(triv) + ", expected m x 3 (one triangle per row)");
  // Column-major storage: an m x 3 TRIV has row r at r, r+m, r+2m; a 3 x m one at 3r, 3r+1, 3r+2.
  const bool rows_are_faces = triv->dims[1] == 3;
  const size_t m = rows_are_faces ? triv->dims[0] : triv->dims[1];
  mesh.F.resize(Eigen::Index(m), 3);
  for (size_t r = 0; r < m; ++r)
    for (int c = 0; c < 3; ++c) {
      const double x = rows_are_faces ? t[r + c * m] : t[3 * r + c];
      if (x != std::floor(x) || x < 1 || x > double(n))
        fail(path, "surface.TRIV(" + std::to_string(r + 1) + "," + std::to_string(c + 1) + ") = " +
                       format_number(x) + " is not a vertex index in 1.." + std::to_string(n));
      mesh.F(Eigen::Index(r), c) = int(x) - 1;
    }
  return mesh;
}

}  // namespace rfcorr::mesh
