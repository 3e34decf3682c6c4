#include "chart_cones.h"

#include <stdexcept>

#include "bijective_conformal_start.h"
#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/uv/boundary_first_flattening.h"
#include "genusmap/uv/conformal_map.h"
#include "genusmap/uv/distortion_cones.h"
#include "genusmap/uv/uv_overlaps.h"

namespace genusmap::uv_internal {

namespace {

// Cuts the chart along `seams` (chart vertex pairs) into out.cut, out.graph and out.loops. A cut tree keeps a disk
// one disk; anything else is a defect.
void cut_chart(const Chart& c, const SurfaceGraph& g, const std::vector<std::array<int, 2>>& seams, ConedChart& out) {
  std::vector<char> local_seam(static_cast<size_t>(g.edge_count()), 0);
  for (const auto& [a, b] : seams) local_seam[find_edge(g, a, b)] = 1;
  out.cut = cut_open(c.V, c.F, g, local_seam, /*analyse=*/false);
  out.graph = build_surface_graph(out.cut.positions, out.cut.faces);
  out.loops = boundary_loops(out.graph);
  if (euler_characteristic(out.graph) != 1 || out.loops.size() != 1)
    throw std::logic_error("cone seams did not leave a disk");
}

// The map of the cut chart the options' method starts from, if verified bijective; empty otherwise. `rank`: per
// chart vertex, the cone prediction's elimination order, which orders the cut chart's factorization.
RowMatrixX2d verified_map(const Chart& c, const ConedChart& coned, const std::vector<int>& rank,
                          const UnwrapOptions& options, std::string& name) {
  const CutMesh& cut = coned.cut;
  const std::vector<int>& loop = coned.loops[0];
  if (options.method == UnwrapMethod::automatic) {
    std::vector<int> cut_rank;
    if (rank.size() == static_cast<size_t>(c.V.rows())) {
      cut_rank.resize(static_cast<size_t>(cut.vertex_origin.size()));
      for (Eigen::Index v = 0; v < cut.vertex_origin.size(); ++v) cut_rank[v] = rank[cut.vertex_origin[v]];
    }
    return bijective_conformal_start(cut.positions, cut.faces, coned.graph, loop, options.balance_steps, &name,
                                     cut_rank);
  }
  RowMatrixX2d trial;
  try {
    trial = options.method == UnwrapMethod::conformal
                ? conformal_map(cut.positions, cut.faces, coned.graph, loop)
                : boundary_first_flattening(cut.positions, cut.faces, coned.graph, loop);
  } catch (const std::runtime_error&) {
    return {};
  }
  if (!is_bijective_disk_map(cut.faces, trial, loop)) return {};
  return trial;
}

}  // namespace

ConedChart cone_chart(const Chart& c, const SurfaceGraph& g, const std::vector<int>& loop,
                      const std::vector<char>& blocked, const UnwrapOptions& options, Stopwatch& clock) {
  const ConePlacement placed = place_cones(c.V, c.F, g, loop, options.cones, blocked);
  clock.lap("cones: place");
  // Where no budget passes (long thin triangles, e.g. around kept holes), the chart has no cone: the refinement then
  // starts from a circle map, which a long cut boundary squeezes.
  for (size_t k = placed.cones.size(); k > 0; k /= 2) {
    ConeJoin joined = join_cones(g, loop, std::vector<int>(placed.cones.begin(), placed.cones.begin() + k), blocked);
    clock.lap("cones: join");
    ConedChart out;
    if (!joined.seams.empty()) {
      cut_chart(c, g, joined.seams, out);
      out.start_uv = verified_map(c, out, placed.elimination_rank, options, out.start_name);
    }
    clock.lap("cones: map");
    if (out.start_uv.rows() > 0) {
      out.cones = std::move(joined.cones);
      out.seams = std::move(joined.seams);
      return out;
    }
  }
  return {};
}

}  // namespace genusmap::uv_internal
