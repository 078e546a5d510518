// libFuzzer harness for the OFF, PLY and OBJ parsers (not part of the default build; see README.md here).
// The first byte picks the parser, the rest is the file. A parser may only return a mesh whose indices are in
// range and whose coordinates are finite, or throw one of rfcorr's errors; anything else (a crash, a hang,
// another exception, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mesh/read.hpp"
#include "util/error.hpp"
#include "util/log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  rfcorr::log::set_quiet(true);
  const std::string_view file(reinterpret_cast<const char*>(data) + 1, size - 1);
  rfcorr::mesh::ReadOptions options;
  if (data[0] & 4) options.polygons = rfcorr::mesh::PolygonPolicy::kReject;
  rfcorr::mesh::TriMesh m;
  try {
    switch (data[0] % 3) {
      case 0: m = rfcorr::mesh::parse_off(file, "fuzz.off", options); break;
      case 1: m = rfcorr::mesh::parse_ply(file, "fuzz.ply", options); break;
      default: m = rfcorr::mesh::parse_obj(file, "fuzz.obj", options); break;
    }
  } catch (const rfcorr::Error&) {
    return 0;
  }
  if (!m.V.allFinite()) std::abort();
  for (Eigen::Index i = 0; i < m.F.size(); ++i)
    if (m.F.data()[i] < 0 || m.F.data()[i] >= m.num_vertices()) std::abort();
  return 0;
}
