// The benchmarks' floor: the time of one Cholesky solve of the cotangent Laplacian of a mesh (symbolic analysis,
// numeric factorization and one solve), with the library's sparse solver (CHOLMOD when built with it).
//
// usage: laplacian_solve <mesh file> [runs] [budget seconds]
// Solves up to `runs` times (default 1), stopping once the runs add up to `budget` seconds (default 5), and prints
// one JSON line: {"seconds": <least time of a run>, "runs": <runs made>, "backend": "<solver>"}.
// Bad input prints {"error": "..."} and exits with 2.
#include <Eigen/Sparse>
#include <algorithm>
#include <chrono>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>

#include "genusmap/geometry/cotan_laplacian.h"
#include "genusmap/io/read_polygons.h"
#include "genusmap/mesh/triangulate_polygons.h"
#include "genusmap/solve/sparse_solver.h"

namespace {

// Escapes a message for a JSON string.
std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
      continue;
    }
    out += c;
  }
  return out + "\"";
}

// Seconds for one factorization and solve of L (a fresh solver each time, so the symbolic analysis is timed too).
double time_one_solve(const Eigen::SparseMatrix<double>& L) {
  const Eigen::MatrixXd b = Eigen::MatrixXd::Ones(L.rows(), 1);
  const auto start = std::chrono::steady_clock::now();
  genusmap::SparseSolver solver;
  solver.factor(L);
  const Eigen::MatrixXd x = solver.solve(b);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!x.allFinite()) throw std::runtime_error("the solve produced non-finite values");
  return seconds;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2 || argc > 4) throw std::invalid_argument("usage: laplacian_solve <mesh file> [runs] [budget seconds]");
    const int runs = argc > 2 ? std::stoi(argv[2]) : 1;
    const double budget = argc > 3 ? std::stod(argv[3]) : 5.0;
    if (runs < 1) throw std::invalid_argument("runs must be at least 1");
    const genusmap::PolygonSoup soup = genusmap::read_polygons(argv[1]);
    const genusmap::Triangulation t = genusmap::triangulate_polygons(soup.loop_vertices, soup.polygon_sizes);
    Eigen::SparseMatrix<double> L = genusmap::cotan_laplacian(soup.positions, t.faces);
    Eigen::SparseMatrix<double> I(L.rows(), L.cols());
    I.setIdentity();
    L += 1e-8 * I;  // the Laplacian is singular; a tiny shift makes it definite without changing the work
    double best = std::numeric_limits<double>::infinity(), spent = 0.0;
    int made = 0;
    while (made < runs && (made == 0 || spent < budget)) {
      const double seconds = time_one_solve(L);
      best = std::min(best, seconds);
      spent += seconds;
      ++made;
    }
    std::cout << "{\"seconds\": " << best << ", \"runs\": " << made
              << ", \"backend\": " << json_string(genusmap::SparseSolver::backend()) << "}" << std::endl;
    return 0;
  } catch (const std::exception& error) {
    std::cout << "{\"error\": " << json_string(error.what()) << "}" << std::endl;
    return 2;
  }
}
