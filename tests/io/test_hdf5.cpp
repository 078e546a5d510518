#include <catch2/catch.hpp>

#include <random>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "io/artifact.hpp"
#include "io/hdf5.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;

namespace {
io::CsrMatrix small_csr() {
  // [[1 0 2], [0 0 0], [0 3 0]] with an empty middle row
  io::CsrMatrix m;
  m.rows = 3;
  m.cols = 3;
  m.indptr = {0, 2, 2, 3};
  m.indices = {0, 2, 1};
  m.data = {1.f, 2.f, 3.f};
  return m;
}

template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError thrown)";
}

// hash64 of docs/artifacts.md, from its definition, over the whole content at once.
std::string reference_hash64(const std::string& content) {
  const uint64_t basis = 1469598103934665603ull, prime = 1099511628211ull;
  uint64_t lanes[4] = {basis, basis ^ 1, basis ^ 2, basis ^ 3};
  const size_t groups = content.size() / 32;
  for (size_t w = 0; w < 4 * groups; ++w) {
    uint64_t word = 0;
    for (int b = 0; b < 8; ++b) word |= uint64_t(uint8_t(content[8 * w + size_t(b)])) << (8 * b);
    lanes[w % 4] = (lanes[w % 4] ^ word) * prime;
  }
  uint64_t h = basis;
  for (int l = 0; l < 4; ++l)
    for (int b = 0; b < 8; ++b) h = (h ^ ((lanes[l] >> (8 * b)) & 0xff)) * prime;
  for (size_t i = 32 * groups; i < content.size(); ++i) h = (h ^ uint8_t(content[i])) * prime;
  const uint64_t n = content.size();
  for (int b = 0; b < 8; ++b) h = (h ^ ((n >> (8 * b)) & 0xff)) * prime;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)h);
  return hex;
}
}  // namespace

TEST_CASE("dense arrays, vectors and attributes round trip", "[io]") {
  auto path = (test::scratch_dir("hdf5_roundtrip") / "a.h5").string();
  Eigen::MatrixXf a = Eigen::MatrixXf::Random(5, 3);  // column-major in memory, stored row-major
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(4, 0.0, 1.0);
  Eigen::Matrix<int32_t, Eigen::Dynamic, 1> idx(3);
  idx << 4, -1, 7;
  {
    auto f = io::File::create(path);
    auto [h, g] = f.root().create_group("grp");
    io::write_matrix(g, "a", a, /*compress=*/true);
    io::write_vector(f.root(), "v", v);
    io::write_vector(f.root(), "idx", idx);
    io::write_attr(g, "name", std::string("ünïcode text"));
    io::write_attr(g, "pi", 3.25);
    io::write_attr(g, "n", int64_t(1) << 40);
    io::write_attr(g, "shape", std::vector<int64_t>{2, 3});
    f.close();
  }
  auto f = io::File::open_read(path);
  auto [h, g] = f.root().open_group("grp");
  CHECK(io::read_matrix<float>(g, "a").isApprox(a.cast<float>(), 0));
  auto dims = io::dataset_dims(g, "a");
  CHECK(dims == std::vector<hsize_t>{5, 3});
  CHECK(io::read_vector<double>(f.root(), "v") == v);
  CHECK(io::read_vector<int32_t>(f.root(), "idx") == idx);
  CHECK(io::read_vector<float>(f.root(), "v").cast<double>().isApprox(v, 1e-6));  // HDF5 converts types on read
  // ... but not integers to real numbers: a real-valued dataset stored as integers lost its fractions.
  CHECK_THROWS_WITH(io::read_vector<double>(f.root(), "idx"), Catch::Contains("'/idx' is stored as 32-bit integers"));
  CHECK(io::read_attr_string(g, "name") == "ünïcode text");
  CHECK(io::read_attr_double(g, "pi") == 3.25);
  CHECK(io::read_attr_int(g, "n") == (int64_t(1) << 40));
  CHECK(io::read_attr_ints(g, "shape") == std::vector<int64_t>{2, 3});
}

TEST_CASE("reading the wrong shape, a missing dataset or a non-HDF5 file names the file and the object", "[io]") {
  auto dir = test::scratch_dir("hdf5_errors");
  auto path = (dir / "a.h5").string();
  {
    auto f = io::File::create(path);
    io::write_matrix(f.root(), "m", Eigen::MatrixXd::Zero(4, 2));
    f.close();
  }
  auto f = io::File::open_read(path);
  auto m = input_error_of([&] { io::read_matrix<double>(f.root(), "m", -1, 3); });
  CHECK_THAT(m, Catch::Contains(path) && Catch::Contains("/m") && Catch::Contains("[4, 2]"));
  m = input_error_of([&] { io::read_vector<double>(f.root(), "m"); });
  CHECK_THAT(m, Catch::Contains("2 dimensions"));
  m = input_error_of([&] { io::read_matrix<double>(f.root(), "nope"); });
  CHECK_THAT(m, Catch::Contains("no dataset '/nope'"));
  std::ofstream(dir / "text.h5") << "not hdf5\n";
  m = input_error_of([&] { io::File::open_read((dir / "text.h5").string()); });
  CHECK_THAT(m, Catch::Contains("text.h5") && Catch::Contains("not an HDF5 file"));
  CHECK_THROWS_AS(io::File::open_read((dir / "absent.h5").string()), IoError);
  CHECK_THROWS_AS(io::File::create((dir / "no-such-folder" / "x.h5").string()), IoError);
}

TEST_CASE("CSR matrices round trip in the anndata layout and bad structure is rejected", "[io]") {
  auto path = (test::scratch_dir("csr") / "x.h5").string();
  {
    auto f = io::File::create(path);
    io::write_csr(f.root(), "X", small_csr());
    io::CsrMatrix bad = small_csr();
    bad.indices[1] = 5;  // column out of range, written raw to simulate a damaged file
    auto [h, g] = f.root().create_group("bad");
    io::write_attr(g, "encoding-type", std::string("csr_matrix"));
    io::write_attr(g, "shape", std::vector<int64_t>{3, 3});
    io::write_array<float>(g, "data", bad.data.data(), {3});
    io::write_array<int32_t>(g, "indices", bad.indices.data(), {3});
    io::write_array<int64_t>(g, "indptr", bad.indptr.data(), {4});
    f.close();
  }
  auto f = io::File::open_read(path);
  auto m = io::read_csr(f.root(), "X");
  auto ref = small_csr();
  CHECK(m.rows == 3);
  CHECK(m.cols == 3);
  CHECK(m.indptr == ref.indptr);
  CHECK(m.indices == ref.indices);
  CHECK(m.data == ref.data);
  auto [h, g] = f.root().open_group("X");
  CHECK(io::read_attr_string(g, "encoding-type") == "csr_matrix");
  CHECK(io::read_attr_string(g, "encoding-version") == "0.1.0");
  auto msg = input_error_of([&] { io::read_csr(f.root(), "bad"); });
  CHECK_THAT(msg, Catch::Contains("column index 5 at entry 1"));
}

TEST_CASE("scipy reads our CSR matrices (peer check through h5py)", "[io][peer]") {
  if (std::system("/usr/bin/python3 -c 'import h5py, scipy.sparse' 2>/dev/null") != 0) {
    std::cout << "RFCORR-SKIP: /usr/bin/python3 with h5py and scipy is not installed\n";
    return;
  }
  auto dir = test::scratch_dir("csr_peer");
  auto path = (dir / "x.h5").string();
  {
    auto f = io::File::create(path);
    io::write_csr(f.root(), "X", small_csr());
    f.close();
  }
  auto script = dir / "read.py";
  std::ofstream(script) << "import h5py, scipy.sparse, sys\n"
                           "g = h5py.File(sys.argv[1])['X']\n"
                           "assert g.attrs['encoding-type'] == 'csr_matrix'\n"
                           "m = scipy.sparse.csr_matrix((g['data'][:], g['indices'][:], g['indptr'][:]), "
                           "shape=tuple(g.attrs['shape']))\n"
                           "print(' '.join(str(x) for x in m.toarray().ravel()))\n";
  auto out = dir / "out.txt";
  REQUIRE(std::system(("/usr/bin/python3 '" + script.string() + "' '" + path + "' > '" + out.string() + "'").c_str()) == 0);
  std::ifstream in(out);
  std::vector<double> dense;
  double x;
  while (in >> x) dense.push_back(x);
  CHECK(dense == std::vector<double>{1, 0, 2, 0, 0, 0, 0, 3, 0});
}

TEST_CASE("an artifact appears under its name only when committed, with its provenance", "[io]") {
  auto dir = test::scratch_dir("artifact");
  auto input = (dir / "input.txt").string();
  std::ofstream(input) << "abc";
  auto target = (dir / "out.h5").string();
  io::Provenance p{"toy", "rfcorr-toy", {{"toy", {{"k", 3}}}}, {input}};
  {
    io::ArtifactWriter w(target, p);
    io::write_vector(w.root(), "v", Eigen::VectorXd::Ones(3));
    CHECK_FALSE(fs::exists(target));
    w.commit();
  }
  REQUIRE(fs::exists(target));
  io::ArtifactReader r(target, "toy");
  CHECK(r.kind() == "toy");
  CHECK(r.config()["toy"]["k"] == 3);
  CHECK(io::read_attr_string(r.root(), "stage") == "rfcorr-toy");
  auto inputs = nlohmann::json::parse(io::read_attr_string(r.root(), "inputs"));
  CHECK(inputs[0]["bytes"] == 3);
  CHECK(inputs[0]["hash64"] == reference_hash64("abc"));
  auto m = input_error_of([&] { io::ArtifactReader(target, "spectrum"); });
  CHECK_THAT(m, Catch::Contains("is a 'toy' artifact, expected a 'spectrum' artifact"));
}

TEST_CASE("the recorded input checksum follows its definition across read buffers", "[io]") {
  auto dir = test::scratch_dir("artifact_hash");
  std::mt19937 rng(5);
  for (size_t size : {size_t(0), size_t(31), size_t(32), size_t(100), (size_t(1) << 20) + 37, size_t(3) << 20}) {
    std::string content(size, '\0');
    for (char& c : content) c = char(rng() & 0xff);
    const fs::path file = dir / ("input" + std::to_string(size));
    std::ofstream(file, std::ios::binary) << content;
    INFO("size " << size);
    const auto d = io::describe_input(file.string());
    CHECK(d["bytes"] == size);
    CHECK(d["hash64"] == reference_hash64(content));
  }
  // One changed byte changes it.
  const fs::path a = dir / "a", b = dir / "b";
  std::ofstream(a, std::ios::binary) << std::string(1000, 'x');
  std::ofstream(b, std::ios::binary) << std::string(999, 'x') + "y";
  CHECK(io::describe_input(a.string())["hash64"] != io::describe_input(b.string())["hash64"]);
}

TEST_CASE("a stage that fails before commit leaves the previous file and no temporary", "[io]") {
  auto dir = test::scratch_dir("artifact_fail");
  auto target = (dir / "out.h5").string();
  io::Provenance p{"toy", "rfcorr-toy", nlohmann::json::object(), {}};
  {
    io::ArtifactWriter w(target, p);
    io::write_attr(w.root(), "generation", int64_t(1));
    w.commit();
  }
  try {
    io::ArtifactWriter w(target, p);
    io::write_attr(w.root(), "generation", int64_t(2));
    throw NumericalError("solver failed");
  } catch (const NumericalError&) {
  }
  io::ArtifactReader r(target, "toy");
  CHECK(io::read_attr_int(r.root(), "generation") == 1);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  CHECK(files == 1);
}

TEST_CASE("a floating-point dataset read as integers must hold integers (HDF5 would truncate 3.7 to 3)", "[io]") {
  auto path = (test::scratch_dir("hdf5_float_indices") / "m.h5").string();
  {
    auto f = io::File::create(path);
    io::write_vector(f.root(), "whole", Eigen::Vector3d(0, 2, 5));
    io::write_vector(f.root(), "fraction", Eigen::Vector3d(0, 3.7, 5));
    io::write_vector(f.root(), "huge", Eigen::Vector2d(1, 1e12));
    f.close();
  }
  auto f = io::File::open_read(path);
  CHECK(io::read_vector<int32_t>(f.root(), "whole") == Eigen::Matrix<int32_t, 3, 1>(0, 2, 5));
  CHECK(io::read_vector<int64_t>(f.root(), "huge")(1) == 1000000000000);
  CHECK_THAT(input_error_of([&] { io::read_vector<int32_t>(f.root(), "fraction"); }),
             Catch::Contains("/fraction") && Catch::Contains("not an integer") && Catch::Contains("entry 1"));
  CHECK_THAT(input_error_of([&] { io::read_vector<int32_t>(f.root(), "huge"); }), Catch::Contains("not an integer"));
}

TEST_CASE("truncated and empty HDF5 files are bad input (exit 2) with the reason", "[io]") {
  auto dir = test::scratch_dir("hdf5_truncated");
  auto path = (dir / "a.h5").string();
  {
    auto f = io::File::create(path);
    io::write_matrix(f.root(), "m", Eigen::MatrixXd::Zero(200, 20));
    f.close();
  }
  const std::string bytes = test::slurp(path);
  std::ofstream(dir / "half.h5", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  std::ofstream(dir / "empty.h5", std::ios::binary);
  CHECK_THAT(input_error_of([&] { io::File::open_read((dir / "half.h5").string()); }), Catch::Contains("truncated"));
  CHECK_THAT(input_error_of([&] { io::File::open_read((dir / "empty.h5").string()); }), Catch::Contains("is empty"));
}
