#include "genusmap/sphere/remove_handles.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "genusmap/common/stopwatch.h"
#include "genusmap/cut/fill_holes.h"
#include "genusmap/geometry/degenerate_faces.h"
#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/mesh/component_submesh.h"
#include "genusmap/sphere/poisson_cap.h"

namespace genusmap {

namespace {

// The surface of one component as handles come off it: positions in the mesh's normalised frame, per vertex the mesh
// vertex it is (-1 for a cap vertex) and whether it is inside a cap (no later loop or strip may use it, so every cap
// face stays on O; a later strip may reach a cap's rim, and parts then touch along it without overlapping).
struct Working {
  RowMatrixX3d V;
  RowMatrixX3i F;
  std::vector<int> origin;
  std::vector<char> capped;
  int subdivisions = 0;  // times subdivide() refined it
  // Rows of F from here on are the caps assemble() just added; the rows before them are faces of a surface that was
  // checked free of self-intersections (0: every face is new).
  Eigen::Index first_new_face = 0;
};

struct Part {
  TriangleSurface surface;
  std::vector<int> origin;  // per vertex: mesh vertex or -1
  PartKind kind = PartKind::difference;
  RemovedHandle info;
};

struct Cap {
  std::vector<int> rim;  // working vertices, in the order the cap's faces run them
  PoissonCap shape;
};

struct Accepted {
  HandleLoop loop;
  HandleStrip strip;
  std::array<Cap, 2> caps;
  bool fans = false;  // the caps are flat centroid fans, not Poisson caps
};

double signed_volume(const RowMatrixX3d& V, const RowMatrixX3i& F) {
  double volume = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) volume += V.row(F(f, 0)).dot(V.row(F(f, 1)).cross(V.row(F(f, 2))));
  return volume / 6.0;
}

// Closed, one component, genus 0; the reason otherwise.
bool is_closed_sphere(const RowMatrixX3d& V, const RowMatrixX3i& F, std::string& why) {
  const SurfaceGraph graph = build_surface_graph(V, F);
  for (int e = 0; e < graph.edge_count(); ++e)
    if (graph.is_boundary(e)) return why = "it has a boundary edge", false;
  if (face_components(graph) != 1) return why = "it falls apart", false;
  const int chi = euler_characteristic(graph);
  if (chi != 2) return why = "its genus is " + std::to_string((2 - chi) / 2) + ", not 0", false;
  return true;
}

// Unit direction from a vertex to the mean of the given neighbours (zero if none).
Eigen::RowVector3d toward_mean(const Working& w, int v, const std::vector<int>& neighbours) {
  if (neighbours.empty()) return Eigen::RowVector3d::Zero();
  Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
  for (int u : neighbours) mean += w.V.row(u);
  const Eigen::RowVector3d d = mean / static_cast<double>(neighbours.size()) - w.V.row(v);
  return d.norm() > 0.0 ? Eigen::RowVector3d(d.normalized()) : Eigen::RowVector3d::Zero();
}

// Per rim vertex, the direction a cap should leave it in: the bisector of the wedge between the surface that stays
// and the strip, on the side of the part's solid (the air a tunnel's plug fills, or the material a cut tube loses),
// so that the cap clears both, turned by the fraction `smooth` towards the surface's continuation across the rim
// (while it stays on the part's side).
RowMatrixX3d departures(const Working& w, const SurfaceGraph& graph, const std::vector<int>& rim,
                        const std::vector<char>& strip_vertex, PartKind kind, double smooth) {
  std::vector<char> on_rim(static_cast<size_t>(graph.vertex_count), 0);
  for (int v : rim) on_rim[v] = 1;
  RowMatrixX3d out = RowMatrixX3d::Zero(static_cast<Eigen::Index>(rim.size()), 3);
  std::vector<int> stays, strip;
  for (size_t k = 0; k < rim.size(); ++k) {
    const int v = rim[k];
    stays.clear(), strip.clear();
    for (int j = graph.vertex_edge_start[v]; j < graph.vertex_edge_start[v + 1]; ++j) {
      const int e = graph.vertex_edges[j], u = graph.other_vertex(e, v);
      if (!on_rim[u]) (strip_vertex[u] ? strip : stays).push_back(u);
    }
    Eigen::RowVector3d normal = Eigen::RowVector3d::Zero();
    for (int j = graph.vertex_edge_start[v]; j < graph.vertex_edge_start[v + 1]; ++j)
      for (int f : graph.edge_faces[graph.vertex_edges[j]])
        if (f >= 0) normal += (w.V.row(w.F(f, 1)) - w.V.row(w.F(f, 0))).cross(w.V.row(w.F(f, 2)) - w.V.row(w.F(f, 0)));
    const Eigen::RowVector3d side = (kind == PartKind::difference ? 1.0 : -1.0) * normal;
    const Eigen::RowVector3d d_stay = toward_mean(w, v, stays);
    const Eigen::RowVector3d d_strip = strip.empty() ? Eigen::RowVector3d(-d_stay) : toward_mean(w, v, strip);
    Eigen::RowVector3d bisector = d_stay + d_strip;
    if (bisector.norm() < 1e-6) bisector = side;
    if (bisector.dot(side) < 0.0) bisector = -bisector;
    if (!(bisector.norm() > 0.0)) continue;
    bisector.normalize();
    // towards the surface's own continuation into the hole (a cap without a crease) as far as `smooth` asks
    const Eigen::RowVector3d blended = (1.0 - smooth) * bisector - smooth * d_stay;
    out.row(static_cast<Eigen::Index>(k)) =
        blended.norm() > 1e-9 && blended.dot(side) > 0.0 ? Eigen::RowVector3d(blended.normalized()) : bisector;
  }
  return out;
}

PoissonCap cone_cap(const RowMatrixX3d& rim) {
  const Eigen::Index m = rim.rows();
  PoissonCap cap;
  cap.boundary = static_cast<int>(m);
  cap.positions.resize(m + 1, 3);
  cap.positions.topRows(m) = rim;
  cap.positions.row(m) = rim.colwise().mean();
  cap.faces.resize(m, 3);
  for (Eigen::Index k = 0; k < m; ++k)
    cap.faces.row(k) << static_cast<int>(k), static_cast<int>((k + 1) % m), static_cast<int>(m);
  return cap;
}

// Which part a strip makes (its volume with flat cone caps: material or air) and the rims of its two caps: each
// boundary reversed (a cap runs the rim's edges against the surface's faces).
PartKind part_kind(const Working& w, Accepted& a) {
  double volume = 0.0;
  for (int f : a.strip.faces) volume += w.V.row(w.F(f, 0)).dot(w.V.row(w.F(f, 1)).cross(w.V.row(w.F(f, 2))));
  for (Cap& cap : a.caps) {
    const Eigen::Index m = static_cast<Eigen::Index>(cap.rim.size());
    Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
    for (int v : cap.rim) centre += w.V.row(v);
    centre /= static_cast<double>(m);
    for (Eigen::Index k = 0; k < m; ++k)  // O's cap (rim k, rim k+1, centre), reversed for the part
      volume += w.V.row(cap.rim[k]).dot(centre.cross(w.V.row(cap.rim[(k + 1) % m])));
  }
  return volume > 0.0 ? PartKind::addition : PartKind::difference;
}

// The caps of one strip, domes scaled by `dome` (1: as the departures ask, 0: flat membranes).
void make_caps(const Working& w, const SurfaceGraph& graph, Accepted& a, bool poisson, double dome, double smooth,
               CapTemplate shape) {
  for (int s = 0; s < 2; ++s) a.caps[s].rim.assign(a.strip.boundaries[s].rbegin(), a.strip.boundaries[s].rend());
  a.fans = !poisson;
  const PartKind kind = part_kind(w, a);
  std::vector<char> strip_vertex(static_cast<size_t>(graph.vertex_count), 0);
  for (int f : a.strip.faces)
    for (int c = 0; c < 3; ++c) strip_vertex[w.F(f, c)] = 1;
  for (const auto& b : a.strip.boundaries)
    for (int v : b) strip_vertex[v] = 0;
  std::array<Eigen::RowVector3d, 2> centre;
  for (int s = 0; s < 2; ++s) {
    centre[s].setZero();
    for (int v : a.strip.boundaries[s]) centre[s] += w.V.row(v);
    centre[s] /= static_cast<double>(a.strip.boundaries[s].size());
  }
  const double gap = (centre[0] - centre[1]).norm();
  for (int s = 0; s < 2; ++s) {
    Cap& cap = a.caps[s];
    RowMatrixX3d rim(static_cast<Eigen::Index>(cap.rim.size()), 3);
    double radius = 0.0;
    for (size_t k = 0; k < cap.rim.size(); ++k) {
      rim.row(static_cast<Eigen::Index>(k)) = w.V.row(cap.rim[k]);
      radius = std::max(radius, (w.V.row(cap.rim[k]) - centre[s]).norm());
    }
    if (!poisson) {
      cap.shape = cone_cap(rim);
      continue;
    }
    const RowMatrixX3d leave = departures(w, graph, cap.rim, strip_vertex, kind, smooth);
    // a dome toward the other cap stays within a third of the gap; one away from it within the rim's radius
    const bool toward = leave.colwise().sum().dot(centre[1 - s] - centre[s]) > 0.0;
    cap.shape = poisson_cap(rim, leave, toward ? 0.3 * gap : radius, dome, shape);
  }
}

// Mean dihedral across a cap's rim: per rim edge, the angle between the normals of the surface's face on it (the one
// outside the strip) and the cap's face on it.
double rim_dihedral(const Working& w, const SurfaceGraph& graph, const std::vector<char>& in_strip, const Cap& cap) {
  const int m = static_cast<int>(cap.rim.size());
  const RowMatrixX3d& P = cap.shape.positions;
  const RowMatrixX3i& C = cap.shape.faces;
  std::vector<int> cap_face(static_cast<size_t>(m), -1);  // per rim edge k (rim[k] to rim[k + 1]): the cap's face on it
  for (Eigen::Index f = 0; f < C.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int i = C(f, c), j = C(f, (c + 1) % 3);
      if (i >= m || j >= m) continue;
      if (j == (i + 1) % m) cap_face[i] = static_cast<int>(f);
      if (i == (j + 1) % m) cap_face[j] = static_cast<int>(f);
    }
  const auto unit_normal = [](const Eigen::RowVector3d& a, const Eigen::RowVector3d& b, const Eigen::RowVector3d& c) {
    const Eigen::RowVector3d n = (b - a).cross(c - a);
    return n.norm() > 0.0 ? Eigen::RowVector3d(n.normalized()) : Eigen::RowVector3d::Zero();
  };
  double sum = 0.0;
  int count = 0;
  for (int k = 0; k < m; ++k) {
    const int e = find_edge(graph, cap.rim[k], cap.rim[(k + 1) % m]);
    if (e < 0 || cap_face[k] < 0) continue;
    int surface = -1, outside = 0;  // an edge with the strip on neither side has no one surface face to compare
    for (int f : graph.edge_faces[e])
      if (f >= 0 && !in_strip[f]) surface = f, ++outside;
    if (outside != 1) continue;
    const Eigen::RowVector3d n0 =
        unit_normal(w.V.row(w.F(surface, 0)), w.V.row(w.F(surface, 1)), w.V.row(w.F(surface, 2)));
    const int f = cap_face[k];
    const Eigen::RowVector3d n1 = unit_normal(P.row(C(f, 0)), P.row(C(f, 1)), P.row(C(f, 2)));
    sum += std::acos(std::clamp(n0.dot(n1), -1.0, 1.0));
    ++count;
  }
  return count > 0 ? sum / count : 0.0;
}

// The working surface with the accepted strips replaced by their caps, and the negative part of each.
// The negative part of one accepted handle: its strip and its two caps (their faces against O's), oriented outward.
Part make_part(const Working& w, const Accepted& a) {
  Part part;
  std::unordered_map<int, int> local;  // working vertex -> part vertex
  std::vector<Eigen::RowVector3d> pv;
  const auto part_vertex = [&](int v) {
    const auto [it, fresh] = local.emplace(v, static_cast<int>(pv.size()));
    if (fresh) {
      pv.push_back(w.V.row(v));
      part.origin.push_back(w.origin[v]);
    }
    return it->second;
  };
  std::vector<std::array<int, 3>> pf;
  for (int f : a.strip.faces) pf.push_back({part_vertex(w.F(f, 0)), part_vertex(w.F(f, 1)), part_vertex(w.F(f, 2))});
  for (const Cap& c : a.caps) {
    const int m = c.shape.boundary;
    const int first = static_cast<int>(pv.size());
    for (Eigen::Index k = m; k < c.shape.positions.rows(); ++k) {
      pv.push_back(c.shape.positions.row(k));
      part.origin.push_back(-1);
    }
    for (Eigen::Index f = 0; f < c.shape.faces.rows(); ++f) {
      std::array<int, 3> corner{};
      for (int j = 0; j < 3; ++j) {
        const int l = c.shape.faces(f, j);
        corner[j] = l < m ? part_vertex(c.rim[l]) : first + l - m;
      }
      pf.push_back({corner[0], corner[2], corner[1]});  // against O's cap: the strip's side
    }
  }
  part.surface.positions.resize(static_cast<Eigen::Index>(pv.size()), 3);
  for (size_t v = 0; v < pv.size(); ++v) part.surface.positions.row(static_cast<Eigen::Index>(v)) = pv[v];
  part.surface.faces.resize(static_cast<Eigen::Index>(pf.size()), 3);
  for (size_t f = 0; f < pf.size(); ++f)
    part.surface.faces.row(static_cast<Eigen::Index>(f)) << pf[f][0], pf[f][1], pf[f][2];
  // strip + reversed caps face out of the strip's solid side: material (a union part) if that volume is positive,
  // air (the plug of a tunnel, a difference part) otherwise, then turned to face outward
  if (signed_volume(part.surface.positions, part.surface.faces) > 0.0) {
    part.kind = PartKind::addition;
  } else {
    part.kind = PartKind::difference;
    part.surface.faces.col(1).swap(part.surface.faces.col(2));
  }
  return part;
}

// The working surface with the accepted strips replaced by their caps, and the negative part of each.
Working assemble(const Working& w, const std::vector<Accepted>& accepted, std::vector<Part>& parts) {
  const Eigen::Index n = w.V.rows();
  std::vector<char> in_strip(static_cast<size_t>(w.F.rows()), 0), interior(static_cast<size_t>(n), 0);
  for (const Accepted& a : accepted) {
    for (int f : a.strip.faces) in_strip[f] = 1;
    for (int v : a.strip.interior_vertices) interior[v] = 1;
  }
  Working out;
  out.subdivisions = w.subdivisions;
  std::vector<int> index(static_cast<size_t>(n), -1);
  int kept = 0;
  for (Eigen::Index v = 0; v < n; ++v)
    if (!interior[v]) index[v] = kept++;
  Eigen::Index cap_interiors = 0, cap_faces = 0;
  for (const Accepted& a : accepted)
    for (const Cap& c : a.caps) {
      cap_interiors += c.shape.positions.rows() - c.shape.boundary;
      cap_faces += c.shape.faces.rows();
    }
  out.V.resize(kept + cap_interiors, 3);
  out.origin.assign(static_cast<size_t>(kept + cap_interiors), -1);
  out.capped.assign(static_cast<size_t>(kept + cap_interiors), 1);
  for (Eigen::Index v = 0; v < n; ++v)
    if (index[v] >= 0) {
      out.V.row(index[v]) = w.V.row(v);
      out.origin[index[v]] = w.origin[v];
      out.capped[index[v]] = w.capped[v];
    }
  Eigen::Index kept_faces = 0;
  for (Eigen::Index f = 0; f < w.F.rows(); ++f) kept_faces += in_strip[f] ? 0 : 1;
  out.F.resize(kept_faces + cap_faces, 3);
  Eigen::Index row = 0;
  for (Eigen::Index f = 0; f < w.F.rows(); ++f)
    if (!in_strip[f]) out.F.row(row++) << index[w.F(f, 0)], index[w.F(f, 1)], index[w.F(f, 2)];
  out.first_new_face = kept_faces;  // w itself passed the test (the input did, and every surface a round accepted)
  int next = kept;
  for (const Accepted& a : accepted) {
    for (const Cap& c : a.caps) {
      const int m = c.shape.boundary, first = next;
      for (Eigen::Index k = m; k < c.shape.positions.rows(); ++k) out.V.row(next++) = c.shape.positions.row(k);
      for (Eigen::Index f = 0; f < c.shape.faces.rows(); ++f) {
        std::array<int, 3> corner{};
        for (int j = 0; j < 3; ++j) {
          const int l = c.shape.faces(f, j);
          corner[j] = l < m ? index[c.rim[l]] : first + l - m;
        }
        out.F.row(row++) << corner[0], corner[1], corner[2];
      }
    }
    parts.push_back(make_part(w, a));
  }
  return out;
}

// Every triangle split in four at its edges' midpoints: the surface as a point set stays the same (each midpoint lies
// on its edge) and every vertex keeps its place, while strips on a coarse mesh (a voxel lattice's bars) get the
// triangles an annulus needs. A midpoint is inside a cap when either end of its edge is.
Working subdivide(const Working& w) {
  const SurfaceGraph graph = build_surface_graph(w.V, w.F);
  const Eigen::Index n = w.V.rows();
  Working out;
  out.subdivisions = w.subdivisions + 1;
  out.V.resize(n + graph.edge_count(), 3);
  out.V.topRows(n) = w.V;
  out.origin = w.origin;
  out.capped = w.capped;
  for (int e = 0; e < graph.edge_count(); ++e) {
    const int a = graph.edge_vertices[e][0], b = graph.edge_vertices[e][1];
    out.V.row(n + e) = 0.5 * (w.V.row(a) + w.V.row(b));
    out.origin.push_back(-1);
    out.capped.push_back(w.capped[a] || w.capped[b]);
  }
  out.F.resize(4 * w.F.rows(), 3);
  for (Eigen::Index f = 0; f < w.F.rows(); ++f) {
    std::array<int, 3> m;  // midpoint of side i (corner i -> corner i + 1)
    for (int i = 0; i < 3; ++i) m[i] = static_cast<int>(n) + graph.face_edges[f][i];
    out.F.row(4 * f) << w.F(f, 0), m[0], m[2];
    out.F.row(4 * f + 1) << m[0], w.F(f, 1), m[1];
    out.F.row(4 * f + 2) << m[2], m[1], w.F(f, 2);
    out.F.row(4 * f + 3) << m[0], m[1], m[2];
  }
  return out;
}

// The surfaces as one (vertices and faces one after another), leaving out `skip`; `origin`, if given, receives the
// joined vertices' origins.
TriangleSurface join(const std::vector<Working>& surfaces, size_t skip = SIZE_MAX, std::vector<int>* origin = nullptr) {
  TriangleSurface out;
  Eigen::Index nv = 0, nf = 0;
  for (size_t i = 0; i < surfaces.size(); ++i)
    if (i != skip) nv += surfaces[i].V.rows(), nf += surfaces[i].F.rows();
  out.positions.resize(nv, 3);
  out.faces.resize(nf, 3);
  nv = nf = 0;
  for (size_t i = 0; i < surfaces.size(); ++i) {
    if (i == skip) continue;
    const Working& w = surfaces[i];
    out.positions.middleRows(nv, w.V.rows()) = w.V;
    out.faces.middleRows(nf, w.F.rows()) = w.F.array() + static_cast<int>(nv);
    if (origin) origin->insert(origin->end(), w.origin.begin(), w.origin.end());
    nv += w.V.rows(), nf += w.F.rows();
  }
  return out;
}

// Whether two distinct vertices, one of them new (`fresh`: a cap's, not the input's), lie within kTouching of each
// other (the working frame's diagonal is about 1): the surface then touches itself to within rounding, which the
// exact test may pass while the same surface moved back to the input's units (where two caps' vertices can round to
// one point) does not. Pairs of input vertices are the input's own business.
constexpr double kTouching = 1e-12;

bool touches_itself(const RowMatrixX3d& V, const std::vector<char>& fresh) {
  struct CellHash {
    size_t operator()(const std::array<std::int64_t, 3>& c) const {
      return static_cast<size_t>(c[0] * 73856093LL ^ c[1] * 19349663LL ^ c[2] * 83492791LL);
    }
  };
  constexpr double cell = 1e3 * kTouching;  // a vertex's neighbours within kTouching lie in its cell or the next
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<Eigen::Index>, CellHash> cells;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const std::array<std::int64_t, 3> c = {static_cast<std::int64_t>(std::floor(V(v, 0) / cell)),
                                           static_cast<std::int64_t>(std::floor(V(v, 1) / cell)),
                                           static_cast<std::int64_t>(std::floor(V(v, 2) / cell))};
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == cells.end()) continue;
          for (Eigen::Index u : it->second)
            if ((fresh[static_cast<size_t>(u)] || fresh[static_cast<size_t>(v)]) &&
                (V.row(u) - V.row(v)).norm() <= kTouching)
              return true;
        }
    cells[c].push_back(v);
  }
  return false;
}

// Whether the surface intersects or touches itself or the other components' surfaces. The other components and the
// surface's faces before its first new one are free of intersections among themselves (they passed this test, or the
// input's), so only pairs with a new face are looked for.
bool intersects(const Working& surface, const TriangleSurface& others) {
  const Eigen::Index n = others.positions.rows();
  std::vector<char> fresh(static_cast<size_t>(n + surface.V.rows()), 0);
  for (size_t v = 0; v < surface.origin.size(); ++v) fresh[static_cast<size_t>(n) + v] = surface.origin[v] < 0;
  RowMatrixX3d V(n + surface.V.rows(), 3);
  RowMatrixX3i F(others.faces.rows() + surface.F.rows(), 3);  // the other components first: the new faces last
  V << others.positions, surface.V;
  F << others.faces, surface.F.array() + static_cast<int>(n);
  return touches_itself(V, fresh) || intersecting_faces(V, F, others.faces.rows() + surface.first_new_face)[0] >= 0;
}

// Rounds cycle through the loop variants (tunnel or handle loops first, smoothed or not): a round of each without
// progress is an idle spell.
constexpr int kVariants = 4;

// Per vertex: on a cap or on one of a cap's faces (loops keep off these, see remove_round).
std::vector<char> near_caps(const Working& w, const std::vector<char>& capped) {
  std::vector<char> near(capped.begin(), capped.end());
  for (Eigen::Index f = 0; f < w.F.rows(); ++f)
    if (capped[w.F(f, 0)] || capped[w.F(f, 1)] || capped[w.F(f, 2)])
      for (int c = 0; c < 3; ++c) near[w.F(f, c)] = 1;
  return near;
}

// The round's loop variant: tunnel loops first in even rounds (if asked), handle loops first in odd ones (where a
// tunnel's caps cannot be placed, e.g. a knotted tube's longitude spans no disk outside it, the tube is cut instead);
// every other pair of rounds without min-cut smoothing (a smoothed loop follows creases, where the strip around it
// can bend across its own caps).
HandleLoopOptions round_loop_options(const HandleLoopOptions& asked, int round) {
  HandleLoopOptions o = asked;
  o.prefer_tunnels = asked.prefer_tunnels && round % 2 == 0;
  o.prefer_handles = asked.prefer_tunnels && round % 2 == 1;
  o.smoothing = asked.smoothing && round % 4 < 2;
  return o;
}

// Where loops went that could not take their handle off once the rounds had escalated to their last means (no
// strip grew around them, or every cap attempt failed): their vertices' positions, which subdivisions keep. Later
// rounds keep loops off these vertices, so such a handle is tried along another loop rather than the same one
// again: on crowded surfaces (a hole grid a voxel between holes, whose late loops cross earlier caps) the first loop
// of the last handles can wind between caps where no strip and no pair of caps fits, while another loop of the same
// handle takes it off.
struct FailedLoops {
  std::set<std::array<double, 3>> at;
  void add(const Working& w, const std::vector<int>& loop) {
    for (int v : loop) at.insert({w.V(v, 0), w.V(v, 1), w.V(v, 2)});
  }
  // per vertex of w: on a loop that failed
  std::vector<char> vertices(const Working& w) const {
    std::vector<char> on(static_cast<size_t>(w.V.rows()), 0);
    if (at.empty()) return on;
    for (Eigen::Index v = 0; v < w.V.rows(); ++v) on[v] = at.count({w.V(v, 0), w.V(v, 1), w.V(v, 2)}) > 0;
    return on;
  }
};

// A strip per loop, clear of caps and of the round's other strips and their neighbours (caps of one round never
// share a vertex or an edge); a loop that cannot have one waits, and goes to `failed` (if given) when it cannot have
// one even without the round's other strips.
std::vector<Accepted> grow_round_strips(const Working& w, const SurfaceGraph& graph, std::vector<HandleLoop>& loops,
                                        const std::vector<char>& capped, const std::vector<char>& near_cap,
                                        const StripOptions& options, std::vector<std::string>& failures,
                                        FailedLoops* failed) {
  std::vector<char> taken(capped.begin(), capped.end());
  std::vector<Accepted> accepted;
  for (HandleLoop& loop : loops) {
    if (std::any_of(loop.vertices.begin(), loop.vertices.end(), [&](int v) { return taken[v] || near_cap[v]; }))
      continue;
    std::string why;
    HandleStrip strip = grow_handle_strip(w.V, w.F, graph, loop.vertices, taken, options, &why);
    if (strip.faces.empty()) {
      failures.push_back(why);
      // failed for good only if it fails without the round's other strips too (else it waits for a later round)
      std::string alone;
      if (failed && (accepted.empty() ||
                     grow_handle_strip(w.V, w.F, graph, loop.vertices, capped, options, &alone).faces.empty()))
        failed->add(w, loop.vertices);
      continue;
    }
    for (int f : strip.faces)
      for (int c = 0; c < 3; ++c) {
        const int v = w.F(f, c);
        taken[v] = 1;
        for (int j = graph.vertex_edge_start[v]; j < graph.vertex_edge_start[v + 1]; ++j)
          taken[graph.other_vertex(graph.vertex_edges[j], v)] = 1;
      }
    accepted.push_back({std::move(loop), std::move(strip), {}});
  }
  return accepted;
}

// Cap attempts, in order: (turn towards the surface's continuation, dome scale): smooth caps first, then ones that
// clear the strip better; all of them on the round template (its rings follow a round hole smoothly), then, once
// rounds of every loop variant have found no caps that way, also through earlier caps, on the hole's outline (which
// cannot fold however long or bent the hole: a fine mesh's narrow strips), and last flat centroid fans (the caps of
// `poisson = false`): a rim that zigzags along a long, coarse tunnel (sliver faces many times longer than the tunnel
// is wide) can bend every stitched membrane into the strip, where the fan's straight spokes still clear it.
constexpr std::array<std::array<double, 2>, 6> kCapAttempts{
    {{0.8, 1.0}, {0.5, 1.0}, {0.0, 1.0}, {0.0, 0.5}, {0.0, 0.25}, {0.0, 0.0}}};
constexpr std::array<CapTemplate, 2> kCapTemplates{CapTemplate::round, CapTemplate::outline};

struct CapPlacer {
  const Working& w;
  const SurfaceGraph& graph;
  const HandleRemovalOptions& options;
  bool outline = false;  // the outline template's attempts too
  bool fans = false;     // then flat fans (the only caps without options.poisson)
  int poisson_levels() const {
    return options.poisson ? static_cast<int>((outline ? kCapTemplates.size() : 1) * kCapAttempts.size()) : 0;
  }
  int levels() const { return poisson_levels() + (fans || !options.poisson ? 1 : 0); }
  bool fans_at(int level) const { return level >= poisson_levels(); }
  void caps_at(Accepted& a, int level) const {
    if (fans_at(level)) {
      make_caps(w, graph, a, false, 0.0, 0.0, CapTemplate::round);
      return;
    }
    const size_t attempt = static_cast<size_t>(level) % kCapAttempts.size();
    make_caps(w, graph, a, true, kCapAttempts[attempt][1], kCapAttempts[attempt][0],
              kCapTemplates[static_cast<size_t>(level) / kCapAttempts.size()]);
  }
  // the part is a closed sphere free of self-intersections
  bool part_passes(const Accepted& a, std::string& why) const {
    const Part part = make_part(w, a);
    if (!is_closed_sphere(part.surface.positions, part.surface.faces, why)) return false;
    if (self_intersects(part.surface.positions, part.surface.faces)) return why = "it intersects itself", false;
    return true;
  }
};

// Per handle the first cap attempt whose part passes, with the strip as grown, then narrower ones (caps closer to the
// loop, where the surface is closer to a tube; each within the strip as grown, so it stays clear of the round's
// others). Returns the handles that found one, each with its attempt in `level`.
std::vector<Accepted> place_caps(const CapPlacer& placer, std::vector<Accepted>& accepted,
                                 const std::vector<char>& capped, std::vector<int>& level,
                                 std::vector<std::string>& failures, FailedLoops* failed) {
  std::vector<Accepted> candidates;
  for (Accepted& a : accepted) {
    std::string why;
    bool found = false;
    const std::vector<int> grown = a.strip.faces;
    for (int narrower = 0; narrower < 3 && !found; ++narrower) {
      if (narrower > 0) {
        StripOptions strip_options = placer.options.strip;
        strip_options.growth_steps *= std::pow(0.5, narrower);
        HandleStrip strip =
            grow_handle_strip(placer.w.V, placer.w.F, placer.graph, a.loop.vertices, capped, strip_options, &why);
        if (strip.faces.empty() || strip.faces == a.strip.faces ||
            !std::includes(grown.begin(), grown.end(), strip.faces.begin(), strip.faces.end()))
          continue;
        a.strip = std::move(strip);
      }
      for (int l = 0; l < placer.levels() && !found; ++l) {
        placer.caps_at(a, l);
        if ((found = placer.part_passes(a, why))) {
          candidates.push_back(a);
          level.push_back(l);
        }
      }
    }
    if (!found) {
      failures.push_back("the negative part of a handle is not a closed sphere free of self-intersections: " + why);
      if (failed) failed->add(placer.w, a.loop.vertices);
    }
  }
  return candidates;
}

// The candidates whose caps keep O free of self-intersections (and clear of the other components): all at once if
// they do together, else handle by handle, each at the first of its remaining attempts that keeps O clear.
std::vector<Accepted> choose_compatible(const CapPlacer& placer, std::vector<Accepted>& candidates,
                                        const std::vector<int>& level, const TriangleSurface& others,
                                        std::vector<std::string>& failures) {
  std::vector<Part> unused;
  if (!intersects(assemble(placer.w, candidates, unused), others)) return std::move(candidates);
  std::vector<Accepted> chosen;
  for (size_t i = 0; i < candidates.size(); ++i) {
    bool placed = false;
    for (int l = level[i]; l < placer.levels() && !placed; ++l) {
      std::string why;
      placer.caps_at(candidates[i], l);
      if (!placer.part_passes(candidates[i], why)) continue;
      std::vector<Accepted> trial(chosen);
      trial.push_back(candidates[i]);
      unused.clear();
      if (!intersects(assemble(placer.w, trial, unused), others)) chosen = std::move(trial), placed = true;
    }
    if (!placed) failures.push_back("the caps of a handle make the positive mesh intersect itself");
  }
  return chosen;
}

// What the result reports of one removed handle.
RemovedHandle describe(const Working& w, const SurfaceGraph& graph, const std::vector<char>& in_strip,
                       const Accepted& a, PartKind kind, int component, int round) {
  RemovedHandle info;
  info.component = component;
  info.round = round;
  for (int v : a.loop.vertices) info.loop.push_back(w.origin[v]);
  info.loop_kind = a.loop.kind;
  info.kind = kind;
  info.strip_faces = static_cast<int>(a.strip.faces.size());
  info.growth_distance = a.strip.growth_distance;
  info.smoothed_faces = a.strip.smoothed_faces;
  info.fan_caps = a.fans;
  for (int s = 0; s < 2; ++s) {
    info.rim_vertices[s] = a.caps[s].shape.boundary;
    info.cap_vertices += static_cast<int>(a.caps[s].shape.positions.rows()) - a.caps[s].shape.boundary;
    info.bulge = std::max(info.bulge, a.caps[s].shape.bulge);
    info.rim_dihedral += 0.5 * rim_dihedral(w, graph, in_strip, a.caps[s]);
    Cap fan = a.caps[s];
    fan.shape = cone_cap(fan.shape.positions.topRows(fan.shape.boundary));
    info.fan_rim_dihedral += 0.5 * rim_dihedral(w, graph, in_strip, fan);
  }
  return info;
}

// What a component's rounds may do once rounds of every loop variant have removed nothing, in order: loops over
// earlier caps, then the outline template's caps too, then flat fans where no stitched cap passes (then subdivision,
// counted apart, for strips that cannot be grown).
enum class Escalation { none, through_caps, outline_caps, fan_caps };

// One round on the working surface: loops, strips clear of each other, caps; the surface with them removed. Loops
// keep off caps and their rims (a loop through a rim would grow its strip into the cap's faces), unless
// `through_caps`: where handles are left that no loop off the caps can cut (a bar cut off between two holes makes its
// caps part of the merged hole's wall), loops and strips may run over earlier caps; the parts then overlap earlier
// ones and make S again only undone in reverse order (`crossed_caps`). `strips_failed` is set when a loop could have no
// strip, `caps_failed` when a grown strip found no caps that pass.
int remove_round(Working& w, const TriangleSurface& others, int component, int round, Escalation escalation,
                 const HandleRemovalOptions& options, std::vector<Part>& parts, std::vector<std::string>& failures,
                 FailedLoops& failed, Findings& findings, bool& crossed_caps, bool& strips_failed, bool& caps_failed,
                 ShortCycleMemo& memo) {
  const SurfaceGraph graph = build_surface_graph(w.V, w.F);
  const std::vector<char> no_caps(w.capped.size(), 0);
  const bool through_caps = escalation >= Escalation::through_caps;
  const std::vector<char>& capped = through_caps ? no_caps : w.capped;
  const std::vector<char> near_cap = near_caps(w, capped);
  const std::vector<char> on_failed = failed.vertices(w);
  // before the last escalation a failed loop may still come off by its means (other loop variants, loops over caps,
  // the outline template), so only failures at the last one are kept
  FailedLoops* record = escalation >= Escalation::outline_caps ? &failed : nullptr;
  std::vector<char> blocked_edges(static_cast<size_t>(graph.edge_count()), 0);
  for (int e = 0; e < graph.edge_count(); ++e) {
    const int a = graph.edge_vertices[e][0], b = graph.edge_vertices[e][1];
    blocked_edges[e] = near_cap[a] || near_cap[b] || on_failed[a] || on_failed[b];
  }
  HandleLoops loops = handle_loops(w.V, w.F, graph, round_loop_options(options.loops, round), blocked_edges,
                                   options.reuse_short_cycles ? &memo : nullptr);
  add_timings(findings.timings, loops.timings);

  Stopwatch clock(findings.timings);
  const size_t failures_before = failures.size();
  std::vector<Accepted> accepted =
      grow_round_strips(w, graph, loops.loops, capped, near_cap, options.strip, failures, record);
  strips_failed = strips_failed || failures.size() > failures_before;
  const CapPlacer placer{w, graph, options, escalation >= Escalation::outline_caps, escalation >= Escalation::fan_caps};
  std::vector<int> level;
  const size_t grown = accepted.size();
  std::vector<Accepted> candidates = place_caps(placer, accepted, capped, level, failures, record);
  accepted = choose_compatible(placer, candidates, level, others, failures);
  caps_failed = caps_failed || accepted.size() < grown;
  if (accepted.empty()) return 0;

  std::vector<Part> round_parts;
  Working next = assemble(w, accepted, round_parts);
  std::vector<char> in_strip(static_cast<size_t>(w.F.rows()), 0);
  for (const Accepted& a : accepted)
    for (int f : a.strip.faces) {
      in_strip[f] = 1;
      for (int c = 0; c < 3; ++c) crossed_caps = crossed_caps || w.capped[w.F(f, c)];
    }
  for (size_t i = 0; i < accepted.size(); ++i) {
    round_parts[i].info = describe(w, graph, in_strip, accepted[i], round_parts[i].kind, component, round);
    parts.push_back(std::move(round_parts[i]));
  }
  clock.lap("strips and caps");
  w = std::move(next);
  return static_cast<int>(accepted.size());
}

RowMatrixX3d to_input_units(const RowMatrixX3d& V, const Frame& frame) {
  RowMatrixX3d out(V.rows(), 3);
  for (Eigen::Index v = 0; v < V.rows(); ++v) out.row(v) = frame.centre + (V.row(v) * frame.half_diagonal) * 2.0;
  return out;
}

int closed_genus(const TriangleSurface& s) {
  const SurfaceGraph graph = build_surface_graph(s.positions, s.faces);
  return (2 * face_components(graph) - euler_characteristic(graph)) / 2;
}

// S as the rounds left it refined: each component subdivided as often as its rounds did. The same point set as S (every
// midpoint lies on its edge, to the rounding of its coordinates) made of the triangles the reconstruction is made of,
// so the distance check below finds them shared instead of sampling every face of both.
TriangleSurface refined_input(const std::vector<Working>& inputs, const std::vector<Working>& done) {
  std::vector<Working> refined = inputs;
  for (size_t c = 0; c < refined.size(); ++c)
    while (refined[c].subdivisions < done[c].subdivisions) refined[c] = subdivide(refined[c]);
  return join(refined);
}

// Parts over no earlier round's caps commute with each other: the unions, then the differences (so the Booleans meet
// long runs of one kind, which they apply together). Otherwise the parts undone last are removed first: each round's
// parts were cut from the surface the earlier rounds left.
std::vector<int> boolean_order(const std::vector<Part>& parts, bool overlapping) {
  std::vector<int> order;
  for (size_t i = parts.size(); i-- > 0;) order.push_back(static_cast<int>(i));
  if (!overlapping)
    std::stable_partition(order.begin(), order.end(), [&](int i) { return parts[i].kind == PartKind::addition; });
  return order;
}

// (O ∪ unions) − differences against S (`refined`, as refined_input makes it), in the normalised frame (S's
// diagonal is 1), the parts in `order`.
Reconstruction reconstruct(const TriangleSurface& refined, const TriangleSurface& positive,
                           const std::vector<Part>& parts, const std::vector<int>& order, int genus) {
  Reconstruction r;
  r.computed = true;
  std::vector<SolidStep> steps;
  for (const int i : order) steps.push_back({parts[i].surface, parts[i].kind == PartKind::addition, i});
  const BooleanResult solid = solid_combination(positive, steps);
  if (!solid.ok) {
    r.error = solid.error;
    return r;
  }
  r.genus = closed_genus(solid.surface);
  r.hausdorff_ratio = hausdorff_distance(solid.surface, refined, 0.004);
  r.ok = r.genus == genus && r.hausdorff_ratio <= 0.005;
  if (!r.ok)
    r.error = r.genus != genus
                  ? "the reconstruction has genus " + std::to_string(r.genus) + ", not " + std::to_string(genus)
                  : "the reconstruction lies " + std::to_string(100.0 * r.hausdorff_ratio) +
                        "% of the diagonal from the surface";
  return r;
}

// How a message names face f of the joined components (`input_face`: per face, its input face; -1 on a hole's cone).
std::string face_name(const std::vector<int>& input_face, int f) {
  return input_face[f] >= 0 ? "input face " + std::to_string(input_face[f]) : std::string("a hole's cone");
}

// Flips the edges that make w's degenerate faces (collinear corners, in the working frame or in input units: the
// pieces are returned in input units, where the Booleans that make S again run too) proper triangles; refuses a face
// no flip mends. `input_face`: per face of w, its input face (a flipped pair takes the input face it lies in).
// Returns the flips.
int mend_degenerate_faces(Working& w, const Frame& frame, std::vector<int>& input_face, int& first) {
  const DegenerateFlips flips = genusmap::flip_degenerate_faces({w.V, to_input_units(w.V, frame)}, w.F, &input_face);
  if (flips.unresolved >= 0)
    throw std::invalid_argument(face_name(input_face, flips.unresolved) +
                                " is degenerate (two of its corners coincide, or its corners are collinear and no "
                                "edge flip mends it): the Booleans that make the surface again from its pieces need "
                                "every face to span a triangle (dissolve or re-triangulate it)");
  if (flips.flips > 0 && first < 0) first = flips.first;
  return flips.flips;
}

// Every component as a working surface facing outward (inside and outside decide which parts are air and which
// material), with its genus, its holes closed by cones (`fill_holes`; else refused) and degenerate faces flipped
// away; refuses non-orientable components. Appends to `input_face` each face's input face (-1: a hole's cone),
// component by component.
std::vector<Working> closed_components(const Mesh& mesh, bool fill_holes, std::vector<int>& genus,
                                       HandleRemovalResult& result, std::vector<int>& input_face) {
  std::vector<Working> surfaces;
  int inward = 0, flips = 0, first_flip = -1, capped = 0, first_capped = -1;
  for (int c = 0; c < mesh.surface.component_count(); ++c) {
    if (!mesh.surface.component_orientable[c])
      throw std::invalid_argument("component " + std::to_string(c) + " is not orientable: it has no inside and " +
                                  "outside, so its handles cannot be filled or cut off");
    const Submesh sub = component_submesh(mesh, c);
    const SurfaceGraph graph = build_surface_graph(sub.positions, sub.faces);
    const std::vector<std::vector<int>> holes = boundary_loops(graph);
    if (!holes.empty() && !fill_holes)
      throw std::invalid_argument("component " + std::to_string(c) + " has " + std::to_string(holes.size()) +
                                  " hole(s) (the first at input vertex " +
                                  std::to_string(mesh.surface.vertex_origin[sub.mesh_vertex[holes[0][0]]]) +
                                  "): handle removal needs closed surfaces (or its holes filled)");
    genus.push_back((2 - euler_characteristic(graph) - static_cast<int>(holes.size())) / 2);
    result.genus += genus.back();
    Working w{sub.positions, sub.faces,
              std::vector<int>(sub.mesh_vertex.data(), sub.mesh_vertex.data() + sub.mesh_vertex.size()),
              std::vector<char>(static_cast<size_t>(sub.positions.rows()), 0)};
    std::vector<int> faces(static_cast<size_t>(sub.faces.rows()));
    for (Eigen::Index f = 0; f < sub.faces.rows(); ++f) faces[f] = mesh.surface.face_origin[sub.mesh_face[f]];
    if (!holes.empty()) {
      // the cones' apexes are caps: no loop or strip is drawn over them, so the cones stay on O
      FilledSurface filled = cap_holes(sub.positions, sub.faces, holes);
      w.V = std::move(filled.positions);
      w.F = std::move(filled.faces);
      w.origin.resize(static_cast<size_t>(w.V.rows()), -1);
      w.capped.resize(static_cast<size_t>(w.V.rows()), 1);
      faces.resize(static_cast<size_t>(w.F.rows()), -1);
      if (first_capped < 0) first_capped = c;
      capped += static_cast<int>(holes.size());
    }
    if (signed_volume(w.V, w.F) < 0.0) {
      w.F.col(1).swap(w.F.col(2));
      ++inward;
    }
    flips += mend_degenerate_faces(w, mesh.frame, faces, first_flip);
    input_face.insert(input_face.end(), faces.begin(), faces.end());
    surfaces.push_back(std::move(w));
  }
  if (capped > 0)
    result.findings.repairs.push_back({"holes_capped", capped, first_capped,
                                       std::to_string(capped) +
                                           " hole(s) closed by a cone (a fan to the centroid of the rim) for the "
                                           "handle removal; the cones stay on the positive mesh (first in component " +
                                           std::to_string(first_capped) + ")"});
  if (flips > 0)
    result.findings.repairs.push_back(
        {"flipped_degenerate_edge", flips, first_flip,
         "flipped " + std::to_string(flips) +
             " edge(s) so that no face has collinear corners (each degenerate face and its neighbour became two "
             "triangles over the same points); first: input face " +
             std::to_string(first_flip)});
  if (inward > 0)
    result.findings.repairs.push_back({"turned_inside_out", inward, -1,
                                       std::to_string(inward) + " component(s) faced inward: the pieces face outward "
                                                                "(their faces run the other way round)"});
  return surfaces;
}

// Rounds on one component until its handles are gone: they go on while they remove handles; each idle spell (every
// loop variant without progress) escalates (see Escalation): loops cross earlier caps from then on, caps follow the
// hole's outline, fans close what no stitched cap can, and last a coarse mesh is subdivided.
// Throws naming the component if handles are left.
void remove_component_handles(Working& w, const TriangleSurface& others, int component, int genus,
                              const HandleRemovalOptions& options, std::vector<Part>& parts,
                              HandleRemovalResult& result, double progress_from, double progress_share) {
  std::vector<std::string> failures;
  FailedLoops failed;
  int left = genus, idle = 0, subdivisions = 0;
  bool strips_failed = false, caps_failed = false;  // in the current idle spell
  ShortCycleMemo memo;                              // rounds that take nothing off draw loops on the same surface again
  Escalation escalation = Escalation::none;
  const size_t first_part = parts.size();
  const int max_rounds = genus + kVariants * (options.max_subdivisions + 4);
  for (int round = 0; round < max_rounds && left > 0 && idle < kVariants; ++round) {
    report_progress(options.progress, progress_from + progress_share * (genus - left) / genus, "removing handles");
    const int removed = remove_round(w, others, component, round, escalation, options, parts, failures, failed,
                                     result.findings, result.overlapping, strips_failed, caps_failed, memo);
    left -= removed;
    idle = removed > 0 ? 0 : idle + 1;
    if (removed > 0) strips_failed = caps_failed = false;
    if (idle < kVariants) continue;
    // Fans next where stitched caps were what failed, or once subdivision is spent; a spell whose strips could not
    // even be grown subdivides first. Once fans are tried, only strips that could not be grown make subdivision
    // worth its cost: where caps alone failed, the pass ends (the caller's next pass draws every cap as a fan).
    const bool may_fan = options.poisson && escalation == Escalation::outline_caps;
    const bool can_subdivide = subdivisions < options.max_subdivisions && w.F.rows() < options.subdivide_below &&
                               (escalation < Escalation::fan_caps || strips_failed);
    if (escalation < Escalation::outline_caps || (may_fan && (caps_failed || !can_subdivide))) {
      escalation = static_cast<Escalation>(static_cast<int>(escalation) + 1);
      if (escalation == Escalation::fan_caps) failed = FailedLoops();  // loops no stitched cap closed may take fans
      idle = 0;
      strips_failed = caps_failed = false;
    } else if (can_subdivide) {
      w = subdivide(w);
      // the parts taken so far are split the same way, so that their caps and rims stay the same triangles, to the
      // bit, as the positive mesh's (the Booleans then meet coincident faces, not near-coincident ones)
      for (size_t i = first_part; i < parts.size(); ++i) {
        Working piece = subdivide({parts[i].surface.positions, parts[i].surface.faces, parts[i].origin,
                                   std::vector<char>(parts[i].origin.size(), 0)});
        parts[i].surface = {std::move(piece.V), std::move(piece.F)};
        parts[i].origin = std::move(piece.origin);
      }
      ++subdivisions;
      idle = 0;
      strips_failed = caps_failed = false;
    }
  }
  if (left > 0 && idle < kVariants)
    failures.insert(failures.begin(), "the rounds ran out: " + std::to_string(max_rounds));
  if (subdivisions > 0)
    result.findings.repairs.push_back(
        {"subdivided_for_strips", subdivisions, component,
         "component " + std::to_string(component) + " was subdivided " + std::to_string(subdivisions) +
             " time(s) (each triangle split in four at its edge midpoints, every vertex in place) so that the "
             "strips of crowded handles could be grown"});
  std::string why;
  if (left > 0 || !is_closed_sphere(w.V, w.F, why))
    throw std::runtime_error("component " + std::to_string(component) + ": " +
                             std::to_string(genus - std::max(left, 0)) + " of its " + std::to_string(genus) +
                             " handles could be removed" +
                             (failures.empty() ? std::string() : " (last: " + failures.back() + ")") +
                             (why.empty() ? std::string() : "; the positive mesh " + why));
}

// The same surface with its vertices numbered otherwise (pass 1: the other way round; pass 2: from the middle on),
// which gives every path and strip other tie-breaks.
Working renumbered(const Working& w, int pass) {
  const int n = static_cast<int>(w.V.rows());
  std::vector<int> to(static_cast<size_t>(n));  // old vertex -> new
  for (int v = 0; v < n; ++v) to[v] = pass == 1 ? n - 1 - v : (v + n / 2) % n;
  Working r{RowMatrixX3d(n, 3), RowMatrixX3i(w.F.rows(), 3), std::vector<int>(static_cast<size_t>(n)),
            std::vector<char>(static_cast<size_t>(n)), w.subdivisions};
  for (int v = 0; v < n; ++v) {
    r.V.row(to[v]) = w.V.row(v);
    r.origin[to[v]] = w.origin[v];
    r.capped[to[v]] = w.capped[v];
  }
  for (Eigen::Index f = 0; f < w.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) r.F(f, c) = to[w.F(f, c)];
  return r;
}

// remove_component_handles, again on the surface renumbered while handles are left (up to kNumberings passes): on
// crowded surfaces whether the last handles' loops find room is a matter of tie-breaks (a hole grid a voxel between
// holes, turned and moved far from the origin, keeps one handle in about one case in fifty). Each pass starts afresh,
// with the progress kept from going back; if every pass fails, the first one's reason is reported.
constexpr int kNumberings = 3;

void remove_handles_of(Working& w, const TriangleSurface& others, int component, int genus,
                       const HandleRemovalOptions& options, std::vector<Part>& parts, HandleRemovalResult& result,
                       double progress_from, double progress_share) {
  const Working input = w;
  const size_t first_part = parts.size(), repairs = result.findings.repairs.size();
  const bool overlapping = result.overlapping;
  double reached = 0.0;
  HandleRemovalOptions watched = options;
  if (options.progress)
    watched.progress = [&](double fraction, const std::string& stage) {
      reached = std::max(reached, fraction);
      return options.progress(reached, stage);
    };
  std::string first_failure;
  // After the numberings, where Poisson caps were asked for, one pass with flat fans for every cap: an earlier
  // handle's stitched caps can fill the room a later handle's caps need (long coarse tunnels side by side), where
  // fans, which keep to the plane of their rims, leave it.
  const int passes = kNumberings + (options.poisson ? 1 : 0);
  for (int pass = 0; pass < passes; ++pass) {
    if (pass > 0) {
      w = pass < kNumberings ? renumbered(input, pass) : input;
      parts.resize(first_part);
      result.findings.repairs.resize(repairs);
      result.overlapping = overlapping;
    }
    if (pass == kNumberings) watched.poisson = false;
    try {
      remove_component_handles(w, others, component, genus, watched, parts, result, progress_from, progress_share);
      return;
    } catch (const Cancelled&) {
      throw;
    } catch (const std::runtime_error& failure) {
      if (pass == 0) first_failure = failure.what();
    }
  }
  throw std::runtime_error(first_failure);
}

// The pieces in input units, and per mesh vertex its piece and row (the positive first: a rim vertex lies on both).
void store_pieces(const Mesh& mesh, const TriangleSurface& positive, std::vector<Part>& parts,
                  HandleRemovalResult& result) {
  result.vertex_piece = VectorXi::Constant(mesh.vertex_count(), -1);
  result.vertex_row = VectorXi::Constant(mesh.vertex_count(), -1);
  const auto place = [&](int vertex, int piece, int row) {
    if (vertex < 0 || result.vertex_piece[vertex] >= 0) return;
    result.vertex_piece[vertex] = piece;
    result.vertex_row[vertex] = row;
  };
  for (Eigen::Index v = 0; v < result.positive_origin.size(); ++v)
    place(result.positive_origin[v], 0, static_cast<int>(v));
  result.positive = {to_input_units(positive.positions, mesh.frame), positive.faces};
  for (size_t i = 0; i < parts.size(); ++i) {
    Part& p = parts[i];
    for (size_t v = 0; v < p.origin.size(); ++v) place(p.origin[v], static_cast<int>(i) + 1, static_cast<int>(v));
    p.info.growth_distance = mesh.frame.length(p.info.growth_distance);
    result.negatives.push_back({to_input_units(p.surface.positions, mesh.frame), p.surface.faces});
    result.negative_origin.push_back(
        Eigen::Map<const VectorXi>(p.origin.data(), static_cast<Eigen::Index>(p.origin.size())));
    result.kinds.push_back(p.kind);
    result.handles.push_back(std::move(p.info));
  }
}

// A surface that intersects itself: refused, naming two input faces that meet (`input_face`: per face of the
// components joined, its input face).
void refuse_self_intersections(const TriangleSurface& surface, const std::vector<int>& input_face) {
  const std::array<int, 2> pair = intersecting_faces(surface.positions, surface.faces);
  if (pair[0] < 0) return;
  throw std::invalid_argument("the surface intersects itself (" + face_name(input_face, pair[0]) + " and " +
                              face_name(input_face, pair[1]) +
                              " meet): it bounds no solid for the positive and negative meshes to make again (Booleans "
                              "need a surface free of self-intersections)");
}

// A warning counting the handles whose caps are flat fans although Poisson caps were asked for, naming the first
// (by its negative's index and an input vertex of its loop, the finding's example).
void warn_about_fans(HandleRemovalResult& result) {
  int fans = 0, first = -1, vertex = -1;
  for (size_t i = 0; i < result.handles.size(); ++i) {
    if (!result.handles[i].fan_caps) continue;
    if (first < 0) {
      first = static_cast<int>(i);
      for (int v : result.handles[i].loop)
        if (vertex < 0 && v >= 0) vertex = v;
    }
    ++fans;
  }
  if (fans == 0) return;
  result.findings.warnings.push_back(
      {"fan_caps", fans, vertex,
       std::to_string(fans) + " handle(s) closed by flat centroid fans instead of Poisson caps: no stitched cap on " +
           "their rims kept the pieces free of self-intersections (first: negative " + std::to_string(first) +
           (vertex >= 0 ? ", its loop through input vertex " + std::to_string(vertex) : std::string()) +
           "); the pieces are valid, with a crease along those rims"});
}

}  // namespace

HandleRemovalResult remove_handles(const Mesh& mesh, const HandleRemovalOptions& options) {
  HandleRemovalResult result;
  std::vector<int> genus;
  std::vector<int> input_face;
  std::vector<Working> surfaces = closed_components(mesh, options.fill_holes, genus, result, input_face);
  const std::vector<Working> inputs = options.reconstruction ? surfaces : std::vector<Working>();
  refuse_self_intersections(join(surfaces), input_face);
  // Each round's caps are checked against every other component as it stands, so O as a whole is free of
  // self-intersections once every component is done.
  std::vector<Part> parts;
  const double share = 0.95 / std::max<size_t>(surfaces.size(), 1);  // then the reconstruction check
  for (size_t c = 0; c < surfaces.size(); ++c)
    if (genus[c] > 0)
      remove_handles_of(surfaces[c], join(surfaces, c), static_cast<int>(c), genus[c], options, parts, result,
                        c * share, share);
  std::vector<int> origin;
  const TriangleSurface positive = join(surfaces, SIZE_MAX, &origin);
  result.positive_origin = Eigen::Map<const VectorXi>(origin.data(), static_cast<Eigen::Index>(origin.size()));
  result.boolean_order = boolean_order(parts, result.overlapping);
  if (options.reconstruction) {
    report_progress(options.progress, 0.95, "checking the reconstruction");
    Stopwatch clock(result.findings.timings);
    result.reconstruction =
        reconstruct(refined_input(inputs, surfaces), positive, parts, result.boolean_order, result.genus);
    if (result.reconstruction.hausdorff_ratio >= 0.0)  // measured (the Booleans made a solid)
      result.reconstruction.hausdorff = mesh.frame.length(result.reconstruction.hausdorff_ratio);
    clock.lap("reconstruction");
  }
  store_pieces(mesh, positive, parts, result);
  if (options.poisson) warn_about_fans(result);
  report_progress(options.progress, 1.0, "removing handles");
  return result;
}

}  // namespace genusmap
