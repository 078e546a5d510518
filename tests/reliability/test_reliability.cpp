// The reliability suite (docs/reliability.md): malformed inputs across the stages, each with its exit code and
// a fragment of its message, and for each that the previous file at the output path is unchanged and that no
// temporary is left; outputs that alias inputs, symlinks, devices and folders as outputs; SIGINT/SIGTERM in the
// middle of a run; SIGKILL's leftovers removed by the next run; a full disk on a small tmpfs, a file-size limit
// (SIGXFSZ), concurrent writers of one output, a memory limit inside an OpenMP region.
#include <catch2/catch.hpp>

#include <matio.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <thread>

#include "mesh/read.hpp"
#include "mesh/write.hpp"
#include "spectral/spectrum.hpp"
#include "spectral/spectral_test_util.hpp"
#include "stage/registry.hpp"
#include "test_support.hpp"
#include "util/error.hpp"

using namespace rfcorr;
namespace fs = std::filesystem;
using test::q;

namespace {

const std::string kPrevious = "previous artifact: must survive a failed run\n";

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::string bin(const std::string& stage) { return q(test::stage(stage)); }

/// Temporaries (NAME.tmp.*) under `dir`.
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) out.push_back(e.path().string());
  return out;
}

/// `mesh` as a TOSCA .mat file (struct surface with X, Y, Z and a 1-based TRIV), compressed or not.
bool write_mat(const fs::path& path, const mesh::TriMesh& mesh, bool compressed) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  if (!mat) return false;
  const char* names[] = {"X", "Y", "Z", "TRIV"};
  size_t one[2] = {1, 1};
  matvar_t* s = Mat_VarCreateStruct("surface", 2, one, names, 4);
  const size_t n = size_t(mesh.num_vertices()), m = size_t(mesh.num_faces());
  std::vector<double> coords[3], triv(3 * m);
  for (int a = 0; a < 3; ++a)
    for (size_t i = 0; i < n; ++i) coords[a].push_back(mesh.V(Eigen::Index(i), a));
  for (size_t f = 0; f < m; ++f)
    for (int c = 0; c < 3; ++c) triv[f + size_t(c) * m] = mesh.F(Eigen::Index(f), c) + 1;
  for (int a = 0; a < 3; ++a) {
    size_t dims[2] = {n, 1};
    Mat_VarSetStructFieldByName(s, names[a], 0, Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, coords[a].data(), 0));
  }
  size_t dims[2] = {m, 3};
  Mat_VarSetStructFieldByName(s, "TRIV", 0, Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, triv.data(), 0));
  const int err = Mat_VarWrite(mat, s, compressed ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE);
  Mat_VarFree(s);
  Mat_Close(mat);
  return err == 0;
}

/// A JSON list nested `depth` deep.
std::string nested(int depth) { return std::string(size_t(depth), '[') + std::string(size_t(depth), ']'); }

/// The shared fixtures: a small sphere and the artifacts of its pipeline, made once by the stages themselves.
struct Fixtures {
  fs::path dir;
  bool ok = false;
  bool h5py = false;
  std::string log;
};

int sh(const std::string& command, const fs::path& err) { return test::run(command, err); }

const Fixtures& fixtures() {
  static Fixtures f = [] {
    // About a hundred short runs: without the re-execution that tunes malloc and OpenBLAS (which changes
    // no result) each costs half as much.
    ::setenv("RFCORR_NO_TUNING", "1", 1);
    Fixtures x;
    // One folder per process: ctest runs the test cases of this file side by side, each making its own.
    x.dir = test::scratch_dir("reliability-" + std::to_string(::getpid()));
    const fs::path d = x.dir, err = d / "fixture.err";
    mesh::write_off((d / "mesh.off").string(), test::icosphere(2));   // 162 vertices
    mesh::write_off((d / "small.off").string(), test::icosphere(1));  // 42 vertices
    std::ofstream map(d / "map.txt");
    for (int i = 0; i < 162; ++i) map << i << "\n";
    map.close();
    const std::string steps[] = {
        bin("spectrum") + " --mesh " + q(d / "mesh.off") + " --out " + q(d / "s.h5") + " --set spectrum.num_eigenpairs=20",
        bin("spectrum") + " --mesh " + q(d / "small.off") + " --out " + q(d / "small.s.h5") +
            " --set spectrum.num_eigenpairs=20",
        bin("wks") + " --spectrum " + q(d / "s.h5") + " --out " + q(d / "w.h5") +
            " --set 'wks.k_values=[4,9]' --set wks.num_energies=10",
        bin("wks") + " --spectrum " + q(d / "small.s.h5") + " --out " + q(d / "small.w.h5") +
            " --set 'wks.k_values=[4,9]' --set wks.num_energies=10",
        bin("train") + " --wks " + q(d / "w.h5") + " --out " + q(d / "f.h5") + " --set train.num_trees=2",
        bin("predict") + " --forest " + q(d / "f.h5") + " --wks " + q(d / "w.h5") + " --out " + q(d / "p.h5"),
        bin("fps") + " --mesh " + q(d / "s.h5") + " --out " + q(d / "fps.h5") + " --set fps.num_samples=10",
        bin("eval") + " --map " + q(d / "map.txt") + " --target " + q(d / "s.h5") + " --out " + q(d / "e.h5") +
            " --set eval.method=heat",
        bin("fps") + " --mesh " + q(d / "small.s.h5") + " --out " + q(d / "small.fps.h5") + " --set fps.num_samples=5",
        bin("gtmatch") + " --test " + q(d / "s.h5") + " --reference " + q(d / "s.h5") + " --prediction " +
            q(d / "p.h5") + " --samples " + q(d / "fps.h5") + " --out " + q(d / "m.h5"),
    };
    x.ok = true;
    for (const auto& s : steps)
      if (sh(s + " --quiet", err) != 0) {
        x.ok = false;
        x.log += s + ": " + test::slurp(err);
      }
    // Corrupted artifacts, crafted with h5py from the good ones (copies edited in place).
    const fs::path py = d / "corrupt.py";
    write_text(py, R"PY(
import shutil, sys, h5py, numpy as np
d = sys.argv[1]
def edit(src, dst, f):
    shutil.copy(d + '/' + src, d + '/' + dst)
    with h5py.File(d + '/' + dst, 'r+') as h:
        f(h)
def replace(h, name, value):
    del h[name]
    h[name] = value
edit('s.h5', 'bad_eigenvalues_nan.h5', lambda h: replace(h, 'eigenvalues', np.full(20, np.nan)))
edit('s.h5', 'bad_eigenvalues_len.h5', lambda h: replace(h, 'eigenvalues', np.zeros(7)))
edit('s.h5', 'bad_no_eigenvectors.h5', lambda h: h.__delitem__('eigenvectors'))
edit('s.h5', 'bad_eigenvectors_shape.h5', lambda h: replace(h, 'eigenvectors', np.zeros((162, 3), np.float32)))
edit('s.h5', 'bad_mass_len.h5', lambda h: replace(h, 'mass', np.ones(5)))
edit('s.h5', 'bad_faces_range.h5', lambda h: replace(h, 'mesh/faces', np.full((320, 3), 9999, np.int32)))
edit('s.h5', 'bad_kind_missing.h5', lambda h: h.attrs.__delitem__('kind'))
edit('s.h5', 'bad_eigenvalues_text.h5', lambda h: replace(h, 'eigenvalues', np.array([b'a'] * 20)))
edit('w.h5', 'bad_wks_nan.h5', lambda h: replace(h, 'values', np.full(h['values'].shape, np.nan, np.float32)))
edit('w.h5', 'bad_wks_shape.h5', lambda h: replace(h, 'values', np.zeros((3, 162), np.float32)))
edit('w.h5', 'bad_wks_no_energies.h5', lambda h: h.__delitem__('energies'))
def nan_threshold(h):
    for k in h['trees']:
        t = h['trees'][k]
        if 'threshold' in t:
            v = t['threshold'][...]
            v[0] = np.nan
            replace(t, 'threshold', v)
            return
    raise SystemExit('no thresholds in the forest layout')
edit('f.h5', 'bad_forest_nan.h5', nan_threshold)
edit('p.h5', 'bad_pred_indptr.h5', lambda h: replace(h, 'X/indptr', np.zeros(3, np.int64)))
edit('fps.h5', 'bad_fps_range.h5', lambda h: replace(h, 'samples', np.full(10, 100000, np.int32)))
edit('fps.h5', 'bad_fps_empty.h5', lambda h: replace(h, 'samples', np.zeros(0, np.int32)))
edit('fps.h5', 'bad_fps_connectivity.h5', lambda h: h.attrs.__setitem__('connectivity', '0123456789abcdef'))
edit('fps.h5', 'bad_fps_faces.h5', lambda h: h.attrs.__setitem__('num_faces', np.int64(7)))
def old_fps(h):
    for a in ('num_faces', 'connectivity', 'num_vertices'):
        h.attrs.__delitem__(a)
edit('fps.h5', 'old_fps.h5', old_fps)
edit('s.h5', 'bad_eigenvalues_int.h5', lambda h: replace(h, 'eigenvalues', np.arange(20, dtype=np.int32)))
edit('s.h5', 'bad_mass_int.h5', lambda h: replace(h, 'mass', np.ones(162, np.int32)))
edit('s.h5', 'bad_vertices_int.h5', lambda h: replace(h, 'mesh/vertices', np.zeros((162, 3), np.int64)))
def eval_error(value, at):
    def f(h):
        v = h['error'][...]
        v[at] = value
        replace(h, 'error', v)
    return f
edit('e.h5', 'bad_eval_nan.h5', eval_error(np.nan, 0))
edit('e.h5', 'bad_eval_negative.h5', eval_error(-0.5, 3))
def weight(value):
    def f(h):
        w = h['weight'][...]
        w[0] = value
        replace(h, 'weight', w)
    return f
edit('m.h5', 'bad_matches_nan.h5', weight(np.nan))
edit('m.h5', 'bad_matches_negative.h5', weight(-1.0))
edit('m.h5', 'bad_matches_inf.h5', weight(np.inf))
edit('f.h5', 'bad_forest_options_deep.h5', lambda h: h.attrs.__setitem__('options', '[' * 100000 + ']' * 100000))
)PY");
    x.h5py = sh("/usr/bin/python3 " + q(py) + " " + q(d), err) == 0;
    if (!x.h5py) x.log += "h5py corruption script: " + test::slurp(err);
    // Files that need no tool.
    write_text(d / "text.h5", "not hdf5 at all\n");
    write_text(d / "empty.h5", "");
    // TOSCA .mat files of the sphere, whole and cut short (as an interrupted copy leaves them).
    const bool mats = write_mat(d / "mesh.mat", test::icosphere(2), false) && write_mat(d / "mesh_z.mat", test::icosphere(2), true);
    if (!mats) x.log += "matio cannot write the .mat fixtures\n";
    x.ok = x.ok && mats;
    {
      const std::string whole = test::slurp(d / "mesh.mat"), zipped = test::slurp(d / "mesh_z.mat");
      write_text(d / "short8.mat", whole.substr(0, whole.size() - 8));
      write_text(d / "short2000.mat", whole.substr(0, whole.size() - 2000));
      write_text(d / "short_z.mat", zipped.substr(0, zipped.size() - 100));
      write_text(d / "short_tag.mat", whole.substr(0, 132));  // the header and half a tag
    }
    // Configs nested 100,000 deep (the stages' stack overflowed on them).
    write_text(d / "deep.json", "{\"wks\": {\"k_values\": " + nested(100000) + "}}");
    write_text(d / "deep_other.json", "{\"_comment\": " + nested(100000) + "}");
    {
      const std::string good = test::slurp(d / "s.h5");
      write_text(d / "truncated.h5", good.substr(0, good.size() / 2));
    }
    return x;
  }();
  return f;
}

struct Case {
  std::string name;
  std::function<void(const fs::path& d)> make;  ///< writes the malformed input(s) into the case folder
  std::string command;                          ///< with @D = case folder, @F = fixtures folder, @OUT = output
  int code;
  std::string fragment;
  bool needs_h5py = false;
};

Case mesh_case(const std::string& name, const std::string& file, const std::string& content, int code,
               const std::string& fragment) {
  return {name, [file, content](const fs::path& d) { write_text(d / file, content); },
          bin("spectrum") + " --mesh @D/" + file + " --out @OUT --set spectrum.num_eigenpairs=5", code, fragment};
}

std::string ply_header(const std::string& format, const std::string& vertex_props, int v, int f) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(v) + "\n" + vertex_props +
         "element face " + std::to_string(f) + "\nproperty list uchar int vertex_indices\nend_header\n";
}

const std::string kXyz = "property float x\nproperty float y\nproperty float z\n";
const std::string kTetra = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
const std::string kTetraFaces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

void add_hardening_cases(std::vector<Case>& c);

std::vector<Case> cases() {
  std::vector<Case> c;
  const std::string off = "OFF\n4 4 0\n";
  // ---- meshes (rfcorr-spectrum --mesh) ------------------------------------------------------------------
  c.push_back(mesh_case("off_empty", "m.off", "", 2, "m.off"));
  c.push_back(mesh_case("off_keyword_only", "m.off", "OFF\n", 2, "m.off"));
  c.push_back(mesh_case("off_counts_not_numbers", "m.off", "OFF\nabc 1 0\n", 2, "line 2"));
  c.push_back(mesh_case("off_truncated_vertices", "m.off", off + "0 0 0\n1 0 0\n", 2, "file ends after 2 of 4 vertices"));
  c.push_back(mesh_case("off_truncated_faces", "m.off", off + kTetra + "3 0 2 1\n", 2, "file ends after 1 of 4 faces"));
  c.push_back(mesh_case("off_nan", "m.off", off + "nan 0 0\n1 0 0\n0 1 0\n0 0 1\n" + kTetraFaces, 2, "line 3"));
  c.push_back(mesh_case("off_inf", "m.off", off + "inf 0 0\n1 0 0\n0 1 0\n0 0 1\n" + kTetraFaces, 2, "line 3"));
  c.push_back(mesh_case("off_index_range", "m.off", off + kTetra + "3 0 2 9\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", 2, "line 7"));
  c.push_back(mesh_case("off_index_negative", "m.off", off + kTetra + "3 0 2 -1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", 2, "line 7"));
  c.push_back(mesh_case("off_two_vertex_face", "m.off", off + kTetra + "2 0 2\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", 2, "line 7"));
  c.push_back(mesh_case("off_fractional_index", "m.off", off + kTetra + "3 0 2 1.5\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", 2, "line 7"));
  c.push_back(mesh_case("off_extra_data", "m.off", off + kTetra + kTetraFaces + "3 0 1 2\n", 2, "m.off"));
  c.push_back(mesh_case("off_binary", "m.off", "OFF BINARY\n" + std::string(40, '\1'), 2, "binary OFF is not supported"));
  c.push_back(mesh_case("off_homogeneous", "m.off", "4OFF\n4 4 0\n", 2, "4OFF"));
  // A file without faces is a point cloud: these four points are too few for five eigenpairs.
  c.push_back(mesh_case("off_no_faces", "m.off", "OFF\n4 0 0\n" + kTetra, 2, "too few"));
  c.push_back(mesh_case("off_huge_coordinates", "m.off",
                        off + "0 0 0\n1e200 0 0\n0 1e200 0\n0 0 1e200\n" + kTetraFaces, 2, "overflows"));
  c.push_back(mesh_case("mesh_unknown_extension", "m.xyz", off + kTetra + kTetraFaces, 2, "m.xyz"));
  c.push_back(mesh_case("ply_no_magic", "m.ply", "plx\n", 2, "m.ply"));
  c.push_back(mesh_case("ply_no_end_header", "m.ply", "ply\nformat ascii 1.0\nelement vertex 4\n" + kXyz, 2, "end_header"));
  c.push_back(mesh_case("ply_no_x", "m.ply", ply_header("ascii", "property float y\nproperty float z\n", 4, 4) +
                                                 "0 0\n0 0\n1 0\n0 1\n" + kTetraFaces, 2, "x"));
  c.push_back(mesh_case("ply_no_faces_element", "m.ply",
                        "ply\nformat ascii 1.0\nelement vertex 4\n" + kXyz + "end_header\n" + kTetra, 2, "too few"));
  c.push_back(mesh_case("ply_bad_format", "m.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", 2, "format"));
  c.push_back(mesh_case("ply_ascii_truncated", "m.ply", ply_header("ascii", kXyz, 4, 4) + kTetra + "3 0 2 1\n", 2,
                        "truncated"));
  c.push_back(mesh_case("ply_binary_truncated", "m.ply", ply_header("binary_little_endian", kXyz, 4, 4) +
                                                             std::string(20, '\0'), 2, "truncated"));
  c.push_back(mesh_case("ply_uchar_coordinate_out_of_type", "m.ply",
                        ply_header("ascii", "property uchar x\nproperty float y\nproperty float z\n", 4, 4) +
                            "-525.7 0 0\n1 0 0\n0 1 0\n0 0 1\n" + kTetraFaces,
                        2, "does not fit its declared type uchar"));
  c.push_back(mesh_case("ply_index_range", "m.ply", ply_header("ascii", kXyz, 4, 4) + kTetra +
                                                        "3 0 2 7\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", 2, "7"));
  c.push_back(mesh_case("obj_index_zero", "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", 2, "line 4"));
  c.push_back(mesh_case("obj_index_range", "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", 2, "line 4"));
  c.push_back(mesh_case("obj_missing_z", "m.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", 2, "line 1"));
  c.push_back(mesh_case("obj_nan", "m.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", 2, "line 1"));
  c.push_back(mesh_case("mat_empty", "m.mat", "", 2, "is empty"));
  c.push_back(mesh_case("mat_garbage", "m.mat", std::string(300, 'x'), 2, "m.mat"));
  c.push_back({"mesh_missing", nullptr, bin("spectrum") + " --mesh @D/absent.off --out @OUT", 4, "absent.off"});
  c.push_back({"mesh_is_folder", [](const fs::path& d) { fs::create_directories(d / "folder.off"); },
               bin("spectrum") + " --mesh @D/folder.off --out @OUT", 4, "folder"});
  c.push_back({"mesh_is_fifo", [](const fs::path& d) { ::mkfifo((d / "fifo.off").c_str(), 0644); },
               bin("spectrum") + " --mesh @D/fifo.off --out @OUT", 2, "FIFO"});
  c.push_back({"mesh_is_device", [](const fs::path& d) { fs::create_symlink("/dev/zero", d / "zero.off"); },
               bin("spectrum") + " --mesh @D/zero.off --out @OUT", 2, "character device"});
  // ---- artifacts ----------------------------------------------------------------------------------------
  c.push_back({"h5_text", nullptr, bin("wks") + " --spectrum @F/text.h5 --out @OUT", 2, "not an HDF5 file"});
  c.push_back({"h5_empty", nullptr, bin("wks") + " --spectrum @F/empty.h5 --out @OUT", 2, "is empty"});
  c.push_back({"h5_truncated", nullptr, bin("wks") + " --spectrum @F/truncated.h5 --out @OUT", 2, "truncated"});
  c.push_back({"h5_wrong_kind", nullptr, bin("wks") + " --spectrum @F/w.h5 --out @OUT", 2, "is a 'wks' artifact"});
  c.push_back({"h5_missing", nullptr, bin("wks") + " --spectrum @F/absent.h5 --out @OUT", 4, "no such file"});
  auto h5 = [&](const std::string& name, const std::string& command, int code, const std::string& fragment) {
    c.push_back({name, nullptr, command, code, fragment, true});
  };
  h5("spectrum_nan_eigenvalues", bin("wks") + " --spectrum @F/bad_eigenvalues_nan.h5 --out @OUT", 2, "eigenvalues");
  h5("spectrum_eigenvalues_length", bin("wks") + " --spectrum @F/bad_eigenvalues_len.h5 --out @OUT", 2, "eigen");
  h5("spectrum_no_eigenvectors", bin("wks") + " --spectrum @F/bad_no_eigenvectors.h5 --out @OUT", 2, "/eigenvectors");
  h5("spectrum_eigenvectors_shape", bin("wks") + " --spectrum @F/bad_eigenvectors_shape.h5 --out @OUT", 2, "eigenvectors");
  h5("spectrum_mass_length", bin("wks") + " --spectrum @F/bad_mass_len.h5 --out @OUT", 2, "mass");
  h5("spectrum_faces_range", bin("fps") + " --mesh @F/bad_faces_range.h5 --out @OUT", 2, "bad_faces_range.h5");
  h5("spectrum_no_kind", bin("wks") + " --spectrum @F/bad_kind_missing.h5 --out @OUT", 2, "not an rfcorr artifact");
  h5("spectrum_text_eigenvalues", bin("wks") + " --spectrum @F/bad_eigenvalues_text.h5 --out @OUT", 2, "eigenvalues");
  h5("wks_nan_values", bin("train") + " --wks @F/bad_wks_nan.h5 --out @OUT", 2, "bad_wks_nan.h5");
  h5("wks_values_shape", bin("predict") + " --forest @F/f.h5 --wks @F/bad_wks_shape.h5 --out @OUT", 2, "values");
  h5("wks_no_energies", bin("train") + " --wks @F/bad_wks_no_energies.h5 --out @OUT", 2, "energies");
  h5("forest_nan_threshold", bin("predict") + " --forest @F/bad_forest_nan.h5 --wks @F/w.h5 --out @OUT", 2,
     "threshold is not finite");
  h5("prediction_bad_indptr", bin("gtmatch") + " --test @F/s.h5 --reference @F/s.h5 --prediction @F/bad_pred_indptr.h5 "
                                             "--samples @F/fps.h5 --out @OUT", 2, "indptr");
  h5("fps_samples_range", bin("gtmatch") + " --test @F/s.h5 --reference @F/s.h5 --prediction @F/p.h5 "
                                         "--samples @F/bad_fps_range.h5 --out @OUT", 2, "100000");
  c.push_back({"forest_wrong_kind", nullptr, bin("predict") + " --forest @F/s.h5 --wks @F/w.h5 --out @OUT", 2,
               "is a 'spectrum' artifact"});
  c.push_back({"train_identity_different_counts", nullptr,
               bin("train") + " --wks @F/w.h5 @F/small.w.h5 --out @OUT --set train.num_trees=1", 2, "one connectivity"});
  c.push_back({"train_labels_garbage", [](const fs::path& d) { write_text(d / "labels.txt", "0\nx\n"); },
               bin("train") + " --wks @F/w.h5 --labels @D/labels.txt --out @OUT", 2, "labels.txt"});
  c.push_back({"eval_map_too_short", [](const fs::path& d) { write_text(d / "short.txt", "0\n99999\n"); },
               bin("eval") + " --map @D/short.txt --target @F/s.h5 --out @OUT --set eval.method=heat", 2, "short.txt"});
  // ---- configs ------------------------------------------------------------------------------------------
  auto config = [&](const std::string& name, const std::string& stage_and_files, const std::string& set,
                    const std::string& fragment) {
    c.push_back({name, nullptr, stage_and_files + " --set '" + set + "'", 1, fragment});
  };
  const std::string wks = bin("wks") + " --spectrum @F/s.h5 --out @OUT";
  const std::string spectrum = bin("spectrum") + " --mesh @F/mesh.off --out @OUT";
  config("set_num_energies_1", wks, "wks.num_energies=1", "wks.num_energies = 1: must be >= 2");
  config("set_log_energy_range_huge", wks, "wks.log_energy_range=[-1000,1000]", "must be >= -700");
  config("set_log_energy_range_descending", wks, "wks.log_energy_range=[3,1]", "ascending");
  config("set_log_energy_range_three", wks, "wks.log_energy_range=[1,2,3]", "must hold 0 or 2 values");
  config("set_wks_normalisation", wks, "wks.normalisation=sideways", "must be one of none | per_energy");
  config("set_wks_k_zero", wks, "wks.k_values=[0,4]", "wks.k_values");
  config("set_tolerance_zero", spectrum, "spectrum.tolerance=0", "spectrum.tolerance = 0: must be > 0");
  config("set_tolerance_nan", spectrum, "spectrum.tolerance=nan", "spectrum.tolerance");
  config("set_shift_positive", spectrum, "spectrum.shift=0.5", "must be < 0");
  config("set_num_eigenpairs_1", spectrum, "spectrum.num_eigenpairs=1", "must be >= 2");
  config("set_mass_unknown", spectrum, "spectrum.mass=lumpy", "must be one of barycentric | voronoi");
  config("set_label_base_2", bin("train") + " --wks @F/w.h5 --out @OUT", "train.label_base=2", "must be 0 or 1");
  config("set_map_base_2", bin("eval") + " --map @F/map.txt --target @F/s.h5 --out @OUT", "eval.truth_base=2",
         "must be 0 or 1");
  config("set_num_trees_0", bin("train") + " --wks @F/w.h5 --out @OUT", "train.num_trees=0", "must be >= 1");
  config("set_fps_samples_0", bin("fps") + " --mesh @F/s.h5 --out @OUT", "fps.num_samples=0", "must be >= 1");
  // One refused value of each other section, at the stage that reads it (refused when the config is read).
  const std::string fmap = bin("fmap") + " --test @F/s.h5 --reference @F/s.h5 --prediction @F/p.h5 --out @OUT";
  const std::string refine = bin("refine") + " --test @F/s.h5 --reference @F/s.h5 --map @F/s.h5 --out @OUT";
  const std::string gtmatch =
      bin("gtmatch") + " --test @F/s.h5 --reference @F/s.h5 --prediction @F/p.h5 --samples @F/fps.h5 --out @OUT";
  const std::string eval = bin("eval") + " --map @F/map.txt --target @F/s.h5 --out @OUT";
  config("set_ncv_too_small", spectrum, "spectrum.ncv=10", "spectrum: ncv = 10 must exceed num_eigenpairs = 100");
  config("set_num_labels_negative", bin("train") + " --wks @F/w.h5 --out @OUT", "train.num_labels=-1", "must be >= 0");
  config("set_predict_max_support_negative", bin("predict") + " --forest @F/f.h5 --wks @F/w.h5 --out @OUT",
         "predict.max_support=-1", "predict.max_support = -1: must be >= 0");
  config("set_affinity_neighbours_0", bin("affinity") + " --test @F/w.h5 --reference @F/w.h5 --out @OUT",
         "affinity.neighbours=0", "affinity.neighbours = 0: must be >= 1");
  config("set_geodesics_time_factor_0", bin("geodesics") + " --mesh @F/s.h5 --sources @F/fps.h5 --out @OUT",
         "geodesics.heat_time_factor=0", "must be > 0");
  config("set_symmetry_trim_0", bin("symmetry") + " --mesh @F/mesh.off --out @OUT", "symmetry.trim=0", "must be > 0");
  config("set_gtmatch_support_threshold_1", gtmatch, "gtmatch.support_threshold=1", "must be < 1");
  config("set_fmap_match_weight_negative", fmap, "fmap.match_weight=-1", "fmap.match_weight = -1: must be >= 0");
  config("set_fmap_orientation_unknown", fmap, "fmap.orientation=sideways", "must be one of none | global | local");
  config("set_fmap_landmark_function", fmap, "fmap.landmark_function=bump", "must be one of distance | gaussian");
  config("set_fmap_nearest_unknown", fmap, "fmap.nearest=fast", "must be one of auto | kdtree | brute");
  config("set_refine_k_start_above_k_end", refine, "refine.k_start=120", "refine: k_start = 120 must be at most k_end = 100");
  config("set_refine_step_0", refine, "refine.step=0", "refine.step = 0: must be >= 1");
  config("set_refine_final_nearest", refine, "refine.final_nearest=close", "must be one of surface | exact");
  config("set_eval_curve_points_1", eval, "eval.curve_points=1", "eval.curve_points = 1: must be >= 2");
  config("set_eval_method_unknown", eval, "eval.method=guess", "must be one of exact | heat");
  config("set_eval_skip_margin_negative", eval, "eval.heat_skip_margin=-0.1", "must be >= 0");
  config("set_labels_base_2", bin("labels") + " --mesh @F/mesh.off --reference @F/mesh.off --out @OUT", "labels.base=2",
         "labels.base = 2: must be 0 or 1");
  config("set_unknown_key", wks, "wks.energies=3", "unknown key 'wks.energies'");
  config("set_wrong_type", wks, "wks.num_energies=ten", "wks.num_energies");
  c.push_back({"config_unknown_section", [](const fs::path& d) { write_text(d / "c.json", R"({"wsk": {}})"); },
               wks + " --config @D/c.json", 1, "unknown section 'wsk'"});
  c.push_back({"config_not_json", [](const fs::path& d) { write_text(d / "c.json", "{\"wks\": "); },
               wks + " --config @D/c.json", 1, "not valid JSON"});
  c.push_back({"config_bad_value", [](const fs::path& d) { write_text(d / "c.json", R"({"wks": {"variance": -1}})"); },
               wks + " --config @D/c.json", 1, "wks.variance = -1: must be > 0"});
  c.push_back({"size_limit", nullptr,
               "RFCORR_MAX_OUTPUT_GB=0.01 " + wks + " --set 'wks.k_values=[4,9]' --set wks.num_energies=100000", 1, "above the limit"});
  // The estimates of the other stages, each refused under a limit set below it (the fixtures are small).
  auto estimate = [&](const std::string& name, const std::string& limit_gb, const std::string& command,
                      const std::string& fragment) {
    c.push_back({name, nullptr, "RFCORR_MAX_OUTPUT_GB=" + limit_gb + " " + command, 1, fragment});
  };
  estimate("size_limit_spectrum", "0.0001", spectrum + " --set spectrum.num_eigenpairs=20",
           "lower spectrum.num_eigenpairs or spectrum.ncv");
  estimate("size_limit_train", "0.0001", bin("train") + " --wks @F/w.h5 --out @OUT --set train.num_trees=1000",
           "lower train.num_trees");
  estimate("size_limit_predict", "0.000005", bin("predict") + " --forest @F/f.h5 --wks @F/w.h5 --out @OUT",
           "lower predict.max_support");
  estimate("size_limit_affinity", "0.00005", bin("affinity") + " --test @F/w.h5 --reference @F/w.h5 --out @OUT",
           "lower affinity.neighbours");
  estimate("size_limit_gtmatch", "0.000001", gtmatch, "lower gtmatch.max_candidates_per_sample");
  estimate("size_limit_eval_curves", "0.1", eval + " --set eval.method=heat --set eval.curve_points=10000000",
           "lower eval.curve_points");
  c.push_back({"threads_zero", nullptr, wks + " --threads 0", 1, "--threads"});
  c.push_back({"unknown_option", nullptr, wks + " --frobnicate", 1, "unknown option"});
  // ---- pipelines (rfcorr-plan validates everything before writing) ---------------------------------------
  const std::string plan = bin("plan") + " --data " + q(test::source_file("data/demo")) + " --out @D/plan --defaults " +
                           q(test::source_file("configs/default.json")) + " --bin " + q(fs::path(RFCORR_BIN_DIR)) +
                           " --pipeline @D/p.json";
  auto pipeline = [&](const std::string& name, const std::string& json, const std::string& fragment) {
    c.push_back({name, [json](const fs::path& d) { write_text(d / "p.json", json); }, plan, 1, fragment});
  };
  const std::string run_ok = R"("runs": [{"id": "wolf", "train": ["wolf0", "wolf1"], "tests": ["wolf2"]}])";
  pipeline("pipeline_unknown_config_key", R"({"name": "x", )" + run_ok + R"(, "config": {"wks": {"energies": 5}}})",
           "unknown key 'wks.energies'");
  pipeline("pipeline_unknown_section", R"({"name": "x", )" + run_ok + R"(, "config": {"wsk": {}}})",
           "unknown section 'wsk'");
  pipeline("pipeline_wrong_type", R"({"name": "x", )" + run_ok + R"(, "config": {"wks": {"num_energies": "ten"}}})",
           "wks.num_energies");
  pipeline("pipeline_run_id_escapes", R"({"name": "x", "runs": [{"id": "w/../..", "train": ["wolf0"], "tests": ["wolf2"]}]})",
           "not a plain name");
  pipeline("pipeline_run_config_key", R"({"name": "x", "runs": [{"id": "w", "train": ["wolf0"], "tests": ["wolf2"], "config": {"train": {"trees": 3}}}]})",
           "unknown key 'train.trees'");
  pipeline("pipeline_unknown_shape", R"({"name": "x", "runs": [{"id": "w", "train": ["wolf9"], "tests": ["wolf2"]}]})",
           "wolf9");
  pipeline("pipeline_value_out_of_range", R"({"name": "x", )" + run_ok + R"(, "config": {"fmap": {"match_weight": -1}}})",
           "p.json: pipeline x: config: fmap.match_weight = -1: must be >= 0");
  pipeline("pipeline_choice_unknown", R"({"name": "x", )" + run_ok + R"(, "config": {"eval": {"method": "guess"}}})",
           "p.json: pipeline x: config: eval.method = \"guess\": must be one of exact | heat");
  pipeline("pipeline_run_relation", R"({"name": "x", "runs": [{"id": "w", "train": ["wolf0"], "tests": ["wolf2"], "config": {"refine": {"k_end": 10}}}]})",
           "p.json: pipeline x: run 'w': config: refine: k_start = 20 must be at most k_end = 10");
  pipeline("pipeline_run_pieces_0", R"({"name": "x", "runs": [{"id": "w", "train": ["wolf0"], "tests": ["wolf2"], "config": {"train": {"pieces": 0}}}]})",
           "run 'w': config: train.pieces = 0: must be >= 1");
  pipeline("pipeline_not_json", "{\"name\": ", "not valid JSON");
  pipeline("pipeline_unknown_key", R"({"name": "x", "rnus": []})", "unknown key 'rnus'");
  // ---- outputs ------------------------------------------------------------------------------------------
  c.push_back({"out_equals_input", [](const fs::path& d) { fs::copy_file(fixtures().dir / "mesh.off", d / "in.off"); },
               bin("spectrum") + " --mesh @D/in.off --out @D/in.off", 1, "an output cannot also be an input"});
  c.push_back({"out_is_input_through_symlink",
               [](const fs::path& d) {
                 fs::copy_file(fixtures().dir / "s.h5", d / "s.h5");
                 fs::create_symlink(d / "s.h5", d / "link.h5");
               },
               bin("wks") + " --spectrum @D/s.h5 --out @D/link.h5", 1, "an output cannot also be an input"});
  c.push_back({"out_twice_in_one_call", nullptr,
               bin("eval") + " --map @F/map.txt @F/map.txt --target @F/s.h5 --out @OUT @OUT --set eval.method=heat", 1,
               "the same file as --out"});
  c.push_back({"out_is_folder", [](const fs::path& d) { fs::create_directories(d / "dir.h5"); },
               bin("wks") + " --spectrum @F/s.h5 --out @D/dir.h5", 1, "is a folder"});
  c.push_back({"out_is_device", nullptr, bin("wks") + " --spectrum @F/s.h5 --out /dev/full", 1, "character device"});
  c.push_back({"out_is_fifo", [](const fs::path& d) { ::mkfifo((d / "out.fifo").c_str(), 0644); },
               bin("wks") + " --spectrum @F/s.h5 --out @D/out.fifo", 1, "FIFO"});
  c.push_back({"out_folder_missing", nullptr, bin("wks") + " --spectrum @F/s.h5 --out @D/no/such/w.h5", 4,
               "does not exist"});
  c.push_back({"eval_csv_folder_missing", nullptr,
               bin("eval") + " --map @F/map.txt --target @F/s.h5 --out @OUT --csv @D/nonexistent/pfx --set eval.method=heat",
               4, "does not exist"});
  c.push_back({"colorize_csv_out_same", nullptr,
               bin("colorize") + " --test @F/s.h5 --reference @F/s.h5 --map @F/map.txt --out-test @OUT --out-reference @OUT",
               1, "same file"});
  add_hardening_cases(c);
  return c;
}

/// The wolf with cap slivers: faces whose apex is moved towards the midpoint of the opposite edge until their
/// area is 3e-10 of the mean, just above the zero-area threshold (1e-10), no two sharing a vertex's faces.
mesh::TriMesh sliver_wolf() {
  mesh::TriMesh m = mesh::read_mesh(test::source_file("data/demo/wolf0.off").string());
  auto area = [&](int f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    return 0.5 * (b - a).cross(c - a).norm();
  };
  double mean = 0;
  for (int f = 0; f < m.num_faces(); ++f) mean += area(f) / m.num_faces();
  std::vector<std::vector<int>> faces_of(size_t(m.num_vertices()));
  for (int f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) faces_of[size_t(m.F(f, c))].push_back(f);
  std::vector<bool> touched(size_t(m.num_faces()), false);
  for (int f = 0, made = 0; f < m.num_faces() && made < 1000; f += std::max(1, m.num_faces() / 1000)) {
    bool free = true;
    for (int c = 0; c < 3; ++c)
      for (int g : faces_of[size_t(m.F(f, c))]) free = free && !touched[size_t(g)];
    if (!free) continue;
    const double t = 3e-10 * mean / area(f);
    const Eigen::RowVector3d mid = 0.5 * (m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2)));
    m.V.row(m.F(f, 0)) = mid + t * (m.V.row(m.F(f, 0)) - mid);
    for (int c = 0; c < 3; ++c)
      for (int g : faces_of[size_t(m.F(f, c))]) touched[size_t(g)] = true;
    ++made;
  }
  return m;
}

/// Cases of the second hardening round: configs nested 100,000 deep at every stage, strict command-line
/// values, the whole pipeline schema, derived and rfcorr-plan outputs that alias inputs, truncated .mat files,
/// artifacts whose values would pass unseen (NaN errors and weights, integers for real numbers, samples of
/// another mesh, no samples), unreadable files.
void add_hardening_cases(std::vector<Case>& c) {
  auto usage = [&](const std::string& name, const std::string& command, const std::string& fragment,
                   std::function<void(const fs::path&)> make = nullptr) {
    c.push_back({name, std::move(make), command, 1, fragment});
  };
  auto bad_input = [&](const std::string& name, const std::string& command, const std::string& fragment,
                       bool needs_h5py = true) { c.push_back({name, nullptr, command, 2, fragment, needs_h5py}); };
  // ---- a config nested 100,000 deep: every stage and command refuses it (it was SIGSEGV) ----------------
  for (const auto& s : stage::stages()) {
    usage("config_deep_" + s.name, bin(s.name) + " --config @F/deep.json", "nested deeper than");
    for (const auto& command : s.commands)
      usage("config_deep_" + s.name + "_" + command.name, bin(s.name) + " " + command.name + " --config @F/deep.json",
            "nested deeper than");
  }
  const std::string wks = bin("wks") + " --spectrum @F/s.h5 --out @OUT";
  usage("config_deep_in_a_comment", wks + " --config @F/deep_other.json", "nested deeper than");
  usage("config_is_folder", wks + " --config @D/conf", "is a folder, not the config file",
        [](const fs::path& d) { fs::create_directories(d / "conf"); });
  usage("config_number_overflow", wks + " --config @D/c.json", "1e400",
        [](const fs::path& d) { write_text(d / "c.json", R"({"wks": {"variance": 1e400}})"); });
  usage("config_not_an_object", wks + " --config @D/c.json", "a config file is a JSON object",
        [](const fs::path& d) { write_text(d / "c.json", "[1, 2]"); });
  usage("config_trailing_garbage", wks + " --config @D/c.json", "not valid JSON",
        [](const fs::path& d) { write_text(d / "c.json", R"({"wks": {}} x)"); });
  usage("set_deep_list", wks + " --set 'wks.k_values=" + nested(50000) + "'", "nested deeper than");
  usage("set_number_overflow", wks + " --set wks.variance=1e400", "wks.variance");
  c.push_back({"config_missing", nullptr, wks + " --config @D/absent.json", 4, "absent.json: cannot open the config file"});
  // ---- command-line values read whole, options given once --------------------------------------------
  usage("threads_fraction", wks + " --threads 1.5", "--threads 1.5: expected a positive integer");
  usage("threads_suffix", wks + " --threads 4x", "--threads 4x: expected a positive integer");
  usage("threads_negative", wks + " --threads -2", "expected a positive integer");
  usage("threads_empty", wks + " --threads=", "expected a positive integer");
  usage("out_given_twice", bin("wks") + " --spectrum @F/s.h5 --out @OUT --out @D/other.h5", "--out given twice");
  usage("input_given_twice", bin("wks") + " --spectrum @F/s.h5 --spectrum @F/small.s.h5 --out @OUT",
        "--spectrum given twice");
  usage("predict_num_trees_above_forest",
        bin("predict") + " --forest @F/f.h5 --wks @F/w.h5 --out @OUT --set predict.num_trees=1000",
        "predict.num_trees = 1000, but the forest has 2 trees");
  // ---- pipelines: the whole schema before anything is written -------------------------------------------
  const std::string plan = bin("plan") + " --data " + q(test::source_file("data/demo")) + " --out @D/plan --defaults " +
                           q(test::source_file("configs/default.json")) + " --bin " + q(fs::path(RFCORR_BIN_DIR));
  auto pipeline = [&](const std::string& name, const std::string& json, const std::string& fragment,
                      const std::string& extra = "", int code = 1) {
    c.push_back({name, [json](const fs::path& d) { write_text(d / "p.json", json); },
                 plan + " --pipeline @D/p.json" + extra, code, fragment});
  };
  const std::string head = R"({"name": "x", "runs": [)";
  const std::string run = R"({"id": "w", "train": ["wolf0"], "tests": ["wolf2"]})";
  pipeline("pipeline_run_unknown_key", head + R"({"id": "w", "trian": ["wolf0"], "train": ["wolf0"], "tests": ["wolf2"]}]})",
           "p.json: runs[0]: unknown key 'trian' (a run has the keys: id, train");
  pipeline("pipeline_test_is_training_shape", head + R"({"id": "w", "train": ["wolf0", "wolf1"], "tests": ["wolf2", "wolf1"]}]})",
           "runs[0] ('w'): tests[1]: shape 'wolf1' is also a training shape (train[1])");
  pipeline("pipeline_duplicate_test", head + R"({"id": "w", "train": ["wolf0"], "tests": ["wolf2", "wolf1", "wolf2"]}]})",
           "runs[0] ('w'): tests[2]: shape 'wolf2' is named twice (also tests[0])");
  pipeline("pipeline_duplicate_train", head + R"({"id": "w", "train": ["wolf0", "wolf0"], "tests": ["wolf2"]}]})",
           "runs[0] ('w'): train[1]: shape 'wolf0' is named twice");
  pipeline("pipeline_top_level_not_object", "[1, 2]", "p.json: a pipeline must be a JSON object, got [1,2]");
  pipeline("pipeline_top_level_string", "\"demo\"", "a pipeline must be a JSON object");
  pipeline("pipeline_run_not_object", head + "3]}", "p.json: runs[0]: a run must be a JSON object, got 3");
  pipeline("pipeline_runs_not_list", R"({"name": "x", "runs": {"id": "w"}})", "p.json: runs: must be a list of runs");
  pipeline("pipeline_train_not_list", head + R"({"id": "w", "train": "wolf0", "tests": ["wolf2"]}]})",
           "p.json: runs[0].train: must be a list of strings, got \"wolf0\"");
  pipeline("pipeline_train_element_not_string", head + R"({"id": "w", "train": ["wolf0", 3], "tests": ["wolf2"]}]})",
           "p.json: runs[0].train[1]: must be a string, got 3");
  pipeline("pipeline_run_config_not_object", head + R"({"id": "w", "train": ["wolf0"], "tests": ["wolf2"], "config": 5}]})",
           "p.json: runs[0].config: must be an object, got 5");
  pipeline("pipeline_run_id_number", head + R"({"id": 7, "train": ["wolf0"], "tests": ["wolf2"]}]})",
           "p.json: runs[0].id: must be a string, got 7");
  pipeline("pipeline_pair_malformed", head + R"({"id": "w", "train": ["wolf0"], "tests": ["wolf2"], "pairs": [["wolf1"]]}]})",
           "p.json: runs[0].pairs[0]: a pair is [M, N]");
  pipeline("pipeline_methods_not_list", R"({"name": "x", "methods": "forest", "runs": [)" + run + "]}",
           "p.json: methods: must be a list of strings");
  pipeline("pipeline_seed_negative", R"({"name": "x", "seed": -1, "runs": [)" + run + "]}",
           "p.json: seed: must be a non-negative integer, got -1");
  pipeline("pipeline_symmetry_not_bool", R"({"name": "x", "symmetry": "yes", "runs": [)" + run + "]}",
           "p.json: symmetry: must be true or false");
  pipeline("pipeline_export_unknown_key", head + run + R"(], "export": [{"run": "w", "tset": "wolf2"}]})",
           "p.json: export[0]: unknown key 'tset'");
  pipeline("pipeline_correspondence_unknown_key", head + run + R"(], "correspondence": {"kind": "pairs", "pair": "x"}})",
           "p.json: correspondence: unknown key 'pair'");
  pipeline("pipeline_name_number", R"({"name": 5, "runs": []})", "p.json: name: must be a string, got 5");
  pipeline("pipeline_deep_run_config",
           head + R"({"id": "w", "train": ["wolf0"], "tests": ["wolf2"], "config": {"wks": {"k_values": )" + nested(100000) +
               "}}}]}",
           "nested deeper than");
  pipeline("pipeline_number_overflow", R"({"name": "x", "seed": 1e400, "runs": []})", "1e400");
  pipeline("pipeline_unknown_class", R"({"name": "x", "protocol": "per_class", "classes": ["zebra"], "train_count": 1})",
           "classes[0]: no meshes of class 'zebra' here (the classes found: centaur, wolf)", "", 2);
  const std::string good = R"({"name": "x", "runs": [{"id": "w", "train": ["wolf0", "wolf1"], "tests": ["wolf2"]}]})";
  pipeline("plan_makefile_is_the_pipeline", good, "an output cannot also be an input", " --makefile @D/./p.json");
  c.push_back({"plan_makefile_is_the_defaults",
               [good](const fs::path& d) {
                 write_text(d / "p.json", good);
                 fs::copy_file(test::source_file("configs/default.json"), d / "d.json");
               },
               bin("plan") + " --data " + q(test::source_file("data/demo")) + " --out @D/plan --bin " +
                   q(fs::path(RFCORR_BIN_DIR)) + " --pipeline @D/p.json --defaults @D/d.json --makefile @D/./d.json",
               1, "an output cannot also be an input"});
  const std::string plan_without = bin("plan") + " --data " + q(test::source_file("data/demo")) + " --defaults " +
                                   q(test::source_file("configs/default.json")) + " --pipeline @D/p.json";
  c.push_back({"plan_bin_missing", [good](const fs::path& d) { write_text(d / "p.json", good); },
               plan_without + " --out @D/plan --bin @D/no-bin", 1, "--bin @D/no-bin: no such folder"});
  c.push_back({"plan_out_is_a_file", [good](const fs::path& d) { write_text(d / "p.json", good); },
               plan_without + " --bin " + q(fs::path(RFCORR_BIN_DIR)) + " --out @OUT", 1,
               "is a file; --out is the experiment's results folder"});
  c.push_back({"plan_pipeline_is_folder", [](const fs::path& d) { fs::create_directories(d / "p.json"); },
               plan + " --pipeline @D/p.json", 1, "p.json: is a folder, not the pipeline"});
  c.push_back({"plan_summary_pipeline_not_object",
               [](const fs::path& d) {
                 write_text(d / "p.json", "[]");
                 write_text(d / "curves.csv", "curve,errors,evaluations,vertices,mean,within_0.05,within_0.10,auc\n");
               },
               bin("plan") + " summary --pipeline @D/p.json --curves @D/curves.csv --out @OUT", 1,
               "a pipeline must be a JSON object"});
  // ---- outputs whose names the call derives, and the other writers' outputs -----------------------------
  c.push_back({"eval_csv_errors_is_the_map",
               [](const fs::path& d) { fs::copy_file(fixtures().dir / "map.txt", d / "m.errors.csv"); },
               bin("eval") + " --map @D/m.errors.csv --target @F/s.h5 --out @OUT --csv @D/m --set eval.method=heat", 1,
               "m.errors.csv, the same file as --map"});
  c.push_back({"eval_csv_summary_is_the_truth",
               [](const fs::path& d) { fs::copy_file(fixtures().dir / "map.txt", d / "m.summary.csv"); },
               bin("eval") + " --map @F/map.txt --truth @D/m.summary.csv --target @F/s.h5 --out @OUT --csv @D/m "
                             "--set eval.method=heat",
               1, "the same file as --truth"});
  c.push_back({"eval_csv_curve_is_a_folder", [](const fs::path& d) { fs::create_directories(d / "m.curve.csv"); },
               bin("eval") + " --map @F/map.txt --target @F/s.h5 --out @OUT --csv @D/m --set eval.method=heat", 1,
               "is a folder"});
  usage("combine_plot_is_an_input", bin("eval") + " combine @D/e.h5 --out @OUT --plot @D/e.h5",
        "an output cannot also be an input", [](const fs::path& d) { fs::copy_file(fixtures().dir / "e.h5", d / "e.h5"); });
  usage("combine_table_is_a_folder", bin("eval") + " combine @F/e.h5 --out @OUT --table @D/t", "is a folder",
        [](const fs::path& d) { fs::create_directories(d / "t"); });
  usage("colorize_html_is_the_map",
        bin("colorize") + " --test @F/s.h5 --reference @F/s.h5 --map @D/map.txt --html @D/map.txt",
        "an output cannot also be an input", [](const fs::path& d) { fs::copy_file(fixtures().dir / "map.txt", d / "map.txt"); });
  usage("labels_out_is_the_pairs",
        bin("labels") + " --mesh @F/mesh.off --reference @F/mesh.off --pairs @D/pairs.txt --out @D/pairs.txt --set labels.base=0",
        "an output cannot also be an input", [](const fs::path& d) { write_text(d / "pairs.txt", "0 0\n1 1\n"); });
  // ---- truncated .mat files: said so, not blamed on a field ---------------------------------------------
  const std::string spectrum = bin("spectrum") + " --out @OUT --set spectrum.num_eigenpairs=5 --mesh ";
  bad_input("mat_truncated_8_bytes", spectrum + "@F/short8.mat", "short8.mat: truncated", false);
  bad_input("mat_truncated_2000_bytes", spectrum + "@F/short2000.mat", "short2000.mat: truncated", false);
  bad_input("mat_compressed_truncated", spectrum + "@F/short_z.mat", "short_z.mat: truncated", false);
  bad_input("mat_truncated_in_a_tag", spectrum + "@F/short_tag.mat", "short_tag.mat: truncated", false);
  // ---- values that used to pass unseen ------------------------------------------------------------------
  const std::string gtmatch = bin("gtmatch") + " --test @F/s.h5 --reference @F/s.h5 --prediction @F/p.h5 --out @OUT --samples ";
  bad_input("fps_no_samples", gtmatch + "@F/bad_fps_empty.h5", "bad_fps_empty.h5: holds no samples");
  bad_input("fps_of_another_shape", gtmatch + "@F/small.fps.h5", "the samples were taken on a mesh of 42 vertices, but", false);
  bad_input("fps_of_another_connectivity", gtmatch + "@F/bad_fps_connectivity.h5",
            "the samples were taken on another mesh (320 faces, connectivity 0123456789abcdef)");
  bad_input("fps_of_another_face_count", gtmatch + "@F/bad_fps_faces.h5", "samples of another shape");
  bad_input("geodesics_sources_of_another_shape", bin("geodesics") + " --mesh @F/s.h5 --out @OUT --sources @F/small.fps.h5",
            "samples of another shape", false);
  c.push_back({"fps_empty_text", [](const fs::path& d) { write_text(d / "none.txt", "# no samples\n"); },
               gtmatch + "@D/none.txt", 2, "none.txt: holds no samples"});
  bad_input("spectrum_eigenvalues_int32", bin("wks") + " --spectrum @F/bad_eigenvalues_int.h5 --out @OUT",
            "dataset '/eigenvalues' is stored as 32-bit integers, but holds real numbers");
  bad_input("spectrum_mass_int32", bin("wks") + " --spectrum @F/bad_mass_int.h5 --out @OUT", "'/mass' is stored as 32-bit integers");
  bad_input("spectrum_vertices_int64", bin("fps") + " --mesh @F/bad_vertices_int.h5 --out @OUT",
            "'/mesh/vertices' is stored as 64-bit integers");
  bad_input("combine_nan_error", bin("eval") + " combine @F/e.h5 @F/bad_eval_nan.h5 --out @OUT",
            "bad_eval_nan.h5: /error[0]: error nan: an error is a distance");
  bad_input("combine_negative_error", bin("eval") + " combine @F/bad_eval_negative.h5 --out @OUT",
            "bad_eval_negative.h5: /error[3]: error -0.5");
  const std::string fmap = bin("fmap") + " --test @F/s.h5 --reference @F/s.h5 --prediction @F/p.h5 --out @OUT --matches ";
  bad_input("matches_nan_weight", fmap + "@F/bad_matches_nan.h5", "bad_matches_nan.h5: /weight[0]: weight nan");
  bad_input("matches_negative_weight", fmap + "@F/bad_matches_negative.h5", "bad_matches_negative.h5: /weight[0]");
  bad_input("matches_infinite_weight", fmap + "@F/bad_matches_inf.h5", "bad_matches_inf.h5: /weight[0]");
  bad_input("forest_options_deep", bin("predict") + " --forest @F/bad_forest_options_deep.h5 --wks @F/w.h5 --out @OUT",
            "attribute options: its JSON: JSON nested deeper than");
  // Sliver faces just above the zero-area threshold: the solve is refused naming the mesh (it passed with
  // eigenvalues of -849 and -729).
  c.push_back({"mesh_sliver_faces", [](const fs::path& d) { mesh::write_off((d / "slivers.off").string(), sliver_wolf()); },
               bin("spectrum") + " --mesh @D/slivers.off --out @OUT", 3, "slivers.off: eigen"});
  // An unreadable artifact says so (root reads every file: the stage runs as nobody then).
  const std::string as_user = ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  c.push_back({"h5_permission_denied",
               [](const fs::path& d) {
                 fs::copy_file(fixtures().dir / "s.h5", d / "locked.h5");
                 fs::permissions(d / "locked.h5", fs::perms::none);
               },
               as_user + bin("wks") + " --spectrum @D/locked.h5 --out @OUT", 4,
               "locked.h5: cannot open for reading: Permission denied"});
}

std::string expand(std::string s, const fs::path& d, const fs::path& f, const fs::path& out) {
  auto sub = [&](const std::string& key, const std::string& value) {
    for (size_t p; (p = s.find(key)) != std::string::npos;) s.replace(p, key.size(), value);
  };
  sub("@OUT", q(out));
  sub("@D", d.string());
  sub("@F", f.string());
  return s;
}

/// Every entry under `dir` (but the call's stderr), with the content of each regular file: what a refused call
/// must leave as it found it (its inputs, the pipeline, the defaults, nothing new).
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(e.path(), dir).string();
    if (name == "stderr.txt") continue;
    out[name] = e.is_regular_file() && !e.is_symlink() ? test::slurp(e.path()) : std::string("(not a regular file)");
  }
  return out;
}

}  // namespace

TEST_CASE("malformed inputs: exit code, message, the previous artifact unchanged, no temporary left",
          "[reliability]") {
  const Fixtures& fx = fixtures();
  INFO(fx.log);
  REQUIRE(fx.ok);
  const auto all = cases();
  std::cout << "reliability: " << all.size() << " cases of malformed input" << std::endl;
  CHECK(all.size() >= 200);
  int run = 0;
  for (const Case& k : all) {
    if (k.needs_h5py && !fx.h5py) continue;
    const fs::path d = fx.dir / "cases" / k.name, out = d / "out.h5", err = d / "stderr.txt";
    fs::remove_all(d);
    fs::create_directories(d);
    if (k.make) k.make(d);
    write_text(out, kPrevious);
    const auto before = snapshot(d);
    const std::string command = expand(k.command, d, fx.dir, out) + " --quiet";
    const int code = test::run(command, err);
    const std::string message = test::slurp(err);
    INFO(k.name << ": " << (command.size() > 600 ? command.substr(0, 600) + "..." : command) << "\n" << message);
    CHECK(code == k.code);
    CHECK_THAT(message, Catch::Contains(expand(k.fragment, d, fx.dir, out)));
    CHECK(message.find(".tmp.") == std::string::npos);  // messages name the outputs, never their temporaries
    CHECK(test::slurp(out) == kPrevious);
    CHECK(snapshot(d) == before);
    CHECK(temporaries(d).empty());
    CHECK(temporaries(fx.dir).empty());
    CHECK(!fs::exists(d / "plan"));  // rfcorr-plan's results folder: nothing written for a refused pipeline
    ++run;
  }
  CHECK(run >= (fx.h5py ? 200 : 150));
}

TEST_CASE("a symlinked output is written through to its target and the link stays", "[reliability]") {
  const Fixtures& fx = fixtures();
  REQUIRE(fx.ok);
  const fs::path d = test::scratch_dir("reliability_symlink"), err = d / "err.txt";
  write_text(d / "target.h5", kPrevious);
  fs::create_symlink("target.h5", d / "link.h5");  // relative, as users make them
  REQUIRE(test::run(bin("wks") + " --spectrum " + q(fx.dir / "s.h5") + " --out " + q(d / "link.h5") +
                        " --set 'wks.k_values=[4,9]' --set wks.num_energies=10 --quiet",
                    err) == 0);
  CHECK(fs::is_symlink(d / "link.h5"));
  CHECK(test::slurp(d / "target.h5") != kPrevious);
  CHECK(test::slurp(d / "target.h5").rfind("\x89HDF", 0) == 0);
  // A dangling link: its target is created.
  fs::create_symlink("new.h5", d / "dangling.h5");
  REQUIRE(test::run(bin("fps") + " --mesh " + q(fx.dir / "s.h5") + " --out " + q(d / "dangling.h5") +
                        " --set fps.num_samples=5 --quiet",
                    err) == 0);
  CHECK(fs::is_symlink(d / "dangling.h5"));
  CHECK(fs::is_regular_file(d / "new.h5"));
  CHECK(temporaries(d).empty());
}

TEST_CASE("rfcorr-eval: a failing --csv leaves the previous artifact and CSVs, all outputs appear together",
          "[reliability]") {
  const Fixtures& fx = fixtures();
  REQUIRE(fx.ok);
  const fs::path d = test::scratch_dir("reliability_eval"), err = d / "err.txt";
  const std::string eval = bin("eval") + " --map " + q(fx.dir / "map.txt") + " --target " + q(fx.dir / "s.h5") +
                           " --set eval.method=heat --quiet --out " + q(d / "e.h5");
  REQUIRE(test::run(eval + " --csv " + q(d / "pfx"), err) == 0);
  const std::string artifact = test::slurp(d / "e.h5"), errors = test::slurp(d / "pfx.errors.csv");
  CHECK(errors.rfind("vertex,mapped", 0) == 0);
  // The CSV cannot be written (its name is taken by a folder): exit 4, nothing replaced, nothing left.
  fs::create_directories(d / "bad.errors.csv");
  write_text(d / "bad.curve.csv", "previous curve\n");
  CHECK(test::run(eval + " --csv " + q(d / "bad"), err) == 1);
  CHECK_THAT(test::slurp(err), Catch::Contains("is a folder"));
  CHECK(test::slurp(d / "e.h5") == artifact);
  CHECK(test::slurp(d / "bad.curve.csv") == "previous curve\n");
  CHECK(temporaries(d).empty());
}

namespace {

/// Starts a command without a shell; returns its pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& err) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::signal(sig, SIG_DFL);  // as from an interactive shell
    std::FILE* e = std::freopen(err.c_str(), "w", stderr);
    (void)e;
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Waits until a temporary appears in `dir` (true) or the process ended (false).
bool wait_for_temporary(pid_t pid, const fs::path& dir, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (!temporaries(dir).empty()) return true;
    int status;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

}  // namespace

TEST_CASE("SIGINT and SIGTERM in the middle of a run remove its temporaries, SIGKILL's are removed next time",
          "[reliability]") {
  const fs::path d = test::scratch_dir("reliability_signals");
  // rfcorr-spectrum writes --operators first and then solves for the eigenpairs: the finished operators file
  // waits under its temporary name for the end of the call, which is when the signal arrives.
  const std::vector<std::string> base = {test::stage("spectrum").string(), "--mesh",
                                         test::source_file("data/demo/wolf0.off").string(), "--quiet",
                                         "--set", "spectrum.num_eigenpairs=300", "--threads", "1"};
  for (int sig : {SIGINT, SIGTERM, SIGKILL}) {
    INFO("signal " << sig);
    const fs::path out = d / ("s" + std::to_string(sig) + ".h5"), ops = d / ("ops" + std::to_string(sig) + ".h5");
    write_text(out, kPrevious);
    write_text(ops, kPrevious);
    auto args = base;
    args.insert(args.end(), {"--out", out.string(), "--operators", ops.string()});
    const pid_t pid = spawn(args, d / "err.txt");
    const bool caught = wait_for_temporary(pid, d, 30);
    REQUIRE(caught);
    ::kill(pid, sig);
    int status = 0;
    ::waitpid(pid, &status, 0);
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == sig);
    CHECK(test::slurp(out) == kPrevious);
    CHECK(test::slurp(ops) == kPrevious);
    if (sig == SIGKILL) {
      // Nothing can run on SIGKILL: the temporary stays until a later run writing the same output removes it.
      CHECK(temporaries(d).size() == 1);
      const fs::path err = d / "err2.txt";
      CHECK(test::run(q(test::stage("spectrum")) + " --mesh " + q(test::source_file("data/demo/wolf0.off")) +
                          " --out " + q(out) + " --operators " + q(ops) + " --quiet --set spectrum.num_eigenpairs=5",
                      err) == 0);
      CHECK(test::slurp(out) != kPrevious);
    }
    CHECK(temporaries(d).empty());
  }
}

TEST_CASE("a full disk: exit 4 with the message, no crash, the previous artifact intact, no temporary left",
          "[reliability]") {
  const fs::path d = test::scratch_dir("reliability_disk_full");
  const fs::path mnt = d / "small";
  fs::create_directories(mnt);
  if (::geteuid() != 0 || ::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=1m") != 0) {
    std::cout << "RFCORR-SKIP: cannot mount a 1 MB tmpfs here (needs root); the disk-full case is not tested"
              << std::endl;
    return;
  }
  struct Unmount {
    fs::path p;
    ~Unmount() { ::umount2(p.c_str(), MNT_DETACH); }
  } unmount{mnt};
  const fs::path out = mnt / "s.h5", err = d / "err.txt";
  write_text(out, kPrevious);
  // The spectrum of the wolf (4,344 vertices x 100 eigenpairs, 1.7 MB of float32) does not fit in 1 MB.
  const int code = test::run(q(test::stage("spectrum")) + " --mesh " + q(test::source_file("data/demo/wolf0.off")) +
                                 " --out " + q(out) + " --quiet",
                             err);
  const std::string message = test::slurp(err);
  INFO(message);
  CHECK(code == 4);
  CHECK_THAT(message, Catch::Contains("disk full") && Catch::Contains("s.h5"));
  CHECK(test::slurp(out) == kPrevious);
  CHECK(temporaries(mnt).empty());
  // A call with several outputs (rfcorr-eval's artifact and CSVs) on a disk with no space left at all.
  {
    std::ofstream filler(mnt / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    for (int i = 0; i < 1024 && filler; ++i) filler << block << std::flush;
  }
  const Fixtures& fx = fixtures();
  REQUIRE(fx.ok);
  fs::rename(out, mnt / "e.h5");  // the previous artifact (its bytes already on the full disk)
  const int code2 = test::run(bin("eval") + " --map " + q(fx.dir / "map.txt") + " --target " + q(fx.dir / "s.h5") +
                                  " --set eval.method=heat --quiet --out " + q(mnt / "e.h5") + " --csv " + q(mnt / "pfx"),
                              err);
  INFO(test::slurp(err));
  CHECK(code2 == 4);
  CHECK(test::slurp(mnt / "e.h5") == kPrevious);
  CHECK(!fs::exists(mnt / "pfx.errors.csv"));
  CHECK(!fs::exists(mnt / "pfx.curve.csv"));
  CHECK(temporaries(mnt).empty());
}

TEST_CASE("an estimate above the output size limit is refused, and the same call with --force runs", "[reliability]") {
  const Fixtures& fx = fixtures();
  REQUIRE(fx.ok);
  const fs::path d = test::scratch_dir("reliability_force"), err = d / "err.txt", out = d / "p.h5";
  const std::string predict = "RFCORR_MAX_OUTPUT_GB=0.000005 " + bin("predict") + " --forest " + q(fx.dir / "f.h5") +
                              " --wks " + q(fx.dir / "w.h5") + " --out " + q(out) + " --quiet";
  CHECK(test::run(predict, err) == 1);
  CHECK_THAT(test::slurp(err), Catch::Contains("the prediction (at most ") && Catch::Contains(" entries for 162 vertices") &&
                                   Catch::Contains("above the limit of 5e-06 GB") && Catch::Contains("--force"));
  CHECK(!fs::exists(out));
  CHECK(test::run(predict + " --force", err) == 0);
  CHECK(test::slurp(out).rfind("\x89HDF", 0) == 0);
  CHECK(temporaries(d).empty());
}

namespace {

/// Pairs `i perm(i)` for every vertex of the 162-vertex sphere: rfcorr-labels turns them into a labelling.
void write_pairs(const fs::path& p, int shift) {
  std::ofstream out(p);
  for (int i = 0; i < 162; ++i) out << i << " " << (i + shift) % 162 << "\n";
}

/// rfcorr-labels of the fixture sphere with `pairs` into `out`.
std::string labels_command(const fs::path& pairs, const fs::path& out) {
  const fs::path mesh = fixtures().dir / "mesh.off";
  return bin("labels") + " --mesh " + q(mesh) + " --reference " + q(mesh) + " --pairs " + q(pairs) + " --out " + q(out) +
         " --set labels.base=0 --quiet";
}

/// Every file under `dir` with its content.
std::map<std::string, std::string> files_under(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = test::slurp(e.path());
  return out;
}

bool any_temporary(const std::map<std::string, std::string>& files) {
  for (const auto& [name, content] : files)
    if (name.find(".tmp") != std::string::npos) return true;
  return false;
}

/// rfcorr-plan of a two-run pipeline on the demo data into `out` (`trees` makes the config files differ).
std::string plan_command(const fs::path& dir, const fs::path& out, int trees) {
  write_text(dir / "p.json", R"({"name": "x", "config": {"train": {"num_trees": )" + std::to_string(trees) +
                                 R"(}}, "runs": [{"id": "w", "train": ["wolf0", "wolf1"], "tests": ["wolf2"]}]})");
  return bin("plan") + " --pipeline " + q(dir / "p.json") + " --data " + q(test::source_file("data/demo")) + " --out " +
         q(out) + " --defaults " + q(test::source_file("configs/default.json")) + " --bin " + q(fs::path(RFCORR_BIN_DIR)) +
         " --quiet";
}

/// Fills the file system of `dir` to the last block.
void fill_disk(const fs::path& dir) {
  std::ofstream filler(dir / "filler", std::ios::binary | std::ios::app);
  const std::string block(4096, 'x');
  for (int i = 0; i < 100000 && filler; ++i) filler << block << std::flush;
  std::ofstream small(dir / "filler2", std::ios::binary);  // the last partial block
  for (int i = 0; i < 4096 && small; ++i) small << 'x' << std::flush;
}

}  // namespace

TEST_CASE("a full disk: rfcorr-labels, rfcorr-plan and rfcorr-eval combine --plot fail with exit 4, every previous "
          "file intact, no temporary left",
          "[reliability]") {
  const Fixtures& fx = fixtures();
  REQUIRE(fx.ok);
  const fs::path d = test::scratch_dir("reliability_disk_full_writers"), mnt = d / "small", err = d / "err.txt";
  fs::create_directories(mnt);
  if (::geteuid() != 0 || ::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=2m") != 0) {
    std::cout << "RFCORR-SKIP: cannot mount a 2 MB tmpfs here (needs root); the disk-full writers are not tested" << std::endl;
    return;
  }
  struct Unmount {
    fs::path p;
    ~Unmount() { ::umount2(p.c_str(), MNT_DETACH); }
  } unmount{mnt};
  // The previous results, written while there is room.
  write_pairs(d / "a.txt", 0);
  write_pairs(d / "b.txt", 5);
  REQUIRE(test::run(labels_command(d / "a.txt", mnt / "labels.txt"), err) == 0);
  REQUIRE(test::run(plan_command(d, mnt / "plan", 3), err) == 0);
  // The plot's artifact on the roomy disk, so that the plot is what fails.
  const std::string combine = bin("eval") + " combine " + q(fx.dir / "e.h5") + " --out " + q(d / "c.h5") + " --plot " +
                              q(mnt / "c.png") + " --quiet --title ";
  const bool gnuplot = test::run(combine + "first", err) == 0;
  INFO(test::slurp(err));
  const std::string previous_artifact = gnuplot ? test::slurp(d / "c.h5") : "";
  const auto previous = files_under(mnt);
  REQUIRE(previous.count("labels.txt") == 1);
  REQUIRE(previous.count("plan/plan.mk") == 1);
  REQUIRE(previous.count("plan/work/config/train.json") == 1);
  fill_disk(mnt);
  auto check_failed = [&](const std::string& what, int code, const std::string& output) {
    const std::string message = test::slurp(err);
    INFO(what << ": " << message);
    CHECK(code == 4);
    CHECK_THAT(message, Catch::Contains(output) && Catch::Contains("disk full"));
    CHECK(message.find(".tmp") == std::string::npos);
    CHECK(message.find("does the folder exist") == std::string::npos);
    auto now = files_under(mnt);
    now.erase("filler");
    now.erase("filler2");
    CHECK(now == previous);
    CHECK_FALSE(any_temporary(now));
  };
  check_failed("labels", test::run(labels_command(d / "b.txt", mnt / "labels.txt"), err), "labels.txt: cannot write");
  check_failed("plan", test::run(plan_command(d, mnt / "plan", 4), err), "cannot write");
  if (gnuplot) {
    check_failed("combine --plot", test::run(combine + "second", err), "c.png: cannot write");
    CHECK(test::slurp(d / "c.h5") == previous_artifact);  // all outputs of the call, or none
  } else std::cout << "RFCORR-SKIP: gnuplot is not installed; combine --plot on a full disk is not tested" << std::endl;
}

TEST_CASE("a file-size limit (SIGXFSZ) is a full disk: exit 4 naming the output, the previous file intact, no "
          "temporary left",
          "[reliability]") {
  const Fixtures& fx = fixtures();
  REQUIRE(fx.ok);
  const fs::path d = test::scratch_dir("reliability_file_size_limit"), err = d / "err.txt";
  // ulimit -f counts 512-byte blocks in dash (/bin/sh).
  struct Writer {
    std::string name, command, output;
  };
  write_pairs(d / "a.txt", 0);
  const std::vector<Writer> writers = {
      {"spectrum (HDF5)", "ulimit -f 100; " + bin("spectrum") + " --mesh " + q(test::source_file("data/demo/wolf0.off")) +
                              " --out " + q(d / "s.h5") + " --quiet",
       "s.h5"},
      {"labels (text)", "ulimit -f 1; " + labels_command(d / "a.txt", d / "labels.txt"), "labels.txt"},
      {"plan (many files)", "ulimit -f 1; " + plan_command(d, d / "plan", 3), "plan"},
  };
  for (const auto& w : writers) {
    INFO(w.name);
    const bool folder = w.output == "plan";  // rfcorr-plan's results folder: no file of it may appear
    if (!folder) write_text(d / w.output, kPrevious);
    const int code = test::run("(" + w.command + ")", err);
    const std::string message = test::slurp(err);
    INFO(message);
    CHECK(code == 4);  // not killed by SIGXFSZ (the shell's 153)
    CHECK_THAT(message, Catch::Contains(w.output) && Catch::Contains("file-size limit"));
    CHECK(message.find(".tmp") == std::string::npos);
    if (!folder) CHECK(test::slurp(d / w.output) == kPrevious);
    if (folder && fs::exists(d / "plan")) CHECK(files_under(d / "plan").empty());
    CHECK(temporaries(d).empty());
  }
}

TEST_CASE("two concurrent writers of one output: each reports success and the file is one of theirs, whole",
          "[reliability]") {
  const Fixtures& fx = fixtures();
  REQUIRE(fx.ok);
  const fs::path d = test::scratch_dir("reliability_concurrent"), out = d / "labels.txt";
  write_pairs(d / "a.txt", 0);
  write_pairs(d / "b.txt", 7);
  REQUIRE(test::run(labels_command(d / "a.txt", d / "expected_a.txt"), d / "err.txt") == 0);
  REQUIRE(test::run(labels_command(d / "b.txt", d / "expected_b.txt"), d / "err.txt") == 0);
  const std::string a = test::slurp(d / "expected_a.txt"), b = test::slurp(d / "expected_b.txt");
  REQUIRE(a != b);
  for (int round = 0; round < 10; ++round) {
    INFO("round " << round);
    const int code = test::run("(" + labels_command(d / "a.txt", out) + " & a=$!; " + labels_command(d / "b.txt", out) +
                                   " & b=$!; wait $a; x=$?; wait $b; y=$?; exit $((x + y)))",
                               d / "err.txt");
    CHECK(code == 0);
    const std::string now = test::slurp(out);
    CHECK((now == a || now == b));
  }
  CHECK(temporaries(d).empty());
}

/// The address space of the memory-limit case, in KB: above what the stage needs to start (its libraries and
/// thread stacks), below the prediction's blocks.
constexpr long kPredictAddressSpaceKb = 300000;

TEST_CASE("std::bad_alloc inside forest::predict's parallel region under a memory limit is exit 3 'out of memory', "
          "not an abort",
          "[reliability]") {
  const fs::path d = test::scratch_dir("reliability_memory_limit"), err = d / "err.txt";
  // A forest of max_depth 0 predicts every label at every vertex: 4 trees of one leaf on the wolf reach nearly
  // all 4,344 labels, about 1.9 x 10^7 entries built in the region's blocks, which the size estimate allows
  // (0.45 GB, below 8 GB) and the address space set here does not (the build of main aborted: exit 134).
  const std::string setup[] = {
      bin("spectrum") + " --mesh " + q(test::source_file("data/demo/wolf0.off")) + " --out " + q(d / "s.h5") +
          " --set spectrum.num_eigenpairs=20",
      bin("wks") + " --spectrum " + q(d / "s.h5") + " --out " + q(d / "w.h5") +
          " --set 'wks.k_values=[4,9]' --set wks.num_energies=5",
      bin("train") + " --wks " + q(d / "w.h5") + " --out " + q(d / "f.h5") +
          " --set train.num_trees=4 --set train.max_depth=0",
  };
  for (const auto& s : setup) REQUIRE(test::run("RFCORR_NO_TUNING=1 " + s + " --quiet", err) == 0);
  write_text(d / "p.h5", kPrevious);
  const int code = test::run("(ulimit -v " + std::to_string(kPredictAddressSpaceKb) + "; RFCORR_NO_TUNING=1 " +
                                 bin("predict") + " --forest " + q(d / "f.h5") + " --wks " + q(d / "w.h5") + " --out " +
                                 q(d / "p.h5") + " --threads 2 --quiet)",
                             err);
  const std::string message = test::slurp(err);
  INFO(message);
  CHECK(code == 3);  // an abort would be -1 here (the shell's 134)
  CHECK_THAT(message, Catch::Contains("out of memory") && Catch::Contains("ulimit -v"));
  CHECK(test::slurp(d / "p.h5") == kPrevious);
  CHECK(temporaries(d).empty());
}

TEST_CASE("a valid 255-character output name is written (its temporary within NAME_MAX)", "[reliability]") {
  const Fixtures& fx = fixtures();
  REQUIRE(fx.ok);
  const fs::path d = test::scratch_dir("reliability_long_name"), err = d / "err.txt";
  const std::string name = std::string(252, 'w') + ".h5";
  REQUIRE(name.size() == 255);
  CHECK(test::run(bin("fps") + " --mesh " + q(fx.dir / "s.h5") + " --out " + q(d / name) + " --set fps.num_samples=5 --quiet",
                  err) == 0);
  INFO(test::slurp(err));
  CHECK(test::slurp(d / name).rfind("\x89HDF", 0) == 0);
  write_pairs(d / "a.txt", 0);
  const std::string text = std::string(251, 'l') + ".txt";
  CHECK(test::run(labels_command(d / "a.txt", d / text), err) == 0);
  CHECK(fs::is_regular_file(d / text));
  CHECK(temporaries(d).empty());
}

TEST_CASE("rfcorr-plan --makefile with a bare file name writes it in the current folder", "[reliability]") {
  const fs::path d = test::scratch_dir("reliability_plan_makefile"), err = d / "err.txt";
  const std::string command = "cd " + q(d) + " && " + plan_command(d, d / "plan", 3) + " --makefile other.mk";
  CHECK(test::run(command, err) == 0);
  INFO(test::slurp(err));
  CHECK(test::slurp(d / "other.mk").find("rfcorr-") != std::string::npos);
  CHECK(!fs::exists(d / "plan" / "plan.mk"));
  CHECK(temporaries(d).empty());
}

TEST_CASE("rfcorr-plan outside the checkout takes the defaults compiled in, which are configs/default.json's",
          "[reliability]") {
  const fs::path d = test::scratch_dir("reliability_plan_elsewhere"), err = d / "err.txt";
  const std::string with_file = plan_command(d, d / "with", 3);
  const std::string defaults = " --defaults " + q(test::source_file("configs/default.json"));
  std::string without = plan_command(d, d / "without", 3);
  REQUIRE(without.find(defaults) != std::string::npos);
  without.replace(without.find(defaults), defaults.size(), "");
  REQUIRE(test::run("cd " + q(d) + " && " + with_file, err) == 0);
  REQUIRE(test::run("cd " + q(d) + " && " + without, err) == 0);
  INFO(test::slurp(err));
  // The same config files.
  for (const auto& section : {"train", "spectrum", "fmap", "refine", "eval"})
    CHECK(test::slurp(d / "with" / "work" / "config" / (std::string(section) + ".json")) ==
          test::slurp(d / "without" / "work" / "config" / (std::string(section) + ".json")));
}

TEST_CASE("fps artifacts written before they recorded their mesh are still read, whole .mat fixtures read back",
          "[reliability]") {
  const Fixtures& fx = fixtures();
  REQUIRE(fx.ok);
  const fs::path d = test::scratch_dir("reliability_old_fps"), err = d / "err.txt";
  if (fx.h5py) {
    CHECK(test::run(bin("gtmatch") + " --test " + q(fx.dir / "s.h5") + " --reference " + q(fx.dir / "s.h5") +
                        " --prediction " + q(fx.dir / "p.h5") + " --samples " + q(fx.dir / "old_fps.h5") + " --out " +
                        q(d / "m.h5") + " --quiet",
                    err) == 0);
    INFO(test::slurp(err));
    CHECK(fs::is_regular_file(d / "m.h5"));
  }
  // The samples of the fixture record the sphere they sampled, and gtmatch accepted them above (fixtures).
  for (const char* mat : {"mesh.mat", "mesh_z.mat"}) {
    INFO(mat);
    CHECK(test::run(bin("spectrum") + " --mesh " + q(fx.dir / mat) + " --out " + q(d / "s.h5") +
                        " --set spectrum.num_eigenpairs=5 --quiet",
                    err) == 0);
  }
}

TEST_CASE("an eigenpair residual far above the tolerance is refused naming the mesh", "[reliability]") {
  CHECK_NOTHROW(spectral::check_residual(3e-8, "m.off"));  // converged pairs: 1e-12 to 3e-8
  CHECK_NOTHROW(spectral::check_residual(1e-5, "m.off"));  // a warning only
  CHECK_THROWS_AS(spectral::check_residual(1104, "m.off"), NumericalError);
  CHECK_THROWS_WITH(spectral::check_residual(1104, "m.off"), Catch::StartsWith("m.off: eigenpair residual 1104"));
  CHECK_THROWS_AS(spectral::check_residual(std::nan(""), "m.off"), NumericalError);
}
