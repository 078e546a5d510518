// rfcorr-remesh-dataset: a FAUST_r-like dataset made from shapes that share vertex order within a class
// (TOSCA): every shape is remeshed on its own by CGAL's isotropic remeshing, and the correspondence is carried
// to the new meshes by closest point, as common-point files (docs/correspondence.md). README.md beside this
// file says what it does, why, and how the figures of issue 13 were made with it.
#include <CGAL/Polygon_mesh_processing/remesh.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "eval/inputs.hpp"
#include "geodesic/point_index.hpp"
#include "mesh/geometry.hpp"
#include "mesh/mesh.hpp"
#include "mesh/orient.hpp"
#include "mesh/read.hpp"
#include "mesh/write.hpp"
#include "pipeline/plan.hpp"
#include "tools/dataset_tools.hpp"
#include "util/error.hpp"

namespace fs = std::filesystem;
namespace PMP = CGAL::Polygon_mesh_processing;

namespace rfcorr {
namespace {

const char* kUsage = R"(usage: rfcorr-remesh-dataset --input DIR --out DIR --symmetry PATTERN [options]

Makes a FAUST_r-like dataset from meshes that share vertex order within a class (TOSCA: catN.off, class =
the name without its trailing digits): each shape is remeshed on its own (CGAL isotropic remeshing, a
target edge length jittered per shape from the seed, so no two shapes share connectivity) into OUT/NAME.off,
and the correspondence is carried by closest point into common-point files:
  OUT/corres/NAME.vts      K lines; line k = the 1-based remeshed vertex closest to original vertex idx[k]
  OUT/corres/NAME.sym.vts  line k = the remeshed vertex closest to original vertex sym(idx[k])
idx = the same original vertices for every shape of a class: every stride-th, stride = ceil(#V / points)
(--sampling stride), or the original vertices nearest to the remeshed first shape's vertices (remeshed).
sym = the class's left/right symmetry map on the original meshes, read from --symmetry (an rfcorr-symmetry
artifact of the class's first shape, e.g. made by rfcorr-symmetry --mesh DIR/cat0.off --out cat.sym.h5, or a
text file of 1-based indices, 0 = none).

arguments:
  --input DIR          folder of .off meshes (only the top level is read)
  --out DIR            output folder (created; existing files of the same names are replaced)
  --symmetry PATTERN   symmetry map per class, '{class}' replaced by the class name (e.g. sym/{class}.sym.h5)
options:
  --classes A,B,...    only these classes (default: every class with at least --min-class-size shapes)
  --min-class-size N   default 1
  --edge-length R      target edge length / sqrt(area of the shape) (default 0.0163: about 5,000 vertices)
  --jitter J           per-shape factor on the edge length, uniform in [1 - J, 1 + J] (default 0.05)
  --seed N             seed of the jitter (default 1)
  --iterations N       isotropic remeshing iterations (default 5)
  --points K           common points per class, at most (default 5000)
  --sampling S         stride (default) or remeshed: how the common points are chosen (above)
  --help               this text

exit codes: 0 ok, 1 usage, 2 bad input, 3 numerical failure, 4 I/O failure, 5 internal error
)";

struct Options {
  std::string input, out, symmetry;
  std::vector<std::string> classes;
  size_t min_class_size = 1;
  double edge_length = 0.0163;
  double jitter = 0.05;
  uint64_t seed = 1;
  unsigned iterations = 5;
  int points = 5000;
  std::string sampling = "stride";
};

Options parse_args(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    }
    static const std::vector<std::string> flags = {"--input", "--out", "--symmetry", "--classes", "--min-class-size",
                                                   "--edge-length", "--jitter", "--seed", "--iterations", "--points",
                                                   "--sampling"};
    if (std::find(flags.begin(), flags.end(), a) == flags.end()) throw UsageError("unknown argument '" + a + "' (--help)");
    if (i + 1 >= argc) throw UsageError(a + ": needs a value (--help)");
    const std::string v = argv[++i];
    if (a == "--input") o.input = v;
    else if (a == "--out") o.out = v;
    else if (a == "--symmetry") o.symmetry = v;
    else if (a == "--classes") o.classes = experiments::split_list(v);
    else if (a == "--min-class-size") o.min_class_size = size_t(experiments::parse_unsigned(a, v));
    else if (a == "--edge-length") o.edge_length = experiments::parse_double(a, v);
    else if (a == "--jitter") o.jitter = experiments::parse_double(a, v);
    else if (a == "--seed") o.seed = experiments::parse_unsigned(a, v);
    else if (a == "--iterations") o.iterations = unsigned(experiments::parse_unsigned(a, v));
    else if (a == "--points") o.points = int(experiments::parse_unsigned(a, v));
    else if (a == "--sampling") o.sampling = v;
    else throw UsageError("unknown argument '" + a + "' (--help)");
  }
  if (o.input.empty() || o.out.empty() || o.symmetry.empty())
    throw UsageError("--input, --out and --symmetry are required (--help)");
  if (o.symmetry.find("{class}") == std::string::npos)
    throw UsageError("--symmetry: '" + o.symmetry + "' has no '{class}' (one map per class)");
  if (!(o.edge_length > 0 && o.edge_length < 1)) throw UsageError("--edge-length must be in (0, 1)");
  if (!(o.jitter >= 0 && o.jitter < 0.5)) throw UsageError("--jitter must be in [0, 0.5)");
  if (o.iterations < 1) throw UsageError("--iterations must be at least 1");
  if (o.points < 1) throw UsageError("--points must be at least 1");
  if (o.sampling != "stride" && o.sampling != "remeshed")
    throw UsageError("--sampling: '" + o.sampling + "' (stride, remeshed)");
  return o;
}

struct Shape {
  std::string name, path, klass;
};

int run(const Options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!fs::is_directory(o.input)) throw InputError(o.input, "", "no such folder");
  std::map<std::string, std::vector<Shape>> by_class;
  for (const auto& e : fs::directory_iterator(o.input)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext != ".off") continue;
    const std::string name = e.path().stem().string();
    by_class[pipeline::class_of(name)].push_back({name, e.path().string(), pipeline::class_of(name)});
  }
  for (auto& [k, shapes] : by_class)
    std::sort(shapes.begin(), shapes.end(), [](const Shape& a, const Shape& b) { return pipeline::natural_less(a.name, b.name); });
  std::vector<std::string> classes;
  if (o.classes.empty()) {
    for (const auto& [k, shapes] : by_class)
      if (shapes.size() >= o.min_class_size) classes.push_back(k);
  } else {
    for (const auto& k : o.classes) {
      if (!by_class.count(k)) throw InputError(o.input, "", "no .off meshes of class '" + k + "'");
      classes.push_back(k);
    }
  }
  if (classes.empty()) throw InputError(o.input, "", "no class with at least " + std::to_string(o.min_class_size) + " .off meshes");

  std::error_code ec;
  fs::create_directories(fs::path(o.out) / "corres", ec);
  if (ec) throw IoError(o.out + "/corres: cannot create: " + ec.message());

  long shapes_done = 0, v_min = -1, v_max = 0;
  double v_sum = 0;
  for (const auto& klass : classes) {
    const auto& shapes = by_class.at(klass);
    const std::string sym_file = [&] {
      std::string s = o.symmetry;
      for (size_t p; (p = s.find("{class}")) != std::string::npos;) s.replace(p, 7, klass);
      return s;
    }();
    // The common points (every stride-th original vertex, or the original vertices nearest to the remeshed
    // first shape's vertices) and their mirrors through the class's symmetry map; set before the first shape's
    // correspondence is written.
    mesh::TriMesh first = mesh::read_off(shapes.front().path);
    const int nv = first.num_vertices();
    const eval::VertexMap sym = eval::read_symmetry(sym_file, nv, 1);
    std::vector<int> idx, sym_idx;
    auto set_points = [&](std::vector<int> points, const std::string& how) {
      idx = std::move(points);
      sym_idx.assign(idx.size(), 0);
      long no_mirror = 0;
      for (size_t k = 0; k < idx.size(); ++k) {
        const int m = sym[size_t(idx[k])];
        sym_idx[k] = m >= 0 ? m : idx[k];  // no mirror: the point itself (its symmetric error is the plain one)
        no_mirror += m < 0;
      }
      std::fprintf(stderr, "  class %s: K = %zu common points (%s)%s\n", klass.c_str(), idx.size(), how.c_str(),
                   no_mirror ? (", " + std::to_string(no_mirror) + " without a mirror (their own vertex in sym.vts)").c_str() : "");
    };
    std::fprintf(stderr, "class %s: %zu shapes, %d vertices, symmetry %s\n", klass.c_str(), shapes.size(), nv, sym_file.c_str());
    if (o.sampling == "stride") {
      const int stride = (nv + o.points - 1) / o.points;
      std::vector<int> points;
      for (int v = 0; v < nv; v += stride) points.push_back(v);
      set_points(points, "every " + std::to_string(stride) + "th original vertex");
    }

    std::vector<std::pair<std::string, mesh::Faces>> class_faces;  // to check that no two shapes share a mesh
    for (const auto& shape : shapes) {
      const auto ts = std::chrono::steady_clock::now();
      mesh::TriMesh orig = mesh::read_off(shape.path);
      if (orig.num_vertices() != nv)
        throw InputError(shape.path, "", std::to_string(orig.num_vertices()) + " vertices, but " + shapes.front().path +
                                             " has " + std::to_string(nv) + " (a class must share its vertex order)");
      const double sqrt_area = std::sqrt(mesh::surface_area(orig));
      if (!(sqrt_area > 0) || !std::isfinite(sqrt_area)) throw InputError(shape.path, "", "zero or non-finite surface area");
      std::mt19937_64 rng(o.seed ^ experiments::fnv1a(shape.name));
      const double factor = std::uniform_real_distribution<double>(1 - o.jitter, 1 + o.jitter)(rng);
      const double target = o.edge_length * factor * sqrt_area;

      experiments::SurfaceMesh sm = experiments::to_surface_mesh(orig, shape.path);
      PMP::isotropic_remeshing(faces(sm), target, sm, CGAL::parameters::number_of_iterations(o.iterations));
      sm.collect_garbage();
      mesh::TriMesh re = experiments::to_trimesh(sm);
      if (re.num_vertices() < 4 || re.num_faces() < 4)
        throw NumericalError(shape.path + ": remeshing left " + std::to_string(re.num_vertices()) + " vertices");
      mesh::orient_faces(re);

      if (idx.empty()) {  // --sampling remeshed: the original vertex nearest to each remeshed vertex of the first shape
        geodesic::PointIndex original{geodesic::PointIndex::Points(orig.V)};
        std::vector<int> points;
        for (int v = 0; v < re.num_vertices(); ++v) points.push_back(original.nearest(re.V.row(v).data()).first);
        std::sort(points.begin(), points.end());
        points.erase(std::unique(points.begin(), points.end()), points.end());
        if (int(points.size()) > o.points) {  // keep at most --points, an even subset in index order
          std::vector<int> kept;
          for (int k = 0; k < o.points; ++k) kept.push_back(points[size_t(k) * points.size() / size_t(o.points)]);
          points = kept;
        }
        set_points(points, "the original vertices nearest to " + shape.name + "'s remeshed vertices");
      }

      // Closest remeshed vertex to each common point and to its mirror.
      geodesic::PointIndex tree(geodesic::PointIndex::Points(re.V));
      std::vector<int> vts(idx.size()), svts(idx.size());
      double dsum = 0, dmax = 0;
      long differ = 0;
      std::vector<char> named(size_t(re.num_vertices()), 0);
      for (size_t k = 0; k < idx.size(); ++k) {
        const Eigen::RowVector3d p = orig.V.row(idx[k]), q = orig.V.row(sym_idx[k]);
        const auto [a, da] = tree.nearest(p.data());
        const auto [b, db] = tree.nearest(q.data());
        (void)db;
        vts[k] = a, svts[k] = b;
        const double d = std::sqrt(da) / sqrt_area;
        dsum += d, dmax = std::max(dmax, d);
        differ += a != b;
        named[size_t(a)] = 1;
      }
      long covered = 0;
      for (char c : named) covered += c;
      const double mean_edge = experiments::mean_edge_length(sm) / sqrt_area;

      for (const auto& [other, F] : class_faces)
        if (F.rows() == re.F.rows() && F == re.F)
          throw NumericalError(shape.name + " got the same connectivity as " + other + " (raise --jitter)");
      class_faces.emplace_back(shape.name, re.F);

      const std::string base = (fs::path(o.out) / shape.name).string();
      mesh::write_off(base + ".off", re);
      experiments::write_indices((fs::path(o.out) / "corres" / (shape.name + ".vts")).string(), vts);
      experiments::write_indices((fs::path(o.out) / "corres" / (shape.name + ".sym.vts")).string(), svts);

      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
      std::fprintf(stderr,
                   "  %s: %d -> %d vertices, %d faces; edge %.4f sqrt(area) (target %.4f, x%.3f); common points named "
                   "%ld vertices; point -> vertex %.4f mean, %.4f max sqrt(area); sym differs on %.1f%%; %.1f s\n",
                   shape.name.c_str(), orig.num_vertices(), re.num_vertices(), re.num_faces(), mean_edge,
                   o.edge_length * factor, factor, covered, dsum / double(idx.size()), dmax,
                   100.0 * double(differ) / double(idx.size()), secs);
      ++shapes_done;
      v_sum += re.num_vertices();
      v_min = v_min < 0 ? re.num_vertices() : std::min<long>(v_min, re.num_vertices());
      v_max = std::max<long>(v_max, re.num_vertices());
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "remeshed %ld shapes of %zu classes into %s: vertices min %ld, mean %.0f, max %ld; %.0f s\n",
               shapes_done, classes.size(), o.out.c_str(), v_min, v_sum / double(shapes_done), v_max, secs);
  return 0;
}

}  // namespace
}  // namespace rfcorr

int main(int argc, char** argv) {
  try {
    return rfcorr::run(rfcorr::parse_args(argc, argv));
  } catch (const rfcorr::Error& e) {
    std::fprintf(stderr, "rfcorr-remesh-dataset: error: %s\n", e.what());
    return int(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rfcorr-remesh-dataset: internal error: %s\n", e.what());
    return int(rfcorr::ExitCode::kInternal);
  }
}
