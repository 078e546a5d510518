// Wavefront OBJ reader: only geometry (`v`) and faces (`f`) matter, and the normals (`vn`) of a point cloud
// (a file without faces); texture coordinates, groups, materials and smoothing are other statements and are
// skipped.
#include <climits>
#include <cmath>

#include "mesh/parse_util.hpp"
#include "mesh/read.hpp"
#include "util/error.hpp"

namespace rfcorr::mesh {
namespace {

using detail::fail;
using detail::Location;
using detail::quote;

/// A face corner that names a vertex not defined yet where it is used; checked once the file is read.
struct ForwardReference {
  long long index;  ///< 0-based
  long long line;
};

}  // namespace

TriMesh parse_obj(std::string_view data, const std::string& name, const ReadOptions& options) {
  if (data.substr(0, 3) == "\xEF\xBB\xBF") data.remove_prefix(3);
  detail::LineReader lines(data);
  detail::FaceCollector faces(name, options);
  std::vector<double> xyz, normals;
  long long bad_normal_line = 0;  // the first vn line without three finite numbers
  std::vector<long long> polygon;
  std::vector<ForwardReference> forward;
  std::string_view line, token;
  while (lines.next(line)) {
    std::string_view content = detail::strip_comment(line);
    if (!detail::next_token(content, token)) continue;
    const Location here{"line", lines.line_number()};
    if (token == "v") {
      for (int c = 0; c < 3; ++c) {
        double x;
        if (!detail::next_token(content, token))
          fail(name, here, "vertex with " + std::to_string(c) + " coordinates, 3 are needed");
        if (!detail::parse_double(token, x)) fail(name, here, "expected a vertex coordinate, got " + quote(token));
        if (!std::isfinite(x)) fail(name, here, "non-finite vertex coordinate " + quote(token));
        xyz.push_back(x);
      }
      // A fourth value (w) or an RGB colour may follow: ignored.
    } else if (token == "f") {
      const long long defined = (long long)(xyz.size() / 3);
      polygon.clear();
      while (detail::next_token(content, token)) {
        // Corner forms: v, v/vt, v//vn, v/vt/vn; only v matters.
        const std::string_view vertex = token.substr(0, token.find('/'));
        long long k;
        if (!detail::parse_int64(vertex, k))
          fail(name, here, "expected a vertex index in the face corner " + quote(token));
        if (k == 0) fail(name, here, "vertex index 0 in " + quote(token) + " (OBJ indices start at 1)");
        const long long index = k > 0 ? k - 1 : defined + k;
        if (index < 0)
          fail(name, here, "relative vertex index " + std::to_string(k) + " points before the first vertex (" +
                               std::to_string(defined) + " vertices defined so far)");
        if (index >= INT_MAX) fail(name, here, "vertex index " + std::to_string(k) + " out of range");
        if (index >= defined) forward.push_back({index, here.number});
        polygon.push_back(index);
      }
      faces.add(polygon.data(), int(polygon.size()), -1, here);
    } else if (token == "vn") {
      // Checked only if the file turns out to be a point cloud: a mesh's normals are not read.
      for (int c = 0; c < 3; ++c) {
        double x = 0;
        if (!bad_normal_line && (!detail::next_token(content, token) || !detail::parse_double(token, x) ||
                                 !std::isfinite(x)))
          bad_normal_line = here.number;
        normals.push_back(x);
      }
    }
    // Every other statement (vt, g, o, s, usemtl, mtllib, l, p, ...) does not describe the surface; normals
    // (vn) only matter for a point cloud.
  }
  const long long num_vertices = (long long)(xyz.size() / 3);
  for (const ForwardReference& r : forward)
    if (r.index >= num_vertices)
      fail(name, Location{"line", r.line},
           "vertex index " + std::to_string(r.index + 1) + " out of range (the file has " +
               std::to_string(num_vertices) + " vertices, indices 1.." + std::to_string(num_vertices) + ")");
  TriMesh mesh;
  mesh.V = detail::to_vertices(xyz);
  mesh.F = faces.finish();
  // A point cloud's normals: without faces, vn number k is the normal of v number k.
  if (mesh.F.rows() == 0 && !normals.empty()) {
    if (bad_normal_line)
      fail(name, Location{"line", bad_normal_line}, "a normal (vn) needs three finite numbers");
    if (normals.size() != xyz.size())
      fail(name, "a point cloud with " + std::to_string(num_vertices) + " vertices and " +
                     std::to_string(normals.size() / 3) + " normals (vn): expected one normal per vertex or none");
    mesh.N = detail::to_vertices(normals);
  }
  return mesh;
}

TriMesh read_obj(const std::string& path, const ReadOptions& options) {
  const std::string data = detail::load_file(path);
  return parse_obj(data, path, options);
}

}  // namespace rfcorr::mesh
