// Wavefront OBJ: 'v x y z [w | r g b]' vertices, 'vt' and 'vn' (counted, so that face corners can be checked), and
// 'f' faces of three or more corners 'v', 'v/vt', 'v//vn' or 'v/vt/vn', each index 1-based or negative (relative to
// the last one defined). Everything else ('o', 'g', 's', 'usemtl', 'mtllib', 'l', 'p', curves, ...) is skipped. '#'
// starts a comment; a line ending in '\' continues on the next one.
#include <string>

#include "io/format_readers.h"

namespace genusmap::io {
namespace {

const char* const kinds[3] = {"vertex", "texture coordinate", "normal"};

// The vertex index of one face corner, 0-based; `defined` counts the v, vt, vn lines before the face.
int corner_vertex(std::string_view corner, const long long defined[3], const std::string& path, long long line) {
  const auto where = [line] { return line_name(line); };  // built only for a message
  auto malformed = [&](const char* why) { refuse(path, where() + ": face corner " + quoted(corner) + " is " + why); };
  std::string_view parts[3];
  int n = 0;
  std::size_t start = 0;
  for (;;) {
    const std::size_t slash = corner.find('/', start);
    if (n == 3) malformed("malformed (more than v/vt/vn)");
    parts[n++] = corner.substr(start, slash == std::string_view::npos ? std::string_view::npos : slash - start);
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  int vertex = -1;
  for (int k = 0; k < n; ++k) {
    if (parts[k].empty()) {
      if (k == 1) continue;  // v//vn, or v/ with nothing after it
      malformed("malformed");
    }
    long long index = 0;
    if (!parse_integer(parts[k], index)) malformed("not made of indices");
    const long long resolved = index < 0 ? defined[k] + index : index - 1;
    if (index == 0 || resolved < 0 || resolved >= defined[k])
      refuse(path, where() + ": face corner " + quoted(corner) + " refers to " + kinds[k] + " " +
                       std::string(parts[k]) + " but only " + std::to_string(defined[k]) + " are defined before it");
    if (k == 0) vertex = static_cast<int>(resolved);
  }
  return vertex;
}

}  // namespace

PolygonLists read_obj(const std::string& path, std::string_view text) {
  PolygonLists out;
  out.coordinates.reserve(3 * capped_reserve(text.size() / 64, 1, text.size()));
  long long defined[3] = {0, 0, 0};  // v, vt, vn lines so far
  Lines lines(without_bom(text));
  std::string_view raw;
  std::string joined;  // a line continued with '\'
  while (lines.next(raw)) {
    std::string_view line = strip_comment(raw);
    const long long first_number = lines.number();
    if (!line.empty() && line.back() == '\\') {  // continued: append the next lines (in place, linear time)
      joined.assign(line.substr(0, line.size() - 1));
      for (std::string_view more; lines.next(more);) {
        more = strip_comment(more);
        joined += ' ';
        const bool continues = !more.empty() && more.back() == '\\';
        joined.append(more.substr(0, more.size() - (continues ? 1 : 0)));
        if (!continues) break;
      }
      line = joined;
    }
    Tokens tokens(line);
    std::string_view keyword;
    if (!tokens.next(keyword)) continue;
    if (keyword == "v") {
      read_coordinates(tokens, 3, defined[0], path, first_number, out.coordinates);
      ++defined[0];
    } else if (keyword == "vt") {
      ++defined[1];
    } else if (keyword == "vn") {
      ++defined[2];
    } else if (keyword == "f") {
      int corners = 0;
      for (std::string_view corner; tokens.next(corner); ++corners)
        out.loop_vertices.push_back(corner_vertex(corner, defined, path, first_number));
      if (corners < 3)
        refuse(path, line_name(first_number) + ": a face needs at least three corners, this one has " +
                         std::to_string(corners));
      out.polygon_sizes.push_back(corners);
    }
    if (defined[0] > (1LL << 31) - 1) refuse(path, line_name(first_number) + ": more vertices than genusmap can index");
    joined.clear();
  }
  if (defined[0] == 0) refuse(path, "it contains no vertices ('v' lines)");
  if (out.polygon_sizes.empty()) refuse(path, "it contains no faces ('f' lines)");
  return out;
}

}  // namespace genusmap::io
