#pragma once
// Small RAII wrappers over the HDF5 C API: files, groups, dense datasets (row-major, as h5py sees them),
// attributes, and sparse matrices in the anndata CSR layout. Every failure throws an rfcorr error naming the
// file and the object, never an HDF5 error stack.
#include <hdf5.h>

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace rfcorr::io {

/// An owned HDF5 identifier (file, group, dataset, dataspace, attribute, type), closed on destruction.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { close(); }
  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void close();
  /// Gives up ownership without closing; returns the identifier.
  hid_t release();

 private:
  hid_t id_ = H5I_INVALID_HID;
};

/// A location inside an open file (the root group or a subgroup) together with the file's name for messages.
class Group {
 public:
  Group(hid_t id, std::string file, std::string path) : id_(id), file_(std::move(file)), path_(std::move(path)) {}
  hid_t id() const { return id_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  /// "file:/path/name", for messages.
  std::string where(const std::string& name) const;

  bool has(const std::string& name) const;
  /// Creates a subgroup (owned by the returned handle pair).
  std::pair<Handle, Group> create_group(const std::string& name) const;
  std::pair<Handle, Group> open_group(const std::string& name) const;

 private:
  hid_t id_;
  std::string file_, path_;
};

/// An HDF5 file opened for reading or created for writing.
class File {
 public:
  /// Opens an existing file read-only. IoError when it cannot be opened; InputError when it is not HDF5.
  static File open_read(const std::string& path);
  /// Creates (truncates) a file.
  /// @param[in] path  the file to create
  /// @param[in] name  the name messages give it (default `path`; a temporary is named by its final name)
  static File create(const std::string& path, const std::string& name = "");
  Group root() const { return Group(handle_.id(), path_, ""); }
  const std::string& path() const { return path_; }
  /// Flushes and closes, with every object still open in it; IoError when that fails (a full disk).
  void close();
  /// Closes a file whose content is to be thrown away, whatever the state of the disk: a file HDF5 could not
  /// close would stay open until the library shuts down at exit, which then crashes in H5F__close_cb (a full
  /// disk made every writing stage exit 139). Never throws.
  void abandon() noexcept;
  File(File&&) = default;
  File& operator=(File&&) = default;
  /// Closes silently (abandon() when the file was created and not closed).
  ~File();

 private:
  File(Handle h, std::string path, bool writable)
      : handle_(std::move(h)), path_(std::move(path)), writable_(writable) {}
  Handle handle_;
  std::string path_;
  bool writable_ = false;
};

/// True when a file could not be closed even by File::abandon(); stage::run then ends the process without
/// running HDF5's shutdown (which would crash on it).
bool& hdf5_left_open();

// ---- dense datasets ------------------------------------------------------------------------------------

/// Writes a 1-D or 2-D dataset of `dims` from contiguous row-major memory. T: float, double, int32_t, int64_t,
/// uint8_t. Large datasets are chunked and compressed when `compress` is set.
template <class T>
void write_array(const Group& g, const std::string& name, const T* data, const std::vector<hsize_t>& dims,
                 bool compress = false);

/// Reads a dataset into `out` (converted to T by HDF5 when the stored type differs), returning its dims.
template <class T>
std::vector<hsize_t> read_array(const Group& g, const std::string& name, std::vector<T>& out);

/// The names of the 1-D integer datasets directly in `g` (sorted), e.g. to list the point maps an artifact holds.
std::vector<std::string> integer_vector_names(const Group& g);

/// Dims of a dataset without reading it.
std::vector<hsize_t> dataset_dims(const Group& g, const std::string& name);

template <class T>
using RowMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Writes an Eigen matrix (any storage order; stored row-major as [rows, cols]).
template <class Derived>
void write_matrix(const Group& g, const std::string& name, const Eigen::DenseBase<Derived>& m,
                  bool compress = false) {
  using T = typename Derived::Scalar;
  RowMatrix<T> rm = m;
  write_array<T>(g, name, rm.data(), {hsize_t(rm.rows()), hsize_t(rm.cols())}, compress);
}

/// Writes an Eigen vector as a 1-D dataset.
template <class Derived>
void write_vector(const Group& g, const std::string& name, const Eigen::DenseBase<Derived>& v) {
  using T = typename Derived::Scalar;
  Eigen::Matrix<T, Eigen::Dynamic, 1> c = v;
  write_array<T>(g, name, c.data(), {hsize_t(c.size())});
}

/// Reads a 2-D dataset; `expect_cols` >= 0 checks the column count (InputError naming file and dataset).
template <class T>
RowMatrix<T> read_matrix(const Group& g, const std::string& name, long expect_rows = -1, long expect_cols = -1);

/// Reads a 1-D dataset; `expect_size` >= 0 checks its length.
template <class T>
Eigen::Matrix<T, Eigen::Dynamic, 1> read_vector(const Group& g, const std::string& name, long expect_size = -1);

// ---- attributes ----------------------------------------------------------------------------------------

void write_attr(const Group& g, const std::string& name, const std::string& value);
void write_attr(const Group& g, const std::string& name, double value);
void write_attr(const Group& g, const std::string& name, int64_t value);
void write_attr(const Group& g, const std::string& name, const std::vector<int64_t>& values);
bool has_attr(const Group& g, const std::string& name);
std::string read_attr_string(const Group& g, const std::string& name);
double read_attr_double(const Group& g, const std::string& name);
int64_t read_attr_int(const Group& g, const std::string& name);
std::vector<int64_t> read_attr_ints(const Group& g, const std::string& name);

// ---- sparse matrices (anndata CSR layout) ------------------------------------------------------------

/// Compressed sparse rows: row r holds indices[indptr[r] .. indptr[r+1]) with values data[...].
struct CsrMatrix {
  int64_t rows = 0, cols = 0;
  std::vector<int64_t> indptr;  ///< rows + 1
  std::vector<int32_t> indices;
  std::vector<float> data;
  int64_t nnz() const { return int64_t(indices.size()); }
};

/// Writes `m` as a group with attributes encoding-type = "csr_matrix", encoding-version = "0.1.0",
/// shape = [rows, cols] and datasets data, indices, indptr (readable by h5py/scipy/anndata).
void write_csr(const Group& g, const std::string& name, const CsrMatrix& m);
/// Reads and checks the structure (monotone indptr, indices in range) of a CSR group.
CsrMatrix read_csr(const Group& g, const std::string& name);

}  // namespace rfcorr::io
