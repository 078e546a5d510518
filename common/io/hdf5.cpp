#include "io/hdf5.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <unistd.h>

#include "io/output.hpp"
#include "util/error.hpp"

namespace rfcorr::io {
namespace {

// HDF5 prints its own error stacks to stderr by default; every failure is reported by our exceptions instead.
void silence_hdf5() {
  static bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

template <class T> hid_t mem_type();
template <> hid_t mem_type<float>() { return H5T_NATIVE_FLOAT; }
template <> hid_t mem_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> hid_t mem_type<int32_t>() { return H5T_NATIVE_INT32; }
template <> hid_t mem_type<int64_t>() { return H5T_NATIVE_INT64; }
template <> hid_t mem_type<uint8_t>() { return H5T_NATIVE_UINT8; }

template <class T> hid_t file_type();
template <> hid_t file_type<float>() { return H5T_IEEE_F32LE; }
template <> hid_t file_type<double>() { return H5T_IEEE_F64LE; }
template <> hid_t file_type<int32_t>() { return H5T_STD_I32LE; }
template <> hid_t file_type<int64_t>() { return H5T_STD_I64LE; }
template <> hid_t file_type<uint8_t>() { return H5T_STD_U8LE; }

/// errno after a failed HDF5 write when it tells why (HDF5 keeps the system call's), else 0.
int write_errno() {
  const int e = errno;
  return e == ENOSPC || e == EFBIG || e == EDQUOT || e == EIO ? e : 0;
}

Handle check(hid_t id, const std::string& what) {
  if (id < 0) throw IoError(what);
  return Handle(id);
}

Handle open_dataset(const Group& g, const std::string& name) {
  if (!g.has(name)) throw InputError(g.file(), "", "no dataset '" + g.path() + "/" + name + "' (is this the right kind of file?)");
  hid_t id = H5Dopen2(g.id(), name.c_str(), H5P_DEFAULT);
  if (id < 0) throw InputError(g.file(), "", "cannot open dataset '" + g.path() + "/" + name + "'");
  return Handle(id);
}

Handle open_attr(const Group& g, const std::string& name) {
  if (H5Aexists(g.id(), name.c_str()) <= 0)
    throw InputError(g.file(), "", "no attribute '" + name + "' on '" + (g.path().empty() ? "/" : g.path()) + "'");
  return check(H5Aopen(g.id(), name.c_str(), H5P_DEFAULT), "cannot open attribute " + g.where(name));
}

Handle string_type() {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.id(), H5T_VARIABLE);
  H5Tset_cset(t.id(), H5T_CSET_UTF8);
  return t;
}

void replace_attr(const Group& g, const std::string& name) {
  if (H5Aexists(g.id(), name.c_str()) > 0) H5Adelete(g.id(), name.c_str());
}

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    close();
    id_ = o.id_;
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}

hid_t Handle::release() {
  const hid_t id = id_;
  id_ = H5I_INVALID_HID;
  return id;
}

void Handle::close() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: break;
  }
  id_ = H5I_INVALID_HID;
}

std::string Group::where(const std::string& name) const { return file_ + ":" + path_ + "/" + name; }

bool Group::has(const std::string& name) const {
  silence_hdf5();
  return H5Lexists(id_, name.c_str(), H5P_DEFAULT) > 0;
}

std::pair<Handle, Group> Group::create_group(const std::string& name) const {
  Handle h = check(H5Gcreate2(id_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                   "cannot create group " + where(name));
  hid_t id = h.id();
  return {std::move(h), Group(id, file_, path_ + "/" + name)};
}

std::pair<Handle, Group> Group::open_group(const std::string& name) const {
  if (!has(name)) throw InputError(file_, "", "no group '" + path_ + "/" + name + "' (is this the right kind of file?)");
  Handle h = check(H5Gopen2(id_, name.c_str(), H5P_DEFAULT), "cannot open group " + where(name));
  hid_t id = h.id();
  return {std::move(h), Group(id, file_, path_ + "/" + name)};
}

File File::open_read(const std::string& path) {
  silence_hdf5();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw IoError(path + ": is a folder, not an HDF5 file");
  check_input_path(path, "an HDF5 input");
  const auto bytes = std::filesystem::file_size(path, ec);
  // H5Fis_hdf5 cannot tell an unreadable file from one without the signature.
  if (::access(path.c_str(), R_OK) != 0)
    throw IoError(path + ": cannot open for reading: " + std::strerror(errno));
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw InputError(path, "", ec || bytes == 0 ? std::string("is empty, not an HDF5 file")
                                                : "not an HDF5 file (no HDF5 signature)");
  // The file is never written, so closing it cannot fail for lack of space; with the strong close degree
  // closing it also closes whatever is still open in it.
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_fclose_degree(fapl.id(), H5F_CLOSE_STRONG);
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.id());
  if (id < 0) {
    if (::access(path.c_str(), R_OK) != 0) throw IoError(path + ": cannot open for reading (permission denied)");
    throw InputError(path, "", "has an HDF5 signature but cannot be opened: truncated or damaged (" +
                                   std::to_string(ec ? 0 : bytes) + " bytes)");
  }
  return File(Handle(id), path, false);
}

File File::create(const std::string& path, const std::string& name) {
  silence_hdf5();
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_fclose_degree(fapl.id(), H5F_CLOSE_STRONG);
  errno = 0;
  hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id());
  const std::string shown = name.empty() ? path : name;
  if (id < 0) {
    if (const int e = write_errno()) throw IoError(write_failure(shown, e));
    throw IoError(shown + ": cannot create (does the folder exist and is it writable?)");
  }
  return File(Handle(id), shown, true);
}

void File::close() {
  if (!handle_.valid()) return;
  hid_t id = handle_.id();
  errno = 0;
  if (H5Fflush(id, H5F_SCOPE_GLOBAL) < 0) throw IoError(write_failure(path_, write_errno()));
  if (H5Fclose(id) < 0) throw IoError(write_failure(path_, write_errno()));
  // The identifier is gone: forget it without closing it again.
  Handle released = std::move(handle_);
  (void)released.release();
}

void File::abandon() noexcept {
  if (!handle_.valid()) return;
  const hid_t id = handle_.id();
  (void)handle_.release();
  if (!writable_) {
    H5Fclose(id);
    return;
  }
  // What HDF5 still has to write goes to /dev/null: the content is being thrown away, and a write that cannot
  // fail lets the close succeed on a full disk (the temporary is removed by its owner).
  void* vfd = nullptr;
  if (H5Fget_vfd_handle(id, H5P_DEFAULT, &vfd) >= 0 && vfd != nullptr) {
    const int fd = *static_cast<int*>(vfd);
    const int null_fd = ::open("/dev/null", O_RDWR | O_CLOEXEC);  // reads get EOF, which HDF5 zero-fills
    if (null_fd >= 0) {
      ::dup2(null_fd, fd);
      ::close(null_fd);
    }
  }
  if (H5Fclose(id) < 0) {
    // Still open (should not happen): keep the library from shutting down over it at exit.
    hdf5_left_open() = true;
  }
}

File::~File() { abandon(); }

bool& hdf5_left_open() {
  static bool flag = false;
  return flag;
}

template <class T>
void write_array(const Group& g, const std::string& name, const T* data, const std::vector<hsize_t>& dims,
                 bool compress) {
  silence_hdf5();
  Handle space = check(H5Screate_simple(int(dims.size()), dims.data(), nullptr), "cannot create dataspace");
  Handle plist(H5Pcreate(H5P_DATASET_CREATE));
  hsize_t total = 1;
  for (auto d : dims) total *= d;
  if (compress && total > 0) {
    std::vector<hsize_t> chunk = dims;
    // Chunks of about 1 MB, whole rows where possible.
    hsize_t row = dims.size() == 2 ? std::max<hsize_t>(dims[1], 1) : 1;
    hsize_t rows_per_chunk = std::max<hsize_t>(1, (1 << 20) / (sizeof(T) * row));
    chunk[0] = std::min<hsize_t>(dims[0], rows_per_chunk);
    if (dims.size() == 2) chunk[1] = std::min<hsize_t>(dims[1], (1 << 20) / sizeof(T));
    for (auto& c : chunk) c = std::max<hsize_t>(c, 1);
    H5Pset_chunk(plist.id(), int(chunk.size()), chunk.data());
    H5Pset_shuffle(plist.id());
    H5Pset_deflate(plist.id(), 1);
  }
  Handle ds = check(H5Dcreate2(g.id(), name.c_str(), file_type<T>(), space.id(), H5P_DEFAULT, plist.id(), H5P_DEFAULT),
                    "cannot create dataset " + g.where(name));
  errno = 0;
  if (total > 0 && H5Dwrite(ds.id(), mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw IoError(write_failure(g.file(), write_errno()) + " (dataset " + g.path() + "/" + name + ")");
}

std::vector<hsize_t> dataset_dims(const Group& g, const std::string& name) {
  Handle ds = open_dataset(g, name);
  Handle space(H5Dget_space(ds.id()));
  int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0) throw InputError(g.file(), "", "cannot read the shape of dataset '" + g.path() + "/" + name + "'");
  std::vector<hsize_t> dims(rank);
  H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  return dims;
}

template <class T>
std::vector<hsize_t> read_array(const Group& g, const std::string& name, std::vector<T>& out) {
  auto dims = dataset_dims(g, name);
  hsize_t total = 1;
  for (auto d : dims) total *= d;
  Handle ds = open_dataset(g, name);
  if constexpr (std::is_integral_v<T>) {
    // HDF5 converts floating-point values to integers by truncating (3.7 -> 3) and clipping: an index
    // dataset stored as floats is read as such and must hold integers of T's range.
    Handle type(H5Dget_type(ds.id()));
    if (H5Tget_class(type.id()) == H5T_FLOAT) {
      std::vector<double> values(total);
      if (total > 0 && H5Dread(ds.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
        throw InputError(g.file(), "", "cannot read dataset '" + g.path() + "/" + name + "' (damaged file)");
      out.resize(total);
      for (hsize_t i = 0; i < total; ++i) {
        const double v = values[i];
        if (!(v == std::floor(v)) || v < double(std::numeric_limits<T>::min()) ||
            v > double(std::numeric_limits<T>::max()) || std::fabs(v) > 9e15)
          throw InputError(g.file(), "", "dataset '" + g.path() + "/" + name + "' holds " + std::to_string(v) +
                                             " at entry " + std::to_string(i) +
                                             ", not an integer: it is read as integers (indices or counts)");
        out[i] = T(v);
      }
      return dims;
    }
  } else {
    // HDF5 would convert integers to real numbers without a word: a real-valued dataset (eigenvalues,
    // coordinates, weights) stored as integers lost its fractions when it was written.
    Handle type(H5Dget_type(ds.id()));
    if (H5Tget_class(type.id()) == H5T_INTEGER)
      throw InputError(g.file(), "", "dataset '" + g.path() + "/" + name + "' is stored as " +
                                         std::to_string(8 * H5Tget_size(type.id())) +
                                         "-bit integers, but holds real numbers (float32 or float64 expected): "
                                         "its values were truncated when it was written");
  }
  out.resize(total);
  if (total > 0 && H5Dread(ds.id(), mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw InputError(g.file(), "", "cannot read dataset '" + g.path() + "/" + name + "' (wrong type or damaged file)");
  return dims;
}

template <class T>
RowMatrix<T> read_matrix(const Group& g, const std::string& name, long expect_rows, long expect_cols) {
  std::vector<T> buf;
  auto dims = read_array<T>(g, name, buf);
  if (dims.size() != 2)
    throw InputError(g.file(), "", "dataset '" + g.path() + "/" + name + "' has " + std::to_string(dims.size()) +
                                       " dimensions, expected 2");
  auto shape = [&] { return "[" + std::to_string(dims[0]) + ", " + std::to_string(dims[1]) + "]"; };
  if ((expect_rows >= 0 && long(dims[0]) != expect_rows) || (expect_cols >= 0 && long(dims[1]) != expect_cols))
    throw InputError(g.file(), "", "dataset '" + g.path() + "/" + name + "' has shape " + shape() + ", expected [" +
                                       (expect_rows >= 0 ? std::to_string(expect_rows) : "*") + ", " +
                                       (expect_cols >= 0 ? std::to_string(expect_cols) : "*") + "]");
  return Eigen::Map<RowMatrix<T>>(buf.data(), Eigen::Index(dims[0]), Eigen::Index(dims[1]));
}

template <class T>
Eigen::Matrix<T, Eigen::Dynamic, 1> read_vector(const Group& g, const std::string& name, long expect_size) {
  std::vector<T> buf;
  auto dims = read_array<T>(g, name, buf);
  if (dims.size() != 1)
    throw InputError(g.file(), "", "dataset '" + g.path() + "/" + name + "' has " + std::to_string(dims.size()) +
                                       " dimensions, expected 1");
  if (expect_size >= 0 && long(dims[0]) != expect_size)
    throw InputError(g.file(), "", "dataset '" + g.path() + "/" + name + "' has " + std::to_string(dims[0]) +
                                       " entries, expected " + std::to_string(expect_size));
  return Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 1>>(buf.data(), Eigen::Index(buf.size()));
}

#define RFCORR_INSTANTIATE(T)                                                                                 \
  template void write_array<T>(const Group&, const std::string&, const T*, const std::vector<hsize_t>&, bool); \
  template std::vector<hsize_t> read_array<T>(const Group&, const std::string&, std::vector<T>&);             \
  template RowMatrix<T> read_matrix<T>(const Group&, const std::string&, long, long);                        \
  template Eigen::Matrix<T, Eigen::Dynamic, 1> read_vector<T>(const Group&, const std::string&, long);
RFCORR_INSTANTIATE(float)
RFCORR_INSTANTIATE(double)
RFCORR_INSTANTIATE(int32_t)
RFCORR_INSTANTIATE(int64_t)
RFCORR_INSTANTIATE(uint8_t)
#undef RFCORR_INSTANTIATE

void write_attr(const Group& g, const std::string& name, const std::string& value) {
  silence_hdf5();
  replace_attr(g, name);
  Handle type = string_type();
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr = check(H5Acreate2(g.id(), name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
                      "cannot create attribute " + g.where(name));
  const char* p = value.c_str();
  if (H5Awrite(attr.id(), type.id(), &p) < 0) throw IoError("cannot write attribute " + g.where(name));
}

void write_attr(const Group& g, const std::string& name, double value) {
  silence_hdf5();
  replace_attr(g, name);
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr = check(H5Acreate2(g.id(), name.c_str(), H5T_IEEE_F64LE, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                      "cannot create attribute " + g.where(name));
  if (H5Awrite(attr.id(), H5T_NATIVE_DOUBLE, &value) < 0) throw IoError("cannot write attribute " + g.where(name));
}

void write_attr(const Group& g, const std::string& name, int64_t value) {
  silence_hdf5();
  replace_attr(g, name);
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr = check(H5Acreate2(g.id(), name.c_str(), H5T_STD_I64LE, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                      "cannot create attribute " + g.where(name));
  if (H5Awrite(attr.id(), H5T_NATIVE_INT64, &value) < 0) throw IoError("cannot write attribute " + g.where(name));
}

void write_attr(const Group& g, const std::string& name, const std::vector<int64_t>& values) {
  silence_hdf5();
  replace_attr(g, name);
  hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr));
  Handle attr = check(H5Acreate2(g.id(), name.c_str(), H5T_STD_I64LE, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                      "cannot create attribute " + g.where(name));
  if (H5Awrite(attr.id(), H5T_NATIVE_INT64, values.data()) < 0)
    throw IoError("cannot write attribute " + g.where(name));
}

bool has_attr(const Group& g, const std::string& name) {
  silence_hdf5();
  return H5Aexists(g.id(), name.c_str()) > 0;
}

std::string read_attr_string(const Group& g, const std::string& name) {
  Handle attr = open_attr(g, name);
  Handle type(H5Aget_type(attr.id()));
  if (H5Tget_class(type.id()) != H5T_STRING)
    throw InputError(g.file(), "", "attribute '" + name + "' is not a string");
  if (H5Tis_variable_str(type.id()) > 0) {
    Handle mem = string_type();
    char* p = nullptr;
    if (H5Aread(attr.id(), mem.id(), &p) < 0 || !p)
      throw InputError(g.file(), "", "cannot read attribute '" + name + "'");
    std::string s(p);
    H5free_memory(p);
    return s;
  }
  size_t size = H5Tget_size(type.id());
  std::string s(size, '\0');
  Handle mem(H5Tcopy(H5T_C_S1));
  H5Tset_size(mem.id(), size);
  if (H5Aread(attr.id(), mem.id(), s.data()) < 0) throw InputError(g.file(), "", "cannot read attribute '" + name + "'");
  s.resize(std::strlen(s.c_str()));
  return s;
}

double read_attr_double(const Group& g, const std::string& name) {
  Handle attr = open_attr(g, name);
  double v = 0;
  if (H5Aread(attr.id(), H5T_NATIVE_DOUBLE, &v) < 0) throw InputError(g.file(), "", "cannot read attribute '" + name + "' as a number");
  return v;
}

int64_t read_attr_int(const Group& g, const std::string& name) {
  Handle attr = open_attr(g, name);
  int64_t v = 0;
  if (H5Aread(attr.id(), H5T_NATIVE_INT64, &v) < 0) throw InputError(g.file(), "", "cannot read attribute '" + name + "' as an integer");
  return v;
}

std::vector<int64_t> read_attr_ints(const Group& g, const std::string& name) {
  Handle attr = open_attr(g, name);
  Handle space(H5Aget_space(attr.id()));
  hssize_t n = H5Sget_simple_extent_npoints(space.id());
  std::vector<int64_t> v(std::max<hssize_t>(n, 0));
  if (n > 0 && H5Aread(attr.id(), H5T_NATIVE_INT64, v.data()) < 0)
    throw InputError(g.file(), "", "cannot read attribute '" + name + "' as integers");
  return v;
}

void write_csr(const Group& g, const std::string& name, const CsrMatrix& m) {
  if (int64_t(m.indptr.size()) != m.rows + 1 || m.indices.size() != m.data.size() ||
      (m.rows >= 0 && !m.indptr.empty() && m.indptr.back() != m.nnz()))
    throw Error(ExitCode::kInternal, "write_csr: inconsistent CSR matrix for " + g.where(name));
  auto [h, sub] = g.create_group(name);
  write_attr(sub, "encoding-type", std::string("csr_matrix"));
  write_attr(sub, "encoding-version", std::string("0.1.0"));
  write_attr(sub, "shape", std::vector<int64_t>{m.rows, m.cols});
  write_array<float>(sub, "data", m.data.data(), {hsize_t(m.data.size())});
  write_array<int32_t>(sub, "indices", m.indices.data(), {hsize_t(m.indices.size())});
  write_array<int64_t>(sub, "indptr", m.indptr.data(), {hsize_t(m.indptr.size())});
}

CsrMatrix read_csr(const Group& g, const std::string& name) {
  const auto opened = g.open_group(name);  // not a structured binding: C++17 lambdas cannot capture one
  const Group& sub = opened.second;
  if (!has_attr(sub, "encoding-type") || read_attr_string(sub, "encoding-type") != "csr_matrix")
    throw InputError(g.file(), "", "group '" + sub.path() + "' is not a CSR matrix (encoding-type != csr_matrix)");
  auto shape = read_attr_ints(sub, "shape");
  if (shape.size() != 2 || shape[0] < 0 || shape[1] < 0)
    throw InputError(g.file(), "", "group '" + sub.path() + "': bad 'shape' attribute");
  CsrMatrix m;
  m.rows = shape[0];
  m.cols = shape[1];
  read_array<int64_t>(sub, "indptr", m.indptr);
  read_array<int32_t>(sub, "indices", m.indices);
  read_array<float>(sub, "data", m.data);
  auto bad = [&](const std::string& why) { return InputError(g.file(), "", "CSR matrix '" + sub.path() + "': " + why); };
  if (int64_t(m.indptr.size()) != m.rows + 1) throw bad("indptr has " + std::to_string(m.indptr.size()) + " entries, expected rows + 1 = " + std::to_string(m.rows + 1));
  if (m.indices.size() != m.data.size()) throw bad("indices and data differ in length");
  if (m.indptr.front() != 0 || m.indptr.back() != m.nnz()) throw bad("indptr does not run from 0 to nnz");
  for (int64_t r = 0; r < m.rows; ++r)
    if (m.indptr[r + 1] < m.indptr[r]) throw bad("indptr decreases at row " + std::to_string(r));
  for (size_t i = 0; i < m.indices.size(); ++i)
    if (m.indices[i] < 0 || m.indices[i] >= m.cols)
      throw bad("column index " + std::to_string(m.indices[i]) + " at entry " + std::to_string(i) + " is out of range [0, " + std::to_string(m.cols) + ")");
  return m;
}

std::vector<std::string> integer_vector_names(const Group& g) {
  std::vector<std::string> names;
  H5G_info_t info;
  if (H5Gget_info(g.id(), &info) < 0) return names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t size = H5Lget_name_by_idx(g.id(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (size <= 0) continue;
    std::string name(size_t(size), '\0');
    H5Lget_name_by_idx(g.id(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), size_t(size) + 1, H5P_DEFAULT);
    Handle object(H5Oopen(g.id(), name.c_str(), H5P_DEFAULT));
    if (!object.valid() || H5Iget_type(object.id()) != H5I_DATASET) continue;
    Handle type(H5Dget_type(object.id())), space(H5Dget_space(object.id()));
    if (H5Tget_class(type.id()) == H5T_INTEGER && H5Sget_simple_extent_ndims(space.id()) == 1) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace rfcorr::io
