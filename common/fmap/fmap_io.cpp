#include "fmap/fmap_io.hpp"

#include "fmap/map_io.hpp"

namespace rfcorr::fmap {

void write_fmap(const io::Group& root, const RegularizedMap& maps, const FmapRecord& r) {
  io::write_matrix(root, "C_pred", maps.C_pred);
  io::write_matrix(root, "C", maps.C_reg);
  write_point_map(root, "map", maps.map_reg);
  if (!maps.map_pred.empty()) write_point_map(root, "map_pred", maps.map_pred);
  write_point_map(root, "map_forest", r.map_forest);
  write_confidence(root, r.confidence);
  io::write_attr(root, "num_matches", int64_t(r.num_matches));
  io::write_attr(root, "reference_free", int64_t(r.reference_free));
  io::write_attr(root, "seconds_solver_setup", r.seconds_solver_setup);
  io::write_attr(root, "seconds_distance_maps", maps.seconds_distance_maps);
  io::write_attr(root, "seconds_solve", maps.seconds_solve);
  if (r.orientation_term) {
    io::write_attr(root, "seconds_orientation_operators", maps.seconds_orientation_operators);
    io::write_attr(root, "orientation_iterations", int64_t(maps.orientation_iterations));
  }
  io::write_attr(root, "seconds_conversion", maps.seconds_conversion);
  io::write_attr(root, "seconds_conversion_pred", maps.seconds_conversion_pred);
  io::write_attr(root, "orientation_score", r.side.score_after);
  if (r.side_decided) {
    io::write_attr(root, "orientation_before", r.side.score_before);
    io::write_attr(root, "orientation_after", r.side.score_after);
    io::write_attr(root, "orientation_mirrored_area", r.side.mirrored_area);
    io::write_attr(root, "orientation_mirrored_whole", int64_t(r.side.mirrored_whole));
    io::write_attr(root, "seconds_orientation", r.seconds_orientation);
  }
  io::write_attr(root, "seconds_total", r.seconds_total);
}

}  // namespace rfcorr::fmap
