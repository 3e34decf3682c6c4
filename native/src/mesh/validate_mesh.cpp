#include "genusmap/mesh/validate_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace genusmap {
namespace {

std::string face_text(const Eigen::Ref<const RowMatrixX3i>& F, Eigen::Index f) {
  std::ostringstream s;
  s << "face " << f << " (" << F(f, 0) << ", " << F(f, 1) << ", " << F(f, 2) << ")";
  return s.str();
}

// One aggregated finding: counts occurrences and remembers the first.
struct Tally {
  std::int64_t count = 0;
  std::int64_t example = -1;
  std::string first;
  void add(std::int64_t where, const std::string& what) {
    if (count++ == 0) {
      example = where;
      first = what;
    }
  }
};

[[noreturn]] void refuse(const std::string& what) {
  throw std::invalid_argument(what + " (strict validation; analyse without strict to repair)");
}

// Faces that repeat a vertex: dropped from `keep`.
Tally drop_repeated_vertices(const Eigen::Ref<const RowMatrixX3i>& F, bool strict, std::vector<char>& keep) {
  Tally repeated;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2)) {
      keep[f] = 0;
      repeated.add(f, face_text(F, f));
      if (strict) refuse(face_text(F, f) + " repeats a vertex");
    }
  }
  return repeated;
}

// Kept faces that duplicate an earlier one (same vertex set, either orientation): dropped from `keep`.
Tally drop_duplicates(const Eigen::Ref<const RowMatrixX3i>& F, bool strict, std::vector<char>& keep) {
  std::vector<std::pair<std::array<int, 3>, Eigen::Index>> keyed;
  keyed.reserve(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (!keep[f]) continue;
    std::array<int, 3> key{F(f, 0), F(f, 1), F(f, 2)};
    std::sort(key.begin(), key.end());
    keyed.push_back({key, f});
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<Eigen::Index> duplicates;
  for (size_t i = 1; i < keyed.size(); ++i) {
    if (keyed[i].first == keyed[i - 1].first) duplicates.push_back(keyed[i].second);  // sorted: later face index
  }
  std::sort(duplicates.begin(), duplicates.end());
  Tally duplicate;
  for (Eigen::Index f : duplicates) {
    keep[f] = 0;
    duplicate.add(f, face_text(F, f));
    if (strict) refuse(face_text(F, f) + " duplicates an earlier face with the same vertices");
  }
  return duplicate;
}

// Kept faces whose area is below `tolerance` times their longest edge squared (or exactly zero: collinear or
// coincident vertices): kept, since their topology is sound, but reported. The test is the triangle's own shape, so a
// vertex far from the rest (stretching the bounding box) makes no other face "zero area".
Tally zero_area_faces(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                      const std::vector<char>& keep, double tolerance, bool strict) {
  Tally zero_area;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (!keep[f]) continue;
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (!(area >= tolerance * longest) || area == 0.0) {
      zero_area.add(f, face_text(F, f));
      if (strict) refuse(face_text(F, f) + " has zero area");
    }
  }
  return zero_area;
}

// Vertices no face of the user's uses.
Tally unreferenced_vertices(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& user_faces,
                            bool strict, std::int64_t& non_finite) {
  const Eigen::Index vertex_count = V.rows();
  const std::vector<char> used = used_vertices(vertex_count, user_faces);
  Tally unreferenced;
  for (Eigen::Index v = 0; v < vertex_count; ++v) {
    if (!used[v]) {
      std::ostringstream s;
      s << "vertex " << v;
      unreferenced.add(v, s.str());
      non_finite += !V.row(v).allFinite();
      if (strict) refuse("vertex " + std::to_string(v) + " is not used by any face");
    }
  }
  return unreferenced;
}

}  // namespace

std::pair<Eigen::RowVector3d, Eigen::RowVector3d> face_vertex_bounds(const Eigen::Ref<const RowMatrixX3d>& V,
                                                                     const Eigen::Ref<const RowMatrixX3i>& F) {
  const double big = std::numeric_limits<double>::infinity();
  Eigen::RowVector3d lo = Eigen::RowVector3d::Constant(big), hi = Eigen::RowVector3d::Constant(-big);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) lo = lo.cwiseMin(V.row(F(f, k))), hi = hi.cwiseMax(V.row(F(f, k)));
  return {lo, hi};
}

std::vector<char> used_vertices(Eigen::Index vertex_count, const Eigen::Ref<const RowMatrixX3i>& F) {
  std::vector<char> used(static_cast<size_t>(vertex_count), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) used[F(f, k)] = 1;
  return used;
}

double bounding_box_diagonal(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F) {
  if (F.rows() == 0) return 0.0;
  const auto [lo, hi] = face_vertex_bounds(V, F);
  // through the largest half side, so the squares neither overflow (sides of 1e200) nor underflow (1e-300)
  const Eigen::RowVector3d half = 0.5 * hi - 0.5 * lo;
  const double largest = half.maxCoeff();
  if (!(largest > 0.0)) return 0.0;
  return 2.0 * largest * (half / largest).norm();
}

bool zero_area_surface(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                       double tolerance) {
  const auto [lo, hi] = face_vertex_bounds(V, F);
  const double half = F.rows() > 0 ? (0.5 * hi - 0.5 * lo).maxCoeff() : 0.0;
  if (!(half > 0.0)) return true;
  // in the unit frame of the faces' bounding box (largest half side 1), so no product over- or underflows
  const Eigen::RowVector3d centre = 0.5 * lo + 0.5 * hi;
  auto point = [&](int v) -> Eigen::Vector3d { return ((0.5 * V.row(v) - 0.5 * centre) / half).transpose(); };
  double area = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = point(F(f, 0));
    area += 0.5 * (point(F(f, 1)) - a).cross(point(F(f, 2)) - a).norm();
  }
  const double diagonal = (0.5 * hi - 0.5 * lo).norm() / half * 2.0;
  return !(area > tolerance * diagonal * diagonal);
}

void check_mesh_arrays(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                       bool used_only) {
  if (V.rows() == 0) throw std::invalid_argument("the mesh has no vertices");
  if (F.rows() == 0) throw std::invalid_argument("the mesh has no faces");
  const Eigen::Index n = V.rows();
  std::vector<char> used(static_cast<size_t>(n), !used_only);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      if (v < 0 || v >= n) {
        std::ostringstream s;
        s << face_text(F, f) << " uses vertex " << v << " but the mesh has " << n << " vertices";
        throw std::invalid_argument(s.str());
      }
      used[v] = 1;
    }
  }
  for (Eigen::Index v = 0; v < n; ++v) {
    if (used[v] && !V.row(v).allFinite()) {
      std::ostringstream s;
      s << "vertex " << v << " has a non-finite coordinate (" << V(v, 0) << ", " << V(v, 1) << ", " << V(v, 2) << ")";
      throw std::invalid_argument(s.str());
    }
  }
}

VectorXi select_valid_faces(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                            const Eigen::Ref<const RowMatrixX3i>& unreferenced_F, const ValidationOptions& options,
                            Findings& findings) {
  const Eigen::Index m = F.rows();
  std::vector<char> keep(static_cast<size_t>(m), 1);
  // In this order, so strict validation refuses the first problem of the first kind.
  const Tally repeated = drop_repeated_vertices(F, options.strict, keep);
  const Tally duplicate = drop_duplicates(F, options.strict, keep);
  const Tally zero_area = zero_area_faces(V, F, keep, options.zero_area_tolerance, options.strict);
  std::int64_t non_finite = 0;  // of the unreferenced vertices
  const Tally unreferenced = unreferenced_vertices(V, unreferenced_F, options.strict, non_finite);

  if (repeated.count > 0)
    findings.repairs.push_back(
        {"degenerate_face", repeated.count, repeated.example,
         "removed " + std::to_string(repeated.count) + " face(s) that repeat a vertex; first: " + repeated.first});
  if (duplicate.count > 0)
    findings.repairs.push_back(
        {"duplicate_face", duplicate.count, duplicate.example,
         "removed " + std::to_string(duplicate.count) +
             " duplicate face(s) (same vertices as an earlier face); first: " + duplicate.first});
  if (zero_area.count > 0)
    findings.warnings.push_back(
        {"zero_area_face", zero_area.count, zero_area.example,
         std::to_string(zero_area.count) + " face(s) have zero area; first: " + zero_area.first});
  if (unreferenced.count > 0)
    findings.warnings.push_back(
        {"unreferenced_vertex", unreferenced.count, unreferenced.example,
         std::to_string(unreferenced.count) + " vertex/vertices are used by no face" +
             (non_finite > 0 ? " (" + std::to_string(non_finite) + " of them with a non-finite coordinate)" : "") +
             "; first: " + unreferenced.first});

  std::vector<int> kept;
  kept.reserve(static_cast<size_t>(m));
  for (Eigen::Index f = 0; f < m; ++f)
    if (keep[f]) kept.push_back(static_cast<int>(f));
  if (kept.empty()) {
    std::ostringstream s;
    s << "no valid face left: all " << m << " face(s) repeat a vertex or duplicate another face; first: "
      << (repeated.count > 0 ? repeated.first : duplicate.first);
    throw std::invalid_argument(s.str());
  }
  return Eigen::Map<VectorXi>(kept.data(), static_cast<Eigen::Index>(kept.size()));
}

}  // namespace genusmap
