#include "fmap/map_io.hpp"

#include "spectral/mesh_input.hpp"
#include "io/artifact.hpp"
#include "mesh/geometry.hpp"
#include "sampling/index_list.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include "util/error.hpp"

namespace rfcorr::fmap {

void write_point_map(const io::Group& root, const std::string& name, const std::vector<int>& map) {
  io::write_vector(root, name, Eigen::Map<const Eigen::VectorXi>(map.data(), Eigen::Index(map.size())));
}

std::vector<int> read_point_map(const std::string& path, const std::string& dataset, long num_source, int num_target) {
  io::ArtifactReader in(path, "");
  if (!in.root().has(dataset)) throw InputError(path, "", "has no dataset '" + dataset + "'" + io::point_maps_in(in.root()));
  const Eigen::VectorXi m = io::read_vector<int32_t>(in.root(), dataset, num_source);
  std::vector<int> map(m.data(), m.data() + m.size());
  if (num_target >= 0)
    for (size_t i = 0; i < map.size(); ++i)
      if (map[i] < 0 || map[i] >= num_target)
        throw InputError(path, "/" + dataset + " entry " + std::to_string(i),
                         "target " + std::to_string(map[i]) + " is not a vertex of the reference");
  return map;
}

double shape_signature(const mesh::TriMesh& mesh) {
  const double area = mesh.num_faces() > 0 ? mesh::surface_area(mesh) : 0.0;
  const Eigen::Index n = mesh.V.rows();
  if (!(area > 0) || n == 0) return 0;
  const Eigen::RowVector3d centroid = mesh.V.colwise().mean();
  const int k = int(std::min<Eigen::Index>(16, n));
  double sum = 0;
  for (int i = 0; i < k; ++i) sum += (mesh.V.row(Eigen::Index(i) * n / k) - centroid).norm();
  return sum / k / std::sqrt(area);
}

void write_map_target(const io::Group& root, const mesh::TriMesh& target) {
  io::write_attr(root, "target_num_vertices", int64_t(target.num_vertices()));
  io::write_attr(root, "target_num_faces", int64_t(target.num_faces()));
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(sampling::connectivity_fingerprint(target)));
  io::write_attr(root, "target_connectivity", std::string(hex));
  io::write_attr(root, "target_shape", shape_signature(target));
}

void check_map_target(const std::string& path, const mesh::TriMesh& target, const std::string& target_name) {
  if (!spectral::is_hdf5_path(path)) return;
  io::ArtifactReader in(path, "");
  const io::Group root = in.root();
  if (!io::has_attr(root, "target_num_vertices")) return;
  const std::string advice = ": maps of another shape (evaluate against the mesh the maps go to: the reference)";
  const int64_t n = io::read_attr_int(root, "target_num_vertices");
  if (n != target.num_vertices())
    throw InputError(path, "", "the maps go to a mesh of " + std::to_string(n) + " vertices, but " + target_name +
                                   " has " + std::to_string(target.num_vertices()) + advice);
  // A point cloud given as its file has none of the local triangles its spectrum artifact holds: its count only.
  if (target.is_point_cloud()) return;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(sampling::connectivity_fingerprint(target)));
  const std::string recorded = io::read_attr_string(root, "target_connectivity");
  if (io::read_attr_int(root, "target_num_faces") != target.num_faces() || recorded != hex)
    throw InputError(path, "", "the maps go to a mesh of connectivity " + recorded + ", but " + target_name +
                                   " has connectivity " + hex + advice);
  const double recorded_shape = io::read_attr_double(root, "target_shape"), shape = shape_signature(target);
  if (recorded_shape > 0 && shape > 0 && std::abs(recorded_shape - shape) > 1e-6 * recorded_shape)
    throw InputError(path, "", "the maps go to a mesh of this connectivity in another pose (shape signature " +
                                   std::to_string(recorded_shape) + ", " + target_name + ": " + std::to_string(shape) +
                                   ")" + advice);
}

void write_refined_map(const io::Group& root, const RefinedMap& r) {
  write_point_map(root, "map", r.map);
  io::write_matrix(root, "C", r.C);
  if (r.oriented) {
    io::write_attr(root, "orientation_input", r.before.score_before);
    io::write_attr(root, "orientation_before", r.before.score_after);
    io::write_attr(root, "orientation_zoomout", r.after.score_before);
    io::write_attr(root, "orientation_after", r.after.score_after);
    io::write_attr(root, "orientation_mirrored_area_before", r.before.mirrored_area);
    io::write_attr(root, "orientation_mirrored_area_after", r.after.mirrored_area);
    io::write_attr(root, "orientation_retried", int64_t(r.retried));
    io::write_attr(root, "orientation_took_local", int64_t(r.took_local));
  }
  write_confidence(root, r.confidence);
  io::write_attr(root, "seconds_total", r.seconds_total);
}

void write_confidence(const io::Group& root, const MapConfidence& c) {
  io::write_attr(root, "confidence", c.value);
  io::write_attr(root, "confidence_consistency", c.consistency);
  io::write_attr(root, "confidence_pair_agreement", c.pair_agreement);
  io::write_attr(root, "confidence_distortion", c.distortion);
  io::write_attr(root, "confidence_orientation", c.orientation);
  io::write_attr(root, "confidence_distance_scale", c.distance_scale);
  io::write_attr(root, "confidence_samples", int64_t(c.num_samples));
  io::write_attr(root, "confidence_flagged", int64_t(c.flagged));
}

bool read_confidence(const io::Group& root, MapConfidence& c) {
  if (!io::has_attr(root, "confidence")) return false;
  c.value = io::read_attr_double(root, "confidence");
  c.consistency = io::read_attr_double(root, "confidence_consistency");
  c.pair_agreement = io::read_attr_double(root, "confidence_pair_agreement");
  c.distortion = io::read_attr_double(root, "confidence_distortion");
  c.orientation = io::read_attr_double(root, "confidence_orientation");
  c.num_samples = int(io::read_attr_int(root, "confidence_samples"));
  // Maps from before the part scale hold none: theirs was 1.
  if (io::has_attr(root, "confidence_distance_scale")) c.distance_scale = io::read_attr_double(root, "confidence_distance_scale");
  c.flagged = io::read_attr_int(root, "confidence_flagged") != 0;
  return true;
}

bool read_map_confidence(const std::string& path, const std::string& dataset, MapConfidence& c) {
  // Only /map carries the confidence (rfcorr-fmap's regularised map, rfcorr-refine's and rfcorr-match's
  // final map); a text map or another dataset has none.
  if (dataset != "map" || !spectral::is_hdf5_path(path)) return false;
  io::ArtifactReader in(path, "");
  return read_confidence(in.root(), c);
}

}  // namespace rfcorr::fmap
