#include "genusmap/io/read_polygons.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "io/format_readers.h"

namespace genusmap {
namespace {

std::string lower_extension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

std::string whole_file(const std::string& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (std::filesystem::is_directory(status))
    throw std::invalid_argument("'" + path + "' is a directory, not a mesh file");
  if (!std::filesystem::exists(status)) throw std::invalid_argument("cannot open '" + path + "': no such file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::invalid_argument("cannot open '" + path + "'");
  const std::streamoff size = in.tellg();
  if (size < 0) throw std::invalid_argument("cannot read '" + path + "': its size is unknown");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), size)) throw std::invalid_argument("cannot read '" + path + "': the read failed");
  return bytes;
}

// Every reader checks its own indices and coordinates with the line they come from; this repeats the checks on the
// result, so that no reader can hand on an index out of range or a coordinate that is not finite.
void check(const std::string& path, const io::PolygonLists& lists) {
  const std::size_t n = lists.vertex_count();
  if (n == 0) io::refuse(path, "it contains no vertices");
  if (lists.polygon_sizes.empty()) io::refuse(path, "it contains no faces");
  for (std::size_t v = 0; v < n; ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(lists.coordinates[3 * v + static_cast<std::size_t>(k)]))
        io::refuse(path, "vertex " + std::to_string(v) + " has a coordinate that is not a finite number");
  std::size_t corner = 0;
  for (std::size_t p = 0; p < lists.polygon_sizes.size(); ++p)
    for (int k = 0; k < lists.polygon_sizes[p]; ++k, ++corner) {
      const int index = lists.loop_vertices[corner];
      if (index < 0 || static_cast<std::size_t>(index) >= n)
        io::refuse(path, "face " + std::to_string(p) + " uses vertex " + std::to_string(index) + " but the file has " +
                             std::to_string(n) + " vertices");
    }
  if (corner != lists.loop_vertices.size()) io::refuse(path, "its face sizes do not match its face corners");
}

}  // namespace

PolygonSoup read_polygons(const std::string& path) {
  const std::string extension = lower_extension(path);
  if (extension != ".obj" && extension != ".off" && extension != ".ply" && extension != ".stl")
    throw std::invalid_argument("'" + path + "' is not a mesh format genusmap reads (.obj .off .ply .stl)");
  const std::string bytes = whole_file(path);
  if (bytes.empty()) io::refuse(path, "the file is empty");
  io::PolygonLists lists;
  if (extension == ".obj")
    lists = io::read_obj(path, bytes);
  else if (extension == ".off")
    lists = io::read_off(path, bytes);
  else if (extension == ".ply")
    lists = io::read_ply(path, bytes);
  else
    lists = io::read_stl(path, bytes);
  check(path, lists);

  PolygonSoup soup;
  const auto n = static_cast<Eigen::Index>(lists.vertex_count());
  soup.positions = Eigen::Map<const RowMatrixX3d>(lists.coordinates.data(), n, 3);
  soup.loop_vertices =
      Eigen::Map<const VectorXi>(lists.loop_vertices.data(), static_cast<Eigen::Index>(lists.loop_vertices.size()));
  soup.polygon_sizes =
      Eigen::Map<const VectorXi>(lists.polygon_sizes.data(), static_cast<Eigen::Index>(lists.polygon_sizes.size()));
  return soup;
}

}  // namespace genusmap
