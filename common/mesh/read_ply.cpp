// PLY reader: the header describes elements and their properties; the body holds them in order, as text or
// binary. Only vertex x, y, z and the face index list are kept (and nx, ny, nz of a point cloud: a file
// without faces); every other property and element is parsed (to stay in step with the file) and dropped.
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>

#include "mesh/parse_util.hpp"
#include "mesh/read.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

namespace rfcorr::mesh {
namespace {

using detail::fail;
using detail::Location;
using detail::quote;

enum class Type { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

int type_size(Type t) {
  switch (t) {
    case Type::kInt8:
    case Type::kUInt8: return 1;
    case Type::kInt16:
    case Type::kUInt16: return 2;
    case Type::kInt32:
    case Type::kUInt32:
    case Type::kFloat32: return 4;
    case Type::kFloat64: return 8;
  }
  return 0;
}

bool parse_type(std::string_view s, Type& t) {
  static const std::pair<const char*, Type> names[] = {
      {"char", Type::kInt8},     {"int8", Type::kInt8},       {"uchar", Type::kUInt8},  {"uint8", Type::kUInt8},
      {"short", Type::kInt16},   {"int16", Type::kInt16},     {"ushort", Type::kUInt16}, {"uint16", Type::kUInt16},
      {"int", Type::kInt32},     {"int32", Type::kInt32},     {"uint", Type::kUInt32},  {"uint32", Type::kUInt32},
      {"float", Type::kFloat32}, {"float32", Type::kFloat32}, {"double", Type::kFloat64}, {"float64", Type::kFloat64}};
  for (const auto& [name, type] : names)
    if (s == name) {
      t = type;
      return true;
    }
  return false;
}

bool is_float(Type t) { return t == Type::kFloat32 || t == Type::kFloat64; }

/// Whether an ASCII value can be held by its declared type (binary values always are): an integer type holds
/// integers of its range, float32 finite values up to its largest.
bool fits_type(Type t, double v) {
  if (t == Type::kFloat64) return true;
  if (t == Type::kFloat32) return !std::isfinite(v) || std::fabs(v) <= 3.4028234663852886e38;
  if (v != std::floor(v)) return false;
  switch (t) {
    case Type::kInt8: return v >= -128 && v <= 127;
    case Type::kUInt8: return v >= 0 && v <= 255;
    case Type::kInt16: return v >= -32768 && v <= 32767;
    case Type::kUInt16: return v >= 0 && v <= 65535;
    case Type::kInt32: return v >= -2147483648.0 && v <= 2147483647.0;
    case Type::kUInt32: return v >= 0 && v <= 4294967295.0;
    default: return true;
  }
}

const char* type_name(Type t) {
  switch (t) {
    case Type::kInt8: return "char";
    case Type::kUInt8: return "uchar";
    case Type::kInt16: return "short";
    case Type::kUInt16: return "ushort";
    case Type::kInt32: return "int";
    case Type::kUInt32: return "uint";
    case Type::kFloat32: return "float";
    case Type::kFloat64: return "double";
  }
  return "?";
}

struct Property {
  std::string name;
  bool is_list = false;
  Type count_type = Type::kUInt8;
  Type type = Type::kFloat32;
};

struct Element {
  std::string name;
  std::string label;  ///< "vertex element", used in binary error locations
  long long count = 0;
  long long header_line = 0;
  std::vector<Property> properties;
};

enum class Format { kAscii, kBinaryLittle, kBinaryBig };

/// What the body walk keeps.
struct Targets {
  int vertex_element = -1;
  int face_element = -1;
  int xyz[3] = {-1, -1, -1};  ///< property index of x, y, z in the vertex element
  int normal[3] = {-1, -1, -1};  ///< property index of nx, ny, nz in the vertex element, when all three exist
  int face_list = -1;         ///< property index of the index list in the face element
};

bool host_is_little_endian() {
  const unsigned one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

/// Reads binary scalars from a byte range, swapping bytes when the file's order differs from the host's.
class BinaryReader {
 public:
  BinaryReader(std::string_view data, bool swap) : p_(data.data()), end_(data.data() + data.size()), swap_(swap) {}
  size_t left() const { return size_t(end_ - p_); }
  std::string_view rest() const { return {p_, left()}; }

  /// Reads one value as double; false at the end of the data.
  bool value(Type t, double& out) {
    const int n = type_size(t);
    if (left() < size_t(n)) return false;
    unsigned char b[8];
    std::memcpy(b, p_, n);
    p_ += n;
    if (swap_) std::reverse(b, b + n);
    switch (t) {
      case Type::kInt8: out = double(static_cast<signed char>(b[0])); break;
      case Type::kUInt8: out = double(b[0]); break;
      case Type::kInt16: out = double(get<int16_t>(b)); break;
      case Type::kUInt16: out = double(get<uint16_t>(b)); break;
      case Type::kInt32: out = double(get<int32_t>(b)); break;
      case Type::kUInt32: out = double(get<uint32_t>(b)); break;
      case Type::kFloat32: out = double(get<float>(b)); break;
      case Type::kFloat64: out = get<double>(b); break;
    }
    return true;
  }

  bool skip(size_t n) {
    if (left() < n) return false;
    p_ += n;
    return true;
  }

 private:
  template <class T>
  static T get(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }
  const char* p_;
  const char* end_;
  bool swap_;
};

/// Walks the whitespace-separated tokens of an ASCII body, counting lines.
class AsciiReader {
 public:
  AsciiReader(std::string_view data, long long first_line) : data_(data), line_(first_line) {}
  bool token(std::string_view& out) {
    while (pos_ < data_.size()) {
      const char c = data_[pos_];
      if (c == '\n') {
        ++line_;
      } else if (!detail::is_space(c)) {
        break;
      }
      ++pos_;
    }
    if (pos_ == data_.size()) return false;
    const size_t b = pos_;
    while (pos_ < data_.size() && data_[pos_] != '\n' && !detail::is_space(data_[pos_])) ++pos_;
    out = data_.substr(b, pos_ - b);
    return true;
  }
  long long line() const { return line_; }
  size_t left() const { return data_.size() - pos_; }

 private:
  std::string_view data_;
  size_t pos_ = 0;
  long long line_;
};

class PlyParser {
 public:
  PlyParser(std::string_view data, const std::string& name, const ReadOptions& options)
      : data_(data), name_(name), faces_(name, options) {}

  TriMesh parse() {
    const size_t body_offset = parse_header();
    find_targets();
    const std::string_view body = data_.substr(body_offset);
    check_sizes(body);
    xyz_.reserve(3 * size_t(elements_[t_.vertex_element].count));
    if (t_.face_element >= 0) faces_.reserve(size_t(elements_[t_.face_element].count));
    if (format_ == Format::kAscii) {
      read_ascii(body);
    } else {
      read_binary(body);
    }
    TriMesh mesh;
    mesh.V = detail::to_vertices(xyz_);
    mesh.F = faces_.finish();
    // A point cloud keeps its normals (the point-cloud Laplacian's tangent planes); a mesh has faces for that.
    if (mesh.F.rows() == 0 && t_.normal[0] >= 0) {
      mesh.N = detail::to_vertices(normals_);
      for (Eigen::Index v = 0; v < mesh.N.rows(); ++v)
        if (!mesh.N.row(v).allFinite())
          fail(name_, "vertex " + std::to_string(v) + ": non-finite normal (nx, ny, nz)");
    }
    return mesh;
  }

 private:
  // ---- header -------------------------------------------------------------------------------------------

  size_t parse_header() {
    detail::LineReader lines(data_);
    std::string_view line, token;
    if (!lines.next(line) || detail::strip_comment(line) != "ply")
      fail(name_, Location{"line", 1}, "not a PLY file: the first line must be 'ply'");
    bool have_format = false;
    while (true) {
      if (!lines.next(line)) fail(name_, "the PLY header has no 'end_header' line");
      const Location here{"line", lines.line_number()};
      std::string_view rest = line;
      if (!detail::next_token(rest, token)) continue;  // blank line
      if (token == "comment" || token == "obj_info") continue;
      if (token == "end_header") break;
      if (token == "format") {
        std::string_view fmt, version;
        if (!detail::next_token(rest, fmt) || !detail::next_token(rest, version))
          fail(name_, here, "the format line must read 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
        if (fmt == "ascii") {
          format_ = Format::kAscii;
        } else if (fmt == "binary_little_endian") {
          format_ = Format::kBinaryLittle;
        } else if (fmt == "binary_big_endian") {
          format_ = Format::kBinaryBig;
        } else {
          fail(name_, here, "unknown PLY format " + quote(fmt));
        }
        have_format = true;
      } else if (token == "element") {
        Element e;
        std::string_view ename, count;
        if (!detail::next_token(rest, ename) || !detail::next_token(rest, count))
          fail(name_, here, "the element line must read 'element <name> <count>'");
        e.name = std::string(ename);
        e.label = e.name + " element";
        if (!detail::parse_int64(count, e.count) || e.count < 0)
          fail(name_, here, "invalid count " + quote(count) + " for element " + quote(ename));
        e.header_line = here.number;
        elements_.push_back(std::move(e));
      } else if (token == "property") {
        if (elements_.empty()) fail(name_, here, "property before any element");
        Property p;
        std::string_view t1, t2, pname;
        if (!detail::next_token(rest, t1)) fail(name_, here, "the property line has no type");
        if (t1 == "list") {
          p.is_list = true;
          if (!detail::next_token(rest, t1) || !detail::next_token(rest, t2) || !detail::next_token(rest, pname))
            fail(name_, here, "the list property must read 'property list <count type> <item type> <name>'");
          if (!parse_type(t1, p.count_type)) fail(name_, here, "unknown PLY type " + quote(t1));
          if (is_float(p.count_type)) fail(name_, here, "a list count type must be an integer type");
          if (!parse_type(t2, p.type)) fail(name_, here, "unknown PLY type " + quote(t2));
        } else {
          if (!parse_type(t1, p.type)) fail(name_, here, "unknown PLY type " + quote(t1));
          if (!detail::next_token(rest, pname)) fail(name_, here, "the property line has no name");
        }
        p.name = std::string(pname);
        elements_.back().properties.push_back(std::move(p));
      } else {
        fail(name_, here, "unknown PLY header keyword " + quote(token));
      }
    }
    if (!have_format) fail(name_, "the PLY header has no 'format' line");
    header_lines_ = lines.line_number();
    return data_.size() - lines.rest().size();
  }

  void find_targets() {
    for (int i = 0; i < int(elements_.size()); ++i) {
      const Element& e = elements_[i];
      const Location where{"line", e.header_line};
      if (e.name == "vertex") {
        if (t_.vertex_element >= 0) fail(name_, where, "a second 'vertex' element");
        t_.vertex_element = i;
        if (e.count > INT_MAX) fail(name_, where, "too many vertices");
        const char* axes[3] = {"x", "y", "z"};
        for (int a = 0; a < 3; ++a) {
          for (int p = 0; p < int(e.properties.size()); ++p)
            if (e.properties[p].name == axes[a]) t_.xyz[a] = p;
          if (t_.xyz[a] < 0) fail(name_, where, std::string("the vertex element has no property '") + axes[a] + "'");
          if (e.properties[t_.xyz[a]].is_list)
            fail(name_, where, std::string("the vertex property '") + axes[a] + "' is a list");
        }
        const char* normal_axes[3] = {"nx", "ny", "nz"};
        int normal[3] = {-1, -1, -1};
        for (int a = 0; a < 3; ++a)
          for (int p = 0; p < int(e.properties.size()); ++p)
            if (e.properties[p].name == normal_axes[a] && !e.properties[p].is_list) normal[a] = p;
        if (normal[0] >= 0 && normal[1] >= 0 && normal[2] >= 0) std::copy(normal, normal + 3, t_.normal);
      } else if (e.name == "face") {
        if (t_.face_element >= 0) fail(name_, where, "a second 'face' element");
        t_.face_element = i;
        if (e.count > INT_MAX) fail(name_, where, "too many faces");
        for (int p = 0; p < int(e.properties.size()); ++p)
          if (e.properties[p].is_list && (e.properties[p].name == "vertex_indices" ||
                                          e.properties[p].name == "vertex_index"))
            t_.face_list = p;
        if (t_.face_list < 0)
          fail(name_, where, "the face element has no list property 'vertex_indices' or 'vertex_index'");
      }
    }
    if (t_.vertex_element < 0) fail(name_, "the PLY header declares no 'vertex' element");
    // No face element: a point cloud (docs/mesh-input.md).
  }

  /// Rejects counts the remaining bytes cannot hold before anything is allocated for them.
  void check_sizes(std::string_view body) const {
    double needed = 0;
    for (const Element& e : elements_) {
      double per = 0;
      for (const Property& p : e.properties)
        per += format_ == Format::kAscii ? 2.0 : double(type_size(p.is_list ? p.count_type : p.type));
      needed += per * double(e.count);
      if (needed > double(body.size()) + 1)
        fail(name_, Location{"line", e.header_line},
             "truncated file: the header announces " + std::to_string(e.count) + " " + quote(e.name) +
                 " elements, more than the " + std::to_string(body.size()) + " bytes after the header can hold");
    }
  }

  // ---- body ---------------------------------------------------------------------------------------------

  [[noreturn]] void truncated(const Element& e, long long k, const Location& where) const {
    fail(name_, where,
         "truncated file: it ends inside " + e.name + " element " + std::to_string(k) + " of " +
             std::to_string(e.count) + (format_ == Format::kAscii ? " (counting from 0)" : ""));
  }

  void store_coordinate(double x, long long k, const Location& where) {
    if (!std::isfinite(x)) fail(name_, where, "vertex " + std::to_string(k) + ": non-finite coordinate");
    xyz_.push_back(x);
  }

  void read_ascii(std::string_view body) {
    AsciiReader in(body, header_lines_ + 1);
    std::string_view token;
    std::vector<long long> polygon;
    double coordinate[3], normal[3] = {0, 0, 0};
    for (int ei = 0; ei < int(elements_.size()); ++ei) {
      const Element& e = elements_[ei];
      const bool is_vertex = ei == t_.vertex_element, is_face = ei == t_.face_element;
      if (e.properties.empty()) continue;  // nothing stored, whatever the count
      for (long long k = 0; k < e.count; ++k) {
        for (int pi = 0; pi < int(e.properties.size()); ++pi) {
          const Property& p = e.properties[pi];
          if (!in.token(token)) truncated(e, k, {"line", in.line()});
          const Location here{"line", in.line()};
          if (!p.is_list) {
            double v = 0;
            if (!detail::parse_double(token, v))
              fail(name_, here, e.name + " " + std::to_string(k) + ", property " + quote(p.name) +
                                    ": expected a number, got " + quote(token));
            const bool used = is_vertex && (pi == t_.xyz[0] || pi == t_.xyz[1] || pi == t_.xyz[2]);
            if (!fits_type(p.type, v)) {
              const std::string what = e.name + " " + std::to_string(k) + ", property " + quote(p.name) + ": " +
                                       quote(token) + " does not fit its declared type " + type_name(p.type);
              if (used) fail(name_, here, what);
              if (!misfit_warned_) log::warn(name_ + ": line " + std::to_string(in.line()) + ": " + what +
                                             " (the property is not used; further such values are not reported)");
              misfit_warned_ = true;
            }
            if (is_vertex)
              for (int a = 0; a < 3; ++a) {
                if (pi == t_.xyz[a]) coordinate[a] = v;
                if (pi == t_.normal[a]) normal[a] = v;
              }
            continue;
          }
          long long n;
          if (!detail::parse_int64(token, n) || n < 0 || n > INT_MAX)
            fail(name_, here, e.name + " " + std::to_string(k) + ", list " + quote(p.name) +
                                  ": expected a list length, got " + quote(token));
          const bool keep = is_face && pi == t_.face_list;
          if (keep) polygon.clear();
          for (long long j = 0; j < n; ++j) {
            if (!in.token(token)) truncated(e, k, {"line", in.line()});
            double v = 0;
            if (!detail::parse_double(token, v))
              fail(name_, {"line", in.line()}, e.name + " " + std::to_string(k) + ", list " + quote(p.name) +
                                                   ": expected a number, got " + quote(token));
            if (keep) polygon.push_back(as_index(v, token, {"line", in.line()}));
          }
          if (keep) faces_.add(polygon.data(), int(n), vertex_count(), here);
        }
        if (is_vertex) {
          for (int a = 0; a < 3; ++a) store_coordinate(coordinate[a], k, {"line", in.line()});
          if (t_.normal[0] >= 0) normals_.insert(normals_.end(), normal, normal + 3);
        }
      }
    }
    if (in.token(token))
      fail(name_, Location{"line", in.line()},
           "unexpected data after the last element (the header's counts do not match the body): " + quote(token));
  }

  long long vertex_count() const { return elements_[t_.vertex_element].count; }

  long long as_index(double v, std::string_view token, const Location& where) const {
    if (v != std::floor(v) || std::fabs(v) > 9e15)
      fail(name_, where, "vertex index " + quote(token) + " is not an integer");
    return (long long)v;
  }

  void read_binary(std::string_view body) {
    BinaryReader in(body, (format_ == Format::kBinaryLittle) != host_is_little_endian());
    std::vector<long long> polygon;
    double coordinate[3], normal[3] = {0, 0, 0};
    for (int ei = 0; ei < int(elements_.size()); ++ei) {
      const Element& e = elements_[ei];
      const bool is_vertex = ei == t_.vertex_element, is_face = ei == t_.face_element;
      bool fixed_size = true;
      size_t stride = 0;
      for (const Property& p : e.properties) {
        fixed_size = fixed_size && !p.is_list;
        stride += size_t(type_size(p.type));
      }
      if (!is_vertex && !is_face && fixed_size) {  // skipped element: jump over it
        if (in.left() / std::max<size_t>(stride, 1) < size_t(e.count) && stride > 0) {
          const long long complete = (long long)(in.left() / stride);
          truncated(e, complete, {e.label.c_str(), complete});
        }
        in.skip(stride * size_t(e.count));
        continue;
      }
      for (long long k = 0; k < e.count; ++k) {
        const Location here{e.label.c_str(), k};
        for (int pi = 0; pi < int(e.properties.size()); ++pi) {
          const Property& p = e.properties[pi];
          double v = 0;
          if (!p.is_list) {
            if (!in.value(p.type, v)) truncated(e, k, here);
            if (is_vertex)
              for (int a = 0; a < 3; ++a) {
                if (pi == t_.xyz[a]) coordinate[a] = v;
                if (pi == t_.normal[a]) normal[a] = v;
              }
            continue;
          }
          double count = 0;
          if (!in.value(p.count_type, count)) truncated(e, k, here);
          if (count < 0) fail(name_, here, "negative list length " + std::to_string((long long)count));
          const long long n = (long long)count;
          const bool keep = is_face && pi == t_.face_list;
          if (!keep) {
            if (!in.skip(size_t(n) * size_t(type_size(p.type)))) truncated(e, k, here);
            continue;
          }
          polygon.clear();
          for (long long j = 0; j < n; ++j) {
            if (!in.value(p.type, v)) truncated(e, k, here);
            if (v != std::floor(v) || std::fabs(v) > 9e15)
              fail(name_, here, "vertex index " + std::to_string(v) + " is not an integer");
            polygon.push_back((long long)v);
          }
          faces_.add(polygon.data(), int(n), vertex_count(), here);
        }
        if (is_vertex) {
          for (int a = 0; a < 3; ++a) store_coordinate(coordinate[a], k, here);
          if (t_.normal[0] >= 0) normals_.insert(normals_.end(), normal, normal + 3);
        }
      }
    }
    // Some writers end the body with a newline; anything else means the header's counts are wrong.
    const std::string_view rest = in.rest();
    for (char c : rest)
      if (c != '\n' && c != '\r' && c != ' ' && c != '\0')
        fail(name_, std::to_string(rest.size()) +
                        " bytes of unexpected data after the last element (the header's counts do not match the "
                        "body)");
  }

  std::string_view data_;
  const std::string& name_;
  detail::FaceCollector faces_;
  Format format_ = Format::kAscii;
  std::vector<Element> elements_;
  Targets t_;
  long long header_lines_ = 0;
  std::vector<double> xyz_;
  std::vector<double> normals_;  ///< nx, ny, nz per vertex when the vertex element has them
  bool misfit_warned_ = false;
};

}  // namespace

TriMesh parse_ply(std::string_view data, const std::string& name, const ReadOptions& options) {
  return PlyParser(data, name, options).parse();
}

TriMesh read_ply(const std::string& path, const ReadOptions& options) {
  const std::string data = detail::load_file(path);
  return parse_ply(data, path, options);
}

}  // namespace rfcorr::mesh
