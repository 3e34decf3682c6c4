#include "genusmap/mesh/component_submesh.h"

#include <stdexcept>
#include <vector>

namespace genusmap {

Submesh component_submesh(const Mesh& mesh, int component) {
  if (component < 0 || component >= mesh.surface.component_count())
    throw std::invalid_argument("component " + std::to_string(component) + " does not exist");
  const RowMatrixX3i& F = mesh.surface.faces;
  std::vector<int> local(static_cast<size_t>(mesh.vertex_count()), -1);
  std::vector<int> faces, vertices;
  for (int f = 0; f < F.rows(); ++f) {
    if (mesh.surface.face_component[f] != component) continue;
    faces.push_back(f);
    for (int k = 0; k < 3; ++k)
      if (local[F(f, k)] < 0) {
        local[F(f, k)] = static_cast<int>(vertices.size());
        vertices.push_back(F(f, k));
      }
  }
  Submesh s;
  s.mesh_vertex = Eigen::Map<VectorXi>(vertices.data(), static_cast<Eigen::Index>(vertices.size()));
  s.mesh_face = Eigen::Map<VectorXi>(faces.data(), static_cast<Eigen::Index>(faces.size()));
  s.positions.resize(s.mesh_vertex.size(), 3);
  for (Eigen::Index v = 0; v < s.mesh_vertex.size(); ++v) s.positions.row(v) = mesh.positions.row(s.mesh_vertex[v]);
  s.faces.resize(s.mesh_face.size(), 3);
  for (Eigen::Index f = 0; f < s.mesh_face.size(); ++f)
    for (int k = 0; k < 3; ++k) s.faces(f, k) = local[F(s.mesh_face[f], k)];
  return s;
}

}  // namespace genusmap
