// Benchmark peer: CGAL's Surface_mesh_parameterization on a disk (one boundary loop), for bench/bench_unwrap.py.
//
//   cgal_parameterize mvc|lscm IN.off OUT.uv
//
// mvc:  Mean_value_coordinates_parameterizer_3 with the circular (arc-length) border, CGAL's default solver
//       (Eigen BiCGSTAB + IncompleteLUT).
// lscm: LSCM_parameterizer_3 with its default two pinned vertices and solver (OpenNL over Eigen SimplicialLDLT).
//
// Only the parameterize() call is timed. OUT.uv receives the UV of every vertex in the order of IN.off as raw
// little-endian float64 pairs (u0 v0 u1 v1 ...). One JSON line on stdout reports status and seconds; the exit code is
// 0 on success, 1 when CGAL reports an error, 2 for bad arguments or input.

#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/Circular_border_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Error_code.h>
#include <CGAL/Surface_mesh_parameterization/LSCM_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Mean_value_coordinates_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>
#include <CGAL/boost/graph/IO/OFF.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point_2 = Kernel::Point_2;
using Point_3 = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point_3>;
using Vertex = boost::graph_traits<Mesh>::vertex_descriptor;
using Halfedge = boost::graph_traits<Mesh>::halfedge_descriptor;
namespace SMP = CGAL::Surface_mesh_parameterization;

int fail(const std::string& message, int code) {
  std::cout << "{\"status\": \"" << message << "\", \"seconds\": null}" << std::endl;
  return code;
}

template <class Parameterizer>
std::pair<SMP::Error_code, double> run(Mesh& mesh, Halfedge border, Mesh::Property_map<Vertex, Point_2> uv) {
  Parameterizer parameterizer;
  const auto start = std::chrono::steady_clock::now();
  const SMP::Error_code status = SMP::parameterize(mesh, parameterizer, border, uv);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  return {status, elapsed.count()};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: cgal_parameterize mvc|lscm IN.off OUT.uv\n";
    return 2;
  }
  const std::string method = argv[1];
  if (method != "mvc" && method != "lscm") return fail("unknown method " + method, 2);

  Mesh mesh;
  std::ifstream in(argv[2]);
  if (!in || !CGAL::IO::read_OFF(in, mesh) || mesh.is_empty()) return fail("cannot read a mesh from the OFF", 2);
  if (!CGAL::is_triangle_mesh(mesh)) return fail("not a triangle mesh", 2);

  // The longest border cycle is the disk's boundary (there should be exactly one).
  std::vector<Halfedge> borders;
  CGAL::Polygon_mesh_processing::extract_boundary_cycles(mesh, std::back_inserter(borders));
  if (borders.empty()) return fail("the mesh has no boundary", 2);
  Halfedge border = borders.front();
  double longest = -1.0;
  for (Halfedge h : borders) {
    double length = 0.0;
    for (Halfedge e : CGAL::halfedges_around_face(h, mesh))
      length += CGAL::Polygon_mesh_processing::edge_length(e, mesh);
    if (length > longest) longest = length, border = h;
  }

  auto uv = mesh.add_property_map<Vertex, Point_2>("v:uv", Point_2(0, 0)).first;
  std::pair<SMP::Error_code, double> result;
  if (method == "mvc")
    result = run<SMP::Mean_value_coordinates_parameterizer_3<Mesh>>(mesh, border, uv);
  else
    result = run<SMP::LSCM_parameterizer_3<Mesh>>(mesh, border, uv);

  std::vector<double> out;
  out.reserve(2 * mesh.number_of_vertices());
  for (Vertex v : mesh.vertices()) {
    out.push_back(uv[v].x());
    out.push_back(uv[v].y());
  }
  std::FILE* file = std::fopen(argv[3], "wb");
  if (!file) return fail("cannot write the UV file", 2);
  const size_t written = std::fwrite(out.data(), sizeof(double), out.size(), file);
  std::fclose(file);
  if (written != out.size()) return fail("short write of the UV file", 2);

  std::cout << "{\"status\": \"" << SMP::get_error_message(result.first)
            << "\", \"ok\": " << (result.first == SMP::OK ? "true" : "false") << ", \"seconds\": " << result.second
            << ", \"vertices\": " << mesh.number_of_vertices() << ", \"faces\": " << mesh.number_of_faces()
            << ", \"border_cycles\": " << borders.size() << "}" << std::endl;
  return result.first == SMP::OK ? 0 : 1;
}
