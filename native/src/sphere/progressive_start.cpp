#include "genusmap/sphere/progressive_start.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <queue>
#include <stdexcept>
#include <vector>

#include "../mesh/halfedge_mesh.h"
#include "genusmap/sphere/star_kernel.h"

namespace genusmap {

namespace {

using Face = std::array<int, 3>;

constexpr int kFattenRounds = 8;  // rounds of centring a star's corners before a vertex is given up on

struct Collapse {
  int removed = -1;        // u: the vertex the collapse removed
  int kept = -1;           // v: the vertex it was merged into
  std::vector<Face> star;  // u's triangles before the collapse, each rotated to start at u
};

Face rotated_to(const Face& f, int v) {
  if (f[1] == v) return {f[1], f[2], f[0]};
  if (f[2] == v) return {f[2], f[0], f[1]};
  return f;
}

// The face's vertices in its orientation (the order of its half-edges).
Face face_vertices(const OpenMeshTriMesh& mesh, OpenMeshTriMesh::FaceHandle f) {
  const auto h0 = mesh.halfedge_handle(f), h1 = mesh.next_halfedge_handle(h0), h2 = mesh.next_halfedge_handle(h1);
  return {mesh.from_vertex_handle(h0).idx(), mesh.from_vertex_handle(h1).idx(), mesh.from_vertex_handle(h2).idx()};
}

// The collapses that take the surface down to a tetrahedron (or as far as the link condition allows), shortest edge
// first, and the faces left.
std::vector<Collapse> simplify(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                               std::vector<Face>& base) {
  OpenMeshTriMesh mesh = make_halfedge_mesh(V, F)->mesh;
  mesh.request_vertex_status();
  mesh.request_edge_status();
  mesh.request_face_status();
  mesh.request_halfedge_status();
  using Entry = std::pair<double, int>;  // (length, halfedge)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  // Priority: the edge's length times the valence the kept vertex would get, so the coarse levels stay free of
  // hubs (a hub's star becomes a long thin polygon for the vertices put back into it).
  auto priority = [&](OpenMeshTriMesh::HalfedgeHandle h) {
    const double valence =
        static_cast<double>(mesh.valence(mesh.from_vertex_handle(h)) + mesh.valence(mesh.to_vertex_handle(h)));
    return mesh.calc_edge_length(h) * valence;
  };
  auto push = [&](OpenMeshTriMesh::HalfedgeHandle h) { queue.push({priority(h), h.idx()}); };
  for (const auto h : mesh.halfedges()) push(h);
  int alive = static_cast<int>(mesh.n_vertices());
  std::vector<Collapse> collapses;
  collapses.reserve(static_cast<size_t>(std::max(alive - 4, 0)));
  while (alive > 4 && !queue.empty()) {
    const auto h = OpenMeshTriMesh::HalfedgeHandle(queue.top().second);
    const double stored = queue.top().first;
    queue.pop();
    if (mesh.status(mesh.edge_handle(h)).deleted()) continue;
    if (priority(h) > stored) {  // a neighbour's collapse raised a valence since: queue it again at its new place
      push(h);
      continue;
    }
    if (!mesh.is_collapse_ok(h)) continue;
    const auto u = mesh.from_vertex_handle(h), v = mesh.to_vertex_handle(h);
    Collapse c;
    c.removed = u.idx();
    c.kept = v.idx();
    for (auto f = mesh.cvf_iter(u); f.is_valid(); ++f) c.star.push_back(rotated_to(face_vertices(mesh, *f), u.idx()));
    mesh.collapse(h);
    --alive;
    collapses.push_back(std::move(c));
    for (auto out = mesh.voh_iter(v); out.is_valid(); ++out) {
      push(*out);
      push(mesh.opposite_halfedge_handle(*out));
    }
  }
  for (const auto f : mesh.faces()) {
    if (!mesh.status(f).deleted()) base.push_back(face_vertices(mesh, f));
  }
  return collapses;
}

// The current level: its faces (dead ones marked) and each vertex's faces.
class Level {
 public:
  Level(int vertices, const std::vector<Face>& faces) : incident_(static_cast<size_t>(vertices)) {
    for (const Face& f : faces) add(f);
  }
  void add(const Face& f) {
    const int index = static_cast<int>(faces_.size());
    faces_.push_back(f);
    alive_.push_back(1);
    for (int v : f) incident_[v].push_back(index);
  }
  // Removes the face (v, a, b) (in any rotation); false if there is none.
  bool remove(int v, int a, int b) {
    for (int index : incident_[v]) {
      const Face f = rotated_to(faces_[index], v);
      if (f[1] != a || f[2] != b) continue;
      alive_[index] = 0;
      for (int w : faces_[index]) {
        auto& list = incident_[w];
        list.erase(std::find(list.begin(), list.end(), index));
      }
      return true;
    }
    return false;
  }
  // The link of v: per face of v, its edge opposite v, as positions.
  std::vector<std::array<Eigen::Vector3d, 2>> link(int v, const RowMatrixX3d& P) const {
    std::vector<std::array<Eigen::Vector3d, 2>> edges;
    for (int index : incident_[v]) {
      const Face f = rotated_to(faces_[index], v);
      edges.push_back({P.row(f[1]).transpose(), P.row(f[2]).transpose()});
    }
    return edges;
  }
  const std::vector<int>& faces_of(int v) const { return incident_[v]; }
  const Face& face(int index) const { return faces_[index]; }
  RowMatrixX3i faces() const {
    int count = 0;
    for (char a : alive_) count += a;
    RowMatrixX3i F(count, 3);
    int row = 0;
    for (size_t i = 0; i < faces_.size(); ++i)
      if (alive_[i]) F.row(row++) << faces_[i][0], faces_[i][1], faces_[i][2];
    return F;
  }

 private:
  std::vector<Face> faces_;
  std::vector<char> alive_;
  std::vector<std::vector<int>> incident_;
};

// The base tetrahedron as a regular one on the sphere, oriented like its faces.
void place_tetrahedron(const std::vector<Face>& base, RowMatrixX3d& P) {
  std::vector<int> vertices;
  for (const Face& f : base)
    for (int v : f)
      if (std::find(vertices.begin(), vertices.end(), v) == vertices.end()) vertices.push_back(v);
  if (vertices.size() != 4 || base.size() != 4)
    throw std::invalid_argument("the surface did not simplify to a tetrahedron (it is not a closed genus-0 surface)");
  const double s = 1.0 / std::sqrt(3.0);
  const Eigen::Vector3d corner[4] = {{s, s, s}, {s, -s, -s}, {-s, s, -s}, {-s, -s, s}};
  for (int k = 0; k < 4; ++k) P.row(vertices[k]) = corner[k].transpose();
  const Face& f = base[0];
  if (P.row(f[0]).dot(P.row(f[1]).cross(P.row(f[2]))) < 0.0)
    for (int v : vertices) P(v, 2) = -P(v, 2);
}

// A point inside u's star next to v, the vertex u was collapsed into: v sees every edge of u's link (the fan from v
// covered that polygon at the coarser level), so a small step from v into the angle of the link at v is inside the
// kernel.
bool start_near_kept(const Collapse& c, const RowMatrixX3d& P, Eigen::Vector3d& start) {
  const Eigen::Vector3d v = P.row(c.kept).transpose();
  Eigen::Vector3d to_previous = Eigen::Vector3d::Zero(), to_next = Eigen::Vector3d::Zero();
  double shortest = 2.0;
  for (const Face& f : c.star) {
    if (f[1] == c.kept) to_next = P.row(f[2]).transpose() - v;  // link edge kept -> f[2]
    if (f[2] == c.kept) to_previous = P.row(f[1]).transpose() - v;
    for (int k = 1; k < 3; ++k)
      if (f[k] != c.kept) shortest = std::min(shortest, (P.row(f[k]).transpose() - v).norm());
  }
  const Eigen::Vector3d a = (to_next - to_next.dot(v) * v).normalized(),
                        b = (to_previous - to_previous.dot(v) * v).normalized();
  for (Eigen::Vector3d direction : {Eigen::Vector3d(a + b), Eigen::Vector3d(-(a + b)), Eigen::Vector3d(v.cross(a))}) {
    if (!(direction.norm() > 1e-12)) continue;
    direction.normalize();
    for (double t = 0.25 * shortest; t > 1e-9 * shortest; t *= 0.5) {
      start = (v + t * direction).normalized();
      bool positive = true;
      for (const Face& f : c.star)
        positive = positive && start.dot(P.row(f[1]).transpose().cross(P.row(f[2]).transpose())) > 0.0;
      if (positive) return true;
    }
  }
  return false;
}

bool place_removed(const Collapse& c, RowMatrixX3d& P) {
  std::vector<std::array<Eigen::Vector3d, 2>> link;
  for (const Face& f : c.star) link.push_back({P.row(f[1]).transpose(), P.row(f[2]).transpose()});
  Eigen::Vector3d start, point;
  const bool near = start_near_kept(c, P, start);
  if (star_kernel_point(link, near ? &start : nullptr, point)) {
    bool positive = true;
    for (const Face& f : c.star)
      positive = positive && point.dot(P.row(f[1]).transpose().cross(P.row(f[2]).transpose())) > 0.0;
    if (positive) {
      P.row(c.removed) = point.transpose();
      return true;
    }
  }
  if (!near) return false;
  P.row(c.removed) = start.transpose();
  return true;
}

// Moves vertex v to the deepest point of its star's kernel in the current level: every triangle around it stays
// positive and becomes as far from degenerate as its neighbours allow.
void centre_in_star(const Level& level, int v, RowMatrixX3d& P) {
  const Eigen::Vector3d here = P.row(v).transpose();
  const std::vector<std::array<Eigen::Vector3d, 2>> link = level.link(v, P);
  Eigen::Vector3d point;
  if (!star_kernel_point(link, &here, point)) return;
  // Kept only if every triangle is positive by its own determinant (a near-degenerate link edge's normal can
  // mislead the kernel search).
  for (const auto& edge : link)
    if (!(point.dot(edge[0].cross(edge[1])) > 0.0)) return;
  P.row(v) = point.transpose();
}

// After a vertex is put back, it and its neighbours are each moved to the centre of their star's kernel, so the
// triangles around the new vertex do not grow thinner level after level (Praun and Hoppe optimise the new vertex's
// neighbourhood after each split for the same reason).
void settle_neighbourhood(const Level& level, const Collapse& c, RowMatrixX3d& P) {
  std::vector<int> ring;
  for (const Face& f : c.star)
    for (int k = 1; k < 3; ++k)
      if (std::find(ring.begin(), ring.end(), f[k]) == ring.end()) ring.push_back(f[k]);
  for (int w : ring) centre_in_star(level, w, P);
  centre_in_star(level, c.removed, P);
}

}  // namespace

RowMatrixX3d progressive_start(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                               const ProgressiveOptions& options) {
  std::vector<Face> base;
  const std::vector<Collapse> collapses = simplify(V, F, base);
  RowMatrixX3d P = RowMatrixX3d::Zero(V.rows(), 3);
  place_tetrahedron(base, P);
  Level level(static_cast<int>(V.rows()), base);

  int count = 4, next_report = 1024;
  for (size_t i = collapses.size(); i-- > 0;) {
    const Collapse& c = collapses[i];
    // Place the vertex while the level still has the kept vertex's fan over its star; if the star's polygon has
    // grown too thin to hold it, fatten the polygon first (its corners centred in their own stars) and retry.
    bool placed_here = place_removed(c, P);
    for (int round = 0; round < kFattenRounds && !placed_here; ++round) {
      centre_in_star(level, c.kept, P);
      for (const Face& f : c.star)
        for (int k = 1; k < 3; ++k)
          if (f[k] != c.kept) centre_in_star(level, f[k], P);
      placed_here = place_removed(c, P);
    }
    if (!placed_here) throw std::runtime_error("vertex " + std::to_string(c.removed) + " found no place in its star");
    for (const Face& f : c.star)
      if (f[1] != c.kept && f[2] != c.kept && !level.remove(c.kept, f[1], f[2]))
        throw std::logic_error("undoing a collapse found a face missing");
    for (const Face& f : c.star) level.add(f);
    settle_neighbourhood(level, c, P);

    if (++count >= next_report) {
      next_report = 2 * count;
      report_progress(options.progress, static_cast<double>(count) / static_cast<double>(V.rows()), "sphere");
    }
  }
  return P;
}

}  // namespace genusmap
