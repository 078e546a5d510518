#include <catch2/catch.hpp>

#include <matio.h>

#include <cstdint>
#include <fstream>

#include "mesh/read.hpp"
#include "mesh_test_util.hpp"

using namespace rfcorr;
using Catch::Matchers::Contains;

namespace {

/// One numeric field of the struct written by write_surface.
struct Field {
  std::string name;
  matio_classes cls;
  matio_types type;
  size_t rows, cols;
  std::vector<char> bytes;  // column-major
};

template <class T>
Field field(const std::string& name, matio_classes cls, matio_types type, size_t rows, size_t cols,
            const std::vector<T>& column_major) {
  Field f{name, cls, type, rows, cols, {}};
  f.bytes.resize(column_major.size() * sizeof(T));
  std::memcpy(f.bytes.data(), column_major.data(), f.bytes.size());
  return f;
}

/// Writes a MAT file holding a struct variable `var` with the given fields; false when matio cannot write
/// this version.
bool write_surface(const std::string& path, mat_ft version, const std::string& var, std::vector<Field> fields) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, version);
  if (!mat) return false;
  std::vector<const char*> names;
  for (const Field& f : fields) names.push_back(f.name.c_str());
  size_t one[2] = {1, 1};
  matvar_t* s = Mat_VarCreateStruct(var.c_str(), 2, one, names.data(), unsigned(names.size()));
  for (Field& f : fields) {
    size_t dims[2] = {f.rows, f.cols};
    matvar_t* v = Mat_VarCreate(nullptr, f.cls, f.type, 2, dims, f.bytes.data(), 0);
    Mat_VarSetStructFieldByName(s, f.name.c_str(), 0, v);
  }
  const int err = Mat_VarWrite(mat, s, MAT_COMPRESSION_NONE);
  Mat_VarFree(s);
  Mat_Close(mat);
  return err == 0;
}

std::vector<double> column(const mesh::TriMesh& m, int c) {
  std::vector<double> v(m.num_vertices());
  for (int i = 0; i < m.num_vertices(); ++i) v[i] = m.V(i, c);
  return v;
}

/// TRIV as an m x 3 column-major array of 1-based indices.
template <class T>
std::vector<T> triv(const mesh::TriMesh& m) {
  std::vector<T> t(3 * size_t(m.num_faces()));
  for (int f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) t[f + size_t(c) * m.num_faces()] = T(m.F(f, c) + 1);
  return t;
}

std::vector<Field> tetra_fields() {
  const mesh::TriMesh t = test::tetrahedron();
  return {field("X", MAT_C_DOUBLE, MAT_T_DOUBLE, 4, 1, column(t, 0)),
          field("Y", MAT_C_DOUBLE, MAT_T_DOUBLE, 4, 1, column(t, 1)),
          field("Z", MAT_C_DOUBLE, MAT_T_DOUBLE, 4, 1, column(t, 2)),
          field("TRIV", MAT_C_DOUBLE, MAT_T_DOUBLE, 4, 3, triv<double>(t))};
}

}  // namespace

TEST_CASE("MAT: TOSCA layout with double or integer TRIV, single or double coordinates", "[mesh][mat]") {
  const auto dir = test::scratch_dir("mat_layouts");
  const mesh::TriMesh t = test::tetrahedron();
  const std::string doubles = (dir / "double.mat").string();
  REQUIRE(write_surface(doubles, MAT_FT_MAT5, "surface", tetra_fields()));
  CHECK(test::same_mesh(mesh::read_mat(doubles), t));
  CHECK(test::same_mesh(mesh::read_mesh(doubles), t));

  // Row vectors, single coordinates, a 3 x m uint16 TRIV (TOSCA stores uint16).
  std::vector<float> x(4), y(4), z(4);
  for (int i = 0; i < 4; ++i) x[i] = float(t.V(i, 0)), y[i] = float(t.V(i, 1)), z[i] = float(t.V(i, 2));
  std::vector<uint16_t> transposed;
  for (int f = 0; f < 4; ++f)
    for (int c = 0; c < 3; ++c) transposed.push_back(uint16_t(t.F(f, c) + 1));
  const std::string mixed = (dir / "mixed.mat").string();
  REQUIRE(write_surface(mixed, MAT_FT_MAT5, "surface",
                        {field("X", MAT_C_SINGLE, MAT_T_SINGLE, 1, 4, x), field("Y", MAT_C_SINGLE, MAT_T_SINGLE, 1, 4, y),
                         field("Z", MAT_C_SINGLE, MAT_T_SINGLE, 1, 4, z),
                         field("TRIV", MAT_C_UINT16, MAT_T_UINT16, 3, 4, transposed)}));
  CHECK(test::same_mesh(mesh::read_mat(mixed), t));
}

TEST_CASE("MAT: v7.3 (HDF5) files", "[mesh][mat]") {
  const auto dir = test::scratch_dir("mat_v73");
  const std::string path = (dir / "v73.mat").string();
  if (!write_surface(path, MAT_FT_MAT73, "surface", tetra_fields())) {
    WARN("this matio cannot write v7.3 files; only the 'cannot read' message is checked");
  } else {
    CHECK(test::same_mesh(mesh::read_mat(path), test::tetrahedron()));
  }
  // A v7.3 header in front of something that is not HDF5: reported as a v7.3 file matio cannot open.
  std::string fake(128, ' ');
  const std::string header = "MATLAB 7.3 MAT-file, Platform: GLNXA64, HDF5 schema 1.00 .";
  fake.replace(0, header.size(), header);
  const std::string broken = test::write_text(dir, "broken.mat", fake + std::string(1024, '\0'));
  CHECK_THAT(test::input_error([&] { mesh::read_mat(broken); }), Contains(broken) && Contains("v7.3"));
}

TEST_CASE("MAT: malformed files name the file and the problem", "[mesh][mat]") {
  const auto dir = test::scratch_dir("mat_errors");
  const mesh::TriMesh t = test::tetrahedron();
  auto with = [&](const std::string& name, std::vector<Field> fields, const std::string& var = "surface") {
    const std::string path = (dir / name).string();
    REQUIRE(write_surface(path, MAT_FT_MAT5, var, std::move(fields)));
    return path;
  };
  auto fields = tetra_fields;
  std::vector<double> zero_index = triv<double>(t);
  zero_index[5] = 0;  // row 2, column 2
  std::vector<double> fraction = triv<double>(t);
  fraction[0] = 1.5;
  std::vector<double> too_big = triv<double>(t);
  too_big[11] = 5;  // row 4, column 3
  struct Case {
    std::string path;
    std::vector<std::string> expected;
  };
  std::vector<Field> no_z = fields();
  no_z.erase(no_z.begin() + 2);
  std::vector<Field> short_y = fields();
  short_y[1] = field("Y", MAT_C_DOUBLE, MAT_T_DOUBLE, 3, 1, std::vector<double>{0, 0, 1});
  std::vector<Field> flat_triv = fields();
  flat_triv[3] = field("TRIV", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, 6, triv<double>(t));
  auto replace_triv = [&](std::vector<double> v) {
    std::vector<Field> f = fields();
    f[3] = field("TRIV", MAT_C_DOUBLE, MAT_T_DOUBLE, 4, 3, v);
    return f;
  };
  const std::vector<Case> cases = {
      {with("other_name.mat", fields(), "shape"), {"without a variable 'surface'"}},
      {with("no_z.mat", no_z), {"no field 'Z'"}},
      {with("short_y.mat", short_y), {"surface.Y has 3 elements"}},
      {with("flat_triv.mat", flat_triv), {"surface.TRIV is 2 x 6"}},
      {with("zero.mat", replace_triv(zero_index)), {"surface.TRIV(2,2)", "not a vertex index in 1..4"}},
      {with("fraction.mat", replace_triv(fraction)), {"surface.TRIV(1,1)"}},
      {with("too_big.mat", replace_triv(too_big)), {"surface.TRIV(4,3)"}},
      {test::write_text(dir, "text.mat", "OFF\n3 1 0\n"), {"not a MATLAB .mat file"}},
  };
  for (const Case& c : cases) {
    INFO(c.path);
    const std::string message = test::input_error([&] { mesh::read_mat(c.path); });
    CHECK_THAT(message, Contains(c.path));
    for (const std::string& e : c.expected) CHECK_THAT(message, Contains(e));
  }
  CHECK_THROWS_AS(mesh::read_mat((dir / "absent.mat").string()), IoError);
}

TEST_CASE("MAT: the TOSCA .mat samples equal the OFF files", "[mesh][mat][data]") {
  for (const char* shape : {"wolf0", "wolf2", "david0"}) {
    RFCORR_REQUIRE_DATA(std::string("tosca_mat/") + shape + ".mat");
    RFCORR_REQUIRE_DATA(std::string("tosca/") + shape + ".off");
    INFO(shape);
    const mesh::TriMesh mat = mesh::read_mat(test::data_file(std::string("tosca_mat/") + shape + ".mat").string());
    const mesh::TriMesh off = mesh::read_off(test::data_file(std::string("tosca/") + shape + ".off").string());
    REQUIRE(mat.num_vertices() == off.num_vertices());
    CHECK(mat.F == off.F);
    // The OFF files keep 5 decimals: rounding moves a coordinate by at most 5e-6 (reached exactly where the
    // .mat value ends in 5 at the sixth decimal), plus the error of the decimal-to-double conversions.
    CHECK((mat.V - off.V).cwiseAbs().maxCoeff() <= 5e-6 + 1e-12);
  }
}
