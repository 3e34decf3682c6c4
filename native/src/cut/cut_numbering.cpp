// to_input_numbering (declared in cut/cut_handles.h): a handle cut renumbered from the Mesh's vertices to the input's.
#include <stdexcept>
#include <string>

#include "genusmap/cut/cut_handles.h"

namespace genusmap {

CutResult to_input_numbering(const CutResult& cut, const Mesh& mesh) {
  const VectorXi& origin = mesh.surface.vertex_origin;
  const auto input_vertex = [&](int v, const char* where) {
    if (v < 0 || v >= origin.size())
      throw std::invalid_argument(std::string(where) + " vertex " + std::to_string(v) +
                                  " is not a vertex of the mesh (" + std::to_string(origin.size()) + " vertices)");
    return origin[v];
  };
  CutResult out = cut;
  out.vertex_rank.clear();  // ranks Mesh vertices: the input's welded or split ones have no rank of their own
  for (std::array<int, 2>& seam : out.seams)
    for (int& v : seam) v = input_vertex(v, "seam");
  for (CutLoop& loop : out.loops)
    for (int& v : loop.vertices) v = input_vertex(v, "loop");
  return out;
}

}  // namespace genusmap
