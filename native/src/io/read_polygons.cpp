#include "genusmap/io/read_polygons.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <cctype>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/openmesh_log.h"

namespace genusmap {
namespace {

using namespace OpenMesh;

// An OpenMesh importer that keeps the file's points and polygons exactly as read. OpenMesh's own importer builds a
// half-edge mesh and silently isolates or drops every face that would make it non-manifold; here nothing is dropped.
class PolygonSoupImporter : public IO::BaseImporter {
 public:
  std::vector<Vec3d> points;
  std::vector<int> loop_vertices;
  std::vector<int> polygon_sizes;

  VertexHandle add_vertex(const Vec3f& p) override { return add_vertex(Vec3d(p)); }
  VertexHandle add_vertex(const Vec3d& p) override {
    points.push_back(p);
    return VertexHandle(static_cast<int>(points.size()) - 1);
  }
  VertexHandle add_vertex() override { return add_vertex(Vec3d(0.0, 0.0, 0.0)); }
  FaceHandle add_face(const VHandles& polygon) override {
    for (const VertexHandle& vh : polygon) loop_vertices.push_back(vh.idx());
    polygon_sizes.push_back(static_cast<int>(polygon.size()));
    return FaceHandle(static_cast<int>(polygon_sizes.size()) - 1);
  }
  void set_point(VertexHandle vh, const Vec3f& p) override {
    if (vh.idx() >= 0 && static_cast<size_t>(vh.idx()) < points.size()) points[vh.idx()] = Vec3d(p);
  }
  size_t n_vertices() const override { return points.size(); }
  size_t n_faces() const override { return polygon_sizes.size(); }
  size_t n_edges() const override { return 0; }
  void reserve(unsigned int nV, unsigned int, unsigned int nF) override {
    // sizes come from file headers: cap what is reserved so a lying header cannot exhaust memory
    points.reserve(std::min(nV, 1u << 20));
    polygon_sizes.reserve(std::min(nF, 1u << 20));
    loop_vertices.reserve(3 * static_cast<size_t>(std::min(nF, 1u << 20)));
  }

  // Attributes genusmap does not read (normals, colours, texture coordinates, status) and half-edge level calls.
  HalfedgeHandle add_edge(VertexHandle _vh0, VertexHandle _vh1) override { return HalfedgeHandle(); }
  FaceHandle add_face(HalfedgeHandle ) override { return FaceHandle(); }
  void add_face_texcoords( FaceHandle , VertexHandle , const std::vector<Vec2f>& _face) override {}
  void add_face_texcoords( FaceHandle , VertexHandle , const std::vector<Vec3f>& _face) override {}
  void set_face_texindex( FaceHandle , int) override {}
  void set_halfedge(VertexHandle , HalfedgeHandle ) override {}
  void set_normal(VertexHandle , const Vec3f& ) override {}
  void set_normal(VertexHandle , const Vec3d& ) override {}
  void set_color(VertexHandle , const Vec3uc& ) override {}
  void set_color(VertexHandle , const Vec4uc& ) override {}
  void set_color(VertexHandle , const Vec3f& ) override {}
  void set_color(VertexHandle , const Vec4f& ) override {}
  void set_texcoord(VertexHandle , const Vec2f& ) override {}
  void set_status(VertexHandle , const OpenMesh::Attributes::StatusInfo& ) override {}
  void set_next(HalfedgeHandle , HalfedgeHandle ) override {}
  void set_face(HalfedgeHandle , FaceHandle ) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle , const Vec2f& ) override {}
  void set_texcoord(VertexHandle , const Vec3f& ) override {}
  void set_texcoord(HalfedgeHandle , const Vec3f& ) override {}
  void set_status(HalfedgeHandle , const OpenMesh::Attributes::StatusInfo& ) override {}
  void set_color(EdgeHandle , const Vec3uc& ) override {}
  void set_color(EdgeHandle , const Vec4uc& ) override {}
  void set_color(EdgeHandle , const Vec3f& ) override {}
  void set_color(EdgeHandle , const Vec4f& ) override {}
  void set_status(EdgeHandle , const OpenMesh::Attributes::StatusInfo& ) override {}
  void set_normal(FaceHandle , const Vec3f& ) override {}
  void set_normal(FaceHandle , const Vec3d& ) override {}
  void set_color(FaceHandle , const Vec3uc& ) override {}
  void set_color(FaceHandle , const Vec4uc& ) override {}
  void set_color(FaceHandle , const Vec3f& ) override {}
  void set_color(FaceHandle , const Vec4f& ) override {}
  void set_status(FaceHandle , const OpenMesh::Attributes::StatusInfo& ) override {}
  void add_texture_information( int _id , std::string) override {}
};

// OFF files written by many tools (CGAL's among them) carry '#' comment lines before the OFF keyword and between
// sections, and blank lines before it, which OpenMesh's OFF reader rejects; those lines are removed. OpenMesh's
// reader also trusts each face line's vertex count and grows its index list until that count is reached even when
// the line ends early (a corrupt "2000000000 1 2 3" exhausts memory), so face lines are checked here first.
// Returns true if `text` holds a cleaned copy to read instead of the file; throws std::invalid_argument for a
// face line whose count exceeds what it lists.
bool clean_ascii_off(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream all;
  all << in.rdbuf();
  std::istringstream lines(all.str());
  std::string line, kept;
  bool changed = false;
  std::vector<std::string> body;  // non-comment lines
  while (std::getline(lines, line)) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') {  // comment or blank line
      changed = true;
      continue;
    }
    if (body.empty() && line.find("BINARY") != std::string::npos) return false;  // binary body: OpenMesh's own
    body.push_back(line);
  }
  // Header: a keyword line ending in OFF, then "#V #F [#E]"; then #V vertex lines and #F face lines.
  long long n_vertices = -1, n_faces = -1;
  if (body.size() >= 2 && body[0].find("OFF") != std::string::npos) {
    std::istringstream counts(body[1]);
    if (!(counts >> n_vertices >> n_faces)) n_vertices = n_faces = -1;
  }
  if (n_vertices >= 0 && n_faces >= 0) {
    const long long first_face = 2 + n_vertices;
    for (long long f = 0; f < n_faces && first_face + f < static_cast<long long>(body.size()); ++f) {
      std::istringstream face(body[static_cast<size_t>(first_face + f)]);
      long long k = 0;
      if (!(face >> k)) continue;
      long long listed = 0;
      for (long long index; listed <= k && face >> index;) ++listed;
      if (k < 0 || listed < k)
        throw std::invalid_argument("face " + std::to_string(f) + " declares " +
                                    std::to_string(k) + " vertices but lists " + std::to_string(listed));
    }
  }
  if (!changed) return false;
  for (const std::string& l : body) kept += l + '\n';
  text = std::move(kept);
  return true;
}

struct TemporaryFile {
  std::string path;
  explicit TemporaryFile(const std::string& suffix) {
    std::string pattern = (std::filesystem::temp_directory_path() / "genusmap-XXXXXX").string() + suffix;
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    const int fd = mkstemps(name.data(), static_cast<int>(suffix.size()));
    if (fd < 0) throw std::invalid_argument("cannot create a temporary file in " + pattern);
    close(fd);
    path = name.data();
  }
  ~TemporaryFile() { std::remove(path.c_str()); }
};

}  // namespace

PolygonSoup read_polygons(const std::string& path) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw std::invalid_argument("cannot open '" + path + "'");
  }
  const size_t dot = path.find_last_of('.');
  std::string extension = dot == std::string::npos ? std::string() : path.substr(dot);
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension != ".obj" && extension != ".off" && extension != ".ply" && extension != ".stl")
    throw std::invalid_argument("'" + path + "' is not a mesh format genusmap reads (.obj .off .ply .stl)");
  IO::_IOManager_& io = IO::IOManager();

  PolygonSoupImporter importer;
  IO::Options options;
  OpenMeshLogCapture log;
  bool ok = false;
  try {
    std::string off_text;
    if (extension == ".off" && clean_ascii_off(path, off_text)) {
      // OpenMesh's stream entry point skips the header check its file entry point does, so the cleaned text goes
      // through a private temporary file.
      TemporaryFile clean(".off");
      {
        std::ofstream out(clean.path, std::ios::binary);
        out << off_text;
        if (!out) throw std::invalid_argument("cannot write a temporary file to read '" + path + "'");
      }
      ok = io.read(clean.path, importer, options);
    } else {
      ok = io.read(path, importer, options);
    }
  } catch (const std::exception& e) {
    throw std::invalid_argument("cannot read '" + path + "': " + e.what());
  }
  if (!ok) {
    const std::string why = log.text();
    throw std::invalid_argument("cannot read '" + path + "'" + (why.empty() ? std::string() : ": " + why));
  }
  if (importer.points.empty() || importer.polygon_sizes.empty())
    throw std::invalid_argument("'" + path + "' contains no " +
                                std::string(importer.points.empty() ? "vertices" : "faces"));

  PolygonSoup soup;
  soup.positions.resize(static_cast<Eigen::Index>(importer.points.size()), 3);
  for (size_t v = 0; v < importer.points.size(); ++v)
    for (int k = 0; k < 3; ++k) soup.positions(static_cast<Eigen::Index>(v), k) = importer.points[v][k];
  soup.loop_vertices = Eigen::Map<VectorXi>(importer.loop_vertices.data(),
                                            static_cast<Eigen::Index>(importer.loop_vertices.size()));
  soup.polygon_sizes = Eigen::Map<VectorXi>(importer.polygon_sizes.data(),
                                            static_cast<Eigen::Index>(importer.polygon_sizes.size()));
  return soup;
}

}  // namespace genusmap
