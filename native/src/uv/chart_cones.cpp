#include "chart_cones.h"

#include <stdexcept>

#include "bijective_conformal_start.h"
#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/solve/sparse_solver.h"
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

// The map of the cut chart the options' method starts from, if verified bijective; empty otherwise. The automatic
// method's map solves with the cone prediction's factorization (lent for the cut's interior) and, where that does
// not serve, orders its own factorization by the prediction's elimination order.
RowMatrixX2d verified_map(const Chart& c, const ConedChart& coned, ConePlacer& placer, const UnwrapOptions& options,
                          std::string& name) {
  const CutMesh& cut = coned.cut;
  const std::vector<int>& loop = coned.loops[0];
  if (options.method == UnwrapMethod::automatic) {
    const Eigen::Index n = cut.vertex_origin.size();
    std::vector<char> inside(static_cast<size_t>(n), 1);
    for (int v : loop) inside[v] = 0;
    std::vector<char> kept(static_cast<size_t>(c.V.rows()), 0);  // chart vertices inside the cut
    for (Eigen::Index v = 0; v < n; ++v)
      if (inside[v]) kept[cut.vertex_origin[v]] = 1;
    LentFactor lent = placer.lend_factor(kept);
    if (lent.solver) {  // per cut vertex
      std::vector<int> row(static_cast<size_t>(n), -1);
      for (Eigen::Index v = 0; v < n; ++v)
        if (inside[v]) row[v] = lent.row[cut.vertex_origin[v]];
      lent.row = std::move(row);
    }
    return bijective_conformal_start(cut.positions, cut.faces, coned.graph, loop, options.balance_steps, &name,
                                     part_rank(placer.elimination_rank(), cut.vertex_origin),
                                     lent.solver ? &lent : nullptr);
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

// The chart cut along the paths joining `cones` to its boundary, with its verified map; start_uv is empty when the
// cut chart has none (or no cone could be joined), and `cones` holds only the joined ones.
ConedChart try_cones(const Chart& c, const SurfaceGraph& g, const std::vector<int>& loop,
                     const std::vector<char>& blocked, const std::vector<int>& cones, ConePlacer& placer,
                     const UnwrapOptions& options, Stopwatch& clock) {
  ConeJoin joined = join_cones(g, loop, cones, blocked);
  clock.lap("cones: join");
  ConedChart out;
  if (!joined.seams.empty()) {
    cut_chart(c, g, joined.seams, out);
    out.start_uv = verified_map(c, out, placer, options, out.start_name);
  }
  clock.lap("cones: map");
  out.cones = std::move(joined.cones);
  out.seams = std::move(joined.seams);
  return out;
}

}  // namespace

ConedChart cone_chart(const Chart& c, const SurfaceGraph& g, const std::vector<int>& loop,
                      const std::vector<char>& blocked, const UnwrapOptions& options,
                      const std::vector<int>& vertex_rank, Stopwatch& clock) {
  const ConeOptions& co = options.cones;
  ConePlacer placer(c.V, c.F, g, loop, blocked, vertex_rank);
  clock.lap("cones: place");
  // Rounds: the greedy cones after the accepted ones (all of them at first: one check when they pass), then half of
  // them, and so on, until the cut chart maps bijectively; the longest prefix that does is accepted. When not even
  // the first new cone passes, it is excluded and the next candidate takes its place in the following round.
  // The automatic method keeps the whole first round unverified instead when it fails (long thin triangles, many
  // kept holes, limbs that a conformal map lays over each other): its refinement starts from a map onto a circle
  // (bijective) and keeps the map bijective, so it needs no verified start, and with every greedy cone's seam it
  // relieves the stretch they were placed for (a verified prefix of fewer cones settles far above the target).
  const bool automatic = options.method == UnwrapMethod::automatic;
  ConedChart best;
  std::vector<int> accepted;
  std::vector<char> excluded(static_cast<size_t>(c.V.rows()), 0);
  int rejected = 0;
  while (static_cast<int>(accepted.size()) < co.max_cones && rejected <= co.max_rejected) {
    const std::vector<int> batch =
        placer.extend(accepted, co.max_cones - static_cast<int>(accepted.size()), co.max_scale, excluded);
    clock.lap("cones: place");
    if (batch.empty()) break;
    bool extended = false;
    for (size_t k = batch.size(); k > 0 && !extended; k /= 2) {
      std::vector<int> trial = accepted;
      trial.insert(trial.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(k));
      ConedChart out = try_cones(c, g, loop, blocked, trial, placer, options, clock);
      // a cone no path could reach is never tried again
      std::vector<char> joined(static_cast<size_t>(c.V.rows()), 0);
      for (int v : out.cones) joined[v] = 1;
      for (int v : trial)
        if (!joined[v]) excluded[v] = 1;
      if (out.start_uv.rows() == 0 && automatic && accepted.empty() && k == batch.size() && rejected == 0 &&
          !out.seams.empty()) {
        out.unverified = true;
        return out;
      }
      if (out.start_uv.rows() == 0) continue;
      accepted = out.cones;
      best = std::move(out);
      extended = true;
    }
    if (extended) continue;
    excluded[batch[0]] = 1;
    ++rejected;
  }
  return best;
}

}  // namespace genusmap::uv_internal
