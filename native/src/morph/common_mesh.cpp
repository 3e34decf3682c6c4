#include "genusmap/morph/common_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <functional>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "../mesh/halfedge_mesh.h"
#include "genusmap/common/parallel_for.h"

namespace genusmap {

namespace {

using TriMesh = OpenMeshTriMesh;

/// Below this (sphere units: the sine of an angle) a point is taken to lie on a vertex or an edge, so that no
/// triangle of the common mesh is degenerate.
constexpr double kSnap = 1e-10;

/// A point of the second surface closer than this fraction of the local edge length to a corner is that corner, and
/// closer than this fraction of an edge's length to the edge lies on the edge (moved onto it): a few per cent of an
/// edge changes the correspondence by nothing visible and leaves no sliver triangles, which fold as soon as the morph
/// moves their corners apart.
constexpr double kRelativeSnap = 0.02;

/// det(a, b, c) of unit vectors carries a rounding error of a few 1e-16 whatever the triangle's size, so a triangle
/// must clear this too to count as positive.
constexpr double kDetFloor = 1e-15;

/// Refinement splits only where every new triangle's height is above this fraction of its longest edge, or above a
/// quarter of the fraction the triangle it splits already has, and in any case above kThinnest: it may refine a thin
/// region, but no chain of splits whittles a sliver (which folds once the morph moves its corners apart).
constexpr double kRefineShape = 1e-3;
constexpr double kThinnest = 1e-7;

/// Refinement splits no edge shorter than this on the sphere (and no face with one): below it the target's detail
/// is finer than the sphere points resolve, and the splits would only make slivers.
constexpr double kShortestSplit = 1e-7;

Eigen::Vector3d vec(const TriMesh::Point& p) { return {p[0], p[1], p[2]}; }

double triple(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return a.dot(b.cross(c));
}

/// det(a, b, c) positive by more than rounding: over the product of the edge lengths (the sine of an angle, up to
/// a factor below 2) at least kSnap.
bool clearly_positive(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double scale = (b - a).norm() * (c - b).norm() * (a - c).norm();
  return triple(a, b, c) > std::max(kSnap * scale, kDetFloor);
}

/// How thin a triangle is: its height over its longest edge (det over the longest edge squared).
double shape_of(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double longest2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return longest2 > 0.0 ? triple(a, b, c) / longest2 : 0.0;
}

/// The thinnest a split may make its triangles, given the one it splits: `shape`, down to a quarter of the parent's
/// own, never below kThinnest (0: no limit beyond positivity).
double refine_threshold(double shape, double parent) {
  return shape > 0.0 ? std::max(std::min(shape, 0.25 * parent), kThinnest) : 0.0;
}

/// Positive and not thinner than `share`.
bool well_shaped(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double share) {
  return clearly_positive(a, b, c) && shape_of(a, b, c) > share;
}

/// The common triangulation while points are inserted: the mesh on the sphere, per face the first surface's
/// triangle it lies in, per edge whether it runs along one of the first surface's edges, per vertex the second
/// surface's vertex it is.
class Overlay {
 public:
  /// `target_at`: the second surface's point at a sphere point of the first sphere's frame.
  Overlay(const MappedSurface& a, const SphereLocator& locate_a,
          const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& target_at)
      : locate_a_(locate_a) {
    mesh_.add_property(parent_);
    mesh_.add_property(constrained_);
    mesh_.add_property(source_vertex_);
    mesh_.add_property(target_vertex_);
    mesh_.add_property(claim_);
    mesh_.add_property(target_);
    std::vector<TriMesh::VertexHandle> handles;
    handles.reserve(static_cast<size_t>(a.sphere.rows()));
    std::vector<Eigen::Vector3d> targets(static_cast<size_t>(a.sphere.rows()));
    parallel_for(targets.size(),
                 [&](size_t v) { targets[v] = target_at(a.sphere.row(static_cast<Eigen::Index>(v)).transpose()); });
    for (Eigen::Index v = 0; v < a.sphere.rows(); ++v) {
      handles.push_back(mesh_.add_vertex(TriMesh::Point(a.sphere(v, 0), a.sphere(v, 1), a.sphere(v, 2))));
      mesh_.property(source_vertex_, handles.back()) = static_cast<int>(v);
      mesh_.property(target_vertex_, handles.back()) = -1;
      mesh_.property(claim_, handles.back()) = std::numeric_limits<double>::infinity();
      set_target(handles.back(), targets[static_cast<size_t>(v)]);
    }
    children_.resize(static_cast<size_t>(a.faces.rows()));
    for (Eigen::Index f = 0; f < a.faces.rows(); ++f) {
      const auto fh =
          mesh_.add_face(handles[static_cast<size_t>(a.faces(f, 0))], handles[static_cast<size_t>(a.faces(f, 1))],
                         handles[static_cast<size_t>(a.faces(f, 2))]);
      if (!fh.is_valid()) throw std::invalid_argument("common_mesh: the first surface is not a manifold oriented mesh");
      mesh_.property(parent_, fh) = static_cast<int>(f);
      children_[static_cast<size_t>(f)].push_back(fh);
    }
    for (const auto eh : mesh_.edges()) mesh_.property(constrained_, eh) = true;
    known_faces_ = mesh_.n_faces();
  }

  /// Adds the second surface's vertex `vertex` at sphere point q (in the first sphere's frame), whose target
  /// position is `target`.
  void insert(const Eigen::Vector3d& q, int vertex, const Eigen::Vector3d& target, CommonMesh& stats) {
    const TriMesh::FaceHandle face = containing_face(locate_a_.locate(q).face, q);
    // the corner q falls on, or else the edge q lies closest to (by the sine of its angle to the edge's great circle)
    double closest_edge = std::numeric_limits<double>::infinity(), closest_length = 0.0, shortest = 1.0;
    TriMesh::HalfedgeHandle edge;
    for (const auto heh : mesh_.fh_range(face))
      shortest = std::min(shortest, (vec(mesh_.point(heh.from())) - vec(mesh_.point(heh.to()))).norm());
    for (const auto heh : mesh_.fh_range(face)) {
      const auto corner = heh.from();
      const Eigen::Vector3d p = vec(mesh_.point(corner));
      const double distance = (p - q).norm();
      if (distance < std::max(kSnap, kRelativeSnap * shortest)) {
        // the nearest of the second surface's vertices that fall on a corner is its partner: a landmark's partner
        // (distance 0) takes the corner back from an ordinary vertex merely near it
        if (distance < mesh_.property(claim_, corner)) {
          mesh_.property(target_vertex_, corner) = vertex;
          mesh_.property(claim_, corner) = distance;
          set_target(corner, target);
        }
        ++stats.merged;
        return;
      }
      const Eigen::Vector3d n = p.cross(vec(mesh_.point(heh.to())));
      const double sine = n.norm() > 0.0 ? std::abs(n.dot(q)) / n.norm() : 0.0;
      if (sine < closest_edge) {
        closest_edge = sine, edge = heh;
        closest_length = (p - vec(mesh_.point(heh.to()))).norm();
      }
    }
    // the edge split at `at`, if it leaves four clearly positive triangles
    const auto split_edge_at = [&](const Eigen::Vector3d& at) {
      if (!edge_split_ok(mesh_.edge_handle(edge), at)) return false;
      split_edge(mesh_.edge_handle(edge), at, vertex, target);
      ++stats.edge_splits;
      ++stats.inserted;
      return true;
    };
    // near an edge (relative to its length): on the edge, so that no sliver triangle is left between q and the edge
    if (closest_edge < kRelativeSnap * closest_length) {
      const Eigen::Vector3d n =
          vec(mesh_.point(mesh_.from_vertex_handle(edge))).cross(vec(mesh_.point(mesh_.to_vertex_handle(edge))));
      if (split_edge_at((q - q.dot(n) / n.squaredNorm() * n).normalized())) return;
    }
    if (closest_edge >= kSnap && face_split_ok(face, q)) {
      split_face(face, q, vertex, target);
      ++stats.inserted;
    } else if (!split_edge_at(q)) {
      ++stats.skipped;  // so close to a corner and an edge that any split would leave a flat triangle
    }
  }

  /// Splits edges and faces whose straight target-space chord strays from the second surface by more than
  /// `tolerance` at its sphere midpoint (centre), until none does or the mesh has `max_vertices`; returns the
  /// vertices added. The source positions stay on the first surface (a split point on a great-circle arc inside one
  /// of its triangles maps to that triangle's straight segment).
  int refine(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& target_at, double tolerance,
             size_t max_vertices) {
    const size_t before = mesh_.n_vertices();
    // A check depends only on the corners, so edges are checked again only when they touch a vertex that a split
    // added or a flip rewired in the round before, and faces (checked once no edge strays) when they touch one since
    // the last face check. The first round checks everything.
    std::vector<char> dirty(mesh_.n_vertices(), 1), pending(mesh_.n_vertices(), 1);
    auto marked = [](const std::vector<char>& marks, TriMesh::VertexHandle v) {
      return static_cast<size_t>(v.idx()) >= marks.size() || marks[static_cast<size_t>(v.idx())] != 0;
    };
    for (int round = 0; round < 64 && mesh_.n_vertices() < max_vertices; ++round) {
      // each split point with its target, found once (a warped target costs a warp and a point location)
      struct EdgeSplit {
        TriMesh::VertexHandle v0, v1;
        Eigen::Vector3d mid, target;
      };
      std::vector<EdgeSplit> candidates, long_edges;
      for (const auto eh : mesh_.edges()) {
        const auto v0 = eh.v0(), v1 = eh.v1();
        if (!marked(dirty, v0) && !marked(dirty, v1)) continue;
        if ((vec(mesh_.point(v0)) - vec(mesh_.point(v1))).norm() < kShortestSplit) continue;
        candidates.push_back({v0, v1, (vec(mesh_.point(v0)) + vec(mesh_.point(v1))).normalized(), {}});
      }
      parallel_for(candidates.size(), [&](size_t i) { candidates[i].target = target_at(candidates[i].mid); });
      for (const EdgeSplit& s : candidates)
        if ((s.target - 0.5 * (target(s.v0) + target(s.v1))).norm() > tolerance) long_edges.push_back(s);
      std::vector<char> next(mesh_.n_vertices(), 0);
      if (!long_edges.empty()) {
        for (const EdgeSplit& s : long_edges) {
          if (mesh_.n_vertices() >= max_vertices) break;
          const auto heh = mesh_.find_halfedge(s.v0, s.v1);
          if (!heh.is_valid()) continue;
          if (edge_split_ok(mesh_.edge_handle(heh), s.mid, kRefineShape))
            split_edge(mesh_.edge_handle(heh), s.mid, -1, s.target);
        }
      } else {
        struct FaceSplit {
          TriMesh::FaceHandle face;
          Eigen::Vector3d centre, target;
        };
        std::vector<FaceSplit> candidates, wide_faces;
        std::vector<Eigen::Vector3d> chords;
        for (const auto fh : mesh_.faces()) {
          Eigen::Vector3d centre = Eigen::Vector3d::Zero(), chord = Eigen::Vector3d::Zero();
          bool touched = false;
          double shortest = std::numeric_limits<double>::infinity();
          for (const auto heh : mesh_.fh_range(fh)) {
            const auto vh = heh.to();
            centre += vec(mesh_.point(vh)), chord += target(vh) / 3.0;
            touched = touched || marked(pending, vh);
            shortest = std::min(shortest, (vec(mesh_.point(vh)) - vec(mesh_.point(heh.from()))).norm());
          }
          if (shortest < kShortestSplit || !touched) continue;
          candidates.push_back({fh, centre.normalized(), {}});
          chords.push_back(chord);
        }
        parallel_for(candidates.size(), [&](size_t i) { candidates[i].target = target_at(candidates[i].centre); });
        for (size_t i = 0; i < candidates.size(); ++i)
          if ((candidates[i].target - chords[i]).norm() > tolerance) wide_faces.push_back(candidates[i]);
        if (wide_faces.empty()) break;
        std::fill(pending.begin(), pending.end(), 0);
        for (const FaceSplit& s : wide_faces) {
          if (mesh_.n_vertices() >= max_vertices) break;
          if (face_split_ok(s.face, s.centre, kRefineShape)) split_face(s.face, s.centre, -1, s.target);
        }
      }
      next.resize(mesh_.n_vertices(), 1);  // the new vertices
      delaunay_flips(&next);
      pending.resize(mesh_.n_vertices(), 0);
      for (size_t v = 0; v < next.size(); ++v) pending[v] = pending[v] || next[v];
      dirty.swap(next);
    }
    return static_cast<int>(mesh_.n_vertices() - before);
  }

  /// Delaunay flips (on the sphere) of the edges inside the first surface's triangles; returns how many. With
  /// `touched`, only edges of faces around a vertex marked there are tried, and the corners a flip joins are marked.
  int delaunay_flips(std::vector<char>* touched = nullptr) {
    int flips = 0;
    auto marked = [&](TriMesh::VertexHandle v) { return (*touched)[static_cast<size_t>(v.idx())] != 0; };
    for (int pass = 0; pass < 100; ++pass) {
      int this_pass = 0;
      for (const auto eh : mesh_.edges()) {
        if (mesh_.property(constrained_, eh)) continue;
        const auto h = mesh_.halfedge_handle(eh, 0), o = mesh_.halfedge_handle(eh, 1);
        if (mesh_.property(parent_, mesh_.face_handle(h)) != mesh_.property(parent_, mesh_.face_handle(o))) continue;
        const auto uh = mesh_.from_vertex_handle(h), vh = mesh_.to_vertex_handle(h);
        const auto wh = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h));
        const auto zh = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(o));
        if (touched && !marked(uh) && !marked(vh) && !marked(wh) && !marked(zh)) continue;
        const Eigen::Vector3d u = vec(mesh_.point(uh)), v = vec(mesh_.point(vh));
        const Eigen::Vector3d w = vec(mesh_.point(wh)), z = vec(mesh_.point(zh));
        // z beyond the plane of (u, v, w) lies inside that triangle's circumcircle on the sphere
        if (triple(v - u, w - u, z - u) <= 0.0) continue;
        // the flipped triangles (w, u, z) and (z, v, w) must stay clearly positive: a rounding-error positive
        // triangle is flat, its vertices on one great circle
        if (!clearly_positive(w, u, z) || !clearly_positive(z, v, w)) continue;
        if (!mesh_.is_flip_ok(eh)) continue;  // last: it walks the corners' stars
        mesh_.flip(eh);  // both faces keep their handles, inside the same triangle of the first surface
        if (touched) (*touched)[static_cast<size_t>(wh.idx())] = (*touched)[static_cast<size_t>(zh.idx())] = 1;
        ++this_pass;
      }
      flips += this_pass;
      if (this_pass == 0) break;
    }
    return flips;
  }

  const TriMesh& mesh() const { return mesh_; }
  int source_vertex(TriMesh::VertexHandle v) const { return mesh_.property(source_vertex_, v); }
  int source_face(TriMesh::FaceHandle f) const { return mesh_.property(parent_, f); }
  Eigen::Vector3d target_position(TriMesh::VertexHandle v) const { return target(v); }
  int target_vertex(TriMesh::VertexHandle v) const { return mesh_.property(target_vertex_, v); }

 private:
  Eigen::Vector3d target(TriMesh::VertexHandle v) const {
    const auto& t = mesh_.property(target_, v);
    return {t[0], t[1], t[2]};
  }
  void set_target(TriMesh::VertexHandle v, const Eigen::Vector3d& t) {
    mesh_.property(target_, v) = OpenMesh::Vec3d(t.x(), t.y(), t.z());
  }

  TriMesh::VertexHandle new_vertex(const Eigen::Vector3d& q, int vertex, const Eigen::Vector3d& target) {
    const auto vh = mesh_.add_vertex(TriMesh::Point(q.x(), q.y(), q.z()));
    mesh_.property(source_vertex_, vh) = -1;
    mesh_.property(target_vertex_, vh) = vertex;
    mesh_.property(claim_, vh) = 0.0;  // placed exactly (a split point of its own, or a refinement point)
    set_target(vh, target);
    return vh;
  }

  /// Whether splitting the face at q leaves three clearly positive triangles (no thinner than `shape`).
  bool face_split_ok(TriMesh::FaceHandle fh, const Eigen::Vector3d& q, double shape = 0.0) const {
    std::array<Eigen::Vector3d, 3> p;
    int k = 0;
    for (const auto vh : mesh_.fv_range(fh)) p[static_cast<size_t>(k++)] = vec(mesh_.point(vh));
    shape = refine_threshold(shape, shape_of(p[0], p[1], p[2]));
    return well_shaped(p[0], p[1], q, shape) && well_shaped(p[1], p[2], q, shape) && well_shaped(p[2], p[0], q, shape);
  }

  /// Whether splitting the edge at q leaves four clearly positive triangles (no thinner than `shape`).
  bool edge_split_ok(TriMesh::EdgeHandle eh, const Eigen::Vector3d& q, double shape = 0.0) const {
    for (int side = 0; side < 2; ++side) {
      const auto h = mesh_.halfedge_handle(eh, side);
      const Eigen::Vector3d u = vec(mesh_.point(mesh_.from_vertex_handle(h)));
      const Eigen::Vector3d v = vec(mesh_.point(mesh_.to_vertex_handle(h)));
      const Eigen::Vector3d w = vec(mesh_.point(mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h))));
      const double least = refine_threshold(shape, shape_of(u, v, w));
      if (!well_shaped(u, q, w, least) || !well_shaped(q, v, w, least)) return false;
    }
    return true;
  }

  /// q on the edge: the edge and its two faces split; the halves of a first-surface edge stay constrained.
  void split_edge(TriMesh::EdgeHandle eh, const Eigen::Vector3d& q, int vertex, const Eigen::Vector3d& target) {
    const bool constrained = mesh_.property(constrained_, eh);
    const auto from = mesh_.from_vertex_handle(mesh_.halfedge_handle(eh, 0));
    const auto to = mesh_.to_vertex_handle(mesh_.halfedge_handle(eh, 0));
    const auto vh = new_vertex(q, vertex, target);
    mesh_.split(eh, vh);
    for (const auto e : mesh_.ve_range(vh)) {
      const auto other = e.v0() == vh ? e.v1() : e.v0();
      mesh_.property(constrained_, e) = constrained && (other == from || other == to);
    }
    adopt_new_faces();
  }

  /// q inside the face: the face split in three.
  void split_face(TriMesh::FaceHandle fh, const Eigen::Vector3d& q, int vertex, const Eigen::Vector3d& target) {
    const auto vh = new_vertex(q, vertex, target);
    mesh_.split(fh, vh);
    for (const auto e : mesh_.ve_range(vh)) mesh_.property(constrained_, e) = false;
    adopt_new_faces();
  }

  /// The face of the common mesh inside the first surface's triangle `parent` that contains q (the one q is
  /// deepest inside, so that a point on a shared edge picks either side); all faces if none of those holds it.
  TriMesh::FaceHandle containing_face(int parent, const Eigen::Vector3d& q) {
    auto depth = [&](TriMesh::FaceHandle f) {
      std::array<Eigen::Vector3d, 3> p;
      int k = 0;
      for (const auto vh : mesh_.fv_range(f)) p[static_cast<size_t>(k++)] = vec(mesh_.point(vh));
      double d = std::numeric_limits<double>::infinity();
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d n = p[static_cast<size_t>(i)].cross(p[static_cast<size_t>((i + 1) % 3)]);
        d = std::min(d, n.dot(q) / std::max(n.norm(), 1e-300));
      }
      return d;
    };
    TriMesh::FaceHandle best;
    double best_depth = -std::numeric_limits<double>::infinity();
    for (const auto f : children_[static_cast<size_t>(parent)]) {
      const double d = depth(f);
      if (d > best_depth) best_depth = d, best = f;
    }
    if (best_depth < -kSnap) {
      for (const auto f : mesh_.faces()) {
        const double d = depth(f);
        if (d > best_depth) best_depth = d, best = f;
      }
    }
    return best;
  }

  /// Records, for the faces a split added, the first surface's triangle each lies in (a split keeps the old face
  /// handles for pieces of the same triangles, so only the new ones need it).
  void adopt_new_faces() {
    for (size_t f = known_faces_; f < mesh_.n_faces(); ++f) {
      const auto fh = mesh_.face_handle(static_cast<int>(f));
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (const auto v : mesh_.fv_range(fh)) centre += vec(mesh_.point(v));
      const int parent = locate_a_.locate(centre).face;
      mesh_.property(parent_, fh) = parent;
      children_[static_cast<size_t>(parent)].push_back(fh);
    }
    known_faces_ = mesh_.n_faces();
  }

  const SphereLocator& locate_a_;
  TriMesh mesh_;
  OpenMesh::FPropHandleT<int> parent_;
  OpenMesh::EPropHandleT<bool> constrained_;
  OpenMesh::VPropHandleT<int> source_vertex_, target_vertex_;
  OpenMesh::VPropHandleT<double> claim_;  // sphere distance of the second surface's vertex that holds the vertex
  OpenMesh::VPropHandleT<OpenMesh::Vec3d> target_;
  std::vector<std::vector<TriMesh::FaceHandle>> children_;
  size_t known_faces_ = 0;
};

}  // namespace

CommonMesh common_mesh(const MappedSurface& a, const MappedSurface& b, const Eigen::Matrix3d& rotation,
                       const CommonMeshOptions& options, const SphereWarp& warp) {
  const SphereLocator locate_a(a.faces, a.sphere), locate_b(b.faces, b.sphere);
  const bool warped = !warp.is_identity();
  const auto target_at = [&](const Eigen::Vector3d& p) {
    return locate_b.surface_point(b.surface, rotation * (warped ? warp.forward(p) : p));
  };
  CommonMesh out;
  Overlay overlay(a, locate_a, target_at);
  const Eigen::Matrix3d back = rotation.transpose();
  std::vector<Eigen::Vector3d> at(static_cast<size_t>(b.sphere.rows()));
  parallel_for(at.size(), [&](size_t v) {
    const Eigen::Vector3d q = (back * b.sphere.row(static_cast<Eigen::Index>(v)).transpose()).normalized();
    at[v] = warped ? warp.inverse(q) : q;
  });
  for (Eigen::Index v = 0; v < b.sphere.rows(); ++v)
    overlay.insert(at[static_cast<size_t>(v)], static_cast<int>(v), b.surface.row(v), out);
  out.flips = overlay.delaunay_flips();
  if (options.tolerance > 0.0) {
    const Eigen::Vector3d lo = b.surface.colwise().minCoeff(), hi = b.surface.colwise().maxCoeff();
    const size_t budget = static_cast<size_t>(
        options.max_vertices > 0 ? options.max_vertices : 4 * (a.sphere.rows() + b.sphere.rows()) + 20000);
    out.refined = overlay.refine(target_at, options.tolerance * (hi - lo).norm(), budget);
  }

  const TriMesh& mesh = overlay.mesh();
  const auto n = static_cast<Eigen::Index>(mesh.n_vertices());
  out.sphere.resize(n, 3);
  out.source.resize(n, 3);
  out.target.resize(n, 3);
  out.source_vertex.resize(n);
  out.target_vertex.resize(n);
  for (const auto vh : mesh.vertices()) {
    const Eigen::Index row = vh.idx();
    const Eigen::Vector3d p = vec(mesh.point(vh));
    out.sphere.row(row) = p;
    const int sv = overlay.source_vertex(vh);
    out.source_vertex[row] = sv;
    out.target_vertex[row] = overlay.target_vertex(vh);
    out.source.row(row) = sv >= 0 ? Eigen::Vector3d(a.surface.row(sv)) : locate_a.surface_point(a.surface, p);
    out.target.row(row) = overlay.target_position(vh);
  }
  out.faces.resize(static_cast<Eigen::Index>(mesh.n_faces()), 3);
  out.source_face.resize(static_cast<Eigen::Index>(mesh.n_faces()));
  for (const auto fh : mesh.faces()) {
    out.source_face[fh.idx()] = overlay.source_face(fh);
    int k = 0;
    for (const auto vh : mesh.fv_range(fh)) out.faces(fh.idx(), k++) = vh.idx();
  }
  out.certificate = certify_sphere_map(out.faces, out.sphere);
  if (!out.certificate.bijective())
    throw std::runtime_error("common_mesh: the common triangulation has " + std::to_string(out.certificate.flipped) +
                             " folded triangles (the sphere maps were not bijective)");
  return out;
}

}  // namespace genusmap
