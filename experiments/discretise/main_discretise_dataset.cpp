// rfcorr-discretise-dataset: the same shapes of a dataset with common-point files (FAUST_r) meshed other ways:
// isotropic remeshes at other resolutions, uneven density, decimation, marching cubes of a voxelisation and a
// point cloud, each with its common points carried by closest point, beside links to the dataset's own shapes.
// README.md beside this file says what each variant is and what was measured with them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "correspondence/correspondence.hpp"
#include "discretise/variants.hpp"
#include "geodesic/point_index.hpp"
#include "mesh/geometry.hpp"
#include "mesh/read.hpp"
#include "mesh/write.hpp"
#include "pipeline/makefile.hpp"
#include "tools/dataset_tools.hpp"
#include "util/error.hpp"

namespace fs = std::filesystem;

namespace rfcorr::experiments::discretise {
namespace {

const char* kUsage = R"(usage: rfcorr-discretise-dataset --input DIR --out DIR [options]

Meshes some shapes of a dataset with common-point files (FAUST_r: NAME.off, corres/NAME.vts and
corres/NAME.sym.vts, 1-based) in other ways, each variant V of shape NAME into its own files:
  OUT/NAME.V.off (OUT/NAME.cloud.ply for the point cloud)
  OUT/corres/NAME.V.vts      line k = the 1-based vertex of NAME.V closest to the vertex corres/NAME.vts names
  OUT/corres/NAME.V.sym.vts  the same for corres/NAME.sym.vts
and links every shape of the input (NAME.off and its corres files) into OUT, so that OUT holds all a pipeline
reads. Last it writes OUT/variants.csv (per shape and variant, and the shape's own mesh as variant "orig":
vertices, faces, zero-area faces, duplicate vertices, how near the common points' vertices are), which marks
the dataset complete.

variants (--variants):
  isoNN    CGAL isotropic remeshing to about NN/10 times the vertices (iso13, iso30)
  uneven   the shape's own mesh, refined (isotropic remeshing of those faces only) around --uneven-seeds random
           faces: the input's mean edge / sqrt(F) within --uneven-radius, / F within half of it (F =
           --uneven-factor), so the density rises by about F^2 towards each seed
  decimNN  CGAL edge-collapse simplification to about NN/10 times the vertices (decim04)
  mc       marching cubes of the shape's signed distance on a grid (sign by the winding number along the grid
           lines, the distance stored quantised like an 8-bit volume), spacing set for --mc-vertices; written as
           marching cubes produce it: coincident vertices and zero-area faces are kept
  cloud    --cloud-points area-uniform surface samples with unit outward normals, binary PLY without faces
  cutNN    a part: the faces on one side of a plane (seeded random direction) holding NN% of the area, its
           largest component; the input's vertices, not moved
  holesNN  a part: --holes geodesic discs of NN% of the area in all removed (seeded centres), the largest
           component of the rest
The parts' common-point files name the part's own vertex of each point exactly, and mark the points that were
cut off as absent ('# absent = 0' heads the file, 0 on their lines).

arguments:
  --input DIR            the dataset (NAME.off and corres/NAME.vts, corres/NAME.sym.vts)
  --out DIR              output folder (created; a file of the same name is replaced unless it holds the same
                         bytes already, which keeps its time: made again, the dataset leaves make nothing to do)
options:
  --shapes LIST          shapes to mesh again, names or ranges A..B of one prefix (default tr_reg_080..tr_reg_099)
  --variants LIST        default iso13,iso30,uneven,decim04,mc,cloud
  --seed N               seed of the random choices (uneven seeds, cloud samples), mixed with the shape's and the
                         variant's names (default 1)
  --iterations N         isotropic remeshing iterations (default 5)
  --uneven-seeds N       default 4
  --uneven-radius R      x sqrt(area) (default 0.15)
  --uneven-factor F      default 2.5
  --mc-vertices N        default 12500
  --mc-quantum Q         quantisation step of the distance, x the grid spacing (default 0.03125; 0: none)
  --cloud-points N       default 6000
  --holes N              discs of the holesNN variants (default 2)
  --table NAME           the table written last, in OUT (default variants.csv): datasets made by several calls
                         into one folder keep one table each
  --help                 this text

exit codes: 0 ok, 1 usage, 2 bad input, 3 numerical failure, 4 I/O failure, 5 internal error
)";

struct Options {
  std::string input, out;
  std::vector<std::string> shapes;
  std::vector<Variant> variants;
  uint64_t seed = 1;
  unsigned iterations = 5;
  UnevenOptions uneven;
  MarchingCubesOptions mc;
  int cloud_points = 6000;
  int holes = 2;
  std::string table = "variants.csv";
};

// "tr_reg_080..tr_reg_099": the names between, in the width of the first.
std::vector<std::string> expand_range(const std::string& item) {
  const size_t dots = item.find("..");
  if (dots == std::string::npos) return {item};
  const std::string a = item.substr(0, dots), b = item.substr(dots + 2);
  auto digits_at = [](const std::string& s) {
    size_t p = s.size();
    while (p > 0 && std::isdigit((unsigned char)s[p - 1])) --p;
    return p;
  };
  const size_t pa = digits_at(a), pb = digits_at(b);
  if (pa == a.size() || pb == b.size() || a.substr(0, pa) != b.substr(0, pb))
    throw UsageError("--shapes: '" + item + "' is not a range A..B of names with one prefix and trailing numbers");
  const long first = std::stol(a.substr(pa)), last = std::stol(b.substr(pb));
  if (last < first) throw UsageError("--shapes: '" + item + "' runs backwards");
  std::vector<std::string> names;
  for (long n = first; n <= last; ++n) {
    std::string number = std::to_string(n);
    if (number.size() < a.size() - pa) number.insert(0, a.size() - pa - number.size(), '0');
    names.push_back(a.substr(0, pa) + number);
  }
  return names;
}

Options parse_args(int argc, char** argv) {
  Options o;
  std::string shapes = "tr_reg_080..tr_reg_099", variants = "iso13,iso30,uneven,decim04,mc,cloud";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    }
    static const std::vector<std::string> flags = {"--input", "--out", "--shapes", "--variants", "--seed", "--iterations",
                                                   "--uneven-seeds", "--uneven-radius", "--uneven-factor", "--mc-vertices",
                                                   "--mc-quantum", "--cloud-points", "--holes", "--table"};
    if (std::find(flags.begin(), flags.end(), a) == flags.end()) throw UsageError("unknown argument '" + a + "' (--help)");
    if (i + 1 >= argc) throw UsageError(a + ": needs a value (--help)");
    const std::string v = argv[++i];
    if (a == "--input") o.input = v;
    else if (a == "--out") o.out = v;
    else if (a == "--shapes") shapes = v;
    else if (a == "--variants") variants = v;
    else if (a == "--seed") o.seed = parse_unsigned(a, v);
    else if (a == "--iterations") o.iterations = unsigned(parse_unsigned(a, v));
    else if (a == "--uneven-seeds") o.uneven.seeds = int(parse_unsigned(a, v));
    else if (a == "--uneven-radius") o.uneven.radius = parse_double(a, v);
    else if (a == "--uneven-factor") o.uneven.factor = parse_double(a, v);
    else if (a == "--mc-vertices") o.mc.target_vertices = int(parse_unsigned(a, v));
    else if (a == "--mc-quantum") o.mc.quantum = parse_double(a, v);
    else if (a == "--cloud-points") o.cloud_points = int(parse_unsigned(a, v));
    else if (a == "--holes") o.holes = int(parse_unsigned(a, v));
    else if (a == "--table") o.table = v;
  }
  if (o.input.empty() || o.out.empty()) throw UsageError("--input and --out are required (--help)");
  for (const auto& item : split_list(shapes))
    for (const auto& name : expand_range(item)) o.shapes.push_back(name);
  for (const auto& name : split_list(variants)) {
    o.variants.push_back(parse_variant(name));
    for (size_t k = 0; k + 1 < o.variants.size(); ++k)
      if (o.variants[k].name == name) throw UsageError("--variants: '" + name + "' is named twice");
  }
  if (o.shapes.empty() || o.variants.empty()) throw UsageError("--shapes and --variants must name at least one each");
  if (o.iterations < 1) throw UsageError("--iterations must be at least 1");
  if (o.uneven.seeds < 1) throw UsageError("--uneven-seeds must be at least 1");
  if (!(o.uneven.radius > 0 && o.uneven.radius < 1)) throw UsageError("--uneven-radius must be in (0, 1)");
  if (!(o.uneven.factor >= 1 && o.uneven.factor <= 10)) throw UsageError("--uneven-factor must be in [1, 10]");
  if (o.mc.target_vertices < 100) throw UsageError("--mc-vertices must be at least 100");
  if (!(o.mc.quantum >= 0 && o.mc.quantum <= 0.5)) throw UsageError("--mc-quantum must be in [0, 0.5]");
  if (o.cloud_points < 10) throw UsageError("--cloud-points must be at least 10");
  if (o.holes < 1 || o.holes > 100) throw UsageError("--holes must be in 1..100");
  if (o.table.empty() || o.table.find('/') != std::string::npos)
    throw UsageError("--table names a file in --out (no folders): '" + o.table + "'");
  return o;
}

// A link OUT/NAME -> the input's file (an existing link or file of that name is replaced).
void link_into(const fs::path& target, const fs::path& link) {
  std::error_code ec;
  if (fs::is_symlink(link, ec) && fs::read_symlink(link, ec) == target) return;
  if (fs::exists(fs::symlink_status(link, ec))) fs::remove(link, ec);
  fs::create_symlink(target, link, ec);
  if (ec) throw IoError(link.string() + ": cannot link to " + target.string() + ": " + ec.message());
}

// Links every shape of the input with its common-point files; returns how many.
int link_dataset(const Options& o) {
  const fs::path in = fs::canonical(o.input), out = o.out;
  int n = 0;
  for (const auto& e : fs::directory_iterator(in)) {
    if (!e.is_regular_file() || e.path().extension() != ".off") continue;
    const std::string name = e.path().stem().string();
    link_into(e.path(), out / e.path().filename());
    for (const std::string suffix : {".vts", ".sym.vts"})
      if (fs::is_regular_file(in / "corres" / (name + suffix)))
        link_into(in / "corres" / (name + suffix), out / "corres" / (name + suffix));
    ++n;
  }
  return n;
}

/// One row of variants.csv.
struct Row {
  std::string shape, variant;
  long vertices = 0, faces = 0;
  Degeneracies degeneracies;
  long named = 0;
  double mean_distance = 0, max_distance = 0;
  std::string detail;
};

// The variant of one shape: its file written, its vertex positions returned (where the common points go).
// A part (cut, holes) also gives where each vertex of the input went (`part_index`; left empty otherwise).
mesh::Vertices make_variant(const Options& o, const Variant& variant, const mesh::TriMesh& orig, const std::string& name,
                            const std::string& file, Row& row, std::vector<int>& part_index) {
  const uint64_t seed = o.seed ^ fnv1a(name + "." + variant.name);
  const fs::path base = fs::path(o.out) / (name + "." + variant.name);
  std::ostringstream detail;
  mesh::TriMesh out;
  switch (variant.kind) {
    case Variant::Kind::kIsotropic:
      out = isotropic(orig, variant.ratio, o.iterations, file);
      break;
    case Variant::Kind::kUneven: {
      UnevenReport r;
      out = uneven(orig, o.uneven, seed, file, &r);
      detail << "density inner/outer " << std::lround(r.inner_density) << "/" << std::lround(r.outer_density) << " = x"
             << std::round(10 * r.inner_density / r.outer_density) / 10 << "; seed faces";
      for (int f : r.seed_faces) detail << " " << f;
      break;
    }
    case Variant::Kind::kDecimate:
      out = decimate(orig, variant.ratio, file);
      break;
    case Variant::Kind::kMarchingCubes: {
      MarchingCubesReport r;
      out = marching_cubes_variant(orig, o.mc, file, &r);
      detail << "grid " << r.nx << "x" << r.ny << "x" << r.nz << ", spacing " << r.h << "; " << r.zero_points
             << " grid points at exactly 0";
      if (r.unbalanced_lines) detail << "; " << r.unbalanced_lines << " grid lines with unbalanced crossings (input not closed?)";
      break;
    }
    case Variant::Kind::kCut:
    case Variant::Kind::kHoles: {
      Part part = variant.kind == Variant::Kind::kCut ? plane_cut(orig, variant.ratio, seed, file)
                                                      : geodesic_holes(orig, variant.ratio, o.holes, seed, file);
      out = std::move(part.mesh);
      part_index = std::move(part.new_index);
      detail << "area kept " << std::round(1000 * part.kept_area) / 10 << "%";
      break;
    }
    case Variant::Kind::kCloud: {
      const PointCloud cloud = sample_cloud(orig, o.cloud_points, seed);
      write_if_changed(base.string() + ".ply", [&](const std::string& file) { write_cloud_ply(file, cloud); });
      out.V = cloud.points;
      row.vertices = out.num_vertices();
      row.degeneracies = count_degeneracies(out);
      return out.V;
    }
  }
  if (out.num_vertices() < 4 || out.num_faces() < 4)
    throw NumericalError(file + ": variant " + variant.name + " left " + std::to_string(out.num_vertices()) + " vertices");
  write_if_changed(base.string() + ".off", [&](const std::string& file) { mesh::write_off(file, out); });
  row.vertices = out.num_vertices();
  row.faces = out.num_faces();
  row.degeneracies = count_degeneracies(out);
  row.detail = detail.str();
  return out.V;
}

int run(const Options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!fs::is_directory(o.input)) throw InputError(o.input, "", "no such folder");
  std::error_code ec;
  fs::create_directories(fs::path(o.out) / "corres", ec);
  if (ec) throw IoError(o.out + "/corres: cannot create: " + ec.message());
  if (fs::equivalent(o.input, o.out)) throw UsageError("--out is the input folder; give another");
  const int linked = link_dataset(o);
  std::fprintf(stderr, "linked the %d shapes of %s (and their common points) into %s\n", linked, o.input.c_str(), o.out.c_str());

  std::vector<Row> rows;
  for (const auto& name : o.shapes) {
    const std::string file = (fs::path(o.input) / (name + ".off")).string();
    const std::string points_file = (fs::path(o.input) / "corres" / (name + ".vts")).string();
    const std::string sym_file = (fs::path(o.input) / "corres" / (name + ".sym.vts")).string();
    if (!fs::is_regular_file(file)) throw InputError(file, "", "no such mesh (--shapes names it)");
    const mesh::TriMesh orig = mesh::read_mesh(file);
    const auto points = correspondence::read_common_points(points_file, orig.num_vertices(), 1);
    const auto mirrored = correspondence::read_common_points(sym_file, orig.num_vertices(), 1, long(points.size()));
    const double sqrt_area = std::sqrt(mesh::surface_area(orig));
    if (!(sqrt_area > 0) || !std::isfinite(sqrt_area)) throw InputError(file, "", "zero or non-finite surface area");
    Row own;  // the shape's own mesh, the "orig" row: its common points are its vertices
    own.shape = name, own.variant = "orig";
    own.vertices = orig.num_vertices(), own.faces = orig.num_faces();
    own.degeneracies = count_degeneracies(orig);
    own.named = long(std::set<int>(points.begin(), points.end()).size());
    rows.push_back(own);
    std::fprintf(stderr, "%s: %d vertices, %d faces, %zu common points; %ld zero-area faces, %ld duplicate vertices\n",
                 name.c_str(), orig.num_vertices(), orig.num_faces(), points.size(), own.degeneracies.zero_area_faces,
                 own.degeneracies.duplicate_vertices);
    for (const auto& variant : o.variants) {
      const auto ts = std::chrono::steady_clock::now();
      Row row;
      row.shape = name, row.variant = variant.name;
      std::vector<int> part_index;
      const mesh::Vertices V = make_variant(o, variant, orig, name, file, row, part_index);
      std::vector<int> vts(points.size()), svts(points.size());
      std::vector<char> named(size_t(V.rows()), 0);
      double sum = 0;
      long present = 0;
      if (!part_index.empty()) {
        // A part keeps the input's vertices: a common point is where its vertex went, or absent with it.
        for (size_t k = 0; k < points.size(); ++k) {
          vts[k] = part_index[size_t(points[k])];
          svts[k] = part_index[size_t(mirrored[k])];
          if (vts[k] >= 0) named[size_t(vts[k])] = 1, ++present;
        }
      } else {
        // Closest variant vertex to each common point and to its mirror.
        const geodesic::PointIndex tree{geodesic::PointIndex::Points(V)};
        for (size_t k = 0; k < points.size(); ++k) {
          const Eigen::RowVector3d p = orig.V.row(points[k]), q = orig.V.row(mirrored[k]);
          const auto [a, da] = tree.nearest(p.data());
          vts[k] = a;
          svts[k] = tree.nearest(q.data()).first;
          const double d = std::sqrt(da) / sqrt_area;
          sum += d, row.max_distance = std::max(row.max_distance, d);
          named[size_t(a)] = 1;
        }
        present = long(points.size());
      }
      row.mean_distance = sum / double(std::max<long>(present, 1));
      row.named = long(std::count(named.begin(), named.end(), 1));
      const std::string stem = (fs::path(o.out) / "corres" / (name + "." + variant.name)).string();
      const bool partial = !part_index.empty();
      write_indices(stem + ".vts", vts, partial);
      write_indices(stem + ".sym.vts", svts, partial);
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
      const Degeneracies& d = row.degeneracies;
      std::fprintf(stderr,
                   "  %s.%s: %ld vertices, %ld faces; %ld zero-area faces, %ld duplicate vertices; common points name %ld "
                   "vertices, point -> vertex %.4f mean, %.4f max sqrt(area)%s%s; %.1f s\n",
                   name.c_str(), variant.name.c_str(), row.vertices, row.faces, d.zero_area_faces, d.duplicate_vertices,
                   row.named, row.mean_distance, row.max_distance, row.detail.empty() ? "" : "; ", row.detail.c_str(), secs);
      rows.push_back(row);
    }
  }

  // variants.csv last: its presence says the dataset is complete.
  std::string csv =
      "shape,variant,vertices,faces,zero_area_faces,repeated_index_faces,duplicate_vertices,boundary_edges,"
      "nonmanifold_edges,components,named_vertices,point_to_vertex_mean,point_to_vertex_max,detail\n";
  for (const auto& r : rows) {
    const Degeneracies& d = r.degeneracies;
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s,%s,%ld,%ld,%ld,%ld,%ld,%ld,%ld,%d,%ld,%.6f,%.6f,\"%s\"\n", r.shape.c_str(),
                  r.variant.c_str(), r.vertices, r.faces, d.zero_area_faces, d.repeated_index_faces, d.duplicate_vertices,
                  d.boundary_edges, d.nonmanifold_edges, d.components, r.named, r.mean_distance, r.max_distance,
                  r.detail.c_str());
    csv += buf;
  }
  pipeline::write_if_changed((fs::path(o.out) / o.table).string(), csv);

  std::fprintf(stderr, "per variant over %zu shapes (vertices min / mean / max; zero-area faces and duplicate vertices "
                       "in all, shapes with any):\n", o.shapes.size());
  std::vector<std::string> names = {"orig"};
  for (const auto& variant : o.variants) names.push_back(variant.name);
  for (const auto& variant : names) {
    long vmin = -1, vmax = 0, zero = 0, dup = 0, with_zero = 0, with_dup = 0;
    double vsum = 0;
    int n = 0;
    for (const auto& r : rows) {
      if (r.variant != variant) continue;
      vmin = vmin < 0 ? r.vertices : std::min(vmin, r.vertices);
      vmax = std::max(vmax, r.vertices);
      vsum += double(r.vertices), ++n;
      zero += r.degeneracies.zero_area_faces, with_zero += r.degeneracies.zero_area_faces > 0;
      dup += r.degeneracies.duplicate_vertices, with_dup += r.degeneracies.duplicate_vertices > 0;
    }
    std::fprintf(stderr, "  %-8s vertices %ld / %.0f / %ld; zero-area faces %ld (%ld shapes); duplicate vertices %ld (%ld shapes)\n",
                 variant.c_str(), vmin, vsum / std::max(1, n), vmax, zero, with_zero, dup, with_dup);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "%zu shapes x %zu variants into %s in %.0f s\n", o.shapes.size(), o.variants.size(), o.out.c_str(), secs);
  return 0;
}

}  // namespace
}  // namespace rfcorr::experiments::discretise

int main(int argc, char** argv) {
  try {
    return rfcorr::experiments::discretise::run(rfcorr::experiments::discretise::parse_args(argc, argv));
  } catch (const rfcorr::Error& e) {
    std::fprintf(stderr, "rfcorr-discretise-dataset: error: %s\n", e.what());
    return int(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rfcorr-discretise-dataset: internal error: %s\n", e.what());
    return int(rfcorr::ExitCode::kInternal);
  }
}
