// The reliability suite (docs/reliability.md): malformed inputs across the stages, each with its exit code and
// a fragment of its message, and for each that the previous file at the output path is unchanged and that no
// temporary is left; outputs that alias inputs, symlinks, devices and folders as outputs; SIGINT/SIGTERM in the
// middle of a run; SIGKILL's leftovers removed by the next run; a full disk on a small tmpfs.
#include <catch2/catch.hpp>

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
#include <thread>

#include "mesh/write.hpp"
#include "spectral/spectral_test_util.hpp"
#include "test_support.hpp"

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
)PY");
    x.h5py = sh("/usr/bin/python3 " + q(py) + " " + q(d), err) == 0;
    if (!x.h5py) x.log += "h5py corruption script: " + test::slurp(err);
    // Files that need no tool.
    write_text(d / "text.h5", "not hdf5 at all\n");
    write_text(d / "empty.h5", "");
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
  return c;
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

}  // namespace

TEST_CASE("malformed inputs: exit code, message, the previous artifact unchanged, no temporary left",
          "[reliability]") {
  const Fixtures& fx = fixtures();
  INFO(fx.log);
  REQUIRE(fx.ok);
  const auto all = cases();
  CHECK(all.size() >= 60);
  int run = 0;
  for (const Case& k : all) {
    if (k.needs_h5py && !fx.h5py) continue;
    const fs::path d = fx.dir / "cases" / k.name, out = d / "out.h5", err = d / "stderr.txt";
    fs::remove_all(d);
    fs::create_directories(d);
    if (k.make) k.make(d);
    write_text(out, kPrevious);
    const std::string command = expand(k.command, d, fx.dir, out) + " --quiet";
    const int code = test::run(command, err);
    const std::string message = test::slurp(err);
    INFO(k.name << ": " << command << "\n" << message);
    CHECK(code == k.code);
    CHECK_THAT(message, Catch::Contains(k.fragment));
    CHECK(test::slurp(out) == kPrevious);
    CHECK(temporaries(d).empty());
    CHECK(temporaries(fx.dir).empty());
    CHECK(!fs::exists(d / "plan"));  // rfcorr-plan's results folder: nothing written for a refused pipeline
    ++run;
  }
  CHECK(run >= (fx.h5py ? 60 : 45));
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
