#pragma once
// Internal to the mesh readers: loading a file whole, walking its lines, parsing numbers without iostream, and
// collecting faces under the polygon policy. Not part of the public API (include mesh/read.hpp instead).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "mesh/mesh.hpp"
#include "mesh/read.hpp"

namespace rfcorr::mesh::detail {

/// Reads a whole file into memory; throws IoError when it is missing, a folder, or unreadable.
/// @param[in] path  file to read
/// @return the file's bytes
std::string load_file(const std::string& path);

/// Throws IoError when `path` is missing, a folder, or cannot be opened for reading.
void check_readable(const std::string& path);

/// A short quote of a token for error messages (at most 40 characters, control bytes escaped).
std::string quote(std::string_view token);

/// Walks the lines of a text buffer, counting them from 1; strips a trailing '\r' (Windows line endings).
class LineReader {
 public:
  explicit LineReader(std::string_view data) : data_(data) {}
  /// Next line without its terminator; false at the end of the buffer.
  bool next(std::string_view& line);
  /// Number of the line last returned by next() (1-based).
  long long line_number() const { return line_; }
  /// Bytes not consumed yet.
  std::string_view rest() const { return data_.substr(pos_); }

 private:
  std::string_view data_;
  size_t pos_ = 0;
  long long line_ = 0;
};

/// Removes a '#' comment and surrounding whitespace.
std::string_view strip_comment(std::string_view line);

/// True for the whitespace that separates tokens in the text formats.
inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// Splits the next whitespace-separated token off the front of `line`; false when none is left.
bool next_token(std::string_view& line, std::string_view& token);

/// Parses a whole token as a finite or non-finite double (locale-independent, accepts a leading '+').
bool parse_double(std::string_view token, double& value);

/// Parses a whole token as a base-10 integer (accepts a leading '+').
bool parse_int64(std::string_view token, long long& value);

/// Where a face came from, formatted only when an error is reported: "line N" or "face element N".
struct Location {
  const char* kind;  ///< "line" (text formats, numbered from 1) or e.g. "face element" (binary PLY)
  long long number;
  std::string str() const;  ///< "line 12", "face element 3 (from 0)"
};

/// Collects polygons as triangles, applying ReadOptions::polygons, and checks their vertex indices.
class FaceCollector {
 public:
  /// @param[in] file     name for error messages
  /// @param[in] options  the polygon policy
  FaceCollector(const std::string& file, const ReadOptions& options) : file_(file), options_(options) {}

  /// Adds one polygon of 0-based indices; throws InputError (naming `where`) when it has fewer than 3
  /// vertices, an index outside [0, num_vertices), or more than 3 vertices under PolygonPolicy::kReject.
  /// @param[in] indices       the polygon's vertex indices, 0-based
  /// @param[in] n             number of indices
  /// @param[in] num_vertices  vertex count the indices must stay below (-1: checked later by the caller)
  /// @param[in] where         location of the polygon in the file
  void add(const long long* indices, int n, long long num_vertices, const Location& where);

  /// Number of polygons with more than 3 vertices that were fan-triangulated.
  long long polygons_split() const { return split_; }
  /// Number of polygons added (before triangulation).
  long long polygons() const { return polygons_; }

  /// Reserves room for about `n` triangles.
  void reserve(size_t n) { tri_.reserve(3 * n); }
  /// The triangles collected so far, flat (3 indices each).
  const std::vector<int>& flat() const { return tri_; }
  /// Moves the triangles into a Faces matrix and warns once about split polygons.
  Faces finish();

 private:
  const std::string& file_;
  const ReadOptions& options_;
  std::vector<int> tri_;
  long long split_ = 0;
  long long polygons_ = 0;
};

/// Throws InputError "file: where: problem".
[[noreturn]] void fail(const std::string& file, const Location& where, const std::string& problem);
[[noreturn]] void fail(const std::string& file, const std::string& problem);

/// Copies a flat coordinate array (3 per vertex) into a Vertices matrix.
Vertices to_vertices(const std::vector<double>& flat);

}  // namespace rfcorr::mesh::detail
