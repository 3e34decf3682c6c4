// libFuzzer: arbitrary bytes as a mesh (vertex count, face count, coordinates, indices, options) through validation,
// repair, the half-edge mesh and topology. Only std::invalid_argument may come out; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "genusmap/mesh/build_mesh.h"
#include "genusmap/topology/analyze_topology.h"

namespace {

template <class T>
bool take(const std::uint8_t*& data, size_t& size, T& out) {
  if (size < sizeof(T)) return false;
  std::memcpy(&out, data, sizeof(T));
  data += sizeof(T);
  size -= sizeof(T);
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  std::uint8_t n = 0, m = 0, flags = 0;
  if (!take(data, size, n) || !take(data, size, m) || !take(data, size, flags)) return 0;
  genusmap::RowMatrixX3d V(n, 3);
  genusmap::RowMatrixX3i F(m, 3);
  // small coordinates from bytes (many coincident points), or raw doubles (NaN, inf, huge) when flag bit 0 is set
  for (int v = 0; v < n; ++v)
    for (int k = 0; k < 3; ++k) {
      if (flags & 1) {
        double x = 0;
        take(data, size, x);
        V(v, k) = x;
      } else {
        std::int8_t x = 0;
        take(data, size, x);
        V(v, k) = x / 4.0;
      }
    }
  for (int f = 0; f < m; ++f)
    for (int k = 0; k < 3; ++k) {
      std::uint8_t x = 0;
      take(data, size, x);
      F(f, k) = static_cast<int>(x) - ((flags & 2) ? 2 : 0);  // flag bit 1: allow negative indices
    }
  genusmap::MeshBuildOptions options;
  options.weld = flags & 4;
  options.validation.strict = flags & 8;
  try {
    const genusmap::Mesh mesh = genusmap::build_mesh(V, F, options);
    const genusmap::TopologyReport t = genusmap::analyze_topology(mesh);
    if (t.faces != mesh.face_count()) __builtin_trap();
  } catch (const std::invalid_argument&) {
    // refused with a message: fine
  }
  return 0;
}
