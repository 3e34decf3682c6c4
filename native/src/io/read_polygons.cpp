#include "genusmap/io/read_polygons.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <algorithm>
#include <cctype>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cmath>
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

// True if `words` starts with `count` numbers that are finite (OpenMesh's readers stop parsing at "nan" or "inf" and
// then misread or drop the rest); `bad` receives the first offending token.
bool finite_coordinates(std::istringstream& words, int count, std::string& bad) {
  for (int k = 0; k < count; ++k) {
    std::string token;
    if (!(words >> token)) {
      bad = "(missing)";
      return false;
    }
    char* end = nullptr;
    const double x = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size() || !std::isfinite(x)) {
      bad = token.substr(0, 32);
      return false;
    }
  }
  return true;
}

// OFF files written by many tools (CGAL's among them) carry '#' comment lines before the OFF keyword and between
// sections, and blank lines before it, which OpenMesh's OFF reader rejects; those lines are removed. OpenMesh's
// reader also trusts each face line's vertex count and grows its index list until that count is reached even when
// the line ends early (a corrupt "2000000000 1 2 3" exhausts memory), and misreads garbage headers, so the header,
// the counts and every face line are checked here first.
// Returns true if `text` holds a cleaned copy to read instead of the file; throws std::invalid_argument for a
// malformed file.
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
    if (body.empty() && line.find("BINARY") != std::string::npos)
      throw std::invalid_argument("binary OFF is not supported (OpenMesh's binary OFF reader cannot be made safe "
                                  "against corrupt files); save it as ASCII OFF, PLY or OBJ");
    body.push_back(line);
  }
  // Header: a keyword ending in OFF (OFF, COFF, NOFF, STOFF, ...), then "#V #F [#E]" on the same or the next line;
  // then #V vertex lines and #F face lines. Anything else is refused here, before OpenMesh's reader sees it.
  if (body.empty()) throw std::invalid_argument("the file is empty");
  std::istringstream header(body[0]);
  std::string keyword;
  header >> keyword;
  if (keyword.size() < 3 || keyword.compare(keyword.size() - 3, 3, "OFF") != 0)
    throw std::invalid_argument("it does not start with an OFF header");
  // the counts: two or three whole numbers, alone on their line (or after the keyword)
  auto parse_counts = [](std::istream& in, long long& nv, long long& nf) {
    std::vector<std::string> tokens;
    for (std::string t; in >> t;) tokens.push_back(t);
    if (tokens.size() < 2 || tokens.size() > 3) return false;
    for (const std::string& t : tokens)
      if (t.size() > 12 || t.find_first_not_of("0123456789") != std::string::npos) return false;
    nv = std::stoll(tokens[0]);
    nf = std::stoll(tokens[1]);
    return true;
  };
  long long n_vertices = -1, n_faces = -1;
  size_t first_vertex_line = 1;
  std::string rest;
  std::getline(header, rest);
  std::istringstream same_line(rest);
  if (rest.find_first_not_of(" \t\r") == std::string::npos) {
    if (body.size() < 2) throw std::invalid_argument("no vertex and face counts after the OFF header");
    std::istringstream counts(body[1]);
    if (!parse_counts(counts, n_vertices, n_faces))
      throw std::invalid_argument("the line after the OFF header is not '#vertices #faces [#edges]'");
    first_vertex_line = 2;
  } else if (!parse_counts(same_line, n_vertices, n_faces)) {
    throw std::invalid_argument("the OFF header line is not 'OFF #vertices #faces [#edges]'");
  } else {
    // OpenMesh expects the counts on their own line: move them there
    body.insert(body.begin() + 1, rest);
    body[0] = keyword;
    first_vertex_line = 2;
    changed = true;
  }
  if (n_vertices == 0 || n_faces == 0)
    throw std::invalid_argument(std::string("it contains no ") + (n_vertices == 0 ? "vertices" : "faces"));
  if (n_vertices < 0 || n_faces < 0) throw std::invalid_argument("negative vertex or face count");
  const long long lines_left = static_cast<long long>(body.size()) - static_cast<long long>(first_vertex_line);
  if (n_vertices + n_faces > lines_left)
    throw std::invalid_argument("it declares " + std::to_string(n_vertices) + " vertices and " +
                                std::to_string(n_faces) + " faces but has only " + std::to_string(lines_left) +
                                " lines after its header");
  for (long long v = 0; v < n_vertices; ++v) {
    std::istringstream vertex(body[static_cast<size_t>(static_cast<long long>(first_vertex_line) + v)]);
    std::string bad;
    if (!finite_coordinates(vertex, 3, bad))
      throw std::invalid_argument("vertex " + std::to_string(v) + " has the coordinate '" + bad +
                                  "', not a finite number");
  }
  const long long first_face = static_cast<long long>(first_vertex_line) + n_vertices;
  for (long long f = 0; f < n_faces; ++f) {
    std::istringstream face(body[static_cast<size_t>(first_face + f)]);
    long long k = 0;
    if (!(face >> k)) throw std::invalid_argument("face " + std::to_string(f) + " has no vertex count");
    long long listed = 0;
    for (long long index; listed <= k && face >> index;) ++listed;
    if (k < 0 || listed < k)
      throw std::invalid_argument("face " + std::to_string(f) + " declares " + std::to_string(k) +
                                  " vertices but lists " + std::to_string(listed));
  }
  if (!changed) return false;
  for (const std::string& l : body) kept += l + '\n';
  text = std::move(kept);
  return true;
}

// OpenMesh's PLY header parser can loop forever or crash on a malformed header, so the header is checked here first:
// the "ply" magic, a format line, and only comment / obj_info / element / property lines with known types, up to
// end_header; element counts must be whole numbers the file's size can hold. Throws std::invalid_argument.
void check_ply_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  const auto file_size = static_cast<long long>(in.tellg());
  in.seekg(0);
  static const std::vector<std::string> types = {"char",   "uchar",  "short",   "ushort",  "int",    "uint",
                                                 "float",  "double", "int8",    "uint8",   "int16",  "uint16",
                                                 "int32",  "uint32", "float32", "float64"};
  auto known = [&](const std::string& t) { return std::find(types.begin(), types.end(), t) != types.end(); };
  auto fail = [&](const std::string& why) { throw std::invalid_argument("'" + path + "' has a broken PLY header: " + why); };
  std::string line;
  size_t read = 0;
  int number = 0;
  bool format = false, has_element = false;
  long long declared = 0;
  while (std::getline(in, line)) {
    read += line.size() + 1;
    ++number;
    if (read > (1u << 16)) fail("no end_header in the first 64 KiB");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream split(line);
    std::vector<std::string> tokens;
    for (std::string t; split >> t;) tokens.push_back(t);
    const std::string keyword = tokens.empty() ? std::string() : tokens[0];
    std::istringstream words(line);
    std::string skip;
    words >> skip;
    auto name_ok = [](const std::string& n) {
      return !n.empty() && n.size() < 64 &&
             std::all_of(n.begin(), n.end(), [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'; });
    };
    if (number == 1) {
      if (keyword != "ply") fail("it does not start with 'ply'");
      continue;
    }
    if (keyword == "end_header") {
      if (!format) fail("no format line");
      if (!has_element) fail("no element");
      if (declared > file_size) fail("its elements cannot fit in a file of " + std::to_string(file_size) + " bytes");
      return;
    }
    // OpenMesh reads the header word by word: binary bytes, or a keyword in the middle of a line, would be read as
    // the start of another declaration
    if (!std::all_of(line.begin(), line.end(), [](char ch) { return ch == '\t' || (ch >= 0x20 && ch < 0x7f); }))
      fail("line " + std::to_string(number) + " holds bytes that are not text");
    for (size_t k = 1; k < tokens.size(); ++k)
      if (tokens[k] == "element" || tokens[k] == "property" || tokens[k] == "format" || tokens[k] == "end_header" ||
          tokens[k] == "comment" || tokens[k] == "obj_info")
        fail("line " + std::to_string(number) + " holds the keyword '" + tokens[k] + "' in the middle");
    if (keyword == "comment" || keyword == "obj_info" || keyword.empty()) continue;
    if (keyword == "format") {
      std::string kind, version;
      words >> kind >> version;
      if (tokens.size() != 3 || version != "1.0" ||
          (kind != "ascii" && kind != "binary_little_endian" && kind != "binary_big_endian"))
        fail("line " + std::to_string(number) + " is not 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      format = true;
    } else if (keyword == "element") {
      std::string name, count;
      words >> name >> count;
      if (tokens.size() != 3 || !name_ok(name) || count.empty() ||
          count.find_first_not_of("0123456789") != std::string::npos || count.size() > 12)
        fail("line " + std::to_string(number) + " is not 'element NAME COUNT'");
      declared += std::stoll(count);  // every element takes at least one byte
      has_element = true;
    } else if (keyword == "property") {
      if (!has_element) fail("a property before any element on line " + std::to_string(number));
      std::string type, a, b, name;
      words >> type;
      if (type == "list") {
        words >> a >> b >> name;
        if (tokens.size() != 5 || !known(a) || !known(b) || !name_ok(name))
          fail("line " + std::to_string(number) + " is not 'property list TYPE TYPE NAME'");
      } else {
        words >> name;
        if (tokens.size() != 3 || !known(type) || !name_ok(name))
          fail("line " + std::to_string(number) + " is not 'property TYPE NAME'");
      }
    } else {
      fail("unexpected '" + keyword.substr(0, 32) + "' on line " + std::to_string(number));
    }
  }
  fail("no end_header");
}

// OpenMesh's OBJ reader asserts (aborting the process, Blender included) on face corners whose vertex, texture or
// normal index is out of range or malformed, so every 'f' line is checked here first. Throws std::invalid_argument.
void check_obj(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  long long counts[3] = {0, 0, 0};  // v, vt, vn declared so far
  std::string line;
  long long number = 0;
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument("line " + std::to_string(number) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++number;
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "v") {
      std::string bad;
      if (!finite_coordinates(words, 3, bad))
        fail("vertex " + std::to_string(counts[0]) + " has the coordinate '" + bad + "', not a finite number");
      ++counts[0];
    }
    if (keyword == "vt") ++counts[1];
    if (keyword == "vn") ++counts[2];
    if (keyword != "f") continue;
    int corners = 0;
    for (std::string corner; words >> corner; ++corners) {
      // v, v/vt, v//vn or v/vt/vn, each a non-zero integer (negative: relative to the end), within range
      std::vector<std::string> parts{""};
      for (char c : corner) {
        if (c == '/')
          parts.emplace_back();
        else
          parts.back() += c;
      }
      if (parts.size() > 3 || parts[0].empty()) fail("face corner '" + corner.substr(0, 32) + "' is malformed");
      for (size_t k = 0; k < parts.size(); ++k) {
        if (parts[k].empty()) {
          if (k == 1) continue;  // v//vn
          fail("face corner '" + corner.substr(0, 32) + "' is malformed");
        }
        const std::string& t = parts[k];
        const size_t digits = t[0] == '-' ? 1 : 0;
        if (t.size() == digits || t.size() > 18 || t.find_first_not_of("0123456789", digits) != std::string::npos)
          fail("face corner '" + corner.substr(0, 32) + "' is not made of indices");
        const long long index = std::stoll(t);
        if (index == 0 || std::llabs(index) > counts[k])
          fail("face corner '" + corner.substr(0, 32) + "' refers to " + std::string(k == 0 ? "vertex" : k == 1 ? "texture coordinate" : "normal") +
               " " + t + " but only " + std::to_string(counts[k]) + " are defined before it");
      }
    }
    if (corners < 3) fail("a face needs at least three corners");
  }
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

  if (extension == ".ply") check_ply_header(path);
  if (extension == ".obj") {
    try {
      check_obj(path);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("cannot read '" + path + "': " + e.what());
    }
  }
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

  for (size_t v = 0; v < importer.points.size(); ++v)  // binary PLY and STL bodies are not checked before reading
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(importer.points[v][k]))
        throw std::invalid_argument("cannot read '" + path + "': vertex " + std::to_string(v) +
                                    " has a coordinate that is not a finite number");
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
