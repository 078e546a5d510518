// OFF reader. The format is line-oriented in practice: one vertex or face per line, with optional extra
// fields (colours, normals, texture coordinates) after the ones we need, so it is parsed line by line and
// everything after the first three coordinates or the listed indices is ignored.
#include <algorithm>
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

/// Parses an OFF keyword: [ST][C][N][4][n]OFF. Sets `has_dimension` for the nOFF variant.
bool parse_keyword(std::string_view t, bool& four_d, bool& has_dimension, bool& has_normals) {
  if (t.size() < 3 || t.substr(t.size() - 3) != "OFF") return false;
  t.remove_suffix(3);
  auto take = [&](std::string_view prefix) {
    if (t.substr(0, prefix.size()) != prefix) return false;
    t.remove_prefix(prefix.size());
    return true;
  };
  take("ST");
  take("C");
  has_normals = take("N");
  four_d = take("4");
  has_dimension = take("n");
  return t.empty();
}

class OffParser {
 public:
  OffParser(std::string_view data, const std::string& name, const ReadOptions& options)
      : name_(name), lines_(data), faces_(name, options) {}

  TriMesh parse() {
    parse_header();
    TriMesh mesh;
    mesh.V = read_vertices();
    read_faces();
    std::string_view extra;
    if (next_content(extra))
      fail(name_, here(),
           "unexpected data after the last face (the header announces " + std::to_string(num_faces_) +
               " faces): " + quote(extra));
    mesh.F = faces_.finish();
    if (mesh.F.rows() == 0 && has_normals_) mesh.N = detail::to_vertices(normals_);
    return mesh;
  }

 private:
  Location here() const { return {"line", lines_.line_number()}; }

  /// Next line that is neither blank nor a comment, without its comment.
  bool next_content(std::string_view& content) {
    std::string_view line;
    while (lines_.next(line)) {
      content = detail::strip_comment(line);
      if (!content.empty()) return true;
    }
    return false;
  }

  long long parse_count(std::string_view token, const char* what) {
    long long n;
    if (!detail::parse_int64(token, n))
      fail(name_, here(), std::string("expected the number of ") + what + ", got " + quote(token));
    if (n < 0 || n > INT_MAX) fail(name_, here(), std::string("invalid number of ") + what + ": " + quote(token));
    return n;
  }

  void parse_header() {
    std::string_view content, token;
    if (!next_content(content)) fail(name_, "empty file (no OFF header)");
    std::string_view probe = content;
    detail::next_token(probe, token);
    bool four_d = false, has_dimension = false;
    if (parse_keyword(token, four_d, has_dimension, has_normals_)) {
      content = probe;
      if (four_d) fail(name_, here(), "4-dimensional OFF (" + quote(token) + ") is not supported");
      std::string_view word = content;
      if (detail::next_token(word, token) && token == "BINARY")
        fail(name_, here(), "binary OFF is not supported (convert it to ASCII OFF or PLY)");
    } else {
      long long dummy;
      if (!detail::parse_int64(token, dummy))
        fail(name_, here(), "not an OFF file: expected the keyword OFF (or COFF, NOFF, STOFF...), got " +
                                quote(token));
      // No keyword: some writers start directly with the counts.
    }
    if (has_dimension) {
      if (!detail::next_token(content, token) && !(next_content(content) && detail::next_token(content, token)))
        fail(name_, here(), "file ends before the dimension of an nOFF file");
      if (parse_count(token, "dimensions") != 3)
        fail(name_, here(), "only 3-dimensional OFF is supported, this file declares " + std::string(token));
    }
    std::string_view counts = content;
    if (!detail::next_token(counts, token)) {
      if (!next_content(content)) fail(name_, here(), "file ends before the vertex and face counts");
      counts = content;
      detail::next_token(counts, token);
    }
    num_vertices_ = parse_count(token, "vertices");
    if (!detail::next_token(counts, token)) fail(name_, here(), "the header has no face count");
    num_faces_ = parse_count(token, "faces");
    if (detail::next_token(counts, token)) parse_count(token, "edges");  // value unused, but must be a count
    if (detail::next_token(counts, token))
      fail(name_, here(), "unexpected " + quote(token) + " after the counts 'vertices faces edges'");
  }

  Vertices read_vertices() {
    // Reserve no more than the bytes left could hold, so that a corrupt header cannot exhaust memory.
    std::vector<double> xyz;
    xyz.reserve(3 * size_t(std::min<long long>(num_vertices_, lines_.rest().size() / 6 + 1)));
    std::string_view content, token;
    for (long long i = 0; i < num_vertices_; ++i) {
      if (!next_content(content))
        fail(name_, here(),
             "file ends after " + std::to_string(i) + " of " + std::to_string(num_vertices_) + " vertices");
      for (int c = 0; c < 3; ++c) {
        if (!detail::next_token(content, token))
          fail(name_, here(), "vertex " + std::to_string(i) + " has " + std::to_string(c) +
                                  " coordinates, 3 are needed");
        double x;
        if (!detail::parse_double(token, x))
          fail(name_, here(), "vertex " + std::to_string(i) + ": expected a number, got " + quote(token));
        if (!std::isfinite(x))
          fail(name_, here(), "vertex " + std::to_string(i) + ": non-finite coordinate " + quote(token));
        xyz.push_back(x);
      }
      // A point cloud's normal (NOFF: nx ny nz after x y z) is kept; anything else (colour, texture
      // coordinates), and a mesh's normals, are ignored.
      if (has_normals_ && num_faces_ == 0)
        for (int c = 0; c < 3; ++c) {
          double x;
          if (!detail::next_token(content, token))
            fail(name_, here(), "vertex " + std::to_string(i) + " has " + std::to_string(c) +
                                    " normal components after x y z, 3 are needed (the keyword announces normals)");
          if (!detail::parse_double(token, x) || !std::isfinite(x))
            fail(name_, here(), "vertex " + std::to_string(i) + ": expected a finite normal component, got " +
                                    quote(token));
          normals_.push_back(x);
        }
    }
    return detail::to_vertices(xyz);
  }

  void read_faces() {
    std::string_view content, token;
    std::vector<long long> indices;
    faces_.reserve(size_t(std::min<long long>(num_faces_, lines_.rest().size() / 8 + 1)));
    for (long long f = 0; f < num_faces_; ++f) {
      if (!next_content(content))
        fail(name_, here(),
             "file ends after " + std::to_string(f) + " of " + std::to_string(num_faces_) + " faces");
      detail::next_token(content, token);
      long long n;
      if (!detail::parse_int64(token, n))
        fail(name_, here(), "expected the number of vertices of face " + std::to_string(f) + ", got " +
                                quote(token));
      if (n < 0 || n > INT_MAX) fail(name_, here(), "invalid face size " + quote(token));
      indices.clear();
      for (long long k = 0; k < n; ++k) {
        if (!detail::next_token(content, token))
          fail(name_, here(), "face " + std::to_string(f) + " announces " + std::to_string(n) +
                                  " vertices but lists " + std::to_string(k));
        long long index;
        if (!detail::parse_int64(token, index))
          fail(name_, here(), "face " + std::to_string(f) + ": expected a vertex index, got " + quote(token));
        indices.push_back(index);
      }
      // Fields after the indices are the face's colour: ignored.
      faces_.add(indices.data(), int(n), num_vertices_, here());
    }
  }

  const std::string& name_;
  detail::LineReader lines_;
  detail::FaceCollector faces_;
  long long num_vertices_ = 0;
  long long num_faces_ = 0;
  bool has_normals_ = false;    ///< the keyword has N (NOFF, CNOFF...)
  std::vector<double> normals_;  ///< a point cloud's nx, ny, nz per vertex
};

}  // namespace

TriMesh parse_off(std::string_view data, const std::string& name, const ReadOptions& options) {
  if (data.substr(0, 3) == "\xEF\xBB\xBF") data.remove_prefix(3);  // UTF-8 byte order mark
  return OffParser(data, name, options).parse();
}

TriMesh read_off(const std::string& path, const ReadOptions& options) {
  const std::string data = detail::load_file(path);
  return parse_off(data, path, options);
}

}  // namespace rfcorr::mesh
